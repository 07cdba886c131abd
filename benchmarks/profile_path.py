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
cProfile's top functions.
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
    args = p.parse_args(argv)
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
