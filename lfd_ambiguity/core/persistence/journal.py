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
A durable, append-only log of state-changing events in SQLite (stdlib, embedded).

Durability: WAL with ``synchronous=FULL``, one transaction per event (or per burst with
``append_many``), so an event is on disk (WAL fsynced) when ``append`` returns, before the
node publishes the state that includes it; ``NORMAL`` would survive a process crash but
could lose the last events to a power cut.
``locking_mode=EXCLUSIVE`` keeps a second node off the same journal. The file is mode 0600.
"""

from dataclasses import dataclass
import json
import os
from pathlib import Path
import sqlite3
import time
from typing import Any, Callable, Iterator, Mapping, Optional, Sequence

from .events import canonical_json, Event
from .fingerprint import differences, fingerprint
from ..errors import JournalError

#: PRAGMA application_id of our journals ("LfDA"): any other SQLite file is refused.
APPLICATION_ID = 0x4C664441
SCHEMA_VERSION = 1
SYNCHRONOUS = 'FULL'
#: Page size of a new journal: a lone event's commit writes (and fsyncs) a few WAL frames of
#: one page each, and 1 KiB frames make that commit faster than the 4 KiB default
#: (docs/benchmarks.md).
PAGE_SIZE = 1024

_SCHEMA = """
CREATE TABLE configuration (
    primitive TEXT PRIMARY KEY,
    fingerprint TEXT NOT NULL,
    description TEXT NOT NULL
);
CREATE TABLE events (
    sequence INTEGER PRIMARY KEY AUTOINCREMENT,
    stamp REAL NOT NULL,
    kind TEXT NOT NULL,
    primitive TEXT NOT NULL,
    event_id TEXT NOT NULL,
    payload TEXT NOT NULL
);
CREATE UNIQUE INDEX events_by_id ON events (kind, event_id) WHERE event_id != '';
"""


def _way_out(path: Path, restore: bool = False) -> str:
    """Say how to go on; the node never mixes, repairs or wipes a journal itself."""
    aside = (f'move the file aside (mv {path} {path}.old) or set journal_path to another file '
             'to start afresh; the node never mixes, repairs or wipes a journal')
    if restore:
        return f'To keep what it learned, restore that configuration; otherwise {aside}.'
    return aside[0].upper() + aside[1:] + '.'


def default_journal_path(environ: Optional[Mapping[str, str]] = None,
                         node: str = '') -> Path:
    """
    Return $ROS_HOME/lfd_ambiguity/<node>/journal.sqlite3, ROS_HOME defaulting to ~/.ros.

    ``node`` is the fully qualified node name (``/robot1/ambiguity_node``), so two robots never
    share a journal; without it, the path of releases before namespaces were supported.
    """
    environ = os.environ if environ is None else environ
    home = environ.get('ROS_HOME') or os.path.join(os.path.expanduser('~'), '.ros')
    return Path(home, 'lfd_ambiguity', *node.strip('/').split('/'), 'journal.sqlite3')


@dataclass(frozen=True)
class JournalEntry:
    """One journaled event with its sequence number and wall-clock commit time."""

    sequence: int
    stamp: float
    event: Event


@dataclass(frozen=True)
class JournalHealth:
    """What /diagnostics reports about the journal."""

    path: str
    events: int
    last_sequence: int
    last_commit: Optional[float]
    errors: int
    last_error: str
    synchronous: str = SYNCHRONOUS
    #: Fingerprint of the configuration the journal was bound to ('' before bind).
    fingerprint: str = ''


def _create_private(path: Path) -> None:
    """Create the file (and missing parent folders) readable by its owner only."""
    if not path.parent.exists():
        path.parent.mkdir(parents=True, mode=0o700)
    created = not path.exists()
    descriptor = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o600)
    try:
        if os.fstat(descriptor).st_mode & 0o077:
            os.fchmod(descriptor, 0o600)
    finally:
        os.close(descriptor)
    if created:
        directory = os.open(path.parent, os.O_RDONLY | os.O_DIRECTORY)
        try:
            os.fsync(directory)   # the new directory entry survives a power cut too
        finally:
            os.close(directory)


class Journal:
    """The event log of one node; open it once, bind the configuration, replay, append."""

    def __init__(self, path: os.PathLike | str, clock: Callable[[], float] = time.time) -> None:
        self.path = Path(path)
        self._clock = clock
        self.errors = 0
        self.last_error = ''
        self.last_commit: Optional[float] = None
        try:
            _create_private(self.path)
        except OSError as error:
            raise JournalError(f'journal {self.path}: cannot create it: {error}',
                               'journal_unavailable') from None
        try:
            self._db = sqlite3.connect(str(self.path), isolation_level=None, timeout=0.5)
        except sqlite3.Error as error:
            raise JournalError(f'journal {self.path}: cannot open it: {error}',
                               'journal_unavailable') from None
        try:
            self._open()
        except sqlite3.Error as error:
            self._db.close()
            raise self._open_error(error) from None
        except JournalError:
            self._db.close()
            raise

    def _open_error(self, error: sqlite3.Error) -> JournalError:
        text = str(error)
        if 'locked' in text or 'busy' in text:
            return JournalError(f'journal {self.path} is in use by another process ({text}): '
                                'stop the other node or set journal_path to another file',
                                'journal_locked')
        return JournalError(f'journal {self.path} is unreadable ({text}). '
                            + _way_out(self.path), 'journal_corrupt')

    def _open(self) -> None:
        db = self._db
        db.execute('PRAGMA locking_mode=EXCLUSIVE')   # the lock is held until close
        # Identify the file before changing anything: a foreign file is left byte for byte.
        application = db.execute('PRAGMA application_id').fetchone()[0]
        tables = db.execute('SELECT count(*) FROM sqlite_master').fetchone()[0]
        version = db.execute('PRAGMA user_version').fetchone()[0]
        fresh = application == 0 and tables == 0
        if not fresh and application != APPLICATION_ID:
            raise JournalError(f'{self.path} is an SQLite file but not an lfd_ambiguity '
                               'journal. ' + _way_out(self.path), 'journal_foreign')
        if not fresh and version != SCHEMA_VERSION:
            raise JournalError(f'journal {self.path} has schema version {version}, this node '
                               f'reads version {SCHEMA_VERSION}. ' + _way_out(self.path),
                               'journal_version')
        if fresh:
            db.execute(f'PRAGMA page_size={PAGE_SIZE}')   # only takes before the first write
        mode = db.execute('PRAGMA journal_mode=WAL').fetchone()[0]
        if mode != 'wal':
            raise JournalError(f'journal {self.path}: SQLite refused WAL mode ({mode})',
                               'journal_unavailable')
        db.execute(f'PRAGMA synchronous={SYNCHRONOUS}')
        if fresh:
            db.execute('BEGIN IMMEDIATE')
            try:
                for statement in _SCHEMA.split(';'):
                    if statement.strip():
                        db.execute(statement)
                db.execute(f'PRAGMA application_id={APPLICATION_ID}')
                db.execute(f'PRAGMA user_version={SCHEMA_VERSION}')
                db.execute('COMMIT')
            except BaseException:
                db.execute('ROLLBACK')
                raise
        self._events, self._last_sequence, self.last_commit = db.execute(
            'SELECT count(*), coalesce(max(sequence), 0), max(stamp) FROM events').fetchone()
        self.fingerprint = ''

    def bind(self, descriptions: Mapping[str, Any]) -> list[str]:
        """
        Check the configured primitives against the ones the journal was written under.

        A journaled primitive that is no longer configured, or configured differently, is
        refused with every difference named; new primitives are recorded. Return those.
        """
        try:
            rows = {primitive: (print_, json.loads(text)) for primitive, print_, text in
                    self._db.execute('SELECT primitive, fingerprint, description '
                                     'FROM configuration')}
        except (sqlite3.Error, ValueError) as error:
            raise JournalError(f'journal {self.path}: unreadable configuration ({error}). '
                               + _way_out(self.path), 'journal_corrupt') from None
        problems = []
        for primitive, (print_, journaled) in rows.items():
            if primitive not in descriptions:
                problems.append(f'{primitive}: in the journal but no longer configured')
            elif fingerprint(descriptions[primitive]) != print_:
                problems.extend(differences(primitive, journaled, descriptions[primitive])
                                or [f'{primitive}: configuration fingerprint differs'])
        if problems:
            raise JournalError(
                f'journal {self.path} was written under a different configuration: '
                + '; '.join(problems) + '. ' + _way_out(self.path, restore=True),
                'journal_config_mismatch')
        added = [p for p in descriptions if p not in rows]
        if added:
            self._transaction([(
                'INSERT INTO configuration (primitive, fingerprint, description) '
                'VALUES (?, ?, ?)',
                (p, fingerprint(descriptions[p]), canonical_json(descriptions[p])))
                for p in added])
        self.fingerprint = fingerprint(dict(descriptions))
        return added

    def _transaction(self, statements: list[tuple[str, tuple]]) -> None:
        try:
            self._db.execute('BEGIN IMMEDIATE')
            for sql, arguments in statements:
                self._db.execute(sql, arguments)
            self._db.execute('COMMIT')
        except sqlite3.Error as error:
            if self._db.in_transaction:
                self._db.execute('ROLLBACK')
            raise self._write_error(error, 'the configuration') from None

    def _write_error(self, error: sqlite3.Error, what: str) -> JournalError:
        self.errors += 1
        self.last_error = f'{type(error).__name__}: {error}'
        return JournalError(f'journal {self.path}: could not record {what} ({error}); '
                            'nothing was applied', 'journal_write_failed')

    def entries(self) -> Iterator[JournalEntry]:
        """Yield every journaled event in the order it was applied."""
        cursor = self._db.execute('SELECT sequence, stamp, kind, primitive, event_id, payload '
                                  'FROM events ORDER BY sequence')
        for sequence, stamp, kind, primitive, event_id, payload in cursor:
            try:
                data = json.loads(payload)
            except ValueError:
                data = None
            if not isinstance(data, dict):
                raise JournalError(f'journal {self.path}: event #{sequence} has an unreadable '
                                   'payload. ' + _way_out(self.path),
                                   'journal_corrupt')
            yield JournalEntry(sequence, stamp, Event(kind, primitive, event_id, data))

    def append(self, event: Event) -> int:
        """Record one event durably (committed and fsynced on return); return its sequence."""
        stamp = self._clock()
        try:
            # Autocommit: the INSERT is its own transaction, committed before execute returns.
            cursor = self._db.execute(
                'INSERT INTO events (stamp, kind, primitive, event_id, payload) '
                'VALUES (?, ?, ?, ?, ?)',
                (stamp, event.kind, event.primitive, event.event_id,
                 canonical_json(event.payload)))
        except sqlite3.Error as error:
            raise self._write_error(error, f'{event.kind} {event.event_id!r}') from None
        self.last_commit = stamp
        self._events += 1
        self._last_sequence = cursor.lastrowid
        return cursor.lastrowid

    def append_many(self, events: Sequence[Event]) -> list[int]:
        """
        Record several events in ONE transaction (one fsync); return their sequences.

        Group commit: all are durable on return, or none is (the transaction is rolled back).
        """
        if not events:
            return []
        stamp = self._clock()
        sequences = []
        try:
            self._db.execute('BEGIN IMMEDIATE')
            for event in events:
                sequences.append(self._db.execute(
                    'INSERT INTO events (stamp, kind, primitive, event_id, payload) '
                    'VALUES (?, ?, ?, ?, ?)',
                    (stamp, event.kind, event.primitive, event.event_id,
                     canonical_json(event.payload))).lastrowid)
            self._db.execute('COMMIT')
        except sqlite3.Error as error:
            if self._db.in_transaction:
                self._db.execute('ROLLBACK')
            raise self._write_error(error, f'{len(events)} events') from None
        self.last_commit = stamp
        self._events += len(events)
        self._last_sequence = sequences[-1]
        return sequences

    def health(self) -> JournalHealth:
        """Return path, event count, last commit and errors, for /diagnostics."""
        return JournalHealth(str(self.path), self._events, self._last_sequence,
                             self.last_commit, self.errors, self.last_error,
                             fingerprint=self.fingerprint)

    def close(self) -> None:
        """Close the database, releasing the lock."""
        self._db.close()

    def __enter__(self) -> 'Journal':
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()
