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
A damaged journal is refused, never replayed as another state; the version-2 journal API.

Run as a script for the corruption probe's counts, from the repository root:
``PYTHONPATH=. python test/core/test_journal_integrity.py 1500 2026 3000`` (flips, seed,
events in the journal).
"""

from collections import Counter
from contextlib import closing
import logging
import os
from pathlib import Path
import random
import shutil
import sqlite3
import sys
import tempfile
from typing import Any

from lfd_ambiguity.core import (DEMONSTRATION, FEEDBACK, Journal, JournalError,
                                primitives_config, RESET, TeachingSession)
from lfd_ambiguity.core.persistence.journal import event_checksum, SCHEMA_VERSION
import pytest

COLOURS = [f'p{index}' for index in range(300)]
CONFIG = {
    'primitives': ['grip', 'place'],
    'grip': {'space': 'power_set', 'parameters': ['type', 'colour'],
             'type': {'values': ['cube', 'ball']},
             'colour': {'values': COLOURS, 'cart_set': 'value_or_wildcard'}},
    'place': {'space': 'unrestricted', 'parameters': ['where'],
              'where': {'values': ['table', 'shelf', 'box']}},
}
#: Journals of the version-1 schema (releases before checksums), as they were created.
VERSION_1 = """
CREATE TABLE configuration (primitive TEXT PRIMARY KEY, fingerprint TEXT NOT NULL,
                            description TEXT NOT NULL);
CREATE TABLE events (sequence INTEGER PRIMARY KEY AUTOINCREMENT, stamp REAL NOT NULL,
                     kind TEXT NOT NULL, primitive TEXT NOT NULL, event_id TEXT NOT NULL,
                     payload TEXT NOT NULL);
CREATE UNIQUE INDEX events_by_id ON events (kind, event_id) WHERE event_id != '';
PRAGMA application_id=1281770561;
PRAGMA user_version=1;
"""


def configs() -> dict:
    return primitives_config(CONFIG)


def teach(session: TeachingSession, count: int, seed: int = 7) -> None:
    """Demonstrations with varied ids and values, a verdict and a reset among them."""
    rng = random.Random(seed)
    for index in range(count):
        if index == count // 2:
            session.reset('grip', f'r{index}')
        elif index % 97 == 5:
            session.demonstrate('place', {'where': rng.choice(['table', 'shelf', 'box'])},
                                f'd{index}')
        else:
            session.demonstrate('grip', {'type': rng.choice(['cube', 'ball']),
                                         'colour': rng.choice(COLOURS)}, f'd{index}')
    session.feedback('grip', {'type': 'cube', 'colour': 'p299'}, True, 'f-last')


def replayed_state(path: Path) -> Any:
    """Open and replay a journal: each primitive's state and every (kind, id, digest) known."""
    with Journal(path) as journal:
        session = TeachingSession(configs())
        known = [(e.kind, e.event_id, e.digest()) for e in session.replay(journal)]
        return ({name: session.report(name) for name in session.primitives}, known)


def build_journal(path: Path, count: int) -> None:
    with Journal(path, sync='normal') as journal:   # the same file, without an fsync each
        teach(TeachingSession(configs(), journal), count)


def probe(flips: int, seed: int = 2026, events: int = 2000) -> Counter:
    """
    Flip one seeded byte of a clean journal per trial, then open and replay it.

    Each outcome is 'refused' (a JournalError), 'same state' or 'other' (another state,
    or any other exception: a traceback for a user).
    """
    logging.getLogger('lfd_ambiguity.journal').setLevel(logging.ERROR)
    outcomes: Counter = Counter()
    with tempfile.TemporaryDirectory() as folder:
        original = Path(folder, 'original.sqlite3')
        build_journal(original, events)
        reference = replayed_state(original)
        content = original.read_bytes()
        rng = random.Random(seed)
        trial = Path(folder, 'trial.sqlite3')
        for _ in range(flips):
            damaged = bytearray(content)
            offset = rng.randrange(len(damaged))
            damaged[offset] ^= rng.randrange(1, 256)
            trial.write_bytes(bytes(damaged))
            try:
                state = replayed_state(trial)
            except JournalError:
                outcomes['refused'] += 1
            except Exception as error:   # noqa: B902 — exactly what the probe counts
                outcomes['other'] += 1
                outcomes[f'other: {type(error).__name__} at {offset}'] += 1
            else:
                key = 'same state' if state == reference else f'other: state at {offset}'
                outcomes['same state' if state == reference else 'other'] += 1
                if key != 'same state':
                    outcomes[key] += 1
            for suffix in ('', '-wal', '-shm'):
                Path(f'{trial}{suffix}').unlink(missing_ok=True)
    return outcomes


