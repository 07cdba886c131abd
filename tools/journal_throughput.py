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


def main() -> int:
    """Print events/s for each mode and the ratio to the baseline."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--events', type=int, default=5000)
    args = parser.parse_args()
    baseline = run(args.events, '')
    print(f'{args.events} demonstrations through TeachingSession.apply in {tempfile.gettempdir()}')
    print(f'  no journal (baseline)   {baseline:9.0f} events/s')
    for mode, note in (('FULL', 'as shipped: durable on power loss'),
                       ('NORMAL', 'comparison only: durable on process crash')):
        rate = run(args.events, mode)
        print(f'  journal, synchronous={mode:<6} {rate:9.0f} events/s  '
              f'({baseline / rate:5.1f}x the baseline time per event; {note})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
