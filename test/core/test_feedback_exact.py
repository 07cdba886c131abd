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

"""Negative feedback: exact ambiguity, support and choices against brute-force enumeration."""

from fractions import Fraction
from itertools import product

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import (CartesianSpace, CartSet, ExplicitFamily, FAMILIES, Primitive,
                                UnrestrictedSpace, ValueSet)
from lfd_ambiguity.core.feedback.feedback_space import with_negatives
from lfd_ambiguity.core.feedback.negatives import (ComplexityError, constrained_total,
                                                   ParameterTerms)
from lfd_ambiguity.core.feedback.semirings import CountSemiring
import oracles
import pytest


@st.composite
def small_spaces(draw, unrestricted_ok: bool = True):
    """Draw a small primitive (1-3 parameters, 1-3 values), a space and random feedback."""
    k = draw(st.integers(1, 3))
    value_sets = tuple(ValueSet(f'p{i}', tuple(f'v{i}{j}' for j in range(draw(st.integers(1, 3)))))
                       for i in range(k))
    primitive = Primitive('grip', value_sets)
    if unrestricted_ok and primitive.instance_space_size <= 6 and draw(st.booleans()):
        space = UnrestrictedSpace(primitive)
    else:
        space = oracles.drawn_cartesian_space(draw, primitive, max_members=5)
    instances = list(product(*(v.values for v in value_sets)))
    demos = draw(st.lists(st.sampled_from(instances), max_size=3))
    negatives = draw(st.lists(st.sampled_from(instances), max_size=5))
    negatives = [n for n in negatives if n not in demos]
    for d in demos:
        space = space.successor(d)
    return space, demos, negatives, instances


@settings(max_examples=300, deadline=None)
@given(small_spaces())
def test_ambiguity_after_negatives_is_the_enumerated_count(case):
    space, demos, negatives, _ = case
    truth = oracles.hypotheses(_initial(space), demos, negatives)
    assert with_negatives(space, negatives).ambiguity().value == len(truth)


@settings(max_examples=200, deadline=None)
@given(small_spaces())
def test_support_after_negatives_is_the_enumerated_share(case):
    space, demos, negatives, instances = case
    truth = oracles.hypotheses(_initial(space), demos, negatives)
    remaining = with_negatives(space, negatives)
    for x in instances:
        expected = (Fraction(sum(oracles.contains(space, h, x) for h in truth), len(truth))
                    if truth else Fraction(0))
        assert remaining.support(x) == expected, x


@settings(max_examples=200, deadline=None)
@given(small_spaces())
def test_most_specific_and_best_instance_after_negatives(case):
    space, demos, negatives, instances = case
    truth = oracles.hypotheses(_initial(space), demos, negatives)
    remaining = with_negatives(space, negatives)
    if not truth:
        return
    best = remaining.best_instance()
    assert remaining.support(best) == max(remaining.support(x) for x in instances)
    if negatives:
        # With negatives, ties prefer demonstrated values, then value-set order.
        def order(x):
            return tuple((v not in c.demonstrated, c.family.value_set.position(v))
                         for v, c in zip(x, space.cart_sets)) if hasattr(space, 'cart_sets') \
                else (x not in demos, instances.index(x))
    else:
        order = instances.index
    first_best = min((x for x in instances if remaining.support(x) == remaining.support(best)),
                     key=order)
    assert best == first_best
    if isinstance(space, CartesianSpace):
        for x in instances:
            found = remaining.most_specific(x)
            holding = [h for h in truth if oracles.contains(space, h, x)]
            if not holding:
                assert found is None
                continue
            assert found in holding
            smallest = min(oracles.size_of(space, h) for h in holding)
            assert oracles.size_of(space, found) == smallest


def _initial(space):
    """Return the initial space of the same families (the oracle applies the demos)."""
    if isinstance(space, UnrestrictedSpace):
        return UnrestrictedSpace(space.primitive)
    return CartesianSpace(space.primitive, tuple(CartSet(c.family) for c in space.cart_sets))


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_count_members_matches_enumeration(data):
    values = tuple(f'v{j}' for j in range(data.draw(st.integers(1, 5))))
    value_set = ValueSet('p', values)
    kind = data.draw(st.sampled_from(sorted(FAMILIES) + ['explicit']))
    if kind == 'explicit':     # counted by the base class, from its listed members
        members = data.draw(st.lists(st.sets(st.sampled_from(values), min_size=1), min_size=1,
                                     max_size=6, unique_by=frozenset))
        family = ExplicitFamily(value_set, [sorted(m) for m in members])
    else:
        family = FAMILIES[kind](value_set)
    required = frozenset(data.draw(st.sets(st.sampled_from(values), max_size=3)))
    forbidden = frozenset(data.draw(st.sets(st.sampled_from(values), max_size=3)))
    expected = sum(1 for m in family.members_containing(frozenset())
                   if required <= m and not m & forbidden)
    assert family.count_members(required, forbidden) == expected


def test_paper_example_after_one_wrong_attempt():
    value_sets = (ValueSet('type', ('cube', 'ball')), ValueSet('colour', ('red', 'green', 'blue')))
    primitive = Primitive('grip', value_sets)
    space = CartesianSpace(primitive, tuple(CartSet(FAMILIES['power_set'](v))
                                            for v in value_sets)).successor(('ball', 'green'))
    # "Not the red ball": every colour set with red goes (ball is demonstrated, so the negative
    # only forbids red). 8 -> 2 x 2 = 4.
    assert with_negatives(space, [('ball', 'red')]).ambiguity().value == 4
    # "Not the red cube" is joint: it removes ({cube, ball}, {.. red ..}) only: 8 - 2 = 6.
    assert with_negatives(space, [('cube', 'red')]).ambiguity().value == 6
    unrestricted = UnrestrictedSpace(primitive).successor(('ball', 'green'))
    assert with_negatives(unrestricted, [('cube', 'red')]).ambiguity().value == 2 ** 4


def test_many_negatives_with_shared_values_stay_fast_and_exact():
    # 30 negatives (cube, c_j) over 100 colours in H': one term per negative would be 2^30.
    colours = ValueSet('colour', tuple(f'c{j}' for j in range(100)))
    types = ValueSet('type', ('cube', 'ball'))
    space = CartesianSpace(Primitive('grip', (types, colours)),
                           (CartSet(FAMILIES['power_set'](types)),
                            CartSet(FAMILIES['power_set'](colours))))
    negatives = [('cube', f'c{j}') for j in range(30)]
    # Closed form: hypotheses without cube: 1 type set x (2^100 - 1) colour sets; with cube:
    # 2 type sets x (2^70 - 1) colour sets avoiding all 30 colours.
    expected = (2 ** 100 - 1) + 2 * (2 ** 70 - 1)
    assert with_negatives(space, negatives).ambiguity().value == expected


def test_interlocking_negatives_beyond_the_budget_are_refused():
    terms = [ParameterTerms(frozenset(), lambda r, x: 1 << (30 - len(r) - len(x)),
                            lambda r, x: 1 << (30 - len(r) - len(x))) for _ in range(3)]
    negatives = [(j, j, j) for j in range(25)]
    with pytest.raises(ComplexityError) as raised:
        constrained_total(terms, negatives, CountSemiring(), budget=5000)
    assert raised.value.reason == 'too_complex'
