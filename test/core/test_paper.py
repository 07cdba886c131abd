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

"""The paper's numbers for its two-parameter grip example (Section 2)."""

from lfd_ambiguity.core import choose, primitive_config, primitives_config
import pytest


def learner_for(config: dict, space: str):
    config['grip']['space'] = space
    return primitives_config(config)['grip'].learner()


def test_instance_space_has_six_instances(grip_config):
    assert primitives_config(grip_config)['grip'].primitive.instance_space_size == 6


@pytest.mark.parametrize('space, initial, after_ball_green', [
    ('unrestricted', 63, 32),       # 2^6 - 1, then the 2^5 supersets of {(ball, green)}
    ('power_set', 21, 8),           # H' = 3 x 7, then {ball, {cube,ball}} x 4 subsets with g
    ('value_or_wildcard', 12, 4),   # H'' = 3 x 4, then {ball, ?} x {green, ?}
    ('singletons', 6, 1),           # H''' = 2 x 3, then (ball, green) alone
])
def test_initial_and_one_demonstration(grip_config, space, initial, after_ball_green):
    learner = learner_for(grip_config, space)
    assert learner.report().ambiguity.value == initial
    learner.demonstrate({'type': 'ball', 'colour': 'green'})
    report = learner.report()
    assert report.ambiguity.value == after_ball_green
    assert report.demonstrations == 1
    assert not report.collapsed


def test_cart_sets_after_ball_green_are_the_papers(grip_config):
    learner = learner_for(grip_config, 'power_set')
    learner.demonstrate({'type': 'ball', 'colour': 'green'})
    type_set, colour_set = learner.space.cart_sets
    assert set(type_set.members()) == {frozenset({'ball'}), frozenset({'cube', 'ball'})}
    assert set(colour_set.members()) == {
        frozenset(s) for s in ({'green'}, {'red', 'green'}, {'blue', 'green'},
                               {'red', 'blue', 'green'})}


def test_two_different_demonstrations_collapse_singletons(grip_config):
    learner = learner_for(grip_config, 'singletons')
    learner.demonstrate({'type': 'ball', 'colour': 'green'})
    learner.demonstrate({'type': 'ball', 'colour': 'red'})
    report = learner.report()
    assert report.collapsed and report.ambiguity.value == 0
    assert report.ambiguity.decimal() == '0'
    choice = choose(learner.space)
    assert not choice.success and 'collapsed' in choice.message


def test_repeated_demonstration_changes_nothing_but_the_count(grip_config):
    learner = learner_for(grip_config, 'unrestricted')
    for _ in range(3):
        learner.demonstrate({'type': 'ball', 'colour': 'green'})
    assert learner.report().ambiguity.value == 32
    assert learner.report().demonstrations == 3


def test_ball_of_any_colour_is_learned_in_h_prime(grip_config):
    learner = learner_for(grip_config, 'power_set')
    for colour in ('green', 'red', 'blue'):
        learner.demonstrate({'type': 'ball', 'colour': colour})
    report = learner.report()
    assert report.ambiguity.value == 2   # ({ball}, V2) and ({cube, ball}, V2)
    assert [c.size.value for c in report.cart_sets] == [2, 1]
    assert report.cart_sets[1].demonstrated_values == ('red', 'blue', 'green')
    choice = choose(learner.space)
    assert [p.acceptable_values for p in choice.assignment] == [
        ('ball',), ('red', 'blue', 'green')]


def test_primitive_config_accepts_mixed_families():
    config = primitive_config('grip', {
        'space': 'power_set', 'parameters': ['type', 'colour'],
        'type': {'values': ['cube', 'ball'], 'cart_set': 'singletons'},
        'colour': {'values': ['red', 'blue', 'green'], 'cart_set': 'value_or_wildcard'}})
    assert config.learner().report().ambiguity.value == 2 * 4
