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

"""The journal through the node: default path, restart, reset service, idempotent ids."""

from contextlib import contextmanager
import os
from pathlib import Path
import stat
import subprocess
from typing import Iterator

from lfd_ambiguity.tools.launching import ros_environment, start_ambiguity_node, stop

from ros_peer import NodeProcess, Peer, write_params


def test_default_journal_lives_under_ros_home_and_is_private(ros, peer, tmp_path, grip_config):
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    env['ROS_HOME'] = str(tmp_path / 'ros_home')
    params = write_params(tmp_path / 'params.yaml', grip_config)
    with open(tmp_path / 'node.log', 'wb') as log:
        process = start_ambiguity_node(str(params), env, ['-p', 'diagnostics_period:=0.3'],
                                       stdout=log, stderr=subprocess.STDOUT)
        try:
            peer.wait_ready()
            peer.demonstrate(type='ball', colour='green')
            peer.wait_demonstrations(1)
            # One journal per node: under its fully qualified name (here /ambiguity_node).
            expected = Path(env['ROS_HOME']) / 'lfd_ambiguity' / 'ambiguity_node' / \
                'journal.sqlite3'
            health = peer.wait_diagnostics(lambda d: d.get('ambiguity_node: journal', {})
                                           .get('events') == '1')['ambiguity_node: journal']
            assert health['path'] == str(expected) and health['_level'] == '0'
            assert health['synchronous'] == 'FULL' and health['last_commit']
            assert stat.S_IMODE(expected.stat().st_mode) == 0o600
            assert stat.S_IMODE(expected.parent.stat().st_mode) == 0o700
        finally:
            assert stop(process) == 0, (tmp_path / 'node.log').read_text()


def test_restart_recovers_state_ids_and_resets(ros, tmp_path, grip_config):
    params = write_params(tmp_path / 'params.yaml', grip_config)
    journal = tmp_path / 'journal.sqlite3'
    node = NodeProcess(params, tmp_path / 'first.log', journal=journal)
    peer = Peer()
    try:
        peer.wait_ready()
        for ident, colour in (('a', 'green'), ('b', 'red'), ('c', 'blue')):
            peer.demonstrate(ident=ident, type='ball', colour=colour)
        before = peer.wait_demonstrations(3)
        assert before.ambiguity == '2'
        cleared = peer.reset('grip', 'reset-1')
        assert cleared.success and not cleared.duplicate and cleared.demonstrations_cleared == 3
        assert peer.spin_until(lambda: peer.latest['grip'].demonstrations == 0)
        peer.demonstrate(ident='d', type='cube', colour='red')
        after = peer.wait_demonstrations(1)
        assert peer.latest['grip'].ambiguity == '8'
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()

    node = NodeProcess(params, tmp_path / 'second.log', journal=journal,
                       extra_ros_args=['-p', 'diagnostics_period:=0.3',
                                       '--log-level', 'ambiguity_node:=debug'])
    peer = Peer()
    try:
        recovered = peer.wait_ready()
        assert (recovered.demonstrations, recovered.ambiguity) == (1, '8')
        assert [(c.parameter, list(c.demonstrated_values)) for c in recovered.cart_sets] == \
            [(c.parameter, list(c.demonstrated_values)) for c in after.cart_sets]
        assert 'replayed 5 events' in node.log()
        again = peer.reset('grip', 'reset-1')           # a retried request: applied once
        assert again.success and again.duplicate and again.demonstrations_cleared == 0
        peer.demonstrate(ident='a', type='ball', colour='green')     # re-sent: not counted
        peer.demonstrate(ident='e', type='cube', colour='blue')
        state = peer.wait_demonstrations(2)
        assert state.demonstrations == 2 and state.ambiguity == '4'
        peer.wait_diagnostics(lambda d: d.get('ambiguity_node: learning', {})
                              .get('demonstration.received') == '2')
        assert peer.counter('demonstration.duplicate') == 1
        assert peer.counter('reset.duplicate') == 1
        assert peer.counter('replayed') == 5
        assert "duplicate demonstration 'a' ignored" in node.log()   # at DEBUG since issue 13
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()


