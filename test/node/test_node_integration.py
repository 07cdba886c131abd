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

"""The node over real DDS: latched ambiguity, choose_parameters, refusals of bad input."""


import pytest

from ros_peer import NodeProcess, Peer, write_params


def test_latched_state_reaches_a_late_subscriber(node, peer):
    initial = peer.wait_ready()
    assert (initial.ambiguity, initial.demonstrations) == ('21', 0)
    assert initial.space_kind == 'cartesian'
    peer.demonstrate(type='ball', colour='green')
    assert peer.wait_demonstrations(1).ambiguity == '8'
    late = Peer()
    try:
        assert late.spin_until(lambda: 'grip' in late.latest)
        state = late.latest['grip']
        assert (state.ambiguity, state.demonstrations) == ('8', 1)
        assert [(c.parameter, c.size, list(c.demonstrated_values)) for c in state.cart_sets] \
            == [('type', '2', ['ball']), ('colour', '4', ['green'])]
        assert state.log2_ambiguity == pytest.approx(3.0) and not state.collapsed
    finally:
        late.destroy_node()


def test_ambiguity_falls_with_each_demonstration(node, peer):
    peer.wait_ready()
    # One at a time: the latched topic keeps only the latest state (KEEP_LAST 1), so a
    # burst may legitimately skip intermediate states.
    for count, colour in enumerate(('green', 'red', 'blue'), start=1):
        peer.demonstrate(type='ball', colour=colour)
        peer.wait_demonstrations(count)
    assert [m.ambiguity for m in peer.history['grip']][-4:] == ['21', '8', '4', '2']


def test_choose_parameters_over_dds(node, peer):
    peer.wait_ready()
    peer.demonstrate(type='ball', colour='green')
    peer.wait_demonstrations(1)
    answer = peer.choose()
    assert answer.success and answer.chosen_candidate == -1 and answer.confidence == 1.0
    assert [(p.name, p.value, list(p.acceptable_values)) for p in answer.assignment] == [
        ('type', 'ball', ['ball']), ('colour', 'green', ['green'])]
    answer = peer.choose(candidates=[{'type': 'cube', 'colour': 'red'},
                                     {'type': 'ball', 'colour': 'blue'}])
    assert answer.success and answer.chosen_candidate == 1
    assert answer.confidence == pytest.approx(0.5)
    assert [p.value for p in answer.assignment] == ['ball', 'blue']


@pytest.mark.parametrize('primitive, named, fragment', [
    ('place', {'type': 'ball', 'colour': 'green'}, "unknown primitive 'place'"),
    ('grip', {'type': 'ball', 'colour': 'purple'}, "value 'purple' is not in the value set"),
    ('grip', {'type': 'ball'}, 'missing parameter(s) colour'),
    ('grip', {'type': 'ball', 'colour': 'green', 'weight': 'x'}, "unknown parameter 'weight'"),
])
def test_bad_demonstration_is_refused_and_state_kept(node, peer, primitive, named, fragment):
    peer.wait_ready()
    peer.demonstrate(type='ball', colour='green')
    peer.wait_demonstrations(1)
    peer.demonstrate(primitive=primitive, ident='bad-one', **named)
    peer.demonstrate(type='ball', colour='red')   # the node keeps running and learning
    state = peer.wait_demonstrations(2)
    assert (state.demonstrations, state.ambiguity) == (2, '4')
    assert peer.spin_until(lambda: fragment in node.log()), node.log()
    assert "refused demonstration 'bad-one'" in node.log()


def test_duplicated_parameter_is_refused(node, peer):
    from lfd_ambiguity_msgs.msg import Demonstration, ParameterValue
    peer.wait_ready()
    peer.publisher.publish(Demonstration(id='dup', primitive='grip', parameters=[
        ParameterValue(name='type', value='ball'), ParameterValue(name='type', value='cube'),
        ParameterValue(name='colour', value='red')]))
    peer.demonstrate(type='cube', colour='red')
    state = peer.wait_demonstrations(1)
    assert state.ambiguity == '8'
    assert peer.spin_until(lambda: "parameter 'type' is given twice" in node.log())


def test_choose_parameters_refuses_bad_requests(node, peer):
    peer.wait_ready()
    answer = peer.choose(primitive='place')
    assert not answer.success and "unknown primitive 'place'" in answer.message
    answer = peer.choose(candidates=[{'type': 'ball', 'colour': 'green'}, {'type': 'ball'}])
    assert not answer.success and answer.message.startswith('candidate 1:')
    assert 'missing parameter(s) colour' in answer.message


def test_configuration_error_exits_non_zero_with_a_message(ros, tmp_path, grip_config):
    grip_config['grip']['space'] = 'fancy'
    process = NodeProcess(write_params(tmp_path / 'bad.yaml', grip_config), tmp_path / 'n.log')
    code = process.process.wait(timeout=30)
    process.stop()
    assert code == 2
    log = process.log()
    assert "grip.space: unknown hypothesis space 'fancy'" in log and 'Traceback' not in log
