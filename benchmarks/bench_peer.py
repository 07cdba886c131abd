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
Cost of a hostile DDS peer (not a test): choose_parameters during a refusal flood, and RSS.

1. choose_parameters p50 idle, then during a flood of refused demonstrations (40 000 by
   default, values outside the value set) published by another process as fast as it can;
   the ratio (goal <= 5), the node's CPU per refused demonstration and the log it wrote.
2. The node's RSS idle and after oversized demonstrations (100 x 10 MB by default: the
   issue's 1 GB); the ratio (goal <= 2).

The flood runs at 2 000 a second (the issue's measured rate), then as fast as the node takes
them (the node is then always busy: the ratio shows how much the services suffer for it).
Run: python benchmarks/bench_peer.py [--flood N] [--rates 2000,0] [--oversized N --size BYTES]
[--skip-rss]
"""

import argparse
import os
from pathlib import Path
import statistics
import subprocess
import sys
import tempfile
import time
from typing import Callable, Optional

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from lfd_ambiguity.client import AmbiguityClient, parameter_values  # noqa: E402
from lfd_ambiguity.node.interfaces import DEMONSTRATIONS, DIAGNOSTICS  # noqa: E402
from lfd_ambiguity.tools.launching import (reserve_domain_id, ros_environment,  # noqa: E402
                                           start_ambiguity_node, stop)
from lfd_ambiguity_msgs.msg import Demonstration  # noqa: E402
import rclpy  # noqa: E402
import yaml  # noqa: E402

GRIP = {'primitives': ['grip'],
        'grip': {'space': 'power_set', 'parameters': ['type', 'colour'],
                 'type': {'values': ['cube', 'ball']},
                 'colour': {'values': ['red', 'blue', 'green']}}}
CANDIDATES = [{'type': 'ball', 'colour': 'red'}, {'type': 'cube', 'colour': 'green'}]


def refused_demonstration(index: int, colour: str = 'purple') -> Demonstration:
    """Build a demonstration the grip node refuses: its colour is outside the value set."""
    return Demonstration(id=f'flood-{index}', primitive='grip', parameters=parameter_values(
        {'type': 'ball', 'colour': colour}))


def flooder(count: int, size: int, rate: float) -> int:
    """
    Publish ``count`` refused demonstrations, ``rate`` a second (0: as fast as taken).

    ``size``: the length of the refused value (0: a short value outside the value set).
    """
    with AmbiguityClient('bench_peer_flooder') as client:
        publisher = client.publisher(DEMONSTRATIONS)
        client.wait_until(lambda: publisher.get_subscription_count() > 0, 30.0)
        colour = 'x' * size if size else 'purple'
        print('flooding', flush=True)
        start = time.monotonic()
        for index in range(count):
            if rate:
                time.sleep(max(0.0, start + index / rate - time.monotonic()))
            message = refused_demonstration(index, colour)
            while True:
                try:
                    publisher.publish(message)
                    break
                except RuntimeError:   # the writer's history is full: as fast as it takes them
                    time.sleep(0.001)
        publisher.wait_for_all_acked(rclpy.duration.Duration(seconds=600))
    return 0


def cpu_seconds(pid: int) -> float:
    """User and system CPU a process used so far."""
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def rss_mb(pid: int) -> float:
    """Resident memory of a process, in MB."""
    for line in Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith('VmRSS:'):
            return int(line.split()[1]) / 1024
    return float('nan')


class Watcher:
    """The measuring side: a client that times choose_parameters and reads /diagnostics."""

    def __init__(self) -> None:
        self.client = AmbiguityClient('bench_peer_client')
        self.counts: dict[str, str] = {}
        self.client.node.create_subscription(DiagnosticArray, DIAGNOSTICS.name,
                                             self._on_diagnostics, DIAGNOSTICS.qos)
        self.client.wait_for_node(60.0)

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name.endswith(': learning'):
                self.counts = {kv.key: kv.value for kv in status.values}

    def refused(self, reason: str) -> int:
        """Refusals of ``reason`` the node counted, as of its latest /diagnostics."""
        return int(self.counts.get(f'refused.{reason}', '0'))

    def choose_ms(self) -> float:
        """Time one choose_parameters call with two candidates, in ms."""
        start = time.perf_counter()
        answer = self.client.choose('grip', CANDIDATES, timeout=120.0)
        elapsed = (time.perf_counter() - start) * 1e3
        assert answer.success, answer.message
        return elapsed

    def wait(self, condition: Callable[[], bool], timeout: float) -> bool:
        """Let callbacks run until ``condition()`` holds or ``timeout`` passes."""
        return self.client.wait_until(condition, timeout)


def start_flooder(env: dict[str, str], count: int, size: int,
                  rate: float = 0.0) -> subprocess.Popen:
    """Start the flooding peer in its own process; return once it publishes."""
    process = subprocess.Popen(
        [sys.executable, str(Path(__file__).resolve()), '--flooder', str(count),
         '--size', str(size), '--rate', str(rate)], env=env, stdout=subprocess.PIPE, text=True)
    assert process.stdout.readline().strip() == 'flooding'
    return process


def choose_during_flood(watcher: Watcher, env: dict[str, str], pid: int, log: Path,
                        count: int, calls: int, rate: float) -> None:
    """Section 1: choose p50 idle and during a flood of ``count`` refused demonstrations."""
    idle = [watcher.choose_ms() for _ in range(calls)]
    before = watcher.refused('unknown_value')
    count += before
    cpu, logged = cpu_seconds(pid), log.stat().st_size
    started = time.monotonic()
    flood = start_flooder(env, count - before, 0, rate)
    during = []
    while watcher.refused('unknown_value') < count:
        during.append(watcher.choose_ms())
        if flood.poll() is not None:   # all published and acknowledged: wait for the count
            if not watcher.wait(lambda: watcher.refused('unknown_value') >= count, 60.0):
                raise SystemExit(f'the flooder exited {flood.returncode}; the node counted '
                                 f'{watcher.refused("unknown_value")} of {count}')
    elapsed = time.monotonic() - started
    flood.wait()
    cpu, logged = cpu_seconds(pid) - cpu, log.stat().st_size - logged
    p50_idle, p50_flood = statistics.median(idle), statistics.median(during)
    print(f'choose_parameters p50 idle: {p50_idle:.2f} ms ({len(idle)} calls)')
    count -= before
    pace = f'{rate:g} a second' if rate else 'as fast as the node takes them'
    print(f'choose_parameters p50 during a flood of {count} refused demonstrations ({pace}): '
          f'{p50_flood:.2f} ms ({len(during)} calls in {elapsed:.1f} s)')
    print(f'choose p50 ratio flood / idle: {p50_flood / p50_idle:.2f} (goal <= 5)')
    print(f'node CPU per refused demonstration: {cpu / count * 1e6:.0f} us '
          '(answers included)')
    print(f'log written during the flood: {logged} bytes ({logged / count:.1f} per refusal)')


def memory_after_oversized(watcher: Watcher, env: dict[str, str], pid: int, count: int,
                           size: int) -> None:
    """Section 2: RSS idle and after ``count`` oversized demonstrations of ``size`` bytes."""
    idle = rss_mb(pid)
    before = watcher.refused('oversized_string')
    flood = start_flooder(env, count, size)
    watcher.wait(lambda: watcher.refused('oversized_string') >= before + count, 600.0)
    flood.wait()
    watcher.wait(lambda: False, 1.0)
    after = rss_mb(pid)
    print(f'RSS idle: {idle:.0f} MB; after {count} x {size / 1e6:g} MB oversized '
          f'demonstrations: {after:.0f} MB; ratio {after / idle:.2f} (goal <= 2)')


def main(argv: Optional[list[str]] = None) -> int:
    """Start a node and a client on a private domain, measure, stop."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--flood', type=int, default=40_000)
    parser.add_argument('--calls', type=int, default=200)
    parser.add_argument('--oversized', type=int, default=100)
    parser.add_argument('--size', type=int, default=10_000_000)
    parser.add_argument('--rates', default='2000,0',
                        help='flood rates a second, comma-separated; 0: as fast as taken')
    parser.add_argument('--skip-rss', action='store_true')
    parser.add_argument('--flooder', type=int, help=argparse.SUPPRESS)
    parser.add_argument('--rate', type=float, default=0.0, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.flooder is not None:
        return flooder(args.flooder, args.size, args.rate)
    env = ros_environment(reserve_domain_id())
    os.environ.update({k: env[k] for k in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE')})
    print(f'load average at start: {os.getloadavg()[0]:.2f} ({os.cpu_count()} cores)')
    with tempfile.TemporaryDirectory(prefix='bench-peer-') as folder:
        params, log = Path(folder) / 'params.yaml', Path(folder) / 'node.log'
        params.write_text(yaml.safe_dump({'ambiguity_node': {'ros__parameters': GRIP}}))
        with open(log, 'wb') as out:
            node = start_ambiguity_node(str(params), env, [
                '-p', f'journal_path:={folder}/journal.sqlite3', '-p',
                'diagnostics_period:=0.5'], stdout=out, stderr=subprocess.STDOUT)
            rclpy.init()
            watcher = Watcher()
            try:
                for rate in (float(r) for r in args.rates.split(',') if r):
                    choose_during_flood(watcher, env, node.pid, log, args.flood, args.calls,
                                        rate)
                if not args.skip_rss:
                    memory_after_oversized(watcher, env, node.pid, args.oversized, args.size)
            finally:
                watcher.client.destroy()
                rclpy.try_shutdown()
                stop(node)
    print(f'load average at end: {os.getloadavg()[0]:.2f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