def test_a_burst_is_counted_whole_refusals_apart_and_replayed(ros, tmp_path, grip_config):
    params = write_params(tmp_path / 'params.yaml', grip_config)
    journal = tmp_path / 'journal.sqlite3'
    node = NodeProcess(params, tmp_path / 'first.log', journal=journal,
                       extra_ros_args=['-p', 'diagnostics_period:=0.3'])
    peer = Peer()
    colours = ('red', 'blue', 'green')
    try:
        peer.wait_ready()
        for k in range(600):    # back to back: the node takes them in bursts
            if k % 50 == 7:
                peer.demonstrate(ident=f'burst-{k}', type='ball', colour='purple')   # refused
            elif k % 50 == 9:
                peer.demonstrate(ident='burst-0', type='cube', colour='red')   # re-sent
            else:
                peer.demonstrate(ident=f'burst-{k}', type=('cube', 'ball')[k % 2],
                                 colour=colours[k % 3])
        state = peer.wait_demonstrations(576, timeout=60.0)
        assert state.demonstrations == 576 and state.ambiguity == '1'
        peer.wait_diagnostics(lambda d: d.get('ambiguity_node: learning', {})
                              .get('demonstration.received') == '600', timeout=30.0)
        assert peer.counter('demonstration.refused') == 12
        assert peer.counter('demonstration.duplicate') == 12
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()
    node = NodeProcess(params, tmp_path / 'second.log', journal=journal)
    peer = Peer()
    try:
        recovered = peer.wait_ready()
        assert (recovered.demonstrations, recovered.ambiguity) == (576, '1')
        assert 'replayed 576 events' in node.log()
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()


def test_an_empty_journal_path_runs_without_durability_and_says_so(
        ros, peer, tmp_path, grip_config):
    node = NodeProcess(write_params(tmp_path / 'params.yaml', grip_config),
                       tmp_path / 'node.log', ['-p', 'journal_path:=""'])
    try:
        peer.wait_ready()
        assert peer.spin_until(lambda: 'journal disabled' in node.log()), node.log()
        assert not list(tmp_path.glob('*.sqlite3'))
    finally:
        assert node.stop() == 0, node.log()


# -- issue 11: the journal stays the journal while the node runs ---------------------------

def _journal_status(peer: Peer, condition) -> dict:
    return peer.wait_diagnostics(lambda d: condition(d.get('ambiguity_node: journal', {})),
                                 timeout=30.0)['ambiguity_node: journal']


@contextmanager
def running(params: Path, log: Path, journal: Path, *ros_args: str) -> Iterator[tuple]:
    """Run a node on ``journal`` with a peer; stop both, the node cleanly (exit 0)."""
    node = NodeProcess(params, log, journal=journal, extra_ros_args=list(ros_args))
    peer = Peer()
    try:
        peer.wait_ready()
        yield node, peer
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()


def test_a_journal_removed_while_running_is_restored_and_nothing_is_lost(
        ros, tmp_path, grip_config):
    params = write_params(tmp_path / 'params.yaml', grip_config)
    journal = tmp_path / 'ros_home' / 'lfd' / 'journal.sqlite3'
    with running(params, tmp_path / 'first.log', journal,
                 '-p', 'diagnostics_period:=0.3') as (node, peer):
        assert peer.spin_until(lambda: f'created a new journal at {journal}' in node.log())
        peer.demonstrate_cycle('a', 100)
        peer.wait_demonstrations(100, timeout=60.0)
        subprocess.run(['rm', '-rf', str(tmp_path / 'ros_home')], check=True)   # a clean-up
        peer.demonstrate_cycle('b', 100)
        peer.wait_demonstrations(200, timeout=60.0)
        health = _journal_status(peer, lambda j: j.get('events') == '200')
        assert health['_level'] == '2' and health['status'] == 'restored', health
        assert int(health['errors']) >= 1 and 'restored at the path' in health['last_error']
        assert 'removed or renamed while the node ran' in node.log()
        assert journal.exists() and stat.S_IMODE(journal.stat().st_mode) == 0o600
        peer.demonstrate(ident='c0', type='ball', colour='red')
        peer.wait_demonstrations(201)
        # ERROR for some seconds after the restore, then OK; the error count stays.
        health = _journal_status(peer, lambda j: j.get('status') == 'ok')
        assert health['_level'] == '0' and int(health['errors']) >= 1, health
        assert health['events'] == '201'
    with running(params, tmp_path / 'second.log', journal) as (node, peer):
        assert peer.latest['grip'].demonstrations == 201
        assert 'replayed 201 events' in node.log()
        assert 'created a new journal' not in node.log()
    assert sorted(p.name for p in journal.parent.iterdir()) == ['journal.sqlite3']


