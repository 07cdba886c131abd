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
Where one accepted demonstration's callback CPU goes, in-process (a side run, not a test).

Drives the node's own code for each demonstration of the bench's steady cycle, as the
demonstration callback does: the handler (validation, journal, Algorithm 1, the report with
the posterior, the outcome text), the ambiguity message fill, the intent (the core's, then
its message) and rclpy's serialisation of both (what ``publish`` spends before DDS). Prints
the median of each part (perf counters), with ``--inside`` the share of named core steps
inside the handler (each wrapped in a timer for this run only), and with ``--profile``
cProfile's top functions. ``--wakeups`` instead times one idle wake-up of rclpy's
single-threaded executor (``spin_once(0)``: the walk over the node's entities, the wait set,
nothing ready) for the bare relay, the relay with idle twins of our entities and our node.
Run: ``.venv/bin/python -m benchmarks.profile_path [--large] [--journal DIR] [--profile]``;
another checkout's ``lfd_ambiguity`` first on PYTHONPATH (a folder holding only a link to it)
times that tree with this script (run it from another folder: the current one comes first).
"""

import argparse
from collections import defaultdict
import cProfile
from pathlib import Path
import pstats
import statistics
import sys
import tempfile
import time
from typing import Any, Callable, Optional

from builtin_interfaces.msg import Time
from lfd_ambiguity.core import (Event, IntentionLearner, Journal, load_params_file,
                                primitives_config, TeachingSession)
from lfd_ambiguity.node import conversion, message_handlers
from lfd_ambiguity_msgs.msg import Intent
from rclpy.serialization import serialize_message

from .bare_relay import steady_cycle
from .large_config import large_mapping
from .ros_client import demonstration

CONFIG = Path(__file__).resolve().parent.parent / 'config' / 'grip.yaml'
PARTS = ('handler', 'ambiguity fill', 'intent (core)', 'intent fill', 'serialise both')
#: Steps inside the handler, timed with --inside: (label, owner, method name).
#: The second call of IntentionLearner.report per demonstration is the intent's (after the
#: handler), which returns the kept report: one _new_report per demonstration.
INSIDE = (('message to event', message_handlers, 'demonstration_event'),
          ('admit: validate (+ digest if known)', TeachingSession, '_admit'),
          ('  of it the validation', TeachingSession, '_check_demonstration'),
          ('  of it the id lookup', TeachingSession, '_known'),
          ('digest (pending id)', Event, 'digest'),
          ('journal record', TeachingSession, '_record_burst'),
          ('apply: demonstrate', IntentionLearner, 'demonstrate'),
          ('  of it validation again', IntentionLearner, 'check_demonstration'),
          ('applied: its report', TeachingSession, '_applied'),
          ('  report with posterior', IntentionLearner, 'report'),
          ('    of it new reports', IntentionLearner, '_new_report'),
          ('      of it the posterior', IntentionLearner, '_posterior_report'),
          ('outcome and its text', message_handlers, '_demonstrated'))


def kept_intents() -> Any:
    """Return the node's intent messages (a tree before IntentMessages: built each time)."""
    kept = getattr(conversion, 'IntentMessages', None)
    if kept is not None:
        return kept()

    class Fresh:   # what the node did before it kept them
        message = staticmethod(conversion.intent_msg)
    return Fresh()


class Inside:
    """The INSIDE steps wrapped in timers (this process only), summed per demonstration."""

    def __init__(self) -> None:
        self.running: dict[str, float] = defaultdict(float)
        self.calls: dict[str, int] = defaultdict(int)
        self.samples: dict[str, list[float]] = defaultdict(list)
        for label, owner, name in INSIDE:
            setattr(owner, name, self._timed(label, getattr(owner, name)))

    def _timed(self, label: str, inner: Callable) -> Callable:
        def timed(*args: Any, **kwargs: Any) -> Any:
            started = time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                self.running[label] += time.perf_counter() - started
                self.calls[label] += 1
        return timed

    def close_demonstration(self, keep: bool) -> None:
        """End one demonstration: keep each step's sum over its calls in it."""
        for label, _, _ in INSIDE:
            if keep:
                self.samples[label].append(self.running[label])
            self.running[label] = 0.0


class CallbackPath:
    """One primitive's callback path, timed part by part (the node's code, no rclpy node)."""

    def __init__(self, mapping: dict[str, Any], journal: Optional[Journal]) -> None:
        configs = primitives_config(mapping)
        self.primitive, config = next(iter(configs.items()))
        self.cycle = steady_cycle(config.primitive.value_sets)
        self.session = TeachingSession(configs, journal)
        self.messages = conversion.AmbiguityMessages()
        self.intents = kept_intents()
        self.serial = 0
        self.samples: dict[str, list[float]] = {part: [] for part in PARTS}

    def one(self, keep: bool = True, inside: Optional[Inside] = None) -> None:
        """Run one demonstration of the next step of the cycle through the callback's parts."""
        k = self.serial
        self.serial += 1
        msg = demonstration(self.primitive, f'profile-{k}', self.cycle[k % len(self.cycle)])
        clock = time.perf_counter
        t0 = clock()
        (outcome,) = message_handlers.on_demonstrations(self.session, [msg])
        t1 = clock()
        ambiguity = self.messages.message(outcome.report, Time(sec=k))
        t2 = clock()
        intent = self.session.intent(self.primitive)
        t3 = clock()
        intent_msg = self.intents.message(intent, Intent)
        t4 = clock()
        serialize_message(ambiguity)
        serialize_message(intent_msg)
        t5 = clock()
        if keep:
            for part, seconds in zip(PARTS, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4)):
                self.samples[part].append(seconds)
        if inside is not None:
            inside.close_demonstration(keep)


