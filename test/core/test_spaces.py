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

"""Exact ambiguity at scale, cart-set families and choosing parameters."""

from fractions import Fraction
from itertools import product as cartesian

from lfd_ambiguity.core import (Ambiguity, CartesianSpace, CartSet, choose, ConfigError,
                                DemonstrationError, ExplicitFamily, PowerSetFamily, Primitive,
                                primitives_config, UnrestrictedSpace, ValueOrWildcardFamily,
                                ValueSet)
import pytest


def colours(n: int) -> ValueSet:
    return ValueSet('colour', tuple(f'c{k}' for k in range(n)))


def test_power_set_of_a_hundred_values_is_counted_not_enumerated():
    cart_set = CartSet(PowerSetFamily(colours(100)))
    assert cart_set.size() == 2 ** 100 - 1
    after = cart_set.successor('c7').successor('c42')
    assert after.size() == 2 ** 98


def test_unrestricted_paper_space_is_exact():
    value_sets = (ValueSet('type', ('cube', 'ball')), ValueSet('colour', ('red', 'green', 'blue')),
                  ValueSet('size', ('s', 'm', 'l', 'xl')), ValueSet('x', tuple('abcdef')))
    space = UnrestrictedSpace(Primitive('grip', value_sets))
    assert space.ambiguity().value == 2 ** 144 - 1
    assert space.ambiguity().decimal() == str(2 ** 144 - 1)
    space = space.successor(('ball', 'green', 's', 'a'))
    assert space.ambiguity().value == 2 ** 143


def test_astronomical_ambiguity_omits_the_decimal_but_keeps_log2():
    types = ValueSet('type', tuple(f't{k}' for k in range(10_000)))
    big = Primitive('grip', (colours(10_000), types))
    space = UnrestrictedSpace(big)
    assert space.ambiguity().value is None
    assert space.ambiguity().log2 == 1e8
    assert space.ambiguity().decimal() is None
    assert space.successor(('c1', 't1')).ambiguity().log2 == 1e8 - 1


def test_thousands_of_digits_stay_exact():
    ambiguity = Ambiguity.power_of_two(20_000, minus_one=True)
    text = ambiguity.decimal()
    assert len(text) == 6021
    # Check every digit without str(int) (capped at 4300 digits by CPython).
    value = 0
    for digit in text:
        value = value * 10 + int(digit)
    assert value == 2 ** 20_000 - 1


def test_value_or_wildcard_with_one_value_has_one_member():
    family = ValueOrWildcardFamily(ValueSet('only', ('x',)))
    assert CartSet(family).size() == 1 == len(list(CartSet(family).members()))


def test_explicit_family_counts_by_definition_6():
    value_set = ValueSet('size', ('s', 'm', 'l'))
    family = ExplicitFamily(value_set, [['s'], ['s', 'm'], ['m', 'l'], ['s', 'm', 'l']])
    cart_set = CartSet(family)
    assert cart_set.size() == 4
    assert cart_set.successor('m').size() == 3
    assert cart_set.successor('m').successor('l').size() == 2


@pytest.mark.parametrize('members, reason', [
    ([], 'empty_cart_set'), ([['s'], []], 'empty_member'), ([['s', 's']], 'duplicate_value'),
    ([['s'], ['xxl']], 'member_outside_value_set'), ([['s', 'm'], ['m', 's']], 'duplicate_member'),
])
def test_explicit_family_is_validated(members, reason):
    with pytest.raises(ConfigError) as raised:
        ExplicitFamily(ValueSet('size', ('s', 'm', 'l')), members)
    assert raised.value.reason == reason


