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
`make bench`: our node against a bare rclpy relay, side by side in one run, as ratios.

Both run in their own processes on one private ROS domain, on the same executor kind, with
the same names, types and QoS; one client process times both with the same code, alternating
between them sample by sample so that load from elsewhere on the machine hits both alike. The
ratios (ours / bare) are the result; absolute numbers depend on the machine. Writes JSON and
a PNG.
With --aa both slots run the bare relay: the ratios then show the harness's own noise.
With --baseline-tree a third target, our node from another checkout (say main), runs in the
same run, timed the same way: its ratios are the "before" beside ours, "after".
With --large the run is followed by one on the large configuration (50 parameters x 10^4
values, generated), and the ratios of both are printed side by side.
"""

import argparse
from importlib import metadata
import inspect
import json
import os
from pathlib import Path
import platform
import subprocess
import sys
import time
from typing import Any, Optional
import uuid

from lfd_ambiguity.core import DEMONSTRATION, Event, Journal, primitives_config
from lfd_ambiguity.node.spinning import EXECUTOR_KINDS
from lfd_ambiguity.tools.launching import (PACKAGE_ROOT, ros_environment, start_ambiguity_node,
                                           start_module, stop)
import numpy
import rclpy

from .bare_relay import steady_cycle
from .bench_figure import write_figure
from .large_config import large_mapping, PARAMETERS, read_params, VALUES, write_params
from .machine import cpu_model
from .ros_client import BenchClient, demonstration

TARGETS = ('bare', 'ours')
#: Our node from another checkout (--baseline-tree): "before", timed beside ours.
BASE = 'base'
#: Timed service calls: (label, target, request case). ``ours`` asks with 100 Instance
#: messages, ``ours_compact`` with the same candidates in the compact form.
SERVICE_CASES = (('bare', 'bare', 'trigger'), ('ours', 'ours', 'nested'),
                 ('ours_compact', 'ours', 'compact'))
BASE_SERVICE_CASES = (('base', BASE, 'nested'), ('base_compact', BASE, 'compact'))
AA_SERVICE_CASES = (('bare', 'bare', 'trigger'), ('ours', 'ours', 'trigger'))
#: journal_sync values of our node; the latency goal is against the floor only for full.
JOURNAL_SYNCS = ('full', 'normal')
#: The issue's targets for the ratios ours / bare: (ratio, comparison, bound). The latency
#: goal is 1.1 x the durability floor with journal_sync full, 1.1 x bare otherwise.
GOALS = (('throughput', '>=', 1.0), ('latency_p50', '<=', 1.1),
         ('latency_over_floor_p50', '<=', 1.1), ('service_compact_p50', '<=', 1.2),
         ('lost', '==', 0))
#: Counts of the --large run, at most (its messages are megabytes: each publish costs
#: milliseconds), and its waits, at least.
LARGE_COUNTS = {'latency_count': 100, 'burst': 200, 'bursts': 2, 'service_count': 60,
                'rounds': 4, 'warmup': 10}
LARGE_WAITS = {'timeout': 60.0, 'idle_timeout': 30.0, 'start_timeout': 180.0}
#: Printed side by side for --large (and for --baseline-tree).
SIDE_BY_SIDE = ('throughput', 'latency_p50', 'latency_floor_p50', 'latency_over_floor_p50',
                'service_p50', 'service_compact_p50', 'lost')


def machine() -> dict[str, Any]:
    """Describe where the numbers come from."""
    return {'nproc': os.cpu_count(), 'cpu_model': cpu_model(), 'platform': platform.platform(),
            'python': platform.python_version(),
            'rclpy': metadata.version('ros-jazzy-rclpy'),
            'rmw': rclpy.utilities.get_rmw_implementation_identifier(),
            'loadavg_start': os.getloadavg()}


def summary(samples: list[float]) -> dict[str, Any]:
    """Percentiles in microseconds of the samples given in seconds."""
    if not samples:
        return {'n': 0}
    p50, p90, p99 = numpy.percentile(numpy.array(samples) * 1e6, [50, 90, 99])
    return {'n': len(samples), 'p50_us': float(p50), 'p90_us': float(p90),
            'p99_us': float(p99), 'mean_us': float(numpy.mean(samples) * 1e6),
            'max_us': float(max(samples) * 1e6)}


def ratios(results: dict[str, Any], target: str = 'ours') -> dict[str, float]:
    """Ours / bare for every compared metric; above 1 means ours is bigger (for time: slower)."""
    bare, ours = results['bare'], results[target]
    out: dict[str, float] = {}
    if bare['throughput_median'] > 0:
        out['throughput'] = ours['throughput_median'] / bare['throughput_median']
    for label, mine in (('latency', 'latency'), ('service', 'service'),
                        ('service_compact', 'service_compact')):
        theirs = bare['latency'] if label == 'latency' else bare['service']
        if mine in ours and ours[mine]['n'] and theirs['n']:
            for pct in ('p50', 'p90', 'p99'):
                out[f'{label}_{pct}'] = ours[mine][f'{pct}_us'] / theirs[f'{pct}_us']
    commit = results['ours'].get('journal_commit', {})
    if commit.get('n') and bare['latency']['n']:
        # A node doing nothing but commit before it publishes could not be faster than this.
        out['latency_floor_p50'] = 1 + commit['p50_us'] / bare['latency']['p50_us']
        if 'latency_p50' in out:
            out['latency_over_floor_p50'] = out['latency_p50'] / out['latency_floor_p50']
    out['lost'] = float(ours['lost'] + ours['timeouts'])
    return out


def goals(measured: dict[str, float], journal_sync: Optional[str]) -> list[dict[str, Any]]:
    """
    Compare the ratios with the issue's targets for this durability setting.

    ``journal_sync`` is our node's (None: the journal is off). With ``full`` the latency goal
    is against the floor a durable commit sets; with ``normal`` or no journal, against bare.
    """
    skip = 'latency_p50' if journal_sync == 'full' else 'latency_over_floor_p50'
    checks = {'>=': float.__ge__, '<=': float.__le__, '==': float.__eq__}
    return [{'ratio': name, 'target': f'{op} {bound}', 'value': measured[name],
             'met': checks[op](measured[name], float(bound))}
            for name, op, bound in GOALS if name in measured and name != skip]


class Run:
    """One benchmark run: processes, client, prebuilt messages, collected samples."""

    def __init__(self, args: argparse.Namespace) -> None:
        self.args = args
        self.mapping = read_params(args.config)
        self.primitive, config = next(iter(primitives_config(self.mapping).items()))
        self.cycle = steady_cycle(config.primitive.value_sets)
        self.targets = TARGETS + ((BASE,) if args.baseline_tree else ())
        self.cases = AA_SERVICE_CASES if args.aa else SERVICE_CASES + (
            BASE_SERVICE_CASES if args.baseline_tree else ())
        self.tag = uuid.uuid4().hex[:8]
        self.serial = dict.fromkeys(self.targets, 0)
        self.latency: dict[str, list[float]] = {name: [] for name in self.targets}
        self.service: dict[str, list[float]] = {label: [] for label, _, _ in self.cases}
        self.bursts: dict[str, list[dict[str, float]]] = {name: [] for name in self.targets}
        self.timeouts = dict.fromkeys(self.targets, 0)
        #: Durations of one FULL-synchronous journal commit, timed beside the latency samples.
        self.commits: list[float] = []
        self.probe: Optional[Journal] = None

    def open_probe(self, folder: Path) -> None:
        """Open a scratch journal beside ours: the durability floor, timed with our own code."""
        path = folder / 'probe_journal.sqlite3'
        # journal_sync as our node's, where this Journal has the setting.
        sync = {'sync': self.args.journal_sync} if self.args.journal_sync != 'full' or (
            'sync' in inspect.signature(Journal).parameters) else {}
        self.probe = Journal(path, **sync)
        self.probe.bind({})

    def time_commit(self) -> None:
        """Time one lone-event commit, exactly what ours pays before publishing a state."""
        if self.probe is None:
            return
        k = len(self.commits)
        event = Event(DEMONSTRATION, self.primitive, f'probe-{self.tag}-{k}',
                      {'parameters': [list(p) for p in self.cycle[k % len(self.cycle)]]})
        started = time.perf_counter()
        self.probe.append_many([event])
        self.commits.append(time.perf_counter() - started)

    def messages(self, name: str, count: int) -> list:
        """Prebuilt, uniquely identified demonstrations cycling through every value."""
        out = []
        for _ in range(count):
            k = self.serial[name]
            self.serial[name] += 1
            out.append(demonstration(self.primitive, f'bench-{self.tag}-{name}-{k}',
                                     self.cycle[k % len(self.cycle)]))
        return out

    def node_params(self, name: str, logs: Path) -> list[str]:
        """Return the ROS arguments of our node ``name`` (ours or base): --node-param, journal."""
        params = [a for p in self.args.node_param for a in ('-p', p)]
        if given_journal_path(self.args) is None:
            # The journal is on, as in production, but in a fresh file of this run: the
            # default one would replay earlier runs and take their ids for duplicates.
            params += ['-p', f'journal_path:={logs / f"{name}_journal.sqlite3"}']
        if journal_on(self.args) and self.args.journal_sync != 'full':
            params += ['-p', f'journal_sync:={self.args.journal_sync}']
        return params

    def start(self, env: dict[str, str], logs: Path) -> dict[str, subprocess.Popen]:
        """Start the bare relay and our node (and the baseline), each in its own namespace."""
        kinds = dict.fromkeys(self.targets, self.args.executor)
        kinds['bare'] = self.args.bare_executor or self.args.executor
        files = {name: open(logs / f'{name}.log', 'wb') for name in self.targets}
        # The node runs in /ours: a params file keyed by its bare name would not match it.
        params = write_params(logs / 'ours_params.yaml', self.mapping)
        processes = {}
        for name in self.targets:
            output = {'stdout': files[name], 'stderr': subprocess.STDOUT, 'cwd': PACKAGE_ROOT}
            common = ['-r', f'__ns:=/{name}', '-p', f'executor:={kinds[name]}']
            if name == 'bare' and self.args.bare_like_ours:
                common += ['-p', 'entities_like_ours:=true']
            if name == 'bare' or self.args.aa:
                processes[name] = start_module('benchmarks.bare_relay', [
                    *common, '-p', f'config:={params}'], env, **output)
                continue
            where = env
            if name == BASE:   # the other checkout's package first on the path, run from it
                tree = str(Path(self.args.baseline_tree).resolve())
                where = {**env, 'PYTHONPATH': os.pathsep.join((tree, env['PYTHONPATH']))}
                output['cwd'] = tree
            ros_args = [*common, *self.node_params(name, logs)]
            if name == 'ours' and self.args.profile_ours:
                # CPU time per function, written when the node exits on the bench's Ctrl-C.
                processes[name] = subprocess.Popen(
                    [sys.executable, '-m', 'benchmarks.profiled', str(self.args.profile_ours),
                     'lfd_ambiguity.node.ambiguity_node', '--ros-args', '--params-file',
                     str(params), *ros_args], env=dict(where), start_new_session=True, **output)
                continue
            processes[name] = start_ambiguity_node(str(params), where, ros_args, **output)
        return processes

    def latency_chunk(self, client: BenchClient, name: str, count: int, keep: bool) -> None:
        """Time ``count`` demonstrations one at a time."""
        for msg in self.messages(name, count):
            elapsed = client.one_latency(name, msg, self.args.timeout)
            if elapsed is None:
                self.timeouts[name] += 1
                client.spin_until(lambda: False, 0.5)   # let a late answer pass
            elif keep:
                self.latency[name].append(elapsed)

    def service_chunk(self, client: BenchClient, case: tuple[str, str, str], count: int,
                      keep: bool) -> None:
        """Time ``count`` service round trips of one case."""
        label, name, request = case
        for _ in range(count):
            elapsed = client.one_call(name, request, self.args.timeout)
            if elapsed is None:
                self.timeouts[name] += 1
            elif keep:
                self.service[label].append(elapsed)

    def measure(self, client: BenchClient) -> None:
        """Warm up, then interleave latency and service rounds, then alternate bursts."""
        args = self.args
        for name in self.targets:
            self.latency_chunk(client, name, args.warmup, keep=False)
        for case in self.cases:
            self.service_chunk(client, case, max(1, args.warmup // 5), keep=False)
        rounds = max(1, args.rounds)
        for r in range(rounds):
            share = (args.latency_count * (r + 1)) // rounds - (args.latency_count * r) // rounds
            calls = (args.service_count * (r + 1)) // rounds - (args.service_count * r) // rounds
            # Sample by sample, each target in turn, the order flipping each round: a load
            # spike from elsewhere on the machine lands on every target alike. The first
            # target rotates sample by sample, so each one follows each other equally often
            # (a target's work after its answer, e.g. the intent it publishes, slows the next).
            targets = self.targets if r % 2 == 0 else self.targets[::-1]
            for k in range(share):
                turn = k % len(targets)
                for name in targets[turn:] + targets[:turn]:
                    self.latency_chunk(client, name, 1, keep=True)
                self.time_commit()
            cases = self.cases if r % 2 == 0 else self.cases[::-1]
            for k in range(calls):
                turn = k % len(cases)
                for case in cases[turn:] + cases[:turn]:
                    self.service_chunk(client, case, 1, keep=True)
            print(f'  round {r + 1}/{rounds} done', flush=True)
        for b in range(args.bursts):
            for name in (self.targets if b % 2 == 0 else self.targets[::-1]):
                messages = self.messages(name, args.burst)
                client.spin_until(lambda: False, 0.3)    # settle before the burst
                delivered, seconds = client.burst(name, messages, args.idle_timeout)
                self.bursts[name].append({
                    'sent': len(messages), 'delivered': delivered, 'seconds': seconds,
                    'per_second': delivered / seconds if seconds > 0 else 0.0})
                print(f'  burst {b + 1}/{args.bursts} {name}: {delivered}/{len(messages)} in '
                      f'{seconds:.2f} s', flush=True)

    def results(self) -> dict[str, Any]:
        """Summaries per target."""
        out: dict[str, Any] = {}
        for name in self.targets:
            rates = [b['per_second'] for b in self.bursts[name]]
            out[name] = {
                'latency': summary(self.latency[name]),
                'service': summary(self.service[name]),
                'bursts': self.bursts[name],
                'throughput_median': float(numpy.median(rates)) if rates else 0.0,
                'lost': sum(b['sent'] - b['delivered'] for b in self.bursts[name]),
                'timeouts': self.timeouts[name],
            }
        for name in self.targets:
            if f'{name}_compact' in self.service:
                out[name]['service_compact'] = summary(self.service[f'{name}_compact'])
        if self.commits:
            out['ours']['journal_commit'] = summary(self.commits)   # beside ours: its cost
        return out


def execute(args: argparse.Namespace, argv: list[str]) -> dict[str, Any]:
    """Run everything, stop every process started, return the report."""
    out = Path(args.out)
    (out / 'logs').mkdir(parents=True, exist_ok=True)
    run = Run(args)
    env = ros_environment(args.domain_id)
    report: dict[str, Any] = {
        'command': ' '.join(['python', '-m', 'benchmarks.bench_ros', *argv]),
        'machine': machine(), 'domain_id': int(env['ROS_DOMAIN_ID']),
        'settings': {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()},
    }
    if args.profile_ours:
        print(f'bench: our node runs under cProfile (stats to {args.profile_ours}; read them '
              'with python -m pstats): a diagnostic run, no targets judged', flush=True)
    if args.bare_like_ours:
        print('bench: the relay also holds idle twins of our other interfaces: this isolates '
              "our per-message work from rclpy's per-entity executor cost; not the issue's "
              'comparison, so no targets are judged', flush=True)
    if args.bare_executor and args.bare_executor != args.executor:
        print(f'bench: the relay runs on {args.bare_executor}, ours on {args.executor}: '
              'a cross comparison, not like for like', flush=True)
    print(f'bench: ROS_DOMAIN_ID={env["ROS_DOMAIN_ID"]}, executor {args.executor}'
          f'{" (A/A: bare relay in both slots)" if args.aa else ""}, '
          f'{report["machine"]["nproc"]} x {report["machine"]["cpu_model"]}', flush=True)
    processes = run.start(env, out / 'logs')
    if journal_on(args):
        run.open_probe(out / 'logs')
    rclpy.init(domain_id=int(env['ROS_DOMAIN_ID']))
    client: Optional[BenchClient] = None
    try:
        client = BenchClient(run.primitive, args.client_executor, args.candidates, run.cycle,
                             ours_is_relay=args.aa, targets=run.targets)
        if not client.ready(args.start_timeout):
            raise RuntimeError('the targets did not come up; see ' + str(out / 'logs'))
        run.measure(client)
    finally:
        if client is not None:
            client.close()
        if run.probe is not None:
            run.probe.close()
        rclpy.try_shutdown()
        report['exit_codes'] = {name: stop(p) for name, p in processes.items()}
    report['machine']['loadavg_end'] = os.getloadavg()
    report['results'] = run.results()
    report['ratios'] = ratios(report['results'])
    if BASE in run.targets:
        report['ratios_base'] = ratios(report['results'], BASE)
    like_for_like = (not args.aa and not args.bare_like_ours and not args.profile_ours
                     and args.bare_executor in (None, args.executor))
    sync = args.journal_sync if journal_on(args) else None
    report['journal_sync'] = sync
    report['goals'] = goals(report['ratios'], sync) if like_for_like else []
    report['samples_us'] = {
        'latency': {n: [s * 1e6 for s in run.latency[n]] for n in run.targets},
        'service': {label: [s * 1e6 for s in samples] for label, samples in run.service.items()}}
    return report


def given_journal_path(args: argparse.Namespace) -> Optional[str]:
    """Return the journal_path given to our node with --node-param (the last one), or None."""
    given = [p.split(':=', 1)[1] for p in args.node_param if p.startswith('journal_path:=')]
    return given[-1] if given else None


def journal_on(args: argparse.Namespace) -> bool:
    """Tell whether our node journals (the default: a fresh file of the run)."""
    given = given_journal_path(args)
    return not args.aa and (given is None or given.strip('\'"') != '')


def _line(stats: dict[str, Any]) -> str:
    if not stats.get('n'):
        return '      -'
    return f'{stats["p50_us"]:7.0f} {stats["p90_us"]:7.0f} {stats["p99_us"]:7.0f}'


def print_report(report: dict[str, Any]) -> None:
    """Print the per-target numbers and the ratios with their targets."""
    print('          latency p50/p90/p99 us   service p50/p90/p99 us   burst msg/s  lost')
    for name, r in report['results'].items():
        print(f'{name:>12}: {_line(r["latency"])}  {_line(r["service"])}  '
              f'{r["throughput_median"]:11.0f}  {r["lost"]:4d}  (timeouts {r["timeouts"]})')
        if 'service_compact' in r:
            print(f'{name + " compact":>20}: {"":15}  {_line(r["service_compact"])}')
    commit = report['results']['ours'].get('journal_commit')
    if commit:
        print(f'one journal commit ({report["journal_sync"]}, same code and disk, timed between '
              f'latency samples): {_line(commit)} us; latency floor for a node that commits '
              f'before publishing: {report["ratios"]["latency_floor_p50"]:.3f}')
    print('ratios ours/bare: ' + ', '.join(f'{k} {v:.3f}' for k, v in report['ratios'].items()))
    if 'ratios_base' in report:
        print(side_by_side({'before (baseline tree)': report['ratios_base'],
                            'after (this tree)': report['ratios']}))
    for goal in report['goals']:
        print(f'  {goal["ratio"]:<22} {goal["value"]:6.3f}  target {goal["target"]:<7} '
              f'{"met" if goal["met"] else "NOT met"}')


def side_by_side(columns: dict[str, dict[str, float]]) -> str:
    """Return the ratios of several runs (or targets) as a table, one column each."""
    width = max(12, *(len(name) for name in columns))
    lines = [f'{"ratio ours/bare":<24}' + ''.join(f'{name:>{width + 2}}' for name in columns)]
    for key in SIDE_BY_SIDE:
        if any(key in ratios_ for ratios_ in columns.values()):
            lines.append(f'{key:<24}' + ''.join(
                f'{ratios_[key]:>{width + 2}.3f}' if key in ratios_ else f'{"-":>{width + 2}}'
                for ratios_ in columns.values()))
    return '\n'.join(lines)


def parser() -> argparse.ArgumentParser:
    """Command-line options; the defaults are the issue's counts."""
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[1].split('\n')[0])
    p.add_argument('--config', type=Path, default=PACKAGE_ROOT / 'config' / 'grip.yaml',
                   help='params file of our node; the relay mirrors its message size')
    p.add_argument('--executor', choices=EXECUTOR_KINDS, default='single_threaded',
                   help='executor kind of both targets')
    p.add_argument('--bare-executor', choices=EXECUTOR_KINDS, default=None,
                   help='executor of the relay only, for a cross comparison (default: the '
                        'same as --executor; differing kinds are not like for like)')
    p.add_argument('--client-executor', choices=EXECUTOR_KINDS, default='events',
                   help='executor of the measuring client (the same for both targets)')
    p.add_argument('--node-param', action='append', default=[], metavar='NAME:=VALUE',
                   help='extra ROS parameter for our node only (repeatable); the journal is '
                        'on in a fresh file of the run unless e.g. journal_path:=/tmp/j.sqlite '
                        "or journal_path:='' (off) is given")
    p.add_argument('--aa', action='store_true',
                   help='A/A run: the bare relay in both slots, to see the harness noise')
    p.add_argument('--journal-sync', choices=JOURNAL_SYNCS, default='full',
                   help="our node's journal_sync (and the probe's that sets the floor)")
    p.add_argument('--baseline-tree', type=Path, default=None, metavar='PATH',
                   help='also run our node from this checkout (e.g. a worktree of main) in '
                        '/base, timed beside ours: before and after in the same run')
    p.add_argument('--large', action='store_true',
                   help='then run again on the large configuration (50 parameters x 10^4 '
                        'values, with the counts of LARGE_COUNTS) and print both side by side')
    p.add_argument('--large-parameters', type=int, default=PARAMETERS, help=argparse.SUPPRESS)
    p.add_argument('--large-values', type=int, default=VALUES, help=argparse.SUPPRESS)
    p.add_argument('--profile-ours', type=Path, default=None, metavar='FILE',
                   help='run our node under cProfile, its stats written to FILE at the end '
                        '(a diagnostic run: the profiler slows ours, no targets judged)')
    p.add_argument('--bare-like-ours', action='store_true',
                   help="give the relay idle twins of our node's other subscriptions, "
                        'services and timer (a diagnostic run: no targets judged)')
    p.add_argument('--latency-count', type=int, default=1000)
    p.add_argument('--burst', type=int, default=5000, help='messages per burst')
    p.add_argument('--bursts', type=int, default=5, help='bursts per target (median rate)')
    p.add_argument('--service-count', type=int, default=300, help='calls per service case')
    p.add_argument('--candidates', type=int, default=100, help='candidates per request')
    p.add_argument('--rounds', type=int, default=10, help='interleaving rounds')
    p.add_argument('--warmup', type=int, default=30)
    p.add_argument('--timeout', type=float, default=10.0, help='seconds per single answer')
    p.add_argument('--idle-timeout', type=float, default=10.0,
                   help='seconds without progress that end a burst')
    p.add_argument('--start-timeout', type=float, default=60.0)
    p.add_argument('--domain-id', type=int, default=None)
    p.add_argument('--out', type=Path, default=PACKAGE_ROOT / 'artifacts' / 'bench')
    return p


