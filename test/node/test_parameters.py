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

"""Parameters: descriptors, refused changes with a reason, accepted ones that act, known keys."""


from lfd_ambiguity.core.spaces.ambiguity import MAX_PUBLISHED_DIGITS
from lfd_ambiguity.node.parameters import (MIN_DIAGNOSTICS_PERIOD, names_are_clean,
                                           NODE_PARAMETERS, PRIMITIVES, unknown_key_problem)
import pytest
from rcl_interfaces.msg import ParameterType
from rcl_interfaces.srv import DescribeParameters, GetParameters, SetParameters
from rclpy.parameter import Parameter, parameter_value_to_python

from ros_peer import NodeProcess, Peer, write_params


@pytest.fixture
def peer(ros):
    """Create a test peer with clients for the node's parameter services."""
    created = Peer()
    created.parameter_clients = {
        kind: created.create_client(kind, f'/ambiguity_node/{name}')
        for kind, name in ((SetParameters, 'set_parameters'),
                           (GetParameters, 'get_parameters'),
                           (DescribeParameters, 'describe_parameters'))}
    yield created
    created.destroy_node()


def call(peer: Peer, kind, request, timeout: float = 15.0):
    """Call one of the node's parameter services over DDS and wait for the answer."""
    client = peer.parameter_clients[kind]
    assert peer.spin_until(client.service_is_ready, 20.0), f'{kind.__name__} not available'
    future = client.call_async(request)
    assert peer.spin_until(future.done, timeout), f'{kind.__name__} did not answer'
    return future.result()


def set_one(peer: Peer, name: str, value):
    """Ask the node to set one parameter; return its SetParametersResult."""
    request = SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()])
    (result,) = call(peer, SetParameters, request).results
    return result


def get_value(peer: Peer, name: str):
    """Read one parameter's current value from the node."""
    (value,) = call(peer, GetParameters, GetParameters.Request(names=[name])).values
    return parameter_value_to_python(value)


def test_descriptors_say_type_meaning_range_and_read_only(node, peer):
    peer.wait_ready()
    names = ['grip.space', 'grip.colour.values', 'executor', 'max_decimal_digits',
             'demonstration_log']
    described = {d.name: d for d in call(
        peer, DescribeParameters, DescribeParameters.Request(names=names)).descriptors}
    space = described['grip.space']
    assert space.type == ParameterType.PARAMETER_STRING and space.read_only
    assert 'Hypothesis space of grip' in space.description
    assert 'power_set' in space.additional_constraints
    assert described['grip.colour.values'].type == ParameterType.PARAMETER_STRING_ARRAY
    assert described['grip.colour.values'].read_only
    assert described['executor'].read_only
    assert 'events' in described['executor'].additional_constraints
    digits = described['max_decimal_digits']
    assert digits.type == ParameterType.PARAMETER_INTEGER and not digits.read_only
    assert (digits.integer_range[0].from_value, digits.integer_range[0].to_value) == \
        (1, MAX_PUBLISHED_DIGITS) == (1, 300_000)
    assert not described['demonstration_log'].read_only


def test_read_only_change_is_refused_and_learning_kept(node, peer):
    peer.wait_ready()
    peer.demonstrate(type='ball', colour='green')
    assert peer.wait_demonstrations(1).ambiguity == '8'
    result = set_one(peer, 'grip.space', 'singletons')
    assert not result.successful
    assert 'read-only' in result.reason and 'grip.space' in result.reason
    assert get_value(peer, 'grip.space') == 'power_set'
    peer.demonstrate(type='ball', colour='red')
    assert peer.wait_demonstrations(2).ambiguity == '4'   # still learning in H'


@pytest.mark.parametrize('name, value, fragment', [
    ('demonstration_log', 'loud', "demonstration_log: 'loud' is not one of refused, all"),
    ('max_decimal_digits', 0, 'out of range'),
    # Past the bound a publish could take more than 50 ms (issue 11).
    ('max_decimal_digits', 1_000_000, 'out of range'),
    ('max_decimal_digits', 'many', 'Wrong parameter type'),
])
def test_invalid_change_is_refused_with_a_reason(node, peer, name, value, fragment):
    peer.wait_ready()
    before = get_value(peer, name)
    result = set_one(peer, name, value)
    assert not result.successful
    assert fragment in result.reason, result.reason
    assert get_value(peer, name) == before


