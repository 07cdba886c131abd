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

"""Teacher feedback on the journaled event path: durable, replayed exactly, idempotent."""

from pathlib import Path

from acting_peer import ActingPeer
from lfd_ambiguity.core import (Event, FEEDBACK, Journal, LfdError, primitives_config,
                                TeachingSession)
import pytest
import rclpy
from ros_peer import NodeProcess, write_params


def _session(config: dict, journal=None) -> TeachingSession:
    return TeachingSession(primitives_config(config), journal)


def test_feedback_is_journaled_and_replayed_exactly(tmp_path, grip_config):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        session = _session(grip_config, journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'd1')
        session.feedback('grip', {'type': 'cube', 'colour': 'green'}, False, 'v1')
        session.feedback('grip', {'type': 'ball', 'colour': 'red'}, True, 'v2')
        before = session.report('grip')
        assert journal.health().events == 3
    # Brute force: ({ball}, {cube, ball}) x colour subsets holding red and green, and the
    # wrong (cube, green) removes every hypothesis with cube: 1 x 2 = 2 left.
    assert before.ambiguity.value == 2
    with Journal(path) as journal:
        again = _session(grip_config, journal)
        assert again.replayed == 3 and again.report('grip') == before


def test_a_resent_verdict_counts_once_and_a_changed_one_is_refused(grip_config):
    session = _session(grip_config)
    session.demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'd1')
    first = session.feedback('grip', {'type': 'cube', 'colour': 'red'}, False, 'v1')
    again = session.apply(Event(FEEDBACK, 'grip', 'v1', {
        'parameters': [('colour', 'red'), ('type', 'cube')], 'correct': False}))
    assert again.duplicate and again.report == first
    with pytest.raises(LfdError) as refused:
        session.feedback('grip', {'type': 'cube', 'colour': 'blue'}, False, 'v1')
    assert refused.value.reason == 'id_conflict'
    assert session.tally['feedback.accepted'] == 1 and session.tally['feedback.duplicate'] == 1


@pytest.mark.parametrize('payload, reason', [
    ({'parameters': {'type': 'ball', 'colour': 'green'}, 'correct': False},
     'contradicts_demonstration'),
    ({'parameters': {'type': 'ball', 'colour': 'green'}}, 'bad_payload'),
    ({'parameters': {'type': 'ball', 'colour': 'purple'}, 'correct': True}, 'unknown_value'),
])
def test_a_refused_verdict_is_not_journaled(tmp_path, grip_config, payload, reason):
    with Journal(tmp_path / 'journal.sqlite3') as journal:
        session = _session(grip_config, journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'd1')
        before = session.report('grip')
        with pytest.raises(LfdError) as refused:
            session.apply(Event(FEEDBACK, 'grip', 'v1', payload))
        assert refused.value.reason == reason
        assert journal.health().events == 1 and session.report('grip') == before


def test_feedback_over_dds_survives_a_crash(tmp_path: Path, grip_config):
    rclpy.init()
    params = write_params(tmp_path / 'params.yaml', grip_config)
    journal = tmp_path / 'shared.journal.sqlite3'
    peer = ActingPeer()
    try:
        node = NodeProcess(params, tmp_path / 'node1.log', journal=journal)
        peer.wait_acting_ready()
        peer.demonstrate(type='ball', colour='green')
        peer.wait_demonstrations(1)
        peer.publish_feedback(False, type='cube', colour='green')
        assert peer.spin_until(lambda: peer.latest['grip'].negative_feedback == 1)
        seen = peer.latest['grip']
        node.kill()
        peer.latest.clear()
        node = NodeProcess(params, tmp_path / 'node2.log', journal=journal)
        assert peer.spin_until(lambda: 'grip' in peer.latest, 30), node.log()
        recovered = peer.latest['grip']
        assert (recovered.ambiguity, recovered.negative_feedback, recovered.demonstrations) == \
            (seen.ambiguity, 1, 1)
        assert 'replayed 2 events' in node.log()
        assert node.stop() == 0, node.log()
    finally:
        peer.destroy_node()
        rclpy.try_shutdown()