def test_support_is_the_share_of_hypotheses_containing_the_instance(grip_config):
    learner = primitives_config(grip_config)['grip'].learner()
    learner.demonstrate({'type': 'ball', 'colour': 'green'})
    space = learner.space
    # Brute force: enumerate the 8 remaining hypotheses and count those containing it.
    hypotheses = list(cartesian(*(c.members() for c in space.cart_sets)))
    for candidate in [('cube', 'red'), ('ball', 'red'), ('ball', 'green'), ('cube', 'blue')]:
        containing = sum(1 for h in hypotheses if all(v in e for v, e in zip(candidate, h)))
        assert space.support(candidate) == Fraction(containing, len(hypotheses))


def test_choose_ranks_candidates_by_support(grip_config):
    learner = primitives_config(grip_config)['grip'].learner()
    learner.demonstrate({'type': 'ball', 'colour': 'green'})
    choice = choose(learner.space, [('cube', 'red'), ('ball', 'red'), ('ball', 'green')])
    assert choice.success and choice.chosen_candidate == 2 and choice.confidence == 1.0
    assert [(p.name, p.value) for p in choice.assignment] == [('type', 'ball'),
                                                              ('colour', 'green')]


def test_choose_with_no_acceptable_candidate_is_an_answer(grip_config):
    grip_config['grip']['space'] = 'singletons'
    learner = primitives_config(grip_config)['grip'].learner()
    learner.demonstrate({'type': 'ball', 'colour': 'green'})
    choice = choose(learner.space, [('cube', 'red')])
    assert choice.success and choice.chosen_candidate == -1 and choice.confidence == 0.0
    assert 'none of the 1 candidates' in choice.message


@pytest.mark.parametrize('pairs, reason', [
    ([('type', 'ball')], 'missing_parameter'),
    ([('type', 'ball'), ('colour', 'green'), ('weight', 'heavy')], 'unknown_parameter'),
    ([('type', 'ball'), ('type', 'cube'), ('colour', 'green')], 'duplicate_parameter'),
    ([('type', 'sphere'), ('colour', 'green')], 'unknown_value'),
    ([('', 'ball'), ('colour', 'green')], 'empty_name'),
])
def test_bad_demonstrations_are_refused_and_change_nothing(grip_config, pairs, reason):
    learner = primitives_config(grip_config)['grip'].learner()
    before = learner.report()
    with pytest.raises(DemonstrationError) as raised:
        learner.demonstrate(pairs)
    assert raised.value.reason == reason
    assert learner.report() == before


@pytest.mark.parametrize('mutate, reason', [
    (lambda c: c.update(primitives=[]), 'no_primitives'),
    (lambda c: c['grip'].update(space='fancy'), 'unknown_space'),
    (lambda c: c['grip']['colour'].update(values=[]), 'empty_value_set'),
    (lambda c: c['grip']['colour'].update(values=['red', 'red']), 'duplicate_value'),
    (lambda c: c['grip']['colour'].update(cart_set='bogus'), 'unknown_cart_set'),
    (lambda c: c['grip'].pop('type'), 'missing_section'),
    (lambda c: c.update(primitives=['grip', 'grip']), 'duplicate_primitive'),
    (lambda c: c.update(primitives=['grip arm']), 'bad_name'),
])
def test_bad_configuration_is_refused_with_a_reason(grip_config, mutate, reason):
    mutate(grip_config)
    with pytest.raises(ConfigError) as raised:
        primitives_config(grip_config)
    assert raised.value.reason == reason


def test_cartesian_space_is_immutable_history(grip_config):
    learner = primitives_config(grip_config)['grip'].learner()
    first = learner.space
    learner.demonstrate({'type': 'ball', 'colour': 'green'})
    assert isinstance(first, CartesianSpace) and first.ambiguity().value == 21


def test_all_of_a_value_set_is_its_own_order_and_subsets_are_sorted():
    colours = ValueSet('colour', tuple(f'c{k}' for k in range(1000)))
    assert colours.ordered(frozenset(colours.values)) is colours.values   # never sorted
    assert colours.ordered({'c7', 'c3', 'c500'}) == ('c3', 'c7', 'c500')
    assert colours.ordered(['c9', 'c1']) == ('c1', 'c9')
