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
After each flood of our node, the same flood of a bare sink (benchmarks/bare_relay.py: takes
and drops each demonstration, a std_srvs Trigger beside; our topic, QoS and Fast DDS profile)
gives the floor: its Trigger p50 ratio and the demonstrations it takes a second beside ours.
Run: python benchmarks/bench_peer.py [--flood N] [--rates 2000,0] [--oversized N --size BYTES]
[--skip-rss] [--skip-bare] [--pause SECONDS]
"""

import argparse
from dataclasses import dataclass
import os
from pathlib import Path
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from typing import Callable, Optional

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from lfd_ambiguity.client import AmbiguityClient, parameter_values  # noqa: E402
from lfd_ambiguity.node.interfaces import DEMONSTRATIONS, DIAGNOSTICS, Interface  # noqa: E402
from lfd_ambiguity.tools.launching import (reserve_domain_id, ros_environment,  # noqa: E402
                                           start_ambiguity_node, stop)
from lfd_ambiguity_msgs.msg import Demonstration  # noqa: E402
import rclpy  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402
import yaml  # noqa: E402

GRIP = {'primitives': ['grip'],
        'grip': {'space': 'power_set', 'parameters': ['type', 'colour'],
                 'type': {'values': ['cube', 'ball']},
                 'colour': {'values': ['red', 'blue', 'green']}}}
CANDIDATES = [{'type': 'ball', 'colour': 'red'}, {'type': 'cube', 'colour': 'green'}]
#: The bare sink's namespace: the flood reaches it alone.
SINK_NAMESPACE = '/bare'


def refused_demonstration(index: int, colour: str = 'purple') -> Demonstration:
    """Build a demonstration the grip node refuses: its colour is outside the value set."""
    return Demonstration(id=f'flood-{index}', primitive='grip', parameters=parameter_values(
        {'type': 'ball', 'colour': colour}))


def flooder(count: int, size: int, rate: float, namespace: str = '') -> int:
    """
    Publish ``count`` refused demonstrations, ``rate`` a second (0: as fast as taken).

    ``size``: the length of the refused value (0: a short value outside the value set);
    ``namespace``: the one of the node flooded (the bare sink's).
    """
    with AmbiguityClient('bench_peer_flooder', namespace=namespace) as client:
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


def start_flooder(env: dict[str, str], count: int, size: int, rate: float = 0.0,
                  namespace: str = '') -> subprocess.Popen:
    """Start the flooding peer in its own process; return once it publishes."""
    process = subprocess.Popen(
        [sys.executable, str(Path(__file__).resolve()), '--flooder', str(count),
         '--size', str(size), '--rate', str(rate), '--namespace', namespace], env=env,
        stdout=subprocess.PIPE, text=True)
    assert process.stdout.readline().strip() == 'flooding'
    return process


@dataclass
class Flooded:
    """One node under one flood: its call's p50 idle and during it, the pace it took them."""

    idle: list[float]
    during: list[float]
    count: int
    seconds: float
    cpu: float

    @property
    def ratio(self) -> float:
        """p50 during the flood over p50 idle (the goal's figure)."""
        return statistics.median(self.during) / statistics.median(self.idle)

    @property
    def per_second(self) -> float:
        """Demonstrations the node took a second during the flood."""
        return self.count / self.seconds


def flood_one(call_ms: Callable[[], float], taken: Callable[[], int],
              wait: Callable[[Callable[[], bool], float], bool], env: dict[str, str],
              pid: int, count: int, calls: int, rate: float, namespace: str = '',
              pause: float = 0.0) -> Flooded:
    """
    Time ``calls`` calls idle, then calls one after the other during a flood of ``count``.

    ``taken()``: how many demonstrations the node took so far; the flood ends when it has
    taken ``count`` more. ``pause``: seconds the node is stopped (SIGSTOP) 2 s into the
    flood, as a load spike would hold it, so that its reader fills.
    """
    idle = [call_ms() for _ in range(calls)]
    before = taken()
    cpu = cpu_seconds(pid)
    started = time.monotonic()
    flood = start_flooder(env, count, 0, rate, namespace)
    during = []
    while taken() < before + count:
        if pause and time.monotonic() > started + 2.0:
            os.kill(pid, signal.SIGSTOP)
            time.sleep(pause)
            os.kill(pid, signal.SIGCONT)
            pause = 0.0
        during.append(call_ms())
        if flood.poll() is not None:   # all published and acknowledged: wait for the count
            if not wait(lambda: taken() >= before + count, 60.0):
                raise SystemExit(f'the flooder exited {flood.returncode}; the node took '
                                 f'{taken() - before} of {count}')
    elapsed = time.monotonic() - started
    flood.wait()
    return Flooded(idle, during, count, elapsed, cpu_seconds(pid) - cpu)


def choose_during_flood(watcher: Watcher, env: dict[str, str], pid: int, log: Path,
                        count: int, calls: int, rate: float,
                        sink: Optional['Sink'] = None, pause: float = 0.0) -> None:
    """Section 1: choose p50 idle and during a flood of ``count`` refused demonstrations."""
    logged = log.stat().st_size
    ours = flood_one(watcher.choose_ms, lambda: watcher.refused('unknown_value'),
                     watcher.wait, env, pid, count, calls, rate, pause=pause)
    logged = log.stat().st_size - logged
    pace = f'{rate:g} a second' if rate else 'as fast as the node takes them'
    print(f'choose_parameters p50 idle: {statistics.median(ours.idle):.2f} ms '
          f'({len(ours.idle)} calls)')
    print(f'choose_parameters p50 during a flood of {count} refused demonstrations ({pace}): '
          f'{statistics.median(ours.during):.2f} ms ({len(ours.during)} calls in '
          f'{ours.seconds:.1f} s)')
    print(f'choose p50 ratio flood / idle: {ours.ratio:.2f} (goal <= 5)')
    print(f'node CPU per refused demonstration: {ours.cpu / count * 1e6:.0f} us '
          '(answers included)')
    print(f'log written during the flood: {logged} bytes ({logged / count:.1f} per refusal)')
    if sink is None:
        return
    bare = flood_one(sink.trigger_ms, sink.taken, watcher.wait, env, sink.pid, count, calls,
                     rate, SINK_NAMESPACE, pause)
    print(f'bare sink (takes and drops them; Trigger) p50 idle: '
          f'{statistics.median(bare.idle):.2f} ms, during the same flood: '
          f'{statistics.median(bare.during):.2f} ms ({len(bare.during)} calls in '
          f'{bare.seconds:.1f} s); ratio {bare.ratio:.2f}')
    print(f'taken a second, ours / bare sink: {ours.per_second:.0f} / {bare.per_second:.0f}; '
          f'CPU per demonstration {ours.cpu / count * 1e6:.0f} / {bare.cpu / count * 1e6:.0f} us')


class Sink:
    """The bare sink (benchmarks/bare_relay.py): the floor of a flood, in its own namespace."""

    def __init__(self, watcher: Watcher, process: subprocess.Popen) -> None:
        self.pid = process.pid
        self.client = watcher.client
        self.interface = Interface(f'{SINK_NAMESPACE}/trigger', Trigger)
        self.count, self.fresh = 0, False
        self.client.call(self.interface, Trigger.Request(), timeout=60.0)

    def trigger_ms(self) -> float:
        """Time one Trigger call, in ms; keep the count of demonstrations it answers."""
        start = time.perf_counter()
        answer = self.client.call(self.interface, Trigger.Request(), timeout=120.0)
        elapsed = (time.perf_counter() - start) * 1e3
        self.count, self.fresh = int(answer.message), True
        return elapsed

    def taken(self) -> int:
        """Demonstrations the sink took: the latest timed answer's, else asked anew."""
        if not self.fresh:
            self.trigger_ms()
        self.fresh = False
        return self.count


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
    parser.add_argument('--skip-bare', action='store_true',
                        help='no bare sink flooded after our node')
    parser.add_argument('--pause', type=float, default=0.0,
                        help='seconds each flooded node is stopped (SIGSTOP) 2 s into the '
                        'flood, as a load spike would hold it')
    parser.add_argument('--flooder', type=int, help=argparse.SUPPRESS)
    parser.add_argument('--rate', type=float, default=0.0, help=argparse.SUPPRESS)
    parser.add_argument('--namespace', default='', help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.flooder is not None:
        return flooder(args.flooder, args.size, args.rate, args.namespace)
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
            bare = None if args.skip_bare else subprocess.Popen(
                [sys.executable, '-m', 'benchmarks.bare_relay', 'sink', '--ros-args', '-r',
                 f'__ns:={SINK_NAMESPACE}'], env=env, start_new_session=True,
                stdout=subprocess.DEVNULL)
            rclpy.init()
            watcher = Watcher()
            try:
                sink = None if bare is None else Sink(watcher, bare)
                for rate in (float(r) for r in args.rates.split(',') if r):
                    choose_during_flood(watcher, env, node.pid, log, args.flood, args.calls,
                                        rate, sink, args.pause)
                if not args.skip_rss:
                    memory_after_oversized(watcher, env, node.pid, args.oversized, args.size)
            finally:
                watcher.client.destroy()
                rclpy.try_shutdown()
                stop(node)
                if bare is not None:
                    stop(bare)
    print(f'load average at end: {os.getloadavg()[0]:.2f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
