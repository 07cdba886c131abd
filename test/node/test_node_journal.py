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

import os
from pathlib import Path
import stat
import subprocess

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
