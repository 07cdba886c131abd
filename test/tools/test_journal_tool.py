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

"""`lfd_journal`: check, export, backup (also of a running node's journal over DDS), salvage."""

from contextlib import closing
import csv
import io
import json
import os
from pathlib import Path
import sqlite3
import stat
import subprocess
import sys

from lfd_ambiguity.core import Journal, primitives_config, TeachingSession
from lfd_ambiguity.tools import journal as tool
import pytest

from ros_peer import NodeProcess, Peer, write_params

REPO = Path(__file__).resolve().parents[2]
CONFIG = {
    'primitives': ['grip'],
    'grip': {'space': 'power_set', 'parameters': ['type', 'colour'],
             'type': {'values': ['cube', 'ball']},
             'colour': {'values': ['red', 'blue', 'green']}},
}


def journal_of(path: Path, count: int = 6) -> Path:
    with Journal(path) as journal:
        session = TeachingSession(primitives_config(CONFIG), journal)
        for index in range(count):
            session.demonstrate('grip', {'type': ('cube', 'ball')[index % 2],
                                         'colour': 'red'}, f'd{index}')
    return path


def run(*argv: str) -> tuple[int, str, str]:
    """Run lfd_journal as a user would (python -m), return (exit code, stdout, stderr)."""
    result = subprocess.run([sys.executable, '-m', 'lfd_ambiguity.tools.journal', *argv],
                            capture_output=True, text=True, timeout=120, cwd=REPO,
                            env={**os.environ, 'PYTHONPATH': str(REPO)})
    return result.returncode, result.stdout, result.stderr


def test_check_passes_a_sound_journal_and_leaves_nothing_behind(tmp_path):
    path = journal_of(tmp_path / 'journal.sqlite3')
    code, out, err = run('check', str(path))
    assert code == 0, err
    assert out.strip() == f'journal {path}: 6 events, last #6: every checksum matches'
    assert sorted(p.name for p in tmp_path.iterdir()) == ['journal.sqlite3']


def test_check_names_every_damaged_row_on_its_own_line(tmp_path):
    path = journal_of(tmp_path / 'journal.sqlite3')
    with closing(sqlite3.connect(path)) as db, db:
        db.execute("UPDATE events SET event_id = 'x' || event_id WHERE sequence IN (2, 5)")
        db.execute("UPDATE configuration SET fingerprint = 'f' || substr(fingerprint, 2)")
    code, out, err = run('check', str(path))
    lines = err.strip().splitlines()
    assert code == 2 and out == '' and 'Traceback' not in err
    assert len(lines) == 3, err
    assert any('event #2 does not match its checksum' in line for line in lines)
    assert any('event #5 does not match its checksum' in line for line in lines)
    assert any("configuration of 'grip'" in line for line in lines)
    assert all(line.startswith('lfd_journal: journal ') for line in lines)


def test_check_compares_the_configuration_with_a_params_file(tmp_path):
    path = journal_of(tmp_path / 'journal.sqlite3')
    same = write_params(tmp_path / 'same.yaml', CONFIG)
    assert run('check', str(path), '--params-file', str(same))[0] == 0
    changed = json.loads(json.dumps(CONFIG))
    changed['grip']['colour']['values'] = ['red', 'blue']
    other = write_params(tmp_path / 'other.yaml', changed)
    code, _, err = run('check', str(path), '--params-file', str(other))
    assert code == 2 and 'grip.colour.values: journal has ["red","blue","green"]' in err


@pytest.mark.parametrize('content, fragment', [
    (b'', 'empty (0-byte) file'), (b'not a journal' * 50, 'not an SQLite file'),
    (None, 'does not exist'),
])
def test_check_refuses_what_is_no_journal_with_one_line(tmp_path, content, fragment):
    path = tmp_path / 'journal.sqlite3'
    if content is not None:
        path.write_bytes(content)
    code, out, err = run('check', str(path))
    assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1, err


