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

"""The journal in the core: durable, private, replayed exactly, refused when it does not fit."""

from contextlib import closing
import hashlib
import json
import logging
import os
from pathlib import Path
import shutil
import sqlite3
import stat
import subprocess
import sys

from hypothesis import given, HealthCheck, settings, strategies as st
from lfd_ambiguity.core import (default_journal_path, DEMONSTRATION, Event, FEEDBACK, Journal,
                                JournalError, LfdError, primitives_config, RESET,
                                TeachingSession)
from lfd_ambiguity.core.persistence.journal import event_checksum, PAGE_SIZE
import pytest

CONFIG = {
    'primitives': ['grip', 'place', 'point'],
    'grip': {'space': 'power_set', 'parameters': ['type', 'colour'],
             'type': {'values': ['cube', 'ball']},
             'colour': {'values': ['red', 'green', 'blue'], 'cart_set': 'value_or_wildcard'}},
    'place': {'space': 'unrestricted', 'parameters': ['where'],
              'where': {'values': ['table', 'shelf', 'box']}},
    'point': {'space': 'singletons', 'parameters': ['at'],
              'at': {'values': ['a', 'b', 'c'], 'cart_set': 'explicit',
                     'members': ['a', 'a,b', 'a,b,c']}},
}
VALUES = {'grip': {'type': ['cube', 'ball'], 'colour': ['red', 'green', 'blue']},
          'place': {'where': ['table', 'shelf', 'box']}, 'point': {'at': ['a', 'b', 'c']}}


def configs(mapping: dict = CONFIG):
    return primitives_config(mapping)


def states(session: TeachingSession) -> dict:
    return {name: session.report(name) for name in session.primitives}


def test_default_path_is_under_ros_home(monkeypatch):
    assert default_journal_path({'ROS_HOME': '/srv/ros'}) == \
        Path('/srv/ros/lfd_ambiguity/journal.sqlite3')
    monkeypatch.setenv('HOME', '/home/teacher')
    assert default_journal_path({}) == Path('/home/teacher/.ros/lfd_ambiguity/journal.sqlite3')


def test_journal_is_private_wal_and_fully_synchronous(tmp_path):
    path = tmp_path / 'new' / 'journal.sqlite3'
    old_umask = os.umask(0o022)
    try:
        with Journal(path) as journal:
            TeachingSession(configs(), journal).demonstrate(
                'grip', {'type': 'ball', 'colour': 'red'}, 'd1')
            assert journal._db.execute('PRAGMA journal_mode').fetchone()[0] == 'wal'
            assert journal._db.execute('PRAGMA synchronous').fetchone()[0] == 2   # FULL
            files = sorted(p.name for p in path.parent.iterdir())
            modes = {p.name: stat.S_IMODE(p.stat().st_mode) for p in path.parent.iterdir()}
    finally:
        os.umask(old_umask)
    assert 'journal.sqlite3-wal' in files and set(modes.values()) == {0o600}, modes
    assert stat.S_IMODE(path.parent.stat().st_mode) == 0o700


def test_a_new_journal_uses_small_pages_and_an_older_one_keeps_its_own(tmp_path):
    new = tmp_path / 'new.sqlite3'
    with Journal(new) as journal:
        assert journal._db.execute('PRAGMA page_size').fetchone()[0] == PAGE_SIZE
    # A journal written before (SQLite's default 4 KiB pages) opens, appends and replays.
    old = tmp_path / 'old.sqlite3'
    with Journal(old) as journal:
        TeachingSession(configs(), journal).demonstrate('grip', {'type': 'ball',
                                                                 'colour': 'red'}, 'd1')
    with closing(sqlite3.connect(old)) as db:
        db.execute('PRAGMA journal_mode=DELETE')
        db.execute('PRAGMA page_size=4096')
        db.execute('VACUUM')
        assert db.execute('PRAGMA page_size').fetchone()[0] == 4096
    with Journal(old) as journal:
        session = TeachingSession(configs(), journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'd2')
        assert session.replayed == 1 and journal.health().events == 2
        assert journal._db.execute('PRAGMA page_size').fetchone()[0] == 4096
    with Journal(old) as journal:
        assert TeachingSession(configs(), journal).report('grip').demonstrations == 2


