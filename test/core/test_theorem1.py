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

"""
Theorem 1 as executable evidence: Algorithm 1 equals explicit Definition 8 elimination.

For random small value sets and random cart sets (any family of non-empty subsets per
parameter, plus the three named families), after every demonstration of a random sequence the
space Algorithm 1 computes (its ambiguity, its hypotheses, support, most specific hypothesis)
equals the one obtained by enumerating H_0 and removing, per Definition 8, every hypothesis
with a parameter that does not contain the demonstrated value. The oracles build the families
from their definitions, never from the code under test.
"""

from fractions import Fraction
from itertools import combinations, product

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import (CartesianSpace, CartSet, ExplicitFamily, FAMILIES, Primitive,
                                UnrestrictedSpace, ValueSet)
from lfd_ambiguity.core.spaces.persistent_sets import PersistentSet

SETTINGS = settings(max_examples=150, deadline=None)


def non_empty_subsets(values):
    """Return 2^V minus the empty set, by definition."""
    return {frozenset(c) for n in range(1, len(values) + 1) for c in combinations(values, n)}


#: Definition 6 families, written from the paper (Section 2.1 and Section 3).
ORACLES = {
    'power_set': non_empty_subsets,
    'value_or_wildcard': lambda vs: {frozenset((v,)) for v in vs} | {frozenset(vs)},
    'singletons': lambda vs: {frozenset((v,)) for v in vs},
}


@st.composite
def cartesian_problems(draw, max_parameters=3, max_values=4, max_demonstrations=8):
    """Draw value sets, a cart set per parameter (any family) and a demonstration sequence."""
    value_sets, families, oracles = [], [], []
    for i in range(draw(st.integers(1, max_parameters))):
        values = tuple(f'v{i}{j}' for j in range(draw(st.integers(1, max_values))))
        value_set = ValueSet(f'p{i}', values)
        kind = draw(st.sampled_from(sorted(ORACLES) + ['explicit']))
        if kind == 'explicit':
            subsets = sorted(non_empty_subsets(values), key=sorted)
            chosen = draw(st.lists(st.sampled_from(subsets), min_size=1, unique=True))
            members = [draw(st.permutations(sorted(m))) for m in chosen]
            families.append(ExplicitFamily(value_set, members))
            oracles.append(set(chosen))
        else:
            families.append(FAMILIES[kind](value_set))
            oracles.append(ORACLES[kind](values))
        value_sets.append(value_set)
    primitive = Primitive('grip', tuple(value_sets))
    instances = list(product(*(v.values for v in value_sets)))
    demonstrations = draw(st.lists(st.sampled_from(instances), max_size=max_demonstrations))
    return primitive, families, oracles, instances, demonstrations


def eliminate(hypotheses, demonstration):
    """Definition 8: drop every hypothesis with some e_i that does not contain d_i."""
    return {h for h in hypotheses if all(d in e for d, e in zip(demonstration, h))}


def contains(hypothesis, instance):
    return all(v in e for v, e in zip(instance, hypothesis))


def size_of(hypothesis):
    count = 1
    for member in hypothesis:
        count *= len(member)
    return count


def assert_same_space(space, explicit, instances):
    ambiguity = space.ambiguity()
    assert ambiguity.value == len(explicit)
    assert ambiguity.collapsed == (not explicit)
    assert ambiguity.decimal() == str(len(explicit))
    assert set(product(*(c.members() for c in space.cart_sets))) == explicit
    for cart_set in space.cart_sets:
        members = set(cart_set.members())
        assert cart_set.size() == len(members)
        assert cart_set.size_ambiguity().value == cart_set.size()
        values = cart_set.family.value_set.values
        counts = [sum(1 for m in members if v in m) for v in values]
        assert [cart_set.count_with(v) for v in values] == counts
        assert cart_set.best_value() == values[counts.index(max(counts))]   # first of ties
    for instance in instances:
        containing = [h for h in explicit if contains(h, instance)]
        expected = Fraction(len(containing), len(explicit)) if explicit else Fraction(0)
        assert space.support(instance) == expected
        chosen = space.most_specific(instance)
        if containing:
            assert chosen in explicit and contains(chosen, instance)
            assert size_of(chosen) == min(map(size_of, containing))
        else:
            assert chosen is None
    if explicit:
        best = space.support(space.best_instance())
        assert best == max(space.support(i) for i in instances)