def test_valid_changes_are_accepted_and_take_effect(node, peer):
    assert peer.wait_ready().ambiguity == '21'
    result = set_one(peer, 'max_decimal_digits', 1)
    assert result.successful, result.reason
    # The latched state is republished in the new form: 21 has two digits.
    assert peer.spin_until(lambda: peer.latest['grip'].decimal_omitted)
    state = peer.latest['grip']
    assert state.ambiguity == '' and state.log2_ambiguity == pytest.approx(4.392317422778761)
    assert [c.size for c in state.cart_sets] == ['3', '7']
    assert set_one(peer, 'demonstration_log', 'all').successful
    peer.demonstrate(ident='logged-1', type='ball', colour='green')
    assert peer.wait_demonstrations(1).ambiguity == '8'   # one digit: sent in decimal
    assert peer.spin_until(lambda: "accepted demonstration 'logged-1'" in node.log()), \
        node.log()


@pytest.mark.parametrize('name, value, fragment', [
    ('demonstration_log', 'loud', "demonstration_log: 'loud' is not one of refused, all"),
    ('executor', 'fancy', "executor: 'fancy' is not one of single_threaded, events"),
    ('max_decimal_digits', -5, 'max_decimal_digits: '),
])
def test_invalid_setting_at_start_exits_2_naming_it(
        ros, tmp_path, grip_config, name, value, fragment):
    grip_config[name] = value
    process = NodeProcess(write_params(tmp_path / 'bad.yaml', grip_config), tmp_path / 'n.log')
    code = process.process.wait(timeout=30)
    process.stop()
    log = process.log()
    assert code == 2, log
    assert 'configuration error: ' + fragment in log and 'Traceback' not in log


GRIP_KEYS = {'primitives': ['grip'],
             'grip': {'parameters': ['type', 'colour'], 'type': {}, 'colour': {}}}
NODE_KEYS = [spec.name for spec in NODE_PARAMETERS] + [PRIMITIVES.name]


@pytest.mark.parametrize('name, problem', [
    ('jounral_path', "unknown parameter of /ambiguity_node; did you mean 'journal_path'? "
     '(known: executor, demonstration_log'),
    ('primitive', "did you mean 'primitives'?"),
    ('grip.spcae', "unknown setting of primitive 'grip'; did you mean 'space'? (known: space, "
     'parameters, noise, noun_parameter, and a section per parameter)'),
    ('grip.noize', "did you mean 'noise'?"),
    ('grip.parameter', "did you mean 'parameters'?"),
    ('grip.colour.cartset', "unknown setting of parameter 'colour' of 'grip'; did you mean "
     "'cart_set'? (known: values, cart_set, members, prior_relevant, bins)"),
    ('grip.colour.prior', "did you mean 'prior_relevant'?"),
    ('grip.size.values', "'size' is not in grip.parameters (type, colour); add it there or "
     'drop its values'),
    ('grip.color.values', "'color' is not in grip.parameters (type, colour); add it there or "
     "drop its values; did you mean 'colour'?"),
    ('place.space', "'place' is not in primitives (grip); add it there or drop the place "
     'section'),
    ('gripp.space', "'gripp' is not in primitives (grip); did you mean 'grip'?; add it there"),
    ('qos_overrides./demonstrations.subscription.depth', 'this node takes no QoS overrides'),
    ('colour.values', "'colour' is a parameter of grip, not a primitive: indent its section "
     'under grip (grip.colour.values)'),
])
def test_an_unknown_key_is_placed_and_a_close_known_key_suggested(name, problem):
    assert problem in unknown_key_problem(name, GRIP_KEYS, NODE_KEYS, '/ambiguity_node')


def test_a_far_key_gets_no_suggestion_but_the_known_ones():
    problem = unknown_key_problem('grip.zzz', GRIP_KEYS, NODE_KEYS, '/ambiguity_node')
    assert 'did you mean' not in problem and '(known: space, parameters' in problem


def test_unknown_keys_wait_for_the_names_they_hang_on_to_be_clean():
    assert names_are_clean(GRIP_KEYS)
    for primitives, parameters in ((['grip', 'grip'], ['type']), (['grip'], ['type', 'type']),
                                   (['grip'], ['colour '])):
        assert not names_are_clean({'primitives': primitives,
                                    'grip': {'parameters': parameters}})


def test_diagnostics_period_is_zero_or_at_least_the_minimum():
    spec = next(s for s in NODE_PARAMETERS if s.name == 'diagnostics_period')
    assert MIN_DIAGNOSTICS_PERIOD == 0.1
    for fine in (0, 0.0, 0.1, 1, 3600.0):
        assert spec.problem(fine) is None, fine
    assert spec.problem(0.000001) == ('1e-06 is below 0.1 (0 switches it off); give 0 or at '
                                      'least 0.1')
    assert spec.problem(-1.0) == '-1.0 is outside [0.0, 3600.0]'
    assert spec.problem(True) == 'True is not a number'
    assert spec.problem('fast') == "'fast' is not a number"
    assert '0 or at least 0.1' in spec.descriptor().additional_constraints
