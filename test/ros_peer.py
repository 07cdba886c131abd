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

"""Test conveniences over DDS: node processes, and a peer built on the shipped client."""

import os
from pathlib import Path
import signal
import subprocess
import time
from typing import Callable, Iterable, Optional

from diagnostic_msgs.msg import DiagnosticArray
from lfd_ambiguity.client import AmbiguityClient
from lfd_ambiguity.node.interfaces import CHOOSE_PARAMETERS, DEMONSTRATIONS, DIAGNOSTICS
from lfd_ambiguity.tools.launching import ros_environment, start_ambiguity_node, stop
from lfd_ambiguity_msgs.msg import Ambiguity, ParameterValue
from lfd_ambiguity_msgs.srv import ChooseParameters, Reset
from rclpy.node import Node
import yaml


def write_params(path: Path, parameters: dict, node_name: str = 'ambiguity_node') -> Path:
    """Write a ROS params file for the node."""
    path.write_text(yaml.safe_dump({node_name: {'ros__parameters': parameters}}))
    return path


def values(**named: str) -> list[ParameterValue]:
    """Build a ParameterValue list from keyword arguments."""
    return [ParameterValue(name=k, value=v) for k, v in named.items()]


class LoggedProcess:
    """A process of ours whose output goes to a log file the test can read."""

    log_path: Path
    process: subprocess.Popen
    stop_timeout = 10.0

    def _open_log(self, log: Path) -> dict:
        self.log_path = log
        self._log = open(log, 'ab')
        return {'stdout': self._log, 'stderr': subprocess.STDOUT}

    def log(self) -> str:
        """Everything the process printed so far."""
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors='replace')

    def _closed(self, code: int) -> int:
        if not self._log.closed:
            self._log.close()
        return code

    def kill(self) -> int:
        """SIGKILL the process, as a crash or power cut would end it; return the exit code."""
        if self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGKILL)
        return self._closed(self.process.wait())

    def stop(self) -> int:
        """Stop like Ctrl-C; return the exit code."""
        return self._closed(stop(self.process, timeout=self.stop_timeout))


class NodeProcess(LoggedProcess):
    """The ambiguity node running in its own process on this test run's domain."""

    def __init__(self, params_file: Path, log: Path, extra_ros_args: Iterable[str] = (),
                 journal: Optional[Path] = None):
        self.env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
        # Each node its own journal beside its log unless a test shares one on purpose.
        self.journal = journal if journal is not None else log.with_suffix('.journal.sqlite3')
        self.process = start_ambiguity_node(
            str(params_file), self.env,
            ['-p', f'journal_path:={self.journal}', *extra_ros_args], **self._open_log(log))


class Peer(Node):
    """What a recognition node and a robot controller would do, over DDS: a client and more."""

    def __init__(self, primitives: Iterable[str] = ('grip',)) -> None:
        super().__init__(f'test_peer_{os.getpid()}_{time.monotonic_ns()}')
        self.client = AmbiguityClient(node=self)
        self.latest: dict[str, Ambiguity] = {}
        self.history: dict[str, list[Ambiguity]] = {}
        for name in primitives:
            self.client.on_ambiguity(name, self._on_ambiguity)
        self.publisher = self.client.publisher(DEMONSTRATIONS)
        self.choose_client = self.client.service(CHOOSE_PARAMETERS)
        self.diagnostics: dict[str, dict[str, str]] = {}
        self.create_subscription(DIAGNOSTICS.type_, DIAGNOSTICS.name, self._on_diagnostics,
                                 DIAGNOSTICS.qos)
        self._count = 0

    def _on_ambiguity(self, msg: Ambiguity) -> None:
        self.latest[msg.primitive] = msg
        self.history.setdefault(msg.primitive, []).append(msg)

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            values['_level'] = str(int.from_bytes(status.level, 'little')
                                   if isinstance(status.level, bytes) else status.level)
            values['_message'] = status.message
            self.diagnostics[status.name] = values

    def wait_diagnostics(self, condition: Callable[[dict[str, dict[str, str]]], bool],
                         timeout: float = 30.0) -> dict[str, dict[str, str]]:
        """Wait for a /diagnostics message (a fresh one) that satisfies ``condition``."""
        self.diagnostics = {}
        assert self.spin_until(lambda: bool(self.diagnostics) and condition(self.diagnostics),
                               timeout), f'diagnostics never matched; last: {self.diagnostics}'
        return self.diagnostics

    def counter(self, key: str, status: str = 'ambiguity_node: learning') -> int:
        """Return one counter of the latest /diagnostics (0 when absent)."""
        return int(self.diagnostics.get(status, {}).get(key, '0'))

    def reset(self, primitive: str = 'grip', ident: str = '',
              timeout: float = 10.0) -> Reset.Response:
        """Call the reset service and wait for the answer."""
        return self.client.reset(primitive, ident, timeout)

    def spin_until(self, condition: Callable[[], bool], timeout: float = 15.0) -> bool:
        """Spin until ``condition()`` holds or the timeout passes."""
        return self.client.wait_until(condition, timeout)

    def wait_ready(self, primitive: str = 'grip', timeout: float = 20.0) -> Ambiguity:
        """Wait for the node: its latched state, the subscription and the service."""
        assert self.spin_until(lambda: primitive in self.latest
                               and self.publisher.get_subscription_count() > 0
                               and self.choose_client.service_is_ready(), timeout), \
            'node did not come up'
        return self.latest[primitive]

    def demonstrate(self, primitive: str = 'grip', ident: Optional[str] = None,
                    **named: str) -> None:
        """Publish one demonstration."""
        self._count += 1
        self.client.demonstrate(primitive, named, ident or f'test-{self._count}')

    def demonstrate_cycle(self, prefix: str, count: int, start: int = 0) -> None:
        """Publish grip demonstrations ``<prefix><n>`` for n from ``start``, cycling the values."""
        for index in range(start, start + count):
            self.demonstrate(ident=f'{prefix}{index}', type=('cube', 'ball')[index % 2],
                             colour=('red', 'blue', 'green')[index % 3])

    def wait_demonstrations(self, count: int, primitive: str = 'grip',
                            timeout: float = 15.0) -> Ambiguity:
        """Wait until the latched state counts ``count`` demonstrations."""
        assert self.spin_until(lambda: primitive in self.latest
                               and self.latest[primitive].demonstrations >= count, timeout), \
            f'never saw {count} demonstrations of {primitive}'
        return self.latest[primitive]

    def choose(self, primitive: str = 'grip', candidates: Iterable[dict] = (),
               timeout: float = 10.0) -> ChooseParameters.Response:
        """Call choose_parameters and wait for the answer."""
        return self.client.choose(primitive, candidates, timeout=timeout)

    def destroy_node(self) -> None:
        """Drop the client's entities, then the node."""
        self.client.destroy()
        super().destroy_node()
