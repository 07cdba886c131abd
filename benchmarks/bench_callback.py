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

"""
CPU of one demonstration callback (not a test): our node's against the bare relay's.

Both nodes are built in this process on the grip example and their subscription callbacks
called directly with the steady cycle of demonstrations (each a new id, so each is validated,
journaled, applied and published), in interleaved chunks so that load hits both alike. CPU is
this process's (time.process_time), per call, median over the chunks; journal off and on.
Run: python benchmarks/bench_callback.py [--calls N]
"""

import argparse
from pathlib import Path
import statistics
import sys
import tempfile
import time
from typing import Callable, Optional

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from lfd_ambiguity.client import parameter_values  # noqa: E402
from lfd_ambiguity.core import load_params_file  # noqa: E402
from lfd_ambiguity.node.ambiguity_node import AmbiguityNode  # noqa: E402
from lfd_ambiguity_msgs.msg import Demonstration  # noqa: E402
import rclpy  # noqa: E402
import yaml  # noqa: E402

from benchmarks.bare_relay import BareRelay, steady_cycle  # noqa: E402, I100

REPO = Path(__file__).resolve().parent.parent
CONFIG = REPO / 'config' / 'grip.yaml'
CHUNK = 200


def messages(count: int, prefix: str) -> list[Demonstration]:
    """Return the grip example's steady cycle as ``count`` demonstrations with fresh ids."""
    configs = load_params_file(str(CONFIG))
    primitive = configs['primitives'][0]
    from lfd_ambiguity.core import primitives_config
    cycle = steady_cycle(primitives_config(configs)[primitive].primitive.value_sets)
    return [Demonstration(id=f'{prefix}-{k}', primitive=primitive,
                          parameters=parameter_values(cycle[k % len(cycle)]))
            for k in range(count)]


def cpu_per_call(callback: Callable[[Demonstration], None], msgs: list[Demonstration]) -> float:
    """Return this process's CPU per callback over ``msgs``, in microseconds."""
    start = time.process_time()
    for msg in msgs:
        callback(msg)
    return (time.process_time() - start) / len(msgs) * 1e6


def main(argv: Optional[list[str]] = None) -> int:
    """Build both nodes, call their callbacks in interleaved chunks, print CPU per call."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--calls', type=int, default=4000)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix='bench-callback-') as folder:
        parameters = load_params_file(str(CONFIG))
        params = Path(folder) / 'params.yaml'
        params.write_text(yaml.safe_dump({
            'ambiguity_node': {'ros__parameters': parameters},
            'bare_relay': {'ros__parameters': {'config': str(CONFIG)}}}))
        rclpy.init(args=['--ros-args', '--params-file', str(params)])
        relay = BareRelay()
        nodes = {}
        for journal in ('off', 'on'):
            path = str(Path(folder) / 'journal.sqlite3') if journal == 'on' else ''
            nodes[journal] = AmbiguityNode(parameter_overrides=[
                rclpy.parameter.Parameter('journal_path', value=path)])
        callbacks = {'bare relay': relay._on_demonstration,
                     **{f'ours, journal {j}': n._demonstrated_on('demonstrations')
                        for j, n in nodes.items()}}
        samples: dict[str, list[float]] = {name: [] for name in callbacks}
        for chunk in range(max(1, args.calls // CHUNK)):
            for name, callback in callbacks.items():
                samples[name].append(cpu_per_call(
                    callback, messages(CHUNK, f'{name}-{chunk}')))
        relay_us = statistics.median(samples['bare relay'])
        for name, values in samples.items():
            median = statistics.median(values)
            print(f'callback CPU per demonstration, {name}: {median:.0f} us '
                  f'({median / relay_us:.2f} x the relay)')
        for node in (relay, *nodes.values()):
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