def main(argv: Optional[list[str]] = None) -> int:
    """Run the benchmark; 0 when it ran to the end (meeting the targets is reported)."""
    argv = sys.argv[1:] if argv is None else argv
    args = parser().parse_args(argv)
    runs = {'small': args}
    if args.large:
        large = parser().parse_args(argv)
        given = vars(large)
        given.update({k: min(given[k], v) for k, v in LARGE_COUNTS.items()})
        given.update({k: max(given[k], v) for k, v in LARGE_WAITS.items()})
        args.out.mkdir(parents=True, exist_ok=True)
        large.out, large.large = args.out / 'large', False
        large.config = write_params(args.out / 'large_params.yaml', large_mapping(
            args.large_parameters, args.large_values))
        runs['large'] = large
    reports, failed = {}, {}
    for label, settings in runs.items():
        if len(runs) > 1:
            print(f'bench: the {label} configuration ({settings.config})', flush=True)
        started = time.monotonic()
        report = reports[label] = execute(settings, argv)
        report['seconds'] = time.monotonic() - started
        print_report(report)
        (settings.out / 'bench_ros.json').write_text(json.dumps(report, indent=1))
        write_figure(report, settings.out / 'bench_ros.png')
        print(f'wrote {settings.out / "bench_ros.json"} and {settings.out / "bench_ros.png"}')
        failed.update({f'{label} {n}': c for n, c in report['exit_codes'].items() if c != 0})
    if len(reports) > 1:
        print(side_by_side({label: r['ratios'] for label, r in reports.items()}))
        for label, report in reports.items():
            if 'ratios_base' in report:
                print(side_by_side({f'{label} before': report['ratios_base'],
                                    f'{label} after': report['ratios']}))
    if failed:
        print(f'bench: processes exited with {failed}', file=sys.stderr)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
