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

"""The managed node over DDS: rclpy's standard lifecycle services, from this test process."""

import os
from pathlib import Path
import time

from lfd_ambiguity.core import Journal, JournalError
from lfd_ambiguity.node.interfaces import (DEMONSTRATIONS, EXPLAIN_HYPOTHESES,
                                           GET_AVAILABLE_TRANSITIONS)
from lfd_ambiguity.tools.launching import ros_environment, start_module
from lfd_ambiguity_msgs.srv import ExplainHypotheses
from lifecycle_msgs.srv import GetAvailableTransitions
import pytest
from ros_peer import LoggedProcess, write_params

INACTIVE = 'the node is inactive: activate it with ros2 lifecycle set /ambiguity_node activate'


class LifecycleProcess(LoggedProcess):
    """The managed node (ambiguity_lifecycle_node) in its own process on this run's domain."""

    def __init__(self, params_file: Path, log: Path, journal: Path,
                 executor: str = 'single_threaded') -> None:
        self.journal = journal
        self.process = start_module(
            'lfd_ambiguity.node.lifecycle_node',
            ['--params-file', str(params_file), '-p', f'journal_path:={journal}',
             '-p', f'executor:={executor}'],
            ros_environment(int(os.environ['ROS_DOMAIN_ID'])), **self._open_log(log))


@pytest.fixture(params=['single_threaded'])
def managed(request, ros, tmp_path: Path, grip_config: dict):
    """Start the managed node on the paper's grip example; it starts unconfigured."""
    process = LifecycleProcess(write_params(tmp_path / 'params.yaml', grip_config),
                               tmp_path / 'managed.log', tmp_path / 'managed.sqlite3',
                               request.param)
    yield process
    assert process.stop() == 0, process.log()


def transitions(client) -> list[str]:
    """Return the labels ros2 lifecycle list shows for the node's current state."""
    answer = client.call(GET_AVAILABLE_TRANSITIONS, GetAvailableTransitions.Request(), 15.0)
    return [t.transition.label for t in answer.available_transitions]


def explain_answer(client):
    """Call explain_hypotheses for grip; return the answer."""
    return client.call(EXPLAIN_HYPOTHESES, ExplainHypotheses.Request(primitive='grip', top_n=1))


def test_the_managed_node_walks_every_standard_transition_and_exits_0(managed, client):
    assert client.lifecycle_state(timeout=20.0) == 'unconfigured'
    assert set(transitions(client)) == {'configure', 'shutdown'}
    assert client.set_lifecycle('configure')
    assert client.lifecycle_state() == 'inactive'
    assert set(transitions(client)) == {'activate', 'cleanup', 'shutdown'}
    refused = explain_answer(client)
    assert not refused.success and refused.message == INACTIVE
    assert client.set_lifecycle('activate')
    assert client.lifecycle_state() == 'active'
    state = client.wait_for_ambiguity('grip', timeout=15.0)   # latched on activate
    assert (state.ambiguity, state.demonstrations) == ('21', 0)
    assert explain_answer(client).success
    assert client.set_lifecycle('deactivate')
    assert client.lifecycle_state() == 'inactive'
    assert explain_answer(client).message == INACTIVE
    with pytest.raises(JournalError, match='in use by another process'):
        Journal(managed.journal)   # configured: the node holds the journal's lock
    assert client.set_lifecycle('cleanup')
    assert client.lifecycle_state() == 'unconfigured'
    Journal(managed.journal).close()   # cleanup released the lock
    assert client.set_lifecycle('shutdown')
    assert managed.process.wait(timeout=20) == 0, managed.log()
    assert 'Traceback' not in managed.log()


@pytest.mark.parametrize('managed', ['single_threaded', 'events'], indirect=True)
def test_demonstrations_sent_while_inactive_are_all_applied_after_activate(managed, client):
    client.lifecycle_state(timeout=20.0)
    assert client.set_lifecycle('configure') and client.set_lifecycle('activate')
    assert client.wait_for_ambiguity('grip', timeout=15.0).demonstrations == 0
    assert client.set_lifecycle('deactivate')
    publisher = client.publisher(DEMONSTRATIONS)
    assert client.wait_until(lambda: publisher.get_subscription_count() > 0, 15.0)
    sent = 120
    for k in range(sent):
        client.demonstrate('grip', {'type': ('ball', 'cube')[k % 2], 'colour': 'green'},
                           f'inactive-{k}')
    time.sleep(1.0)   # while inactive the node takes nothing: its state stays where it was
    assert client.latest_ambiguity('grip').demonstrations == 0
    assert client.set_lifecycle('activate')
    state = client.wait_for_ambiguity('grip', demonstrations=sent, timeout=30.0)
    assert (state.demonstrations, state.ambiguity) == (sent, '4')


def test_a_configuration_error_fails_configure_and_the_node_stays_up_unconfigured(
        ros, tmp_path, grip_config, client):
    grip_config['intent_type'] = 'hri_actions_msgs'   # not installed on these machines
    process = LifecycleProcess(write_params(tmp_path / 'bad.yaml', grip_config),
                               tmp_path / 'bad.log', tmp_path / 'bad.sqlite3')
    try:
        assert client.lifecycle_state(timeout=20.0) == 'unconfigured'
        assert not client.set_lifecycle('configure')
        assert client.lifecycle_state() == 'unconfigured'
        assert process.process.poll() is None
        assert client.wait_until(
            lambda: 'configure failed: configuration error: intent_type hri_actions_msgs: '
                    'that package is not installed' in process.log(), 10.0), process.log()
        assert 'Traceback' not in process.log()
    finally:
        assert process.stop() == 0, process.log()


def test_a_journal_in_use_fails_configure_until_it_is_released(managed, client):
    held = Journal(managed.journal)
    try:
        assert client.lifecycle_state(timeout=20.0) == 'unconfigured'
        assert not client.set_lifecycle('configure')
        assert client.lifecycle_state() == 'unconfigured'
        assert 'configure failed: journal error: ' in managed.log(), managed.log()
    finally:
        held.close()
    assert client.set_lifecycle('configure') and client.set_lifecycle('activate')
    client.demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'after-release')
    assert client.wait_for_ambiguity('grip', demonstrations=1, timeout=15.0).ambiguity == '8'


def test_configure_after_cleanup_replays_the_journal_and_shutdown_when_active_exits_0(
        managed, client):
    client.lifecycle_state(timeout=20.0)
    assert client.set_lifecycle('configure') and client.set_lifecycle('activate')
    client.wait_for_node(timeout=20.0)
    client.demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'before-cleanup')
    assert client.wait_for_ambiguity('grip', demonstrations=1, timeout=15.0).ambiguity == '8'
    for transition in ('deactivate', 'cleanup', 'configure', 'activate'):
        assert client.set_lifecycle(transition), (transition, managed.log())
    assert client.lifecycle_state() == 'active'
    assert explain_answer(client).ambiguity == '8'   # replayed from the journal
    assert 'replayed 1 events' in managed.log()
    client.demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'before-cleanup')
    client.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'after-configure')
    assert client.wait_for_ambiguity('grip', demonstrations=2, timeout=15.0).ambiguity == '4'
    assert client.set_lifecycle('shutdown')
    assert managed.process.wait(timeout=20) == 0, managed.log()
