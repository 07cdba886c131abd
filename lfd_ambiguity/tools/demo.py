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

"""The main job: node and simulated teacher over real DDS, watched and queried from here."""

import argparse
from pathlib import Path
import shutil
import sys
import tempfile
import time
from typing import Optional

from lfd_ambiguity_msgs.msg import Ambiguity as AmbiguityMsg
from lfd_ambiguity_msgs.srv import ChooseParameters
import rclpy

from .launching import ros_environment, shipped, start_ambiguity_node, start_teacher, stop
from ..client import AmbiguityClient, NodeNotAvailable
from ..core import load_params_file, primitives_config
from ..core.recordings.demonstration_script import load_script

DEFAULT_CONFIG = shipped('config/grip.yaml')
DEFAULT_SCRIPT = shipped('config/grip_demonstrations.yaml')


def describe(msg: AmbiguityMsg) -> str:
    """One line per ambiguity update, e.g. ``grip  demos=1  ambiguity=8 ...``."""
    value = msg.ambiguity if not msg.decimal_omitted else f'2^{msg.log2_ambiguity:.1f}'
    carts = ' '.join(f'{c.parameter}={c.size}' for c in msg.cart_sets)
    flag = '  COLLAPSED' if msg.collapsed else ''
    belief = (f'\n{"":9}posterior: {msg.effective_hypotheses:.2f} effective hypotheses; most '
              f'probable "{msg.most_probable}" ({msg.most_probable_probability:.2f})'
              if msg.posterior_available else '')
    return (f'{msg.primitive:<8} demonstrations={msg.demonstrations:<3} '
            f'ambiguity={value:<6} log2={msg.log2_ambiguity:6.3f}  '
            f'cart sets: {carts or "-"}{flag}{belief}')


def describe_choice(response: ChooseParameters.Response) -> str:
    """Readable choose_parameters answer."""
    lines = [f'  success={response.success} strategy={response.strategy} '
             f'confidence={response.confidence:.3f} '
             f'chosen_candidate={response.chosen_candidate}', f'  message: {response.message}']
    for p in response.assignment:
        lines.append(f'  {p.name}: use {p.value!r} (acceptable: {", ".join(p.acceptable_values)})')
    return '\n'.join(lines)


def run(config: Path, script_path: Path, timeout: float,
        domain_id: Optional[int] = None) -> int:
    """Run the whole demo; 0 when every demonstration was counted and the query answered."""
    primitives = list(primitives_config(load_params_file(str(config))))
    script = load_script(str(script_path))
    env = ros_environment(domain_id)
    print(f'ROS_DOMAIN_ID={env["ROS_DOMAIN_ID"]} (localhost only); config {config}', flush=True)
    # A fresh journal per demo run, so every run starts from H_0 and leaves nothing behind.
    journal_dir = tempfile.mkdtemp(prefix='lfd_demo-')
    node = start_ambiguity_node(str(config), env,
                                ['-p', f'journal_path:={journal_dir}/journal.sqlite3'])
    teacher, client = None, None
    rclpy.init(domain_id=int(env['ROS_DOMAIN_ID']))
    try:
        client = AmbiguityClient('demo_observer')
        latest: dict[str, AmbiguityMsg] = {}

        def show(msg: AmbiguityMsg) -> None:
            latest[msg.primitive] = msg
            print(describe(msg), flush=True)

        for primitive in primitives:
            client.on_ambiguity(primitive, show)
        deadline = time.monotonic() + timeout
        client.wait_until(lambda: len(latest) >= len(primitives),
                          deadline - time.monotonic())
        teacher = start_teacher(str(script_path), env)
        expected = dict.fromkeys(primitives, 0)
        for demo in script.demonstrations:
            expected[demo.primitive] = expected.get(demo.primitive, 0) + 1
        client.wait_until(lambda: teacher.poll() is not None and all(
            p in latest and latest[p].demonstrations >= n
            for p, n in expected.items() if p in primitives), deadline - time.monotonic())
        if teacher.wait(timeout=max(1.0, deadline - time.monotonic())) != 0:
            print('demo: the teacher failed', file=sys.stderr)
            return 1
        status = 0
        for primitive in primitives:
            for label, candidates in (('no candidates', ()),
                                      ('perceived candidates',
                                       script.candidates.get(primitive, ()))):
                if label != 'no candidates' and not candidates:
                    continue
                try:
                    response = client.choose(primitive, candidates)
                except NodeNotAvailable:
                    print(f'demo: choose_parameters did not answer for {primitive}',
                          file=sys.stderr)
                    return 1
                shown = '; '.join(', '.join(f'{k}={v}' for k, v in c) for c in candidates)
                print(f'choose_parameters({primitive}, {label}{": " + shown if shown else ""})')
                print(describe_choice(response), flush=True)
                status |= 0 if response.success else 1
        return status
    finally:
        if teacher is not None:
            stop(teacher)
        stop(node)
        shutil.rmtree(journal_dir, ignore_errors=True)
        if client is not None:
            client.destroy()
        rclpy.try_shutdown()


def main(argv: Optional[list[str]] = None) -> int:
    """Command line: ``lfd_demo [--config YAML] [--script YAML]``."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--config', type=Path, default=DEFAULT_CONFIG,
                        help='ROS params file of the node (default: the paper grip example)')
    parser.add_argument('--script', type=Path, default=DEFAULT_SCRIPT,
                        help='demonstration script of the simulated teacher')
    parser.add_argument('--timeout', type=float, default=60.0, help='seconds before giving up')
    parser.add_argument('--domain-id', type=int, default=None,
                        help='ROS_DOMAIN_ID to run on (default: a random one, so the demo '
                             'never joins a live system)')
    args = parser.parse_args(argv)
    try:
        return run(args.config, args.script, args.timeout, args.domain_id)
    except KeyboardInterrupt:   # Ctrl-C: run() has stopped the node and the teacher
        print('demo: interrupted', file=sys.stderr)
        return 0


if __name__ == '__main__':
    sys.exit(main())
