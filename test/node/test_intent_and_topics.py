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

"""The intent topic and several recognised-behaviour topics, over DDS."""

import json
import time

from lfd_ambiguity.node.interfaces import demonstration_topic, DEMONSTRATIONS
from lfd_ambiguity_msgs.msg import Demonstration, Intent
import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from ros_peer import NodeProcess, values, write_params

GRIP_VALUES = {'type': ['cube', 'ball'], 'colour': ['red', 'blue', 'green']}


def test_the_intent_after_the_papers_demonstrations_is_the_most_probable_hypothesis(
        node, client):
    client.wait_for_node(timeout=20.0)
    for count, colour in enumerate(('green', 'red', 'blue'), start=1):   # 21 -> 8 -> 4 -> 2
        client.demonstrate('grip', {'type': 'ball', 'colour': colour}, f'paper-{count}')
        state = client.wait_for_ambiguity('grip', demonstrations=count, timeout=15.0)
    assert state.ambiguity == '2'
    intent = client.wait_for_intent(
        'grip', lambda msg: msg.confidence == pytest.approx(state.most_probable_probability))
    assert intent.action == 'grip'
    assert (intent.source, intent.modality, intent.priority) == (
        Intent.UNKNOWN_AGENT, Intent.MODALITY_MOTION, 128)
    data = json.loads(intent.data)
    assert data['hypothesis'] == state.most_probable and data['note'] == ''
    assert data['acceptable']['type'] == ['ball']
    assert data['acceptable']['colour'] == ['red', 'blue', 'green']
    assert data['chosen']['type'] == 'ball'
    assert data['chosen']['colour'] == 'red'   # every colour certain: the first of the value set


def test_the_intent_is_latched_before_any_demonstration(node, client):
    intent = client.wait_for_intent('grip', timeout=20.0)
    state = client.wait_for_ambiguity('grip')
    data = json.loads(intent.data)
    assert intent.confidence == pytest.approx(state.most_probable_probability)
    assert set(data['chosen']) == set(GRIP_VALUES) == set(data['acceptable'])
    for name, accepted in data['acceptable'].items():
        assert data['chosen'][name] in accepted and set(accepted) <= set(GRIP_VALUES[name])


def test_two_recognisers_bursting_at_once_lose_nothing(ros, tmp_path, grip_config, peer):
    grip_config['demonstration_topics'] = ['vision/demonstrations', 'speech/demonstrations']
    process = NodeProcess(write_params(tmp_path / 'params.yaml', grip_config),
                          tmp_path / 'node.log')
    vision, speech = (peer.create_publisher(t.type_, t.name, t.qos) for t in map(
        demonstration_topic, grip_config['demonstration_topics']))
    default = peer.client.publisher(DEMONSTRATIONS)
    try:
        assert peer.spin_until(lambda: 'grip' in peer.latest and vision.get_subscription_count()
                               and speech.get_subscription_count(), 20.0), process.log()
        assert default.get_subscription_count() == 0   # the topics replace demonstrations
        burst = 300
        for k in range(burst):   # interleaved: both recognisers publish at once
            for publisher, source in ((vision, 'v'), (speech, 's')):
                publisher.publish(demonstration(f'{source}-{k}', ('ball', 'cube')[k % 2]))
        state = peer.wait_demonstrations(2 * burst, timeout=60.0)
        assert (state.demonstrations, state.ambiguity) == (2 * burst, '4')
        speech.publish(demonstration('v-0', 'ball'))   # a duplicate on another topic
        found = peer.wait_diagnostics(
            lambda d: peer.counter('demonstration.duplicate') == 1, timeout=30.0)
        learning = found['ambiguity_node: learning']
        assert learning['demonstration.accepted'] == str(2 * burst)
        assert learning['demonstration.received'] == str(2 * burst + 1)
        assert [learning[f'demonstrations.vision/demonstrations.{k}'] for k in (
            'received', 'accepted', 'duplicate', 'refused')] == [str(burst), str(burst), '0', '0']
        assert [learning[f'demonstrations.speech/demonstrations.{k}'] for k in (
            'received', 'accepted', 'duplicate', 'refused')] == [
            str(burst + 1), str(burst), '1', '0']
        time.sleep(0.5)
        assert peer.latest['grip'].demonstrations == 2 * burst   # the duplicate changed nothing
    finally:
        peer.destroy_publisher(vision)
        peer.destroy_publisher(speech)
        assert process.stop() == 0, process.log()


def demonstration(ident: str, type_: str) -> Demonstration:
    """Build one grip demonstration of a green object."""
    return Demonstration(primitive='grip', id=ident,
                         parameters=values(type=type_, colour='green'))


@pytest.mark.parametrize('name, value, fragment', [
    ('demonstration_topics', ['vision', 'vision'],
     "demonstration_topics names 'vision' twice: list each topic once"),
    ('demonstration_topics', ['bad topic'],
     "demonstration_topics: 'bad topic' is not a valid topic name"),
    ('intent_type', 'hri_actions_msgs',
     'intent_type hri_actions_msgs: that package is not installed'),
    ('intent_type', 'json', "intent_type: 'json' is not one of lfd_ambiguity_msgs, "
                            'hri_actions_msgs'),
])
def test_a_bad_topic_list_or_intent_type_exits_2_naming_it(
        ros, tmp_path, grip_config, name, value, fragment):
    grip_config[name] = value
    process = NodeProcess(write_params(tmp_path / 'bad.yaml', grip_config), tmp_path / 'n.log')
    assert process.process.wait(timeout=30) == 2 == process.stop(), process.log()
    lines = [line for line in process.log().splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith(
        f'ambiguity_node: configuration error: {fragment}'), lines


def test_a_recogniser_with_incompatible_qos_is_still_named_in_the_nodes_log(node, peer):
    # The node walks its QoS event handlers once a second, not on every wake-up (EventGate):
    # the warning must still come, for a best-effort recogniser the RELIABLE topic refuses.
    assert peer.wait_ready(), node.log()
    best_effort = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
    publisher = peer.create_publisher(Demonstration, DEMONSTRATIONS.name, best_effort)
    try:
        deadline = time.monotonic() + 20.0
        while 'offering incompatible QoS' not in node.log() and time.monotonic() < deadline:
            peer.spin_until(lambda: False, 0.2)
        log = node.log()
        assert f"{DEMONSTRATIONS.name}', offering incompatible QoS" in log, log
        assert 'RELIABILITY' in log, log
    finally:
        peer.destroy_publisher(publisher)


def test_the_qos_event_gate_is_open_only_for_its_window_after_each_tick():
    from lfd_ambiguity.node.ambiguity_node import EventGate
    now = [100.0]
    gate = EventGate(window=0.05, clock=lambda: now[0])

    class Entity:
        """Stands for an executable entity of the group (the group holds a weak reference)."""

    entity = Entity()
    gate.add_entity(entity)
    assert not gate.can_execute(entity)   # closed until its timer first opens it
    gate.unlock()
    now[0] += 0.04
    assert gate.can_execute(entity)
    now[0] += 0.02
    assert not gate.can_execute(entity)
    assert gate.take([entity, 'not a handler']) == 0   # only rclpy's QoS event handlers move
