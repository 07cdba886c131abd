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
Measure what journaling costs per event, in the core (no DDS): ``make bench-journal``.

Runs the same stream of demonstrations through a session without a journal (the baseline),
with the journal as shipped (WAL, synchronous=FULL) and, for comparison only, with
synchronous=NORMAL (survives a process crash, not a power cut); prints events/s and ratios.
"""

import argparse
from pathlib import Path
import statistics
import sys
import tempfile
import time

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from lfd_ambiguity.core import Journal, primitives_config, TeachingSession  # noqa: E402

CONFIG = {'primitives': ['grip'],
          'grip': {'space': 'power_set', 'parameters': ['type', 'colour'],
                   'type': {'values': ['cube', 'ball']},
                   'colour': {'values': ['red', 'green', 'blue']}}}


def run(events: int, journal_mode: str) -> float:
    """Apply ``events`` demonstrations; return events per second."""
    with tempfile.TemporaryDirectory() as folder:
        journal = None
        if journal_mode:
            journal = Journal(Path(folder) / 'journal.sqlite3')
            journal._db.execute(f'PRAGMA synchronous={journal_mode}')
        session = TeachingSession(primitives_config(CONFIG), journal)
        started = time.perf_counter()
        for index in range(events):
            session.demonstrate('grip', [('type', ('cube', 'ball')[index % 2]),
                                         ('colour', ('red', 'green', 'blue')[index % 3])],
                                f'e{index}')
        elapsed = time.perf_counter() - started
        if journal is not None:
            journal.close()
    return events / elapsed


MODES = (('', 'no journal (baseline)'),
         ('FULL', 'journal as shipped, durable on power loss'),
         ('NORMAL', 'comparison only, durable on a process crash'))


def main() -> int:
    """Print the median events/s of each mode over interleaved rounds, and the ratios."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--events', type=int, default=5000)
    parser.add_argument('--rounds', type=int, default=3)
    args = parser.parse_args()
    rates: dict[str, list[float]] = {mode: [] for mode, _ in MODES}
    for _ in range(args.rounds):          # interleaved, so load changes hit every mode alike
        for mode, _ in MODES:
            rates[mode].append(run(args.events, mode))
    medians = {mode: statistics.median(values) for mode, values in rates.items()}
    print(f'{args.events} demonstrations through TeachingSession.apply in '
          f'{tempfile.gettempdir()}, median of {args.rounds} interleaved rounds')
    for mode, label in MODES:
        print(f'  {mode or "-":<6} {medians[mode]:9.0f} events/s  '
              f'{medians[""] / medians[mode]:5.1f}x the baseline time per event  ({label})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
