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
Start-up against the length of the history: ``make bench-journal``.

Builds journals of 10^4, 10^5 and 10^6 demonstrations of config/grip.yaml (batch inserts
through the Journal API, not a running node) and starts the node on each, without a
snapshot (every event replayed) and with one (the latest snapshot and SNAPSHOT_EVERY - 1
events after it: a crash just before the next snapshot was due, the worst case). Prints,
side by side, the node's process start to ready (its 'learning ...' line) and the replay part
alone (restore and replay, as the node logs it).
"""

import argparse
from pathlib import Path
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from typing import Iterator

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from lfd_ambiguity.core import (DEMONSTRATION, Event, Journal, load_params_file,  # noqa: E402
                                primitives_config, TeachingSession)
from lfd_ambiguity.core.session import SNAPSHOT_EVERY  # noqa: E402
from lfd_ambiguity.tools.launching import (PACKAGE_ROOT, ros_environment,  # noqa: E402
                                           start_ambiguity_node, stop)

GRIP = PACKAGE_ROOT / 'config' / 'grip.yaml'
TYPES, COLOURS = ('cube', 'ball'), ('red', 'green', 'blue')
#: Events per append_many (one transaction each).
BATCH = 20_000
_REPLAYED = re.compile(r'replayed (\d+) events.* in ([0-9.]+) s')


def demonstrations(count: int, first: int = 0) -> Iterator[Event]:
    """Yield ``count`` valid demonstrations of grip, each with its own id."""
    for k in range(first, first + count):
        yield Event(DEMONSTRATION, 'grip', f'bench-{k}',
                    {'parameters': {'type': TYPES[k % 2], 'colour': COLOURS[k % 3]}})


def append(journal: Journal, events: Iterator[Event]) -> None:
    """Append events in batches of BATCH, one transaction each."""
    batch: list[Event] = []
    for event in events:
        batch.append(event)
        if len(batch) == BATCH:
            journal.append_many(batch)
            batch = []
    if batch:
        journal.append_many(batch)


def write_journal(path: Path, count: int, config: Path = GRIP) -> None:
    """Write a journal of ``count`` demonstrations bound to ``config`` (no snapshot)."""
    with Journal(path) as journal:
        TeachingSession(primitives_config(load_params_file(str(config))), journal,
                        snapshot_every=0)   # binds the configuration
        journal._db.execute('PRAGMA synchronous=OFF')   # a bench fixture, not the node
        append(journal, demonstrations(count))


def add_snapshot(path: Path, count: int, tail: int) -> None:
    """Replay the ``count`` events once, snapshot, then append ``tail`` events after it."""
    with Journal(path) as journal:
        session = TeachingSession(primitives_config(load_params_file(str(GRIP))), journal,
                                  snapshot_every=0)
        session.snapshot()
        journal._db.execute('PRAGMA synchronous=OFF')
        append(journal, demonstrations(tail, count))


def node_start(path: Path, env: dict, timeout: float) -> tuple[float, float]:
    """Start the node on a copy of the journal; return (start to ready, replay) seconds."""
    with tempfile.TemporaryDirectory() as folder:
        copy, log = Path(folder) / 'journal.sqlite3', Path(folder) / 'node.log'
        shutil.copy(path, copy)
        with open(log, 'wb') as out:
            started = time.perf_counter()
            process = start_ambiguity_node(str(GRIP), env, ['-p', f'journal_path:={copy}'],
                                           stdout=out, stderr=subprocess.STDOUT)
            try:
                while 'learning ' not in log.read_text(errors='replace'):
                    if process.poll() is not None or time.perf_counter() - started > timeout:
                        raise RuntimeError('the node did not start:\n' + log.read_text())
                    time.sleep(0.005)
                ready = time.perf_counter() - started
            finally:
                stop(process)
        found = _REPLAYED.search(log.read_text(errors='replace'))
        return ready, float(found.group(2)) if found else float('nan')


def main() -> int:
    """Print start-up with and without a snapshot at each journal length, side by side."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--sizes', type=int, nargs='+', default=[10**4, 10**5, 10**6])
    parser.add_argument('--rounds', type=int, default=3)
    parser.add_argument('--timeout', type=float, default=300.0)
    args = parser.parse_args()
    env = ros_environment()
    tail = SNAPSHOT_EVERY - 1
    print(f'node on config/grip.yaml, journals in {tempfile.gettempdir()}; with a snapshot: '
          f'the latest snapshot and {tail} events after it (the most before the next); '
          f'median of {args.rounds} rounds')
    print(f'{"events":>9} | {"process start to ready (s)":^28} | {"replay, as logged (s)":^24}')
    print(f'{"":>9} | {"without":>8} {"with":>8} {"ratio":>9} | {"without":>7} {"with":>7} '
          f'{"ratio":>8}')
    for size in args.sizes:
        with tempfile.TemporaryDirectory() as folder:
            plain, snapped = Path(folder) / 'plain.sqlite3', Path(folder) / 'snapped.sqlite3'
            write_journal(plain, size)
            write_journal(snapped, size - tail)
            add_snapshot(snapped, size - tail, tail)
            times: dict[str, list[float]] = {key: [] for key in ('ready0', 'ready1', 'log0',
                                                                 'log1')}
            for _ in range(args.rounds):       # interleaved: load changes hit both alike
                for mark, path in (('0', plain), ('1', snapped)):
                    ready, logged = node_start(path, env, args.timeout)
                    times['ready' + mark].append(ready)
                    times['log' + mark].append(logged)
            m = {key: statistics.median(values) for key, values in times.items()}
            print(f'{size:>9} | {m["ready0"]:8.2f} {m["ready1"]:8.2f} '
                  f'{m["ready0"] / m["ready1"]:8.1f}x | {m["log0"]:7.2f} {m["log1"]:7.2f} '
                  f'{m["log0"] / m["log1"]:7.1f}x', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
