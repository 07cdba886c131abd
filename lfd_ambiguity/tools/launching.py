# Copyright 2026 lfd_ambiguity contributors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""Start and stop our nodes as separate processes (used by the demo, tests and benchmarks)."""

import fcntl
import os
from pathlib import Path
import random
import signal
import subprocess
import sys
import tempfile
from typing import Mapping, Optional, Sequence

PACKAGE_ROOT = Path(__file__).resolve().parents[2]


def shipped(source: str, package: str = 'lfd_ambiguity',
            installed: Optional[str] = None) -> Path:
    """
    Find a shipped file or folder: in the source tree, else in an installed share/ folder.

    ``source`` is relative to the source tree (``config/grip.yaml``, ``msg_defs/msg``);
    ``installed`` relative to ``share/<package>`` (default: the same as ``source``). The
    share/ folders are those of AMENT_PREFIX_PATH, then this Python's prefix (a venv).
    """
    in_tree = PACKAGE_ROOT / source
    if in_tree.exists():
        return in_tree
    prefixes = os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) + [sys.prefix]
    for prefix in filter(None, prefixes):
        candidate = Path(prefix) / 'share' / package / (installed or source)
        if candidate.exists():
            return candidate
    raise FileNotFoundError(f'cannot find {installed or source} of {package} (looked in '
                            f'{in_tree} and share/{package} under AMENT_PREFIX_PATH and '
                            f'{sys.prefix})')


_LOCK_DIR = Path(tempfile.gettempdir()) / 'lfd_ambiguity-domains'
_held: list = []   # open lock files: a reservation lasts as long as this process


def reserve_domain_id(first: int = 1, last: int = 101) -> int:
    """
    Reserve a ROS domain id no other process of ours holds, for this process's lifetime.

    An exclusive flock on a file per id in the temp dir: concurrent test runs, demos and
    benchmarks on one machine never share a domain; a crashed holder frees its id.
    """
    _LOCK_DIR.mkdir(exist_ok=True)
    ids = list(range(first, last + 1))
    random.SystemRandom().shuffle(ids)
    for domain_id in ids:
        handle = open(_LOCK_DIR / f'{domain_id}.lock', 'a')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _held.append(handle)
        return domain_id
    raise RuntimeError(f'every ROS domain id from {first} to {last} is in use here')


def ros_environment(domain_id: Optional[int] = None,
                    base: Optional[Mapping[str, str]] = None) -> dict[str, str]:
    """Return an environment on its own ROS domain, discovery limited to this machine."""
    env = dict(os.environ if base is None else base)
    if domain_id is None:
        domain_id = reserve_domain_id()
    env['ROS_DOMAIN_ID'] = str(domain_id)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['PYTHONPATH'] = os.pathsep.join(
        p for p in (str(PACKAGE_ROOT), env.get('PYTHONPATH', '')) if p)
    env.setdefault('PYTHONUNBUFFERED', '1')
    return env


def start_module(module: str, ros_args: Sequence[str], env: Mapping[str, str],
                 **popen_kwargs) -> subprocess.Popen:
    """Run ``python -m module --ros-args ...`` in its own process group."""
    command = [sys.executable, '-m', module]
    if ros_args:
        command += ['--ros-args', *ros_args]
    return subprocess.Popen(command, env=dict(env), start_new_session=True, **popen_kwargs)


def start_ambiguity_node(params_file: str, env: Mapping[str, str],
                         extra_ros_args: Sequence[str] = (), **popen_kwargs) -> subprocess.Popen:
    """Start the intention-learning node on ``params_file``."""
    return start_module('lfd_ambiguity.node.ambiguity_node',
                        ['--params-file', str(params_file), *extra_ros_args], env,
                        **popen_kwargs)


def start_teacher(script: str, env: Mapping[str, str], period: float = 0.2,
                  **popen_kwargs) -> subprocess.Popen:
    """Start the simulated teacher on a demonstration script."""
    return start_module('lfd_ambiguity.tools.teacher',
                        ['-p', f'script:={script}', '-p', f'period:={period}'], env,
                        **popen_kwargs)


def stop(process: subprocess.Popen, timeout: float = 10.0) -> int:
    """Interrupt a node like Ctrl-C would, then kill its group if it does not exit."""
    if process.poll() is None:
        try:
            os.killpg(process.pid, signal.SIGINT)
            return process.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return process.wait()