def test_a_world_readable_journal_is_tightened(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    Journal(path).close()
    path.chmod(0o644)
    Journal(path).close()
    assert stat.S_IMODE(path.stat().st_mode) == 0o600


def test_replay_reaches_the_same_state_and_remembers_ids(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        session = TeachingSession(configs(), journal)
        session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')], 'd1')
        session.demonstrate('place', {'where': 'box'}, 'd2')
        session.reset('grip', 'r1')
        session.demonstrate('grip', {'type': 'cube', 'colour': 'red'}, 'd3')
        session.demonstrate('point', {'at': 'b'}, 'd4')
        before = states(session)
        assert journal.health().events == 5
    with Journal(path) as journal:
        again = TeachingSession(configs(), journal)
        assert states(again) == before and again.replayed == 5
        # A re-sent demonstration after the restart is still recognised.
        applied = again.apply(Event(DEMONSTRATION, 'grip', 'd1',
                                    {'parameters': {'colour': 'green', 'type': 'ball'}}))
        assert applied.duplicate and states(again) == before
        with pytest.raises(LfdError) as refused:
            again.demonstrate('grip', {'type': 'cube', 'colour': 'green'}, 'd1')
        assert refused.value.reason == 'id_conflict'
        assert journal.health().events == 5


def test_a_resent_demonstration_counts_once_in_any_parameter_order():
    session = TeachingSession(configs())
    first = session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')], 'x')
    for pairs in ([('colour', 'green'), ('type', 'ball')], {'type': 'ball', 'colour': 'green'}):
        assert session.apply(Event(DEMONSTRATION, 'grip', 'x', {'parameters': pairs})).duplicate
    assert session.report('grip') == first and first.demonstrations == 1
    assert session.tally['demonstration.duplicate'] == 2


def test_reset_is_journaled_and_replayed(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        session = TeachingSession(configs(), journal)
        initial = session.report('grip')
        session.demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'd1')
        applied = session.reset('grip', 'r1')
        assert applied.report == initial and applied.sequence == 2
        assert session.reset('grip', 'r1').duplicate
        with pytest.raises(LfdError) as refused:
            session.reset('place', 'r1')     # same id, other primitive
        assert refused.value.reason == 'id_conflict'
    with Journal(path) as journal:
        kinds = [e.event.kind for e in journal.entries()]
        assert kinds == [DEMONSTRATION, RESET]
        assert TeachingSession(configs(), journal).report('grip') == initial


@pytest.mark.parametrize('change, fragment', [
    (lambda c: c['grip']['colour'].update(values=['red', 'green']), 'grip.colour.values'),
    (lambda c: c['grip'].update(space='singletons'), 'grip.type.cart_set'),
    (lambda c: c['place'].update(space='power_set'), 'place.space'),
    (lambda c: c['point']['at'].update(members=['a', 'a,b']), 'point.at.members'),
    (lambda c: c['grip']['type'].update(values=['ball', 'cube']), 'grip.type.values'),
    (lambda c: c.update(primitives=['grip', 'place']), 'point: in the journal but no longer'),
])
def test_a_journal_of_another_configuration_is_refused_untouched(tmp_path, change, fragment):
    import copy
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        TeachingSession(configs(), journal).demonstrate('grip', {'type': 'ball',
                                                                 'colour': 'red'}, 'd1')
    content = path.read_bytes()
    changed = copy.deepcopy(CONFIG)
    change(changed)
    with Journal(path) as journal:
        with pytest.raises(JournalError) as refused:
            TeachingSession(configs(changed), journal)
    assert refused.value.reason == 'journal_config_mismatch'
    message = str(refused.value)
    assert fragment in message and f'mv {path} {path}.old' in message, message
    assert 'journal_path' in message
    assert path.read_bytes() == content            # never wiped, never mixed
    with Journal(path) as journal:                 # and still fine for its own configuration
        assert TeachingSession(configs(), journal).report('grip').demonstrations == 1


def test_a_newly_configured_primitive_joins_an_existing_journal(tmp_path):
    import copy
    path = tmp_path / 'journal.sqlite3'
    smaller = copy.deepcopy(CONFIG)
    smaller['primitives'] = ['grip']
    with Journal(path) as journal:
        TeachingSession(configs(smaller), journal).demonstrate(
            'grip', {'type': 'ball', 'colour': 'red'}, 'd1')
    with Journal(path) as journal:
        session = TeachingSession(configs(), journal)
        assert session.report('grip').demonstrations == 1
        session.demonstrate('place', {'where': 'box'}, 'd2')
    with Journal(path) as journal:
        with pytest.raises(JournalError):   # now 'place' belongs to the journal too
            TeachingSession(configs(smaller), journal)


def test_a_second_process_cannot_open_a_journal_in_use(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path):
        probe = ('import sys\nfrom lfd_ambiguity.core import Journal, JournalError\n'
                 'try:\n    Journal(sys.argv[1])\nexcept JournalError as e:\n'
                 '    print(e.reason, e)\n')
        env = {**os.environ, 'PYTHONPATH': str(Path(__file__).resolve().parents[2])}
        result = subprocess.run([sys.executable, '-c', probe, str(path)], capture_output=True,
                                text=True, timeout=60, env=env)
    assert result.stdout.startswith('journal_locked'), result.stdout + result.stderr
    assert 'in use by another process' in result.stdout
    Journal(path).close()        # free again once the holder closed it


@pytest.mark.parametrize('content, reason', [
    (b'this is not a database at all, just some bytes' * 100, 'journal_corrupt'),
    (None, 'journal_foreign'),
    ('version', 'journal_version'),
])
def test_unusable_files_are_refused_with_a_way_out(tmp_path, content, reason):
    path = tmp_path / 'journal.sqlite3'
    if content is None:
        with closing(sqlite3.connect(path)) as db, db:
            db.execute('CREATE TABLE photos (name TEXT)')
    elif content == 'version':
        Journal(path).close()
        with closing(sqlite3.connect(path)) as db, db:
            db.execute('PRAGMA user_version=99')
    else:
        path.write_bytes(content)
    before = path.read_bytes()
    with pytest.raises(JournalError) as refused:
        Journal(path)
    assert refused.value.reason == reason
    assert f'mv {path} {path}.old' in str(refused.value)
    assert path.read_bytes() == before


@pytest.mark.parametrize('statements, fragment', [
    (['INSERT INTO events (sequence, stamp, kind, primitive, event_id, payload, checksum) '
      "VALUES (2, 0.0, 'teleport', 'grip', 't1', '{}', ?)"], "event #2 (teleport 't1')"),
    (['DROP INDEX events_by_id',
      'INSERT INTO events (sequence, stamp, kind, primitive, event_id, payload, checksum) '
      'SELECT 2, stamp, kind, primitive, event_id, payload, ? FROM events'],
     "event #2 (demonstration 'd1') cannot be replayed: its id was journaled twice"),
], ids=['unknown event kind', 'id journaled twice'])
def test_an_event_replay_refuses_stops_it(tmp_path, statements, fragment):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        TeachingSession(configs(), journal).demonstrate('grip', {'type': 'ball',
                                                                 'colour': 'red'}, 'd1')
    with closing(sqlite3.connect(path)) as db, db:
        first = db.execute('SELECT stamp, kind, primitive, event_id, payload FROM events'
                           ).fetchone()
        # Rows with valid checksums: what the session itself refuses, not a damaged row.
        row = (0.0, 'teleport', 'grip', 't1', '{}') if 'teleport' in fragment else first
        for statement in statements:
            db.execute(statement, (event_checksum(2, *row),) if '?' in statement else ())
    with Journal(path) as journal:
        with pytest.raises(JournalError) as refused:
            TeachingSession(configs(), journal)
    assert refused.value.reason == 'journal_corrupt'
    assert fragment in str(refused.value)


def test_replay_yields_each_event_once_applied_and_counts_nothing_live(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        session = TeachingSession(configs(), journal)
        live = [session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1'),
                session.feedback('grip', {'type': 'cube', 'colour': 'blue'}, False, 'f1'),
                session.reset('grip', 'r1').report]
    reader = TeachingSession(configs())          # as lfd_plot reads a stopped node's journal
    with Journal(path) as journal:
        replayed = [(e.kind, e.event_id, reader.report(e.primitive))
                    for e in reader.replay(journal)]
    assert replayed == [(DEMONSTRATION, 'd1', live[0]), (FEEDBACK, 'f1', live[1]),
                        (RESET, 'r1', live[2])]
    assert reader.replayed == 3 and not reader.tally and not reader.refused


def test_a_failed_write_refuses_the_event_and_changes_nothing(tmp_path):
    with Journal(tmp_path / 'journal.sqlite3') as journal:
        session = TeachingSession(configs(), journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1')
        before = states(session)
        # A full disk, as SQLite sees it: no page may be added.
        pages = journal._db.execute('PRAGMA page_count').fetchone()[0]
        journal._db.execute(f'PRAGMA max_page_count={pages}')
        refused = 0
        for index in range(200):   # until the pages on hand are used up
            try:
                session.demonstrate('place', {'where': 'box'}, f'fill-{index}-' + 'x' * 200)
            except LfdError as error:
                assert error.reason == 'journal_write_failed', error
                refused += 1
                break
        assert refused == 1
        health = journal.health()
        assert health.errors == 1 and 'full' in health.last_error
        after = states(session)
        assert after['grip'] == before['grip']
        assert after['place'].demonstrations == index   # the refused one was not applied
        journal._db.execute(f'PRAGMA max_page_count={pages * 100}')
        session.demonstrate('place', {'where': 'box'}, f'fill-{index}-' + 'x' * 200)
        assert session.report('place').demonstrations == index + 1


# -- replay equals the live state, for any mix of good and bad events ----------------------

_names = st.sampled_from(['grip', 'place', 'point', 'wave', ''])
_ids = st.sampled_from([f'e{k}' for k in range(12)] + [''])


@st.composite
def _events(draw) -> Event:
    primitive = draw(_names)
    if draw(st.integers(0, 9)) == 0:
        return Event(RESET, primitive, draw(_ids))
    known = VALUES.get(primitive, {'type': ['ball']})
    parameters = {name: draw(st.sampled_from(values + ['purple'])) for name, values in
                  known.items() if draw(st.integers(0, 12)) > 0}
    return Event(DEMONSTRATION, primitive, draw(_ids), {'parameters': parameters})


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.lists(_events(), max_size=25))
def test_replay_of_any_event_stream_rebuilds_the_live_state(tmp_path_factory, events):
    path = tmp_path_factory.mktemp('replay') / 'journal.sqlite3'
    with Journal(path) as journal:
        live = TeachingSession(configs(), journal)
        memory = TeachingSession(configs())        # the same stream without a journal
        for event in events:
            outcomes = []
            for session in (live, memory):
                before = states(session)
                try:
                    outcomes.append(session.apply(event).duplicate)
                except LfdError as error:
                    outcomes.append(error.reason)
                    assert states(session) == before
            assert outcomes[0] == outcomes[1]
        assert journal.health().events == live.tally['demonstration.accepted'] + \
            live.tally['reset.accepted']
        expected = states(live)
        assert states(memory) == expected
    with Journal(path) as journal:
        assert states(TeachingSession(configs(), journal)) == expected


# -- the path: identified before it is touched ---------------------------------------------

def teach_one(path: Path, ident: str = 'd1', colour: str = 'red', **options) -> None:
    with Journal(path, **options) as journal:
        TeachingSession(configs(), journal).demonstrate('grip', {'type': 'ball',
                                                                 'colour': colour}, ident)


def refused_untouched(path: Path, reason: str, fragment: str) -> JournalError:
    """Open ``path``; it must be refused with ``reason`` and left exactly as it was."""
    before = os.lstat(path)
    with pytest.raises(JournalError) as refused:
        Journal(path)
    after = os.lstat(path)
    assert refused.value.reason == reason and fragment in str(refused.value), refused.value
    assert (after.st_mode, after.st_size, after.st_mtime_ns) == \
        (before.st_mode, before.st_size, before.st_mtime_ns)
    sidecars = ('-wal', '-shm', '-journal')
    assert not any(os.path.lexists(f'{path}{suffix}') for suffix in sidecars)
    return refused.value


def test_a_symlink_at_the_path_is_refused_and_its_target_untouched(tmp_path):
    target = tmp_path / 'notes.txt'
    target.write_text('my notes')
    target.chmod(0o644)
    link = tmp_path / 'journal.sqlite3'
    link.symlink_to(target)
    refused_untouched(link, 'journal_not_regular', 'is a symbolic link')
    assert stat.S_IMODE(target.stat().st_mode) == 0o644 and target.read_text() == 'my notes'


def test_a_fifo_a_directory_and_a_device_are_refused_untouched(tmp_path):
    fifo = tmp_path / 'fifo.sqlite3'
    os.mkfifo(fifo, 0o644)
    refused_untouched(fifo, 'journal_not_regular', 'a device, FIFO or socket')
    folder = tmp_path / 'folder.sqlite3'
    folder.mkdir(mode=0o755)
    refused_untouched(folder, 'journal_not_regular', 'is a directory')
    refused_untouched(Path('/dev/null'), 'journal_not_regular', 'a device, FIFO or socket')


@pytest.mark.skipif(os.geteuid() != 0, reason='giving a file to another user needs root')
def test_a_file_of_another_user_is_refused_untouched(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    teach_one(path)
    path.chmod(0o644)
    os.chown(path, 65534, 65534)
    refused_untouched(path, 'journal_not_regular', 'not to the user running the node')


def test_an_empty_file_is_refused_not_initialised(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    path.touch()
    error = refused_untouched(path, 'journal_foreign', 'empty (0-byte) file')
    assert f'mv {path} {path}.old' in str(error) and path.stat().st_size == 0


def test_an_empty_sqlite_file_is_refused_as_foreign(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    sqlite3.connect(path).execute('PRAGMA user_version=0').connection.close()
    with closing(sqlite3.connect(path)) as db, db:
        db.execute('VACUUM')
    assert path.read_bytes()[:16] == b'SQLite format 3\x00'
    refused_untouched(path, 'journal_foreign', 'not an lfd_ambiguity journal')


def test_a_loose_wal_left_by_a_crash_is_tightened_and_an_odd_one_refused(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    teach_one(path)
    wal = Path(f'{path}-wal')
    wal.touch(mode=0o644)
    wal.chmod(0o644)
    with Journal(path):
        assert stat.S_IMODE(wal.stat().st_mode) == 0o600
        assert stat.S_IMODE(Path(f'{path}-shm').stat().st_mode) == 0o600
    wal.unlink(missing_ok=True)
    wal.symlink_to(tmp_path / 'elsewhere')
    with pytest.raises(JournalError) as refused:
        Journal(path)
    assert refused.value.reason == 'journal_not_regular' and '-wal' in str(refused.value)
    assert not (tmp_path / 'elsewhere').exists()


def test_created_folders_are_private_down_to_the_first_existing_one(tmp_path):
    path = tmp_path / 'a' / 'b' / 'c' / 'journal.sqlite3'
    old_umask = os.umask(0o022)
    try:
        teach_one(path)
    finally:
        os.umask(old_umask)
    for folder in (tmp_path / 'a', tmp_path / 'a' / 'b', path.parent):
        assert stat.S_IMODE(folder.stat().st_mode) == 0o700, folder
    assert stat.S_IMODE(path.stat().st_mode) == 0o600
    assert sorted(p.name for p in path.parent.iterdir()) == ['journal.sqlite3']


def test_a_relative_journal_path_is_taken_under_ros_home(monkeypatch):
    from lfd_ambiguity.core.persistence.journal import resolve_journal_path
    assert resolve_journal_path('robot/journal.sqlite3', {'ROS_HOME': '/srv/ros'}) == \
        '/srv/ros/robot/journal.sqlite3'
    monkeypatch.setenv('HOME', '/home/teacher')
    assert resolve_journal_path('j.sqlite3', {}) == '/home/teacher/.ros/j.sqlite3'
    assert resolve_journal_path('~/j.sqlite3', {}) == '/home/teacher/j.sqlite3'
    assert resolve_journal_path('/abs/j.sqlite3', {'ROS_HOME': '/srv'}) == '/abs/j.sqlite3'
    assert resolve_journal_path('', {'ROS_HOME': '/srv'}) == ''


def _without_root_powers() -> list[str]:
    """Prefix a command so root, too, is held to file modes (setpriv drops DAC override)."""
    if os.geteuid() != 0:
        return []
    return ['setpriv', '--inh-caps=-all', '--bounding-set=-dac_override,-dac_read_search']


@pytest.mark.parametrize('existing', [False, True], ids=['new journal', 'existing journal'])
def test_a_read_only_folder_is_named_as_such_with_the_fix(tmp_path, existing):
    folder = tmp_path / 'readonly'
    folder.mkdir()
    path = folder / 'journal.sqlite3'
    if existing:
        teach_one(path)
    folder.chmod(0o500)
    probe = ('import sys\nfrom lfd_ambiguity.core import Journal, JournalError\n'
             'try:\n    Journal(sys.argv[1])\nexcept JournalError as e:\n'
             '    print(e.reason, e)\n')
    env = {**os.environ, 'PYTHONPATH': str(Path(__file__).resolve().parents[2])}
    try:
        result = subprocess.run([*_without_root_powers(), sys.executable, '-c', probe,
                                 str(path)], capture_output=True, text=True, timeout=60,
                                env=env)
    finally:
        folder.chmod(0o700)
    assert result.stdout.startswith('journal_readonly'), result.stdout + result.stderr
    assert f'{folder} is read-only' in result.stdout and f'chmod u+w {folder}' in result.stdout
    assert 'unreadable' not in result.stdout and 'move the file aside' not in result.stdout


# -- removal while running, clean stop, sync modes, a lost -wal ----------------------------

def test_a_journal_removed_while_running_is_restored_at_its_path(
        tmp_path, caplog, monkeypatch):
    from lfd_ambiguity.core.persistence import journal as module
    path = tmp_path / 'ros' / 'lfd' / 'journal.sqlite3'
    with Journal(path) as journal:
        session = TeachingSession(configs(), journal)
        for index in range(5):
            session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, f'a{index}')
        before = states(session)
        for remove in (lambda: path.unlink(), lambda: shutil.rmtree(tmp_path / 'ros'),
                       lambda: path.rename(tmp_path / 'renamed.sqlite3')):
            remove()
            with caplog.at_level(logging.ERROR, logger='lfd_ambiguity.journal'):
                session.demonstrate('place', {'where': 'box'}, f'p{journal.health().events}')
            health = journal.health()
            assert health.status == 'restored' and 'restored at the path' in health.last_error
            assert any('was removed' in r.message or 'removed or renamed' in r.message
                       for r in caplog.records if r.levelno == logging.ERROR), caplog.text
            caplog.clear()
            session.demonstrate('place', {'where': 'table'}, f'q{health.events}')
            # ERROR for a while, so a monitor sees it, then OK; the error count stays.
            assert journal.health().status == 'restored'
            monkeypatch.setattr(module, 'RESTORED_ERROR_SECONDS', 0.0)
            assert journal.health().status == 'ok' and journal.health().errors == health.errors
            monkeypatch.undo()
        assert journal.health().errors == 3
        live = states(session)
        assert live != before
    with Journal(path) as journal:
        again = TeachingSession(configs(), journal)
        assert again.replayed == 11 and states(again) == live
    assert stat.S_IMODE(path.stat().st_mode) == 0o600
    assert stat.S_IMODE(path.parent.stat().st_mode) == 0o700


def test_a_removal_during_a_commit_is_restored_with_that_commit_in_it(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        session = TeachingSession(configs(), journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1')
        removals = []

        def remove_at_commit(statement: str) -> None:
            if statement == 'COMMIT' and not removals:
                removals.append(statement)
                path.unlink()

        journal._db.set_trace_callback(remove_at_commit)
        applied = session.apply_many([Event(DEMONSTRATION, 'grip', f'b{index}', {
            'parameters': {'type': 'cube', 'colour': 'red'}}) for index in range(3)])
        assert removals and [a.sequence for a in applied] == [2, 3, 4]
        assert journal.health().status == 'restored' and journal.health().events == 4
        session.demonstrate('grip', {'type': 'cube', 'colour': 'blue'}, 'd5')
        assert journal.health().last_sequence == 5 and journal.health().events == 5
        live = states(session)
    with Journal(path) as journal:
        assert [e.sequence for e in journal.entries()] == [1, 2, 3, 4, 5]
        assert states(TeachingSession(configs(), journal)) == live


def test_a_wal_removed_while_running_is_restored_with_the_journal(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        session = TeachingSession(configs(), journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1')
        Path(f'{path}-wal').unlink()            # a clean-up of 'stale' files
        session.demonstrate('grip', {'type': 'cube', 'colour': 'red'}, 'd2')
        health = journal.health()
        assert health.status == 'restored' and '-wal file was removed' in health.last_error
        session.demonstrate('grip', {'type': 'cube', 'colour': 'blue'}, 'd3')
        crashed = tmp_path / 'crashed'         # what a crash now would leave behind
        crashed.mkdir()
        for suffix in ('', '-wal'):
            shutil.copyfile(f'{path}{suffix}', crashed / f'journal.sqlite3{suffix}')
    with Journal(crashed / 'journal.sqlite3') as journal:
        assert [e.event.event_id for e in journal.entries()] == ['d1', 'd2', 'd3']


def test_a_removal_while_idle_is_restored_at_the_next_check_or_at_close(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        TeachingSession(configs(), journal).demonstrate('grip', {'type': 'ball',
                                                                 'colour': 'red'}, 'd1')
        path.unlink()
        journal.watch()
        assert path.exists() and journal.health().status == 'restored'
        path.unlink()
    assert path.exists()
    with Journal(path) as journal:
        assert [e.event.event_id for e in journal.entries()] == ['d1']


def test_a_journal_that_cannot_be_restored_refuses_new_events_until_it_can(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        session = TeachingSession(configs(), journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1')
        path.unlink()
        path.write_text('somebody else put this here')
        before = states(session)
        for attempt in range(2):
            with pytest.raises(LfdError) as refused:
                session.demonstrate('grip', {'type': 'cube', 'colour': 'red'}, 'd2')
            assert refused.value.reason == 'journal_lost' and 'move it away' in \
                str(refused.value)
            assert states(session) == before and journal.health().status == 'lost'
        path.rename(tmp_path / 'theirs.txt')
        session.demonstrate('grip', {'type': 'cube', 'colour': 'red'}, 'd2')
        assert journal.health().status == 'restored'
    assert (tmp_path / 'theirs.txt').read_text() == 'somebody else put this here'
    with Journal(path) as journal:
        assert [e.event.event_id for e in journal.entries()] == ['d1', 'd2']


def test_a_clean_close_leaves_one_self_contained_file(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    teach_one(path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ['journal.sqlite3']
    copy = tmp_path / 'copy' / 'journal.sqlite3'
    copy.parent.mkdir()
    shutil.copyfile(path, copy)   # a plain copy of a stopped node's journal is a backup
    with Journal(copy) as journal:
        assert [e.event.event_id for e in journal.entries()] == ['d1']


@pytest.mark.parametrize('sync, level', [('full', 2), ('normal', 1)])
def test_journal_sync_sets_sqlite_synchronous_and_is_reported(tmp_path, sync, level):
    with Journal(tmp_path / 'journal.sqlite3', sync=sync) as journal:
        assert journal._db.execute('PRAGMA synchronous').fetchone()[0] == level
        assert journal._db.execute('PRAGMA journal_mode').fetchone()[0] == 'wal'
        health = journal.health()
        assert (health.sync, health.synchronous) == (sync, sync.upper())
    with pytest.raises(JournalError) as refused:
        Journal(tmp_path / 'other.sqlite3', sync='off')
    assert 'journal_sync' in str(refused.value)


def _killed_after(path: Path, idents: list[str]) -> None:
    """Journal demonstrations in another process, then end it without closing (a crash)."""
    code = ('import os, sys\nfrom lfd_ambiguity.core import Journal, primitives_config, '
            'TeachingSession\nimport yaml\n'
            'journal = Journal(sys.argv[1])\n'
            'session = TeachingSession(primitives_config(yaml.safe_load(sys.argv[2])), journal)\n'
            'for ident in sys.argv[3:]:\n'
            "    session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, ident)\n"
            'os._exit(9)\n')
    import yaml
    env = {**os.environ, 'PYTHONPATH': str(Path(__file__).resolve().parents[2])}
    subprocess.run([sys.executable, '-c', code, str(path), yaml.safe_dump(CONFIG), *idents],
                   check=False, timeout=60, env=env)


def test_a_wal_lost_after_a_crash_is_refused_and_salvage_goes_on(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    teach_one(path, 'd0')
    _killed_after(path, ['d1', 'd2', 'd3'])
    copy = tmp_path / 'naive-copy.sqlite3'
    shutil.copyfile(path, copy)      # `cp journal.sqlite3` of a running or crashed node
    with Journal(path) as journal:   # with its -wal: every acknowledged event is there
        assert [e.event.event_id for e in journal.entries()] == ['d0', 'd1', 'd2', 'd3']
    for damaged in (copy,):
        with pytest.raises(JournalError) as refused:
            Journal(damaged)
        assert refused.value.reason == 'journal_wal_lost'
        assert f'lfd_journal salvage {damaged}' in str(refused.value)
    assert Journal.salvage(copy) == 1
    with Journal(copy) as journal:
        assert [e.event.event_id for e in journal.entries()] == ['d0']


_JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers() | st.text(),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(), inner, max_size=3),
    max_leaves=8)


@given(st.text(), st.text(), st.text(), st.dictionaries(st.text(), _JSON_VALUES, max_size=4))
def test_an_events_content_and_digest_are_the_canonical_json_of_kind_primitive_payload(
        kind, primitive, event_id, payload):
    event = Event(kind, primitive, event_id, payload)
    plain = json.dumps([kind, primitive, payload], sort_keys=True, separators=(',', ':'))
    assert event.content() == plain
    assert event.payload_json == json.dumps(payload, sort_keys=True, separators=(',', ':'))
    assert event.digest() == hashlib.blake2b(plain.encode('utf-8'), digest_size=16).digest()


@given(st.text(), st.dictionaries(st.text(), _JSON_VALUES, max_size=4), st.text(), st.text())
def test_the_same_content_under_another_id_has_the_digest_a_fresh_event_has(
        primitive, payload, first_id, other_id):
    template = Event(DEMONSTRATION, primitive, first_id, payload)
    template.digest()
    other = template.with_id(other_id)
    fresh = Event(DEMONSTRATION, primitive, other_id, payload)
    assert other == fresh and other.event_id == other_id
    assert (other.content(), other.payload_json, other.digest()) == (
        fresh.content(), fresh.payload_json, fresh.digest())


def test_a_repeated_instance_under_a_new_id_is_journaled_exactly_as_a_fresh_one(tmp_path):
    session = TeachingSession(configs(), Journal(tmp_path / 'j.sqlite3'))
    for ident in ('a', 'b', 'c'):
        session.demonstrate('grip', [('type', 'ball'), ('colour', 'red')], ident)
    session.demonstrate('grip', [('colour', 'red'), ('type', 'ball')], 'b')   # a re-send
    with pytest.raises(LfdError) as refused:
        session.demonstrate('grip', [('type', 'cube'), ('colour', 'red')], 'c')
    assert refused.value.reason == 'id_conflict'
    journal = session.journal
    fresh = Event(DEMONSTRATION, 'grip', 'c', {'parameters': {'type': 'ball', 'colour': 'red'}})
    assert journal.digest(DEMONSTRATION, 'c') == fresh.digest()
    assert [(e.event.event_id, e.event.payload) for e in journal.entries()] == [
        (ident, {'parameters': {'type': 'ball', 'colour': 'red'}}) for ident in 'abc']
    assert session.outcomes(DEMONSTRATION) == {
        'received': 5, 'accepted': 3, 'duplicate': 1, 'refused': 1}
    session.close()