def test_diagnostics_return_to_ok_once_commits_succeed_again(ros, tmp_path, grip_config):
    import resource
    params = write_params(tmp_path / 'params.yaml', grip_config)
    with running(params, tmp_path / 'node.log', tmp_path / 'journal.sqlite3',
                 '-p', 'diagnostics_period:=0.3') as (node, peer):
        pid = node.process.pid
        soft, hard = resource.prlimit(pid, resource.RLIMIT_FSIZE)
        peer.demonstrate_cycle('a', 3)
        peer.wait_demonstrations(3)
        resource.prlimit(pid, resource.RLIMIT_FSIZE, (1, hard))   # no file may grow now
        peer.demonstrate_cycle('full', 3)
        health = _journal_status(peer, lambda j: j.get('status') == 'failing')
        assert health['_level'] == '2' and int(health['errors']) >= 1, health
        resource.prlimit(pid, resource.RLIMIT_FSIZE, (soft, hard))   # the disk recovered
        peer.demonstrate_cycle('b', 2)
        peer.wait_demonstrations(5, timeout=30.0)
        health = _journal_status(peer, lambda j: j.get('events') == '5')
        assert health['_level'] == '0' and health['status'] == 'ok', health
        assert int(health['errors']) >= 1 and health['last_error']   # the count stays
        assert 'earlier error(s)' in health['_message']


def test_a_relative_journal_path_is_taken_under_ros_home(ros, peer, tmp_path, grip_config):
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    env['ROS_HOME'] = str(tmp_path / 'ros_home')
    params = write_params(tmp_path / 'params.yaml', grip_config)
    with open(tmp_path / 'node.log', 'wb') as log:
        process = start_ambiguity_node(
            str(params), env, ['-p', 'journal_path:=robot/journal.sqlite3',
                               '-p', 'journal_sync:=normal', '-p', 'diagnostics_period:=0.3'],
            stdout=log, stderr=subprocess.STDOUT, cwd=str(tmp_path))
        try:
            peer.wait_ready()
            expected = tmp_path / 'ros_home' / 'robot' / 'journal.sqlite3'
            health = peer.wait_diagnostics(lambda d: 'ambiguity_node: journal' in d)[
                'ambiguity_node: journal']
            assert health['path'] == str(expected) and expected.exists()
            assert (health['journal_sync'], health['synchronous']) == ('normal', 'NORMAL')
            assert not (tmp_path / 'robot').exists()
        finally:
            assert stop(process) == 0, (tmp_path / 'node.log').read_text()


def test_every_damaged_or_odd_journal_stops_the_node_with_one_line(ros, tmp_path, grip_config):
    from bad_input_catalogue import JOURNALS
    params = write_params(tmp_path / 'params.yaml', grip_config)
    cases = []
    for index, (name, make, reason, fragment) in enumerate(JOURNALS):
        folder = tmp_path / f'case{index}'
        folder.mkdir()
        path = folder / 'journal.sqlite3'
        make(path)
        before = sorted((p.name, p.lstat().st_mode, p.lstat().st_size)
                        for p in folder.iterdir())
        cases.append((name, path, fragment, before,
                      NodeProcess(params, folder / 'node.log', journal=path)))
    for name, path, fragment, before, node in cases:
        code = node.process.wait(timeout=60)
        lines = [line for line in node.log().splitlines() if 'ambiguity_node:' in line]
        assert code == 2, (name, node.log())
        assert 'Traceback' not in node.log(), (name, node.log())
        assert len(lines) == 1 and 'journal error: journal ' in lines[0], (name, node.log())
        assert fragment in lines[0] and str(path) in lines[0], (name, lines)
        after = sorted((p.name, p.lstat().st_mode, p.lstat().st_size)
                       for p in path.parent.iterdir() if p.name != 'node.log')
        assert after == [b for b in before if b[0] != 'node.log'], name