def test_export_prints_every_event_as_json_lines_or_csv(tmp_path):
    path = journal_of(tmp_path / 'journal.sqlite3', 3)
    code, out, _ = run('export', str(path))
    rows = [json.loads(line) for line in out.splitlines()]
    assert code == 0 and [r['event_id'] for r in rows] == ['d0', 'd1', 'd2']
    assert rows[1]['payload'] == {'parameters': {'type': 'ball', 'colour': 'red'}}
    assert [r['sequence'] for r in rows] == [1, 2, 3] and rows[0]['kind'] == 'demonstration'
    code, out, _ = run('export', str(path), '--format', 'csv')
    table = list(csv.DictReader(io.StringIO(out)))
    assert code == 0 and [r['event_id'] for r in table] == ['d0', 'd1', 'd2']
    assert json.loads(table[2]['payload']) == rows[2]['payload']
    assert list(table[0]) == list(tool.EXPORT_FIELDS)


def test_export_of_a_damaged_journal_stops_with_one_line(tmp_path):
    path = journal_of(tmp_path / 'journal.sqlite3', 3)
    with closing(sqlite3.connect(path)) as db, db:
        db.execute("UPDATE events SET payload = replace(payload, 'red', 'blue')")
    code, _, err = run('export', str(path))
    assert code == 2 and 'event #1 does not match its checksum' in err and 'Traceback' not in err


def test_backup_makes_a_private_verified_self_contained_copy(tmp_path):
    path = journal_of(tmp_path / 'journal.sqlite3')
    dest = tmp_path / 'backups' / 'monday.sqlite3'
    code, out, err = run('backup', str(path), str(dest))
    assert code == 0, err
    assert 'backed up 6 events' in out and stat.S_IMODE(dest.stat().st_mode) == 0o600
    assert sorted(p.name for p in dest.parent.iterdir()) == ['monday.sqlite3']
    with Journal(dest) as journal:
        assert [e.event.event_id for e in journal.entries()] == [f'd{i}' for i in range(6)]
    code, _, err = run('backup', str(path), str(dest))
    assert code == 2 and 'exists already' in err


def test_salvage_accepts_a_lost_wal_only(tmp_path):
    path = journal_of(tmp_path / 'journal.sqlite3')
    code, _, err = run('salvage', str(path))
    assert code == 2 and 'nothing to salvage' in err
    with closing(sqlite3.connect(path)) as db, db:   # what a crash leaves without its -wal
        db.execute("UPDATE meta SET value = 'running' WHERE key = 'state'")
    code, _, err = run('check', str(path))
    assert code == 2 and '-wal file is missing' in err
    code, out, err = run('salvage', str(path))
    assert code == 0 and 'its 6 events' in out, err
    assert run('check', str(path))[0] == 0


def test_the_subcommand_table_builds_the_command_line():
    names = [subcommand.name for subcommand in tool.SUBCOMMANDS]
    assert names[:4] == ['check', 'export', 'backup', 'salvage']
    code, out, _ = run('--help')
    assert code == 0 and all(name in out for name in names)
    setup = (REPO / 'setup.py').read_text()
    assert "'lfd_journal = lfd_ambiguity.tools.journal:main'" in setup


def test_backup_of_a_running_nodes_journal_over_dds(ros, tmp_path):
    params = write_params(tmp_path / 'params.yaml', CONFIG)
    journal = tmp_path / 'journal.sqlite3'
    node = NodeProcess(params, tmp_path / 'node.log', journal=journal)
    peer = Peer()
    try:
        peer.wait_ready()
        peer.demonstrate_cycle('a', 20)
        peer.wait_demonstrations(20)
        code, out, err = run('backup', str(journal), str(tmp_path / 'live.sqlite3'))
        assert code == 0 and 'backed up 20 events' in out, err + node.log()
        assert run('check', str(journal))[0] == 0   # readable while the node runs
        # The node goes on: still one node per journal, still committing.
        with pytest.raises(Exception) as second:
            Journal(journal)
        assert getattr(second.value, 'reason', '') == 'journal_locked'
        peer.demonstrate(ident='after', type='ball', colour='red')
        peer.wait_demonstrations(21)
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()
    with Journal(tmp_path / 'live.sqlite3') as copy:
        assert [e.event.event_id for e in copy.entries()] == [f'a{i}' for i in range(20)]
    with Journal(journal) as original:
        assert len(list(original.entries())) == 21