def test_single_byte_flips_are_refused_or_change_nothing():
    outcomes = probe(200, events=500)
    assert outcomes['refused'] + outcomes['same state'] == 200, outcomes
    assert outcomes['refused'] > 0


@pytest.fixture(scope='module')
def journal_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp('journal') / 'journal.sqlite3'
    build_journal(path, 300)
    return path


def copy_of(journal_file: Path, tmp_path: Path) -> Path:
    path = tmp_path / 'journal.sqlite3'
    shutil.copyfile(journal_file, path)
    return path


@pytest.mark.parametrize('cut', [1, 357, 4096, 20_000])
def test_a_truncated_journal_is_refused_with_one_line(journal_file, tmp_path, cut):
    path = copy_of(journal_file, tmp_path)
    with open(path, 'r+b') as handle:
        handle.truncate(path.stat().st_size - cut)
    with pytest.raises(JournalError) as refused:
        replayed_state(path)
    assert refused.value.reason == 'journal_corrupt'
    assert str(path) in str(refused.value) and '\n' not in str(refused.value)
    assert 'lfd_journal backup' in str(refused.value)


@pytest.mark.parametrize('column, value', [
    ('event_id', "'d\x0b04'"), ('payload', "replace(payload, '\"p', '\"q')"),
    ('stamp', 'stamp + 1'), ('kind', "'feedback'"), ('checksum', 'NULL'),
    ('payload', 'NULL'), ('payload', "CAST(x'c328' AS TEXT)"), ('checksum', "x''"),
])
def test_a_changed_column_is_refused_naming_the_event(journal_file, tmp_path, column, value):
    path = copy_of(journal_file, tmp_path)
    with closing(sqlite3.connect(path)) as db, db:
        # What a damaged record header can say: NULL where the schema forbids it.
        db.execute('PRAGMA writable_schema=ON')
        db.execute("UPDATE sqlite_master SET sql = replace(sql, 'NOT NULL', '') "
                   "WHERE name = 'events'")
    with closing(sqlite3.connect(path)) as db, db:
        db.execute('DROP INDEX events_by_id')   # so a changed id or kind is accepted
        db.execute(f'UPDATE events SET {column} = {value} WHERE sequence = 104')
    with pytest.raises(JournalError) as refused:
        replayed_state(path)
    assert refused.value.reason == 'journal_corrupt'
    assert 'event #104' in str(refused.value) or 'after event #103' in str(refused.value), \
        refused.value


def test_a_removed_event_is_refused_in_the_middle_and_at_the_end(journal_file, tmp_path):
    for sequence, named in ((150, 'event #150 is missing'), (301, 'event #301 is missing')):
        path = copy_of(journal_file, tmp_path)
        with closing(sqlite3.connect(path)) as db, db:
            db.execute('DELETE FROM events WHERE sequence = ?', (sequence,))
        with pytest.raises(JournalError) as refused:
            replayed_state(path)
        assert refused.value.reason == 'journal_corrupt' and named in str(refused.value)
        path.unlink()


def test_a_changed_configuration_description_is_refused(journal_file, tmp_path):
    path = copy_of(journal_file, tmp_path)
    with closing(sqlite3.connect(path)) as db, db:
        db.execute("UPDATE configuration SET description = replace(description, 'p1', 'q1')")
    with pytest.raises(JournalError) as refused:
        replayed_state(path)
    assert refused.value.reason == 'journal_corrupt' and 'fingerprint' in str(refused.value)


def test_entries_after_a_sequence_yield_only_the_later_events(journal_file):
    with Journal(journal_file) as journal:
        every = list(journal.entries())
        assert [e.sequence for e in every] == list(range(1, 302))
        assert list(journal.entries(after=290)) == every[290:]
        assert list(journal.entries(after=301)) == []