@SETTINGS
@given(cartesian_problems())
def test_algorithm_1_equals_definition_8_after_every_demonstration(problem):
    primitive, families, oracles, instances, demonstrations = problem
    space = CartesianSpace(primitive, tuple(CartSet(f) for f in families))
    explicit = set(product(*oracles))      # H_0 = C_1 x ... x C_k (Definition 7)
    assert_same_space(space, explicit, instances)
    for demonstration in demonstrations:
        space = space.successor(demonstration)
        explicit = eliminate(explicit, demonstration)
        assert_same_space(space, explicit, instances)


@SETTINGS
@given(cartesian_problems(max_demonstrations=6), st.data())
def test_branching_from_an_earlier_space_leaves_both_histories_exact(problem, data):
    primitive, families, oracles, instances, demonstrations = problem
    spaces = [CartesianSpace(primitive, tuple(CartSet(f) for f in families))]
    explicit = [set(product(*oracles))]
    for demonstration in demonstrations:
        spaces.append(spaces[-1].successor(demonstration))
        explicit.append(eliminate(explicit[-1], demonstration))
    fork = data.draw(st.integers(0, len(demonstrations)))
    branch, branch_explicit = spaces[fork], explicit[fork]
    for demonstration in data.draw(st.lists(st.sampled_from(instances), max_size=4)):
        branch = branch.successor(demonstration)
        branch_explicit = eliminate(branch_explicit, demonstration)
        assert_same_space(branch, branch_explicit, instances)
    for space, hypotheses in zip(spaces, explicit):    # the old history is untouched
        assert_same_space(space, hypotheses, instances)


@st.composite
def unrestricted_problems(draw):
    """Draw a tiny instance space (|I| <= 6, so 2^I has at most 64 hypotheses)."""
    sizes = draw(st.lists(st.integers(1, 3), min_size=1, max_size=2).filter(
        lambda s: s[0] * (s[1] if len(s) > 1 else 1) <= 6))
    value_sets = tuple(ValueSet(f'p{i}', tuple(f'v{i}{j}' for j in range(n)))
                       for i, n in enumerate(sizes))
    instances = list(product(*(v.values for v in value_sets)))
    demonstrations = draw(st.lists(st.sampled_from(instances), max_size=8))
    return Primitive('grip', value_sets), instances, demonstrations


@SETTINGS
@given(unrestricted_problems())
def test_unrestricted_space_equals_brute_force_over_2_to_the_i(problem):
    primitive, instances, demonstrations = problem
    space = UnrestrictedSpace(primitive)
    explicit = {frozenset(c) for n in range(1, len(instances) + 1)
                for c in combinations(instances, n)}          # 2^I minus the empty set
    for demonstration in [None] + demonstrations:
        if demonstration is not None:
            space = space.successor(demonstration)
            explicit = {h for h in explicit if demonstration in h}   # Definition 8
        assert space.ambiguity().value == len(explicit)
        for instance in instances:
            containing = sum(1 for h in explicit if instance in h)
            assert space.support(instance) == Fraction(containing, len(explicit))
        best = space.support(space.best_instance())
        assert best == max(space.support(i) for i in instances)
        for instance in instances:
            hull = space.most_specific(instance)
            assert all(contains(hull, i) for i in set(space.demonstrated) | {instance})


@SETTINGS
@given(st.lists(st.tuples(st.integers(0, 20), st.integers(0, 6)), max_size=40))
def test_persistent_set_versions_behave_like_frozensets(operations):
    versions, models = [PersistentSet()], [frozenset()]
    for parent, item in operations:
        parent %= len(versions)
        versions.append(versions[parent].add(item))
        models.append(models[parent] | {item})
        for version, model in zip(versions, models):
            assert version == model and len(version) == len(model)
            assert all((x in version) == (x in model) for x in range(7))
            assert version.frozen() == model and hash(version) == hash(model)
