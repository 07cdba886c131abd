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

"""Custom and mixed cart sets through configuration parsing, with clear refusals."""

from pathlib import Path

from lfd_ambiguity.core import ConfigError, load_params_file, primitives_config
from lfd_ambiguity.core.recordings.demonstration_sources import from_script
from lfd_ambiguity.core.recordings.replay import replay
import pytest

CONFIG = Path(__file__).resolve().parents[2] / 'config'


def mixed() -> dict:
    return load_params_file(str(CONFIG / 'mixed_cart_sets.yaml'))


def test_shipped_mixed_config_uses_one_family_per_parameter():
    learner = primitives_config(mixed())['pick'].learner()
    report = learner.report()
    assert [(c.parameter, c.family, c.size.value) for c in report.cart_sets] == [
        ('object', 'explicit', 5), ('colour', 'value_or_wildcard', 4),
        ('grasp', 'singletons', 2), ('place', 'power_set', 7)]
    assert report.ambiguity.value == 280
    assert set(learner.space.cart_sets[0].members()) == {
        frozenset(m) for m in (['cup'], ['bowl'], ['plate'], ['cup', 'bowl'],
                               ['cup', 'bowl', 'plate'])}


def test_shipped_mixed_demonstrations_give_the_documented_numbers():
    result = replay(mixed(), from_script(str(CONFIG / 'mixed_demonstrations.yaml')))
    assert [r.report.ambiguity.value for r in result.series('pick', 'configured')] == [
        280, 24, 8, 4]


def test_explicit_members_are_trimmed_and_in_any_order():
    config = mixed()
    config['pick']['object']['members'] = ['  bowl ,cup', 'plate']
    family = primitives_config(config)['pick'].initial_space.cart_sets[0].family
    assert family.members == (frozenset({'cup', 'bowl'}), frozenset({'plate'}))


def _refusal(members=None, **changes):
    config = mixed()
    section = config['pick']['object']
    if members is not None:
        section['members'] = members
    section.update(changes)
    with pytest.raises(ConfigError) as raised:
        primitives_config(config)
    return raised.value


@pytest.mark.parametrize('members, reason, fragment', [
    ([], 'empty_cart_set', "explicit cart set of 'object' has no members"),
    (['cup', ''], 'empty_member', 'member 1 []: a member is empty'),
    (['cup', 'cup,,bowl'], 'empty_value_in_member',
     "pick.object.members[1] 'cup,,bowl': an empty value between commas"),
    (['cup', 'cup, spoon'], 'member_outside_value_set',
     "member 1 ['cup', 'spoon']: 'spoon' not in the value set of 'object' (cup, bowl, plate)"),
    (['cup', 'cup, cup'], 'duplicate_value', "member 1 ['cup', 'cup']: repeats a value"),
    (['cup, bowl', 'bowl, cup'], 'duplicate_member', 'the same subset as member 0'),
    ('cup, bowl', 'bad_type', 'pick.object.members must be a list of strings'),
    ([['cup']], 'bad_type', 'pick.object.members must be a list of strings'),
])
def test_bad_explicit_members_are_refused_naming_the_member(members, reason, fragment):
    error = _refusal(members)
    assert error.reason == reason
    assert fragment in str(error)
    assert str(error).startswith('pick.object.members')


def test_explicit_without_members_is_refused():
    config = mixed()
    del config['pick']['object']['members']
    with pytest.raises(ConfigError) as raised:
        primitives_config(config)
    assert raised.value.reason == 'missing_setting'
    assert 'pick.object.members is not set' in str(raised.value)


def test_members_without_explicit_clash():
    error = _refusal(cart_set='power_set')
    assert error.reason == 'members_without_explicit'
    assert "pick.object.members is set but the cart set is 'power_set'" in str(error)


def test_members_in_the_unrestricted_space_clash():
    config = mixed()
    config['pick']['space'] = 'unrestricted'
    for name in ('colour', 'grasp', 'object'):
        config['pick'][name].pop('cart_set')
    with pytest.raises(ConfigError) as raised:
        primitives_config(config)
    assert raised.value.reason == 'cart_set_in_unrestricted'


def test_a_value_with_a_comma_cannot_be_named_by_members():
    error = _refusal(values=['cup', 'bowl, large', 'plate'])
    assert error.reason == 'comma_in_value'
    assert "value 'bowl, large' contains a comma" in str(error)


def test_explicit_family_with_a_single_value_set_and_unused_values():
    config = mixed()
    config['pick']['object']['members'] = ['cup, bowl']          # plate is in no member
    learner = primitives_config(config)['pick'].learner()
    assert learner.report().cart_sets[0].size.value == 1
    learner.demonstrate({'object': 'plate', 'colour': 'red', 'grasp': 'top', 'place': 'sink'})
    assert learner.report().collapsed                        # a state, not an error