def executor_wakeups(count: int, rounds: int = 10) -> dict[str, float]:
    """
    Return the median of ``rounds`` medians of ``count`` idle ``spin_once(0)`` per node, in us.

    Each node on its own single-threaded executor, in this process, interleaved by round so
    load hits all alike; journal off (its file is not touched by a wake-up).
    """
    import rclpy
    from lfd_ambiguity.node.ambiguity_node import AmbiguityNode
    from lfd_ambiguity.node.spinning import make_executor
    from .bare_relay import BareRelay
    rclpy.init(args=['--ros-args', '--params-file', str(CONFIG)])
    relay = rclpy.parameter.Parameter('config', value=str(CONFIG))
    try:
        nodes = {'bare relay': BareRelay(parameter_overrides=[relay]),
                 'relay with twins of our entities': BareRelay(parameter_overrides=[
                     relay, rclpy.parameter.Parameter('entities_like_ours', value=True)]),
                 'ours (journal off)': AmbiguityNode(parameter_overrides=[
                     rclpy.parameter.Parameter('journal_path', value='')])}
        executors = {}
        for name, node in nodes.items():
            executors[name] = make_executor('single_threaded', node.context)
            executors[name].add_node(node)
            for _ in range(20):   # the latched publishes and start-up work, out of the way
                executors[name].spin_once(timeout_sec=0.05)
        clock = time.perf_counter
        medians: dict[str, list[float]] = {name: [] for name in nodes}
        for _ in range(rounds):
            for name, executor in executors.items():
                samples = []
                for _ in range(count):
                    started = clock()
                    executor.spin_once(timeout_sec=0)
                    samples.append(clock() - started)
                medians[name].append(statistics.median(samples) * 1e6)
        for name, node in nodes.items():
            executors[name].remove_node(node)
            executors[name].shutdown(timeout_sec=1.0)
            node.destroy_node()
    finally:
        rclpy.try_shutdown()
    return {name: statistics.median(values) for name, values in medians.items()}


def main(argv: Optional[list[str]] = None) -> int:
    """Time the parts, print their medians; profile the whole callback with --profile."""
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    p.add_argument('--config', type=Path, default=CONFIG)
    p.add_argument('--large', action='store_true',
                   help='the large configuration of make bench-large instead of --config')
    p.add_argument('--count', type=int, default=300, help='timed demonstrations')
    p.add_argument('--warmup', type=int, default=30)
    p.add_argument('--journal', type=Path, default=None,
                   help='journal in a fresh file in this folder (default: no journal)')
    p.add_argument('--journal-sync', choices=('full', 'normal'), default='full',
                   help="the journal's journal_sync (normal: no fsync, the CPU shows)")
    p.add_argument('--profile', action='store_true', help='print cProfile top 25 (cumulative)')
    p.add_argument('--inside', action='store_true',
                   help="time named steps inside the handler (adds each wrapper's cost)")
    p.add_argument('--wakeups', action='store_true',
                   help='time idle executor wake-ups (relay, relay with twins, ours) instead')
    args = p.parse_args(argv)
    if args.wakeups:
        wakeups = executor_wakeups(args.count)
        relay = wakeups['bare relay']
        print(f"idle spin_once(0) of rclpy's single-threaded executor, median of 10 rounds "
              f'of {args.count}:')
        for name, us in wakeups.items():
            print(f'  {name:<34} {us:8.1f} us  ({us / relay:.2f} x the relay)')
        return 0
    inside = Inside() if args.inside else None
    mapping = large_mapping() if args.large else load_params_file(str(args.config))
    with tempfile.TemporaryDirectory(dir=args.journal) as folder:
        journal = (Journal(Path(folder) / 'j.sqlite3', sync=args.journal_sync)
                   if args.journal else None)
        path = CallbackPath(mapping, journal)
        for _ in range(args.warmup):
            path.one(keep=False, inside=inside)
        profiler = cProfile.Profile() if args.profile else None
        if profiler is not None:
            profiler.enable()
        for _ in range(args.count):
            path.one(inside=inside)
        if profiler is not None:
            profiler.disable()
        path.session.close()
    total = 0.0
    print(f'{path.primitive}: {args.count} demonstrations of the steady cycle '
          f'({len(path.cycle)} steps), journal {"on" if args.journal else "off"}; medians:')
    for part in PARTS:
        median = statistics.median(path.samples[part])
        total += median
        print(f'  {part:<16} {median * 1e6:10.1f} us')
    print(f'  {"sum":<16} {total * 1e6:10.1f} us')
    if inside is not None:
        print('inside the handler, per demonstration (median of the sum of its calls; nested '
              'steps are part of the step above):')
        runs = args.count + args.warmup
        for label, _, _ in INSIDE:
            print(f'  {label:<36} {statistics.median(inside.samples[label]) * 1e6:8.1f} us'
                  f'  ({inside.calls[label] / runs:.1f} calls)')
    if profiler is not None:
        pstats.Stats(profiler, stream=sys.stdout).sort_stats('cumulative').print_stats(25)
    return 0


if __name__ == '__main__':
    sys.exit(main())
