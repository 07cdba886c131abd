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

Durability: WAL, one transaction per event (or per burst with ``append_many``), committed
before the node publishes the state that includes it; ``journal_sync`` ``full``
(``synchronous=FULL``: survives a power cut) or ``normal`` (``synchronous=NORMAL``: survives a
crash of the node, may lose the last commits to a power cut). Every row carries a checksum of
its canonical content, verified whenever it is read: a damaged journal is refused, never
replayed as another state. The file is identified before it is touched, created 0600 (its
folders 0700), locked with ``flock`` (one node per journal; readers such as ``lfd_journal
backup`` may read it while the node runs), and watched: if the path stops naming the file the
node opened, the journal is restored there from the open connection.
"""

from dataclasses import dataclass
import errno
import fcntl
import hashlib
import json
import logging
import os
from pathlib import Path
import sqlite3
import stat
import time
from typing import Any, Callable, Iterator, Mapping, Optional, Sequence

from .events import canonical_json, Event
from .fingerprint import differences, fingerprint
from .journal_files import creation_error, identify, install, private, refuse, writable_folder
from ..errors import JournalError

#: PRAGMA application_id of our journals ("LfDA"): any other SQLite file is refused.
APPLICATION_ID = 0x4C664441
SCHEMA_VERSION = 2
#: journal_sync choices and the SQLite ``synchronous`` setting each stands for.
SYNC_MODES = {'full': 'FULL', 'normal': 'NORMAL'}
DEFAULT_SYNC = 'full'
SYNCHRONOUS = SYNC_MODES[DEFAULT_SYNC]
#: Page size of a new journal: a lone event's commit writes (and fsyncs) a few WAL frames of
#: one page each, and 1 KiB frames make that commit faster than the 4 KiB default
#: (docs/benchmarks.md).
PAGE_SIZE = 1024
#: The first 16 bytes of every SQLite 3 file.
SQLITE_MAGIC = b'SQLite format 3\x00'
#: The files SQLite keeps beside a journal in WAL mode.
SIDECARS = ('-wal', '-shm')
#: Health states: committing, the last commit failed, restored after a removal, refusing.
OK, FAILING, RESTORED, LOST = 'ok', 'failing', 'restored', 'lost'
#: A restored journal stays ERROR on /diagnostics this long, so a monitor sees it happened.
RESTORED_ERROR_SECONDS = 10.0
#: meta ``state``: the node has the journal open, or closed it cleanly (checkpointed).
RUNNING, CLOSED = 'running', 'closed'

_EVENTS = """
CREATE TABLE events (
    sequence INTEGER PRIMARY KEY AUTOINCREMENT,
    stamp REAL NOT NULL,
    kind TEXT NOT NULL,
    primitive TEXT NOT NULL,
    event_id TEXT NOT NULL,
    payload TEXT NOT NULL,
    checksum BLOB NOT NULL DEFAULT x''
)"""
_VERSION_2 = """
CREATE TABLE snapshots (
    sequence INTEGER PRIMARY KEY,
    stamp REAL NOT NULL,
    state TEXT NOT NULL,
    checksum BLOB NOT NULL
);
CREATE TABLE meta (
    key TEXT PRIMARY KEY,
    value TEXT NOT NULL
)"""
_SCHEMA = f"""
CREATE TABLE configuration (
    primitive TEXT PRIMARY KEY,
    fingerprint TEXT NOT NULL,
    description TEXT NOT NULL
);
{_EVENTS};
CREATE UNIQUE INDEX events_by_id ON events (kind, event_id) WHERE event_id != '';
{_VERSION_2}
"""
#: Version 1 (no checksums, snapshots or meta) to 2, in one transaction at open.
_UPGRADE_1 = f"""
ALTER TABLE events ADD COLUMN checksum BLOB NOT NULL DEFAULT x'';
{_VERSION_2}
"""
_INSERT = ('INSERT INTO events (sequence, stamp, kind, primitive, event_id, payload, checksum) '
           'VALUES (?, ?, ?, ?, ?, ?, ?)')
_COLUMNS = 'sequence, stamp, kind, primitive, event_id, payload, checksum'
_BY_ID = (f'SELECT {_COLUMNS} FROM events INDEXED BY events_by_id '
          "WHERE kind = ? AND event_id = ? AND event_id != ''")
#: What reading a damaged file can raise besides JournalError.
_DAMAGE = (sqlite3.Error, UnicodeError, ValueError, TypeError, KeyError, OverflowError,
           IndexError, RecursionError)


class IdJournaled(JournalError):
    """
    An event's (kind, id) is journaled already: the unique index refused the commit.

    Nothing was written and the journal is healthy: the session looks the ids up and commits
    again without the ones already journaled.
    """


def _id_taken(error: sqlite3.Error) -> bool:
    """Tell whether SQLite refused a write for an event id the unique index already holds."""
    return (isinstance(error, sqlite3.IntegrityError)
            and getattr(error, 'sqlite_errorname', '') == 'SQLITE_CONSTRAINT_UNIQUE'
            and 'events.event_id' in str(error))


#: Logs one line at a level ('warning' or 'error'); the node passes its ROS logger.
Log = Callable[[str, str], None]


def _python_log(level: str, text: str) -> None:
    logging.getLogger('lfd_ambiguity.journal').log(
        logging.ERROR if level == 'error' else logging.WARNING, text)


def _way_out(path: Path, restore: bool = False) -> str:
    """Say how to go on; the node never mixes, repairs or wipes a journal itself."""
    aside = (f'move the file aside (mv {path} {path}.old) or set journal_path to another file '
             'to start afresh; the node never mixes, repairs or wipes a journal')
    if restore:
        return f'To keep what it learned, restore that configuration; otherwise {aside}.'
    return aside[0].upper() + aside[1:] + '.'


def _damaged_way_out(path: Path) -> str:
    return (f'Restore it from a backup (lfd_journal backup makes one; lfd_journal check {path} '
            'lists every problem), or ' + _way_out(path)[0].lower() + _way_out(path)[1:])


def _digest(text: str) -> bytes:
    return hashlib.blake2b(text.encode('utf-8', 'surrogatepass'), digest_size=16).digest()


def event_checksum(sequence: int, stamp: float, kind: str, primitive: str, event_id: str,
                   payload: str) -> bytes:
    """
    Checksum of one journal row: every column, the payload as stored.

    Canonical and unambiguous: numbers in their exact repr, each text but the last prefixed
    by its length.
    """
    return _digest(f'{sequence!r}|{stamp!r}|{len(kind)}:{kind}|{len(primitive)}:{primitive}|'
                   f'{len(event_id)}:{event_id}|{payload}')


def snapshot_checksum(sequence: int, stamp: float, state: str) -> bytes:
    """Checksum of one snapshot row (its state as stored, canonical JSON)."""
    return _digest(f'snapshot|{sequence!r}|{stamp!r}|{state}')


def default_journal_path(environ: Optional[Mapping[str, str]] = None,
                         node: str = '') -> Path:
    """
    Return $ROS_HOME/lfd_ambiguity/<node>/journal.sqlite3, ROS_HOME defaulting to ~/.ros.

    ``node`` is the fully qualified node name (``/robot1/ambiguity_node``), so two robots never
    share a journal; without it, the path of releases before namespaces were supported.
    """
    return Path(ros_home(environ), 'lfd_ambiguity', *node.strip('/').split('/'),
                'journal.sqlite3')


def ros_home(environ: Optional[Mapping[str, str]] = None) -> str:
    """Return $ROS_HOME, or ~/.ros where it is not set (as ROS 2 itself does)."""
    environ = os.environ if environ is None else environ
    return environ.get('ROS_HOME') or os.path.join(os.path.expanduser('~'), '.ros')


def resolve_journal_path(value: str, environ: Optional[Mapping[str, str]] = None) -> str:
    """Expand ``~``; resolve a relative journal_path against ROS_HOME ('' disables: stays '')."""
    if not value:
        return ''
    path = os.path.expanduser(value)
    return path if os.path.isabs(path) else os.path.join(ros_home(environ), path)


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
    #: ok, failing (the last commit failed), restored (after a removal) or lost (refusing).
    status: str = OK
    #: The journal_sync setting (full or normal).
    sync: str = DEFAULT_SYNC


def _initialise(db: sqlite3.Connection) -> None:
    db.execute(f'PRAGMA page_size={PAGE_SIZE}')
    db.execute('BEGIN IMMEDIATE')
    for statement in _SCHEMA.split(';'):
        if statement.strip():
            db.execute(statement)
    db.execute('INSERT INTO meta (key, value) VALUES (?, ?)', ('state', CLOSED))
    db.execute(f'PRAGMA application_id={APPLICATION_ID}')
    db.execute(f'PRAGMA user_version={SCHEMA_VERSION}')
    db.execute('COMMIT')


def _verified(path: Path, row: Sequence[Any]) -> JournalEntry:
    """Check one events row's types and checksum; return it as an entry or refuse it."""
    sequence, stamp, kind, primitive, event_id, payload, checksum = row
    where = f'event #{sequence}' if isinstance(sequence, int) else 'an event'
    if not (isinstance(sequence, int) and isinstance(stamp, float)
            and all(isinstance(text, str) for text in (kind, primitive, event_id, payload))
            and isinstance(checksum, bytes)
            and checksum == event_checksum(sequence, stamp, kind, primitive, event_id,
                                           payload)):
        raise refuse(path, f'is damaged: {where} does not match its checksum. '
                     + _damaged_way_out(path), 'journal_corrupt')
    data = json.loads(payload)
    if not isinstance(data, dict):
        raise refuse(path, f'is damaged: {where} has an unreadable payload. '
                     + _damaged_way_out(path), 'journal_corrupt')
    return JournalEntry(sequence, stamp, Event(kind, primitive, event_id, data))