def test_digest_reads_one_id_through_the_index_verified(journal_file, tmp_path):
    with Journal(journal_file) as journal:
        by_id = {(e.event.kind, e.event.event_id): e.event for e in journal.entries()}
        for key in [(DEMONSTRATION, 'd0'), (DEMONSTRATION, 'd200'), (RESET, 'r150'),
                    (FEEDBACK, 'f-last')]:
            assert journal.digest(*key) == by_id[key].digest()
        assert journal.digest(DEMONSTRATION, 'never') is None
        assert journal.digest(RESET, 'd0') is None and journal.digest(DEMONSTRATION, '') is None
    path = copy_of(journal_file, tmp_path)
    with closing(sqlite3.connect(path)) as db, db:
        db.execute("UPDATE events SET payload = replace(payload, 'p', 'q') WHERE event_id='d7'")
    with Journal(path) as journal:
        with pytest.raises(JournalError) as refused:
            journal.digest(DEMONSTRATION, 'd7')
    assert refused.value.reason == 'journal_corrupt' and 'event #8' in str(refused.value)


def test_a_snapshot_is_written_in_one_commit_and_read_back_verified(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        assert journal.latest_snapshot() is None
        teach(TeachingSession(configs(), journal), 20)
        journal.write_snapshot(10, {'grip': {'demonstrations': 9}, 'ids': ['d0', 'd1']})
        journal.write_snapshot(15, {'grip': {'demonstrations': 14}})
        with pytest.raises(ValueError):
            journal.write_snapshot(99, {})   # beyond the journal's last event
        assert journal.latest_snapshot() == (15, {'grip': {'demonstrations': 14}})
    with Journal(path) as journal:
        assert journal.latest_snapshot() == (15, {'grip': {'demonstrations': 14}})
    with closing(sqlite3.connect(path)) as db, db:
        db.execute("UPDATE snapshots SET state = replace(state, '14', '41')")
    with Journal(path) as journal:
        with pytest.raises(JournalError) as refused:
            journal.latest_snapshot()
    assert refused.value.reason == 'journal_corrupt' and 'snapshot' in str(refused.value)


def test_a_version_1_journal_is_upgraded_in_place_with_a_warning(tmp_path, caplog):
    path = tmp_path / 'journal.sqlite3'
    reference = tmp_path / 'reference.sqlite3'
    build_journal(reference, 50)
    with closing(sqlite3.connect(path)) as db, closing(sqlite3.connect(reference)) as ref:
        db.executescript(VERSION_1)
        db.executemany('INSERT INTO configuration VALUES (?, ?, ?)',
                       ref.execute('SELECT * FROM configuration'))
        db.executemany('INSERT INTO events VALUES (?, ?, ?, ?, ?, ?)', ref.execute(
            'SELECT sequence, stamp, kind, primitive, event_id, payload FROM events'))
        db.commit()
    with caplog.at_level(logging.WARNING, logger='lfd_ambiguity.journal'):
        upgraded = replayed_state(path)
    assert upgraded == replayed_state(reference)
    assert any('upgraded from schema version 1' in r.message and str(path) in r.message
               for r in caplog.records), caplog.text
    with closing(sqlite3.connect(path)) as db:
        assert db.execute('PRAGMA user_version').fetchone()[0] == SCHEMA_VERSION
        row = db.execute('SELECT sequence, stamp, kind, primitive, event_id, payload, checksum '
                         'FROM events WHERE sequence = 3').fetchone()
    assert row[-1] == event_checksum(*row[:-1])


def test_a_new_journal_is_announced_and_an_existing_one_is_not(tmp_path, caplog):
    path = tmp_path / 'journal.sqlite3'
    with caplog.at_level(logging.WARNING, logger='lfd_ambiguity.journal'):
        Journal(path).close()
        assert [r.message for r in caplog.records] == [f'created a new journal at {path}']
        Journal(path).close()
        assert len(caplog.records) == 1


def test_every_journal_of_the_catalogue_is_refused_in_the_core(tmp_path):
    from bad_input_catalogue import GRIP, JOURNALS
    for index, (name, make, reason, fragment) in enumerate(JOURNALS):
        path = tmp_path / f'case{index}' / 'journal.sqlite3'
        path.parent.mkdir()
        make(path)
        with pytest.raises(JournalError) as refused:
            with Journal(path) as journal:
                TeachingSession(primitives_config(GRIP), journal)
        assert (refused.value.reason, name) == (reason, name), refused.value
        assert fragment in str(refused.value) and str(path) in str(refused.value), name
        assert '\n' not in str(refused.value)


if __name__ == '__main__':
    arguments = [int(argument) for argument in sys.argv[1:4]]
    counts = probe(*arguments)
    print(', '.join(f'{key}: {n}' for key, n in sorted(counts.items())))
    os._exit(0)