class Journal:
    """The event log of one node; open it once, bind the configuration, replay, append."""

    #: Opened by :meth:`reader`: read-only, unlocked or share-locked, never written.
    _reading = False
    _restored_at = 0.0
    #: (st_dev, st_ino) of the -wal the connection writes, watched like the journal's own.
    _wal_identity: Optional[tuple[int, int]] = None

    def __init__(self, path: os.PathLike | str, clock: Callable[[], float] = time.time,
                 sync: str = DEFAULT_SYNC, log: Optional[Log] = None) -> None:
        self.path = Path(path)
        if sync not in SYNC_MODES:
            raise JournalError(f'journal_sync: unknown mode {sync!r} (expected one of '
                               f'{", ".join(SYNC_MODES)})', 'invalid_parameter')
        self.sync = sync
        self._clock = clock
        self._log = log or _python_log
        self.errors = 0
        self.last_error = ''
        self.last_commit: Optional[float] = None
        self.status = OK
        self.fingerprint = ''
        #: True when this open created the journal (a new, empty one).
        self.created = False
        self._db: Optional[sqlite3.Connection] = None
        self._descriptor = -1
        self._marked = False
        self._open_path()
        if self.created:
            self._log('warning', f'created a new journal at {self.path}')

    # -- lfd_journal: read beside a running node, back up, salvage -------------------------

    @classmethod
    def reader(cls, path: os.PathLike | str) -> 'Journal':
        """
        Open an existing journal read-only, as lfd_journal does, even while its node runs.

        It takes no lock and writes nothing; a journal written by an older release (schema
        version 1) is refused: the node upgrades it at its next start.
        """
        journal = cls.__new__(cls)
        journal._reading = True
        journal.path = Path(path)
        journal.sync, journal._clock, journal._log = DEFAULT_SYNC, time.time, _python_log
        journal.errors, journal.last_error, journal.status = 0, '', OK
        journal.fingerprint, journal.created, journal._marked = '', False, False
        journal._db, journal._descriptor = None, -1
        status = identify(journal.path)
        if status is None:
            raise refuse(journal.path, 'does not exist', 'journal_unavailable')
        journal._descriptor = os.open(journal.path, os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC)
        try:
            journal._check_header(journal._descriptor)
            # A node holds LOCK_EX while it runs; without one, hold it off while reading.
            try:
                fcntl.flock(journal._descriptor, fcntl.LOCK_SH | fcntl.LOCK_NB)
                journal._left = [Path(f'{journal.path}{suffix}') for suffix in SIDECARS
                                 if not os.path.lexists(f'{journal.path}{suffix}')]
            except OSError:
                journal._left = []   # the node's own -wal and -shm: never removed here
            journal._db = sqlite3.connect(f'file:{journal.path}?mode=ro', uri=True,
                                          isolation_level=None, timeout=5.0)
            application, version = (journal._db.execute(f'PRAGMA {name}').fetchone()[0]
                                    for name in ('application_id', 'user_version'))
            if application != APPLICATION_ID:
                raise refuse(journal.path, 'is an SQLite file but not an lfd_ambiguity '
                             'journal', 'journal_foreign')
            if version != SCHEMA_VERSION:
                raise refuse(journal.path, f'has schema version {version}, lfd_journal reads '
                             f'version {SCHEMA_VERSION} (a version-1 journal is upgraded by '
                             'the node at its next start)', 'journal_version')
            journal._events, journal._last_sequence, journal.last_commit = journal._counters()
        except BaseException as error:
            journal.close()
            if isinstance(error, _DAMAGE) and not isinstance(error, JournalError):
                raise journal._open_error(error) from None
            raise
        return journal

    def backup(self, destination: os.PathLike | str) -> int:
        """
        Copy the journal into a new file (0600, refused if it exists), one self-contained file.

        SQLite's online backup API: a consistent state, also while the node commits. Return
        the number of events copied.
        """
        target = Path(destination)
        if os.path.lexists(target):
            raise refuse(self.path, f'was not backed up: {target} exists already; name a new '
                         'file', 'journal_unavailable')
        counted: list[int] = []

        def copy(db: sqlite3.Connection) -> None:
            self._db.backup(db)
            db.execute('UPDATE meta SET value = ? WHERE key = ?', (CLOSED, 'state'))
            counted.append(db.execute('SELECT count(*) FROM events').fetchone()[0])

        try:
            install(target, copy)
        except OSError as error:
            raise creation_error(target, error) from None
        except sqlite3.Error as error:
            raise refuse(self.path, f'was not backed up: {error}', 'journal_unavailable') \
                from None
        return counted[0]

    @classmethod
    def salvage(cls, path: os.PathLike | str) -> int:
        """
        Accept that a journal's -wal is lost: mark it closed, so a node opens what it holds.

        Only for the journal_wal_lost refusal, on a stopped node's journal; return the events
        the main file holds.
        """
        journal = cls.__new__(cls)
        journal.path = Path(path)
        journal._db, journal._descriptor, journal._left = None, -1, []
        status = identify(journal.path)
        if status is None:
            raise refuse(journal.path, 'does not exist', 'journal_unavailable')
        if os.path.lexists(f'{journal.path}-wal'):
            raise refuse(journal.path, 'has its -wal file: there is nothing to salvage',
                         'journal_unavailable')
        journal._open_locked(status)
        try:
            journal._db = sqlite3.connect(str(journal.path), isolation_level=None)
            if journal._db.execute('PRAGMA application_id').fetchone()[0] != APPLICATION_ID:
                raise refuse(journal.path, 'is not an lfd_ambiguity journal',
                             'journal_foreign')
            if journal._meta('state') != RUNNING:
                raise refuse(journal.path, 'was closed cleanly: there is nothing to salvage',
                             'journal_unavailable')
            journal._set_meta('state', CLOSED)
            return journal._db.execute('SELECT count(*) FROM events').fetchone()[0]
        except sqlite3.Error as error:
            raise journal._open_error(error) from None
        finally:
            journal._release()

    def problems(self) -> Iterator[str]:
        """
        Yield one line per defect: every row and snapshot checked, not only the first.

        What ``lfd_journal check`` prints; nothing yielded means every checksum matched.
        """
        checks: list[Callable[[], Any]] = [self.configuration, self._check_state]
        for check in checks:
            try:
                check()
            except JournalError as error:
                yield str(error)
        yield from self._row_problems()
        yield from self._snapshot_problems()
        try:
            for (line,) in self._db.execute('PRAGMA integrity_check(20)'):
                if line != 'ok':
                    yield f'journal {self.path}: SQLite integrity check: {line}'
        except _DAMAGE as error:
            yield f'journal {self.path}: SQLite integrity check failed: {error}'

    def _check_state(self) -> None:
        state = self._meta('state')
        if state not in (RUNNING, CLOSED):
            raise refuse(self.path, f'is damaged: its state is {state!r}', 'journal_corrupt')
        if state == RUNNING and self._left and Path(f'{self.path}-wal') in self._left:
            raise refuse(self.path, 'was not closed cleanly and its -wal file is missing: the '
                         'events committed after its last checkpoint are lost; lfd_journal '
                         f'salvage {self.path} lets a node start from the rest',
                         'journal_wal_lost')

    def _row_problems(self) -> Iterator[str]:
        """Check every event row: its checksum, and no sequence missing."""
        expected = self._compacted_through() + 1
        try:
            last = self._sequence_counter()
            for row in self._db.execute(f'SELECT {_COLUMNS} FROM events ORDER BY sequence'):
                sequence = row[0]
                if isinstance(sequence, int) and sequence > expected:
                    yield str(self._missing(expected, sequence - 1)).split('. ')[0]
                try:
                    _verified(self.path, row)
                except (JournalError, ValueError) as error:
                    yield str(error).split('. ')[0]
                expected = sequence + 1 if isinstance(sequence, int) else expected + 1
        except _DAMAGE as error:
            yield f'journal {self.path} is damaged after event #{expected - 1} ({error})'
            return
        if expected - 1 < last:
            yield str(self._missing(expected, last)).split('. ')[0]

    def _snapshot_problems(self) -> Iterator[str]:
        try:
            for sequence, stamp, text, checksum in self._db.execute(
                    'SELECT sequence, stamp, state, checksum FROM snapshots'):
                if not (isinstance(sequence, int) and isinstance(stamp, float)
                        and isinstance(text, str) and isinstance(checksum, bytes)
                        and checksum == snapshot_checksum(sequence, stamp, text)):
                    yield (f'journal {self.path} is damaged: the snapshot at event '
                           f'#{sequence} does not match its checksum')
        except _DAMAGE as error:
            yield f'journal {self.path} is damaged: unreadable snapshots ({error})'

    # -- opening ---------------------------------------------------------------------------

    def _open_path(self) -> None:
        """Identify the path, create a journal there if absent, open and lock it, check it."""
        if identify(self.path) is None:
            try:
                install(self.path, _initialise)
            except FileExistsError:
                pass   # another process created it meanwhile: open it as found below
            except JournalError:
                raise
            except OSError as error:
                raise creation_error(self.path, error) from None
            except sqlite3.Error as error:
                raise refuse(self.path, f'cannot be created: {error}',
                             'journal_unavailable') from None
            else:
                self.created = True
        status = identify(self.path)
        if status is None:
            raise refuse(self.path, 'disappeared while it was being opened',
                         'journal_unavailable')
        writable_folder(self.path)
        wal_present = self._sidecars()
        self._open_locked(status)
        try:
            self._db = sqlite3.connect(str(self.path), isolation_level=None, timeout=0.5)
            self._open(wal_present)
            private(self._descriptor, status)   # ours and a journal: tightened to 0600
            self._sidecars(tighten=True)   # -wal and -shm exist now: 0600 from the start
            self._wal = f'{self.path}-wal'
            try:
                wal = os.lstat(self._wal)   # SQLite opened it at the first read
                self._wal_identity = (wal.st_dev, wal.st_ino)
            except FileNotFoundError:
                self._wal_identity = None
        except BaseException as error:
            self._release()
            if isinstance(error, JournalError):
                raise
            if isinstance(error, _DAMAGE):
                raise self._open_error(error) from None
            raise

    def _sidecars(self, tighten: bool = False) -> bool:
        """Identify -wal and -shm (refusing anything odd), maybe tighten them; is a -wal there."""
        present = False
        for suffix in SIDECARS:
            sidecar = Path(f'{self.path}{suffix}')
            status = identify(sidecar, f'(its {suffix} file {sidecar}) ')
            if status is None:
                continue
            present = present or suffix == '-wal'
            if tighten and stat.S_IMODE(status.st_mode) & 0o077:
                os.chmod(sidecar, 0o600, follow_symlinks=False)
        return present

    def _open_locked(self, status: os.stat_result) -> None:
        """Open the identified file for writing and lock it; it stays open until close."""
        try:
            descriptor = os.open(self.path, os.O_RDWR | os.O_NOFOLLOW | os.O_CLOEXEC)
        except OSError as error:
            if error.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
                raise refuse(self.path, f'cannot be opened for writing ({error.strerror}): '
                             f'make it writable (chmod u+w {self.path}) or set journal_path '
                             'to another file', 'journal_readonly') from None
            raise refuse(self.path, f'cannot be opened: {error.strerror}',
                         'journal_unavailable') from None
        try:
            self._claim(descriptor, status)
        except BaseException:
            os.close(descriptor)
            raise
        self._descriptor = descriptor

    def _claim(self, descriptor: int, status: os.stat_result) -> None:
        """Check what was opened is what was identified, an SQLite file; lock it."""
        opened = os.fstat(descriptor)
        if (opened.st_dev, opened.st_ino) != (status.st_dev, status.st_ino):
            raise refuse(self.path, 'was replaced while it was being opened',
                         'journal_unavailable')
        self._check_header(descriptor)
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise refuse(self.path, 'is in use by another process (locked): stop the other '
                         'node or set journal_path to another file', 'journal_locked') from None
        self._identity = (opened.st_dev, opened.st_ino)
        self._where = str(self.path)   # what the check before and after each commit stats

    def _check_header(self, descriptor: int) -> None:
        """Refuse, untouched, a file that is not SQLite: empty, foreign or a damaged header."""
        if os.pread(descriptor, len(SQLITE_MAGIC), 0) == SQLITE_MAGIC:
            return
        if os.fstat(descriptor).st_size == 0:
            raise refuse(self.path, 'is an empty (0-byte) file, not an lfd_ambiguity '
                         'journal: it was left untouched. ' + _way_out(self.path),
                         'journal_foreign')
        raise refuse(self.path, 'is not an SQLite file (or its header is damaged): it was '
                     'left untouched. ' + _way_out(self.path), 'journal_corrupt')

    def _open_error(self, error: BaseException) -> JournalError:
        text = str(error)
        if 'locked' in text or 'busy' in text:
            return refuse(self.path, f'is in use by another process ({text}): stop the other '
                          'node or set journal_path to another file', 'journal_locked')
        if 'readonly' in text or 'read-only' in text:
            return refuse(self.path, f'cannot be written ({text}): make it and its folder '
                          'writable or set journal_path to another file', 'journal_readonly')
        return refuse(self.path, f'is unreadable ({text}). ' + _damaged_way_out(self.path),
                      'journal_corrupt')

    def _open(self, wal_present: bool) -> None:
        db = self._db
        # Identify the file before changing anything: a foreign file is left byte for byte.
        application = db.execute('PRAGMA application_id').fetchone()[0]
        version = db.execute('PRAGMA user_version').fetchone()[0]
        if application != APPLICATION_ID:
            raise refuse(self.path, 'is an SQLite file but not an lfd_ambiguity journal: it '
                         'was left untouched. ' + _way_out(self.path), 'journal_foreign')
        if version not in (1, SCHEMA_VERSION):
            raise refuse(self.path, f'has schema version {version}, this node reads version '
                         f'{SCHEMA_VERSION}. ' + _way_out(self.path), 'journal_version')
        mode = db.execute('PRAGMA journal_mode=WAL').fetchone()[0]
        if mode != 'wal':
            raise refuse(self.path, f': SQLite refused WAL mode ({mode})',
                         'journal_unavailable')
        db.execute(f'PRAGMA synchronous={SYNC_MODES[self.sync]}')
        if version == 1:
            self._upgrade()
        state = self._meta('state')
        if state not in (RUNNING, CLOSED):
            raise refuse(self.path, f'is damaged: its state is {state!r}. '
                         + _damaged_way_out(self.path), 'journal_corrupt')
        if state == RUNNING and not wal_present:
            raise refuse(
                self.path, f'was not closed cleanly and its -wal file ({self.path}-wal) is '
                'missing: the events committed after its last checkpoint are lost (a -wal '
                'deleted after a crash, or a copy of the main file alone). Put the -wal back '
                f'beside it if you have it; otherwise lfd_journal salvage {self.path} goes on '
                'with the events the file holds. A safe backup is lfd_journal backup (or the '
                'one file of a stopped node).', 'journal_wal_lost')
        self._events, self._last_sequence, self.last_commit = self._counters()
        self._marked = False

    def _mark_running(self) -> None:
        """
        Before the first write, record in the main file that the journal is open.

        Events then live in the -wal until a checkpoint: a later open that finds the mark but
        no -wal knows the -wal was lost. A journal only read is never written.
        """
        if not self._marked:
            self._set_meta('state', RUNNING)
            busy = self._db.execute('PRAGMA wal_checkpoint(TRUNCATE)').fetchone()[0]
            self._marked = not busy   # a reader held it off: again at the next commit

    def _upgrade(self) -> None:
        """Upgrade a version-1 journal in place, in one transaction: checksums for old rows."""
        db = self._db
        db.execute('BEGIN IMMEDIATE')
        try:
            for statement in _UPGRADE_1.split(';'):
                if statement.strip():
                    db.execute(statement)
            rows = db.execute('SELECT sequence, stamp, kind, primitive, event_id, payload '
                              'FROM events').fetchall()
            db.executemany('UPDATE events SET stamp = ?, checksum = ? WHERE sequence = ?',
                           [(float(stamp), event_checksum(sequence, float(stamp), *rest),
                             sequence) for sequence, stamp, *rest in rows])
            db.execute('INSERT INTO meta (key, value) VALUES (?, ?)', ('state', CLOSED))
            db.execute(f'PRAGMA user_version={SCHEMA_VERSION}')
            db.execute('COMMIT')
        except BaseException:
            db.execute('ROLLBACK')
            raise
        self._log('warning', f'journal {self.path}: upgraded from schema version 1 to '
                  f'{SCHEMA_VERSION} in place (checksums computed for its {len(rows)} events); '
                  'releases before it cannot read it any more')

    def _meta(self, key: str, default: str = '') -> str:
        row = self._db.execute('SELECT value FROM meta WHERE key = ?', (key,)).fetchone()
        return default if row is None else row[0]

    def _set_meta(self, key: str, value: str) -> None:
        self._db.execute('INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)', (key, value))

    def _release(self) -> None:
        """Close the connection and the locked descriptor (the lock goes with it)."""
        if self._db is not None:
            self._db.close()
            self._db = None
        for sidecar in getattr(self, '_left', ()):   # what a reader's connection left behind
            sidecar.unlink(missing_ok=True)
        self._left = []
        if self._descriptor >= 0:
            os.close(self._descriptor)
            self._descriptor = -1

    # -- configuration ---------------------------------------------------------------------

    def bind(self, descriptions: Mapping[str, Any]) -> list[str]:
        """
        Check the configured primitives against the ones the journal was written under.

        A journaled primitive that is no longer configured, or configured differently, is
        refused with every difference named; new primitives are recorded. Return those.
        """
        rows = self.configuration()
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
                for p in added], 'the configuration')
        self.fingerprint = fingerprint(dict(descriptions))
        return added

    def configuration(self) -> dict[str, tuple[str, Any]]:
        """Return each journaled primitive's (fingerprint, description), each one verified."""
        try:
            rows = {}
            for primitive, print_, text in self._db.execute(
                    'SELECT primitive, fingerprint, description FROM configuration'):
                description = json.loads(text)
                if fingerprint(description) != print_:
                    raise refuse(self.path, f'is damaged: the configuration of {primitive!r} '
                                 'does not match its fingerprint. '
                                 + _damaged_way_out(self.path), 'journal_corrupt')
                rows[primitive] = (print_, description)
            return rows
        except _DAMAGE as error:
            raise refuse(self.path, f'is damaged: unreadable configuration ({error}). '
                         + _damaged_way_out(self.path), 'journal_corrupt') from None

    # -- reading ---------------------------------------------------------------------------

    def entries(self, after: int = 0) -> Iterator[JournalEntry]:
        """
        Yield every journaled event with a sequence above ``after``, in order, verified.

        A row that does not match its checksum, a missing row, or anything SQLite cannot read
        is refused (``journal_corrupt``, naming the event), never yielded.
        """
        compacted = self._compacted_through()
        if after < compacted:
            raise refuse(self.path, f'holds no events up to #{compacted} any more (they '
                         'were compacted into a snapshot): replay from its snapshot',
                         'journal_compacted')
        expected = after + 1
        try:
            last = self._sequence_counter()
            cursor = self._db.execute(f'SELECT {_COLUMNS} FROM events WHERE sequence > ? '
                                      'ORDER BY sequence', (after,))
            for row in cursor:
                entry = _verified(self.path, row)
                if entry.sequence != expected:
                    raise self._missing(expected, entry.sequence - 1)
                expected += 1
                yield entry
        except JournalError:
            raise
        except _DAMAGE as error:
            raise refuse(self.path, f'is damaged after event #{expected - 1} ({error}). '
                         + _damaged_way_out(self.path), 'journal_corrupt') from None
        if expected - 1 < last:
            raise self._missing(expected, last)

    def _counters(self) -> tuple[int, int, Optional[float]]:
        """
        Return (events, last sequence, last commit time) from the newest row, not a scan.

        Sequences run without a gap after the compacted ones (replay refuses a gap), so the
        count follows from the last sequence: opening stays as fast at 10^6 events as at 10.
        """
        row = self._db.execute('SELECT sequence, stamp FROM events '
                               'ORDER BY sequence DESC LIMIT 1').fetchone()
        if row is None:
            return 0, 0, None
        return row[0] - self._compacted_through(), row[0], row[1]

    def _missing(self, first: int, last: int) -> JournalError:
        which = f'#{first}' if first == last else f'#{first} to #{last}'
        return refuse(self.path, f'is damaged: event {which} is missing. '
                      + _damaged_way_out(self.path), 'journal_corrupt')

    def _sequence_counter(self) -> int:
        """Return the last sequence ever given (SQLite's AUTOINCREMENT counter), 0 before any."""
        row = self._db.execute("SELECT seq FROM sqlite_sequence WHERE name = 'events'").fetchone()
        value = 0 if row is None else row[0]
        if not isinstance(value, int):
            raise TypeError(f'sequence counter {value!r}')
        return value

    def _compacted_through(self) -> int:
        """Return the last sequence folded into a snapshot and deleted (0: none)."""
        try:
            return int(self._meta('compacted_through', '0'))
        except _DAMAGE as error:
            raise refuse(self.path, f'is damaged: unreadable meta table ({error}). '
                         + _damaged_way_out(self.path), 'journal_corrupt') from None

    def digest(self, kind: str, event_id: str) -> Optional[bytes]:
        """
        Return the content digest of the journaled event with this id (None: not journaled).

        That is Event.digest, read through the unique index and verified, so a session can
        recognise a re-sent event without holding every id in memory.
        """
        if not event_id:
            return None
        try:
            row = self._db.execute(_BY_ID, (kind, event_id)).fetchone()
            if row is None:
                return None
            entry = _verified(self.path, row)
        except JournalError:
            raise
        except _DAMAGE as error:
            raise refuse(self.path, f'is damaged: the event with id {event_id!r} is '
                         f'unreadable ({error}). ' + _damaged_way_out(self.path),
                         'journal_corrupt') from None
        if (entry.event.kind, entry.event.event_id) != (kind, event_id):
            raise refuse(self.path, f'is damaged: its index of ids points {event_id!r} at '
                         f'event #{entry.sequence}. ' + _damaged_way_out(self.path),
                         'journal_corrupt')
        return entry.event.digest()

    def latest_snapshot(self) -> Optional[tuple[int, dict]]:
        """Return the newest snapshot as (sequence, state), verified; None if there is none."""
        try:
            row = self._db.execute('SELECT sequence, stamp, state, checksum FROM snapshots '
                                   'ORDER BY sequence DESC LIMIT 1').fetchone()
            if row is None:
                return None
            sequence, stamp, text, checksum = row
            if not (isinstance(sequence, int) and isinstance(stamp, float)
                    and isinstance(text, str) and isinstance(checksum, bytes)
                    and checksum == snapshot_checksum(sequence, stamp, text)):
                raise refuse(self.path, f'is damaged: the snapshot at event #{sequence} does '
                             'not match its checksum. ' + _damaged_way_out(self.path),
                             'journal_corrupt')
            state = json.loads(text)
            if not isinstance(state, dict):
                raise TypeError('the snapshot is not an object')
            return sequence, state
        except JournalError:
            raise
        except _DAMAGE as error:
            raise refuse(self.path, f'is damaged: unreadable snapshot ({error}). '
                         + _damaged_way_out(self.path), 'journal_corrupt') from None

    # -- writing ---------------------------------------------------------------------------

    def _transaction(self, statements: Sequence[tuple[str, tuple]], what: str) -> None:
        """
        Run statements in ONE transaction on the journal at the path (one fsync).

        The path is checked before the commit (restore it, or refuse the commit if it cannot
        be) and after it (a removal during the commit: the copy then holds this commit too).
        """
        restored = self._ensure_present()
        db = self._db
        try:
            self._mark_running()
            if len(statements) == 1:   # autocommit: its own transaction, one statement less
                db.execute(*statements[0])
            else:
                db.execute('BEGIN IMMEDIATE')
                for sql, arguments in statements:
                    db.execute(sql, arguments)
                db.execute('COMMIT')
        except sqlite3.Error as error:
            if db.in_transaction:
                db.execute('ROLLBACK')
            if _id_taken(error):   # not a failure: the caller asked for it by not looking up
                raise IdJournaled(f'journal {self.path}: {what}: an id is journaled already',
                                  'id_journaled') from None
            raise self._write_error(error, what) from None
        # Moved during the commit: the copy restored now holds it too. If it cannot be
        # restored, this event is still committed in the open file, which the copy will
        # hold once it can be made: it is applied; the next commit is refused.
        try:
            restored = self._ensure_present() or restored
        except JournalError:
            restored = True
        if not restored and not self._restored_recently():
            self.status = OK   # a commit succeeded again: /diagnostics is back to OK

    def _write_error(self, error: sqlite3.Error, what: str) -> JournalError:
        self.errors += 1
        self.last_error = f'{type(error).__name__}: {error}'
        self.status = FAILING
        return refuse(self.path, f': could not record {what} ({error}); nothing was applied',
                      'journal_write_failed')

    def _rows(self, events: Sequence[Event], stamp: float) -> list[tuple[str, tuple]]:
        rows = []
        for sequence, event in enumerate(events, self._last_sequence + 1):
            payload = event.payload_json
            rows.append((_INSERT, (sequence, stamp, event.kind, event.primitive,
                                   event.event_id, payload,
                                   event_checksum(sequence, stamp, event.kind, event.primitive,
                                                  event.event_id, payload))))
        return rows

    def append(self, event: Event) -> int:
        """Record one event durably (committed on return); return its sequence."""
        return self.append_many([event])[0]

    def append_many(self, events: Sequence[Event]) -> list[int]:
        """
        Record several events in ONE transaction (one fsync); return their sequences.

        Group commit: all are durable on return, or none is (the transaction is rolled back).
        An event whose (kind, id) is journaled already writes nothing and raises IdJournaled.
        """
        if not events:
            return []
        stamp = float(self._clock())
        what = (f'{events[0].kind} {events[0].event_id!r}' if len(events) == 1
                else f'{len(events)} events')
        self._transaction(self._rows(events, stamp), what)
        first = self._last_sequence + 1
        self.last_commit = stamp
        self._events += len(events)
        self._last_sequence += len(events)
        return list(range(first, first + len(events)))

    def write_snapshot(self, sequence: int, state: Mapping[str, Any]) -> None:
        """
        Record the state after event ``sequence`` (canonical JSON, checksummed), one commit.

        Only the newest snapshot is kept: start-up reads no other, and the events stay.
        """
        if not 0 <= sequence <= self._last_sequence:
            raise ValueError(f'snapshot at event #{sequence}: the journal ends at '
                             f'#{self._last_sequence}')
        stamp = float(self._clock())
        text = canonical_json(dict(state))
        # Start-up reads only the newest snapshot: older ones go in the same commit.
        self._transaction([('INSERT OR REPLACE INTO snapshots (sequence, stamp, state, '
                            'checksum) VALUES (?, ?, ?, ?)',
                            (sequence, stamp, text, snapshot_checksum(sequence, stamp, text))),
                           ('DELETE FROM snapshots WHERE sequence < ?', (sequence,))],
                          f'the snapshot at event #{sequence}')

    # -- the path stays the journal --------------------------------------------------------

    def _moved(self) -> str:
        """Say how the path no longer names the file the node opened ('' if it still does)."""
        try:
            status = os.lstat(self._where)
        except FileNotFoundError:
            return 'it was removed or renamed'
        except OSError as error:
            return f'it cannot be examined ({error.strerror})'
        if (status.st_dev, status.st_ino) != self._identity:
            return 'another file took its place'
        if self._wal_identity is not None:
            try:
                wal = os.lstat(self._wal)
            except OSError:
                return 'its -wal file was removed'
            if (wal.st_dev, wal.st_ino) != self._wal_identity:
                return 'its -wal file was replaced'
        return ''

    def _ensure_present(self) -> bool:
        """
        Restore the journal at its path if the path lost it; True if it restored one now.

        Refuse (``journal_lost``) while it cannot be restored: an event journaled in a file
        nobody can find again would be lost at the next start.
        """
        if self._db is None:
            raise refuse(self.path, 'is closed', 'journal_lost')
        how = self._moved()
        if not how:
            return False
        problem = self._restore()
        if problem:
            self.errors += 1
            self.last_error = (f'journal lost: {how} while the node ran, and it cannot be '
                               f'restored there ({problem})')
            if self.status != LOST:
                self._log('error', f'journal {self.path}: {self.last_error}; new events are '
                          'refused until it can be restored')
            self.status = LOST
            raise refuse(self.path, f'is lost: {how} while the node ran and it cannot be '
                         f'restored there ({problem}); new events are refused until it can '
                         'be (make the folder writable, move what took its place away)',
                         'journal_lost')
        self.errors += 1
        self.last_error = (f'journal restored: {how} while the node ran; restored at the path '
                           f'from the open journal with all {self._events} events')
        self._log('error', f'journal {self.path}: {self.last_error}')
        self.status = RESTORED
        self._restored_at = time.monotonic()
        return True

    def _restored_recently(self) -> bool:
        return (self.status == RESTORED
                and time.monotonic() - self._restored_at < RESTORED_ERROR_SECONDS)

    def _restore(self) -> str:
        """
        Write a complete copy of the open journal at the path and switch to it.

        The copy is linked into place before the old connection closes: closing it deletes
        the -wal and -shm names beside the path, which belong to the old file until the new
        one is opened. Return the problem, '' once restored.
        """
        # Only the -wal lost: the copy replaces the main file, which is still ours.
        replace = os.path.lexists(self.path) and not self._moved().startswith('another')
        if os.path.lexists(self.path) and not replace:
            return f'{self.path} now holds another file: move it away'

        def copy(target: sqlite3.Connection) -> None:
            self._db.backup(target)
            target.execute('UPDATE meta SET value = ? WHERE key = ?', (CLOSED, 'state'))

        try:
            install(self.path, copy, replace)
        except (JournalError, OSError, sqlite3.Error) as error:
            return str(error)
        # The copy holds what the counters count (a commit in flight is counted after it).
        counters = self._events, self._last_sequence, self.last_commit
        self._release()
        try:
            self._open_path()
        except JournalError as error:
            return str(error)
        self._events, self._last_sequence, self.last_commit = counters
        return ''

    # -- health and closing ----------------------------------------------------------------

    def watch(self) -> None:
        """Check, between commits, that the path is still the journal (restore it if not)."""
        if self._db is not None and not self._reading:
            try:
                self._ensure_present()
            except JournalError:
                pass   # logged once, on /diagnostics; new events are refused meanwhile

    def health(self) -> JournalHealth:
        """Return path, event count, last commit, errors and status, for /diagnostics."""
        if self.status == RESTORED and not self._restored_recently():
            self.status = OK
        return JournalHealth(str(self.path), self._events, self._last_sequence,
                             self.last_commit, self.errors, self.last_error,
                             synchronous=SYNC_MODES[self.sync], fingerprint=self.fingerprint,
                             status=self.status, sync=self.sync)

    def close(self) -> None:
        """Mark the journal closed, checkpoint it into one self-contained file, unlock it."""
        if self._db is None or self._reading:
            self._release()
            return
        try:
            self._ensure_present()   # removed since the last commit: restore it first
            if self._marked:
                self._set_meta('state', CLOSED)
                self._db.execute('PRAGMA wal_checkpoint(TRUNCATE)')
        except (JournalError, sqlite3.Error):
            pass   # still closed; the next open recovers from the -wal (or says it is lost)
        finally:
            self._release()

    def __enter__(self) -> 'Journal':
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()
