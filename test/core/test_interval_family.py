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

"""The interval family: closed forms against brute force, twin to an explicit list of ranges."""

from itertools import product
import re
import time

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import (CartesianSpace, CartSet, IntentionLearner, PowerSetFamily,
                                Primitive, primitives_config, ValueSet)
from lfd_ambiguity.core.acting.explanations import cartesian_phrase, explain
from lfd_ambiguity.core.acting.strategies import choose_with, STRATEGIES
from lfd_ambiguity.core.acting.suggestions import suggest
from lfd_ambiguity.core.bayes.posterior import PosteriorUnavailable
from lfd_ambiguity.core.bayes.preference import Preference
from lfd_ambiguity.core.feedback.feedback_space import with_negatives
from lfd_ambiguity.core.feedback.negatives import ComplexityError
from lfd_ambiguity.core.spaces.cart_sets import FAMILIES, IntervalFamily
import oracles
import pytest

SIZES = ValueSet('size', ('s', 'm', 'l', 'xl'))


def _order(n: int, name: str = 'size') -> ValueSet:
    return ValueSet(name, tuple(f'{name}{k}' for k in range(n)))


def test_an_interval_family_has_every_range_and_nothing_else():
    for n in range(1, 7):
        family = IntervalFamily(_order(n))
        members = list(family.members_containing(frozenset()))
        assert members == oracles.ranges(family.value_set.values)
        assert len(members) == family.count_containing(frozenset()) == n * (n + 1) // 2


def test_interval_is_a_named_family_for_cart_set_and_space():
    assert FAMILIES['interval'] is IntervalFamily
    config = {'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['type', 'colour', 'size'],
        'type': {'values': ['cube', 'ball']}, 'colour': {'values': ['red', 'green', 'blue']},
        'size': {'values': ['s', 'm', 'l', 'xl'], 'cart_set': 'interval'}}}
    learner = primitives_config(config)['grip'].learner()
    assert [(c.family, c.size.value) for c in learner.report().cart_sets] == [
        ('power_set', 3), ('power_set', 7), ('interval', 10)]
    assert learner.report().ambiguity.value == 3 * 7 * 10
    learner.demonstrate({'type': 'ball', 'colour': 'green', 'size': 'm'})
    assert learner.report().ambiguity.value == 2 * 4 * 6
    learner.demonstrate({'type': 'ball', 'colour': 'green', 'size': 'l'})
    assert learner.report().ambiguity.value == 2 * 4 * 4
    assert learner.space.cart_sets[2].demonstrated_values() == ('m', 'l')
    config['grip']['space'] = 'interval'
    del config['grip']['size']['cart_set']
    whole = primitives_config(config)['grip'].learner()
    assert [c.family for c in whole.report().cart_sets] == ['interval'] * 3
    assert whole.report().ambiguity.value == 3 * 6 * 10


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 7), st.data())
def test_counts_with_required_and_forbidden_values_are_the_enumerated_ones(n, data):
    family = IntervalFamily(_order(n))
    values = family.value_set.values
    required = frozenset(data.draw(st.sets(st.sampled_from(values), max_size=3)))
    forbidden = frozenset(data.draw(st.sets(st.sampled_from(values), max_size=3)))
    fitting = [m for m in oracles.ranges(values) if required <= m and not m & forbidden]
    assert family.count_members(required, forbidden) == len(fitting)
    assert family.count_containing(required) == sum(required <= m for m in oracles.ranges(values))
    assert list(family.members_by_size(required, forbidden)) == fitting
    smallest = family.smallest_containing(required)
    assert smallest == min((m for m in oracles.ranges(values) if required <= m), key=len)
    cart_set = CartSet(family)
    for value in sorted(required, key=family.value_set.position):
        cart_set = cart_set.successor(value)
    assert cart_set.size() == cart_set.size_ambiguity().value == family.count_containing(required)
    if required:
        lo, hi = (f(map(family.value_set.position, required)) for f in (min, max))
        assert cart_set.size() == (lo + 1) * (n - hi)
    counts = {v: cart_set.count_with(v) for v in values}
    assert counts == {v: sum(required | {v} <= m for m in oracles.ranges(values)) for v in values}
    assert counts[cart_set.best_value()] == max(counts.values())
    assert cart_set.best_value() == max(values, key=counts.__getitem__)


def test_a_long_order_is_counted_and_streamed_without_listing_its_ranges():
    family = IntervalFamily(_order(10_000))
    values = family.value_set.values
    started = time.perf_counter()
    cart_set = CartSet(family).successor(values[4000]).successor(values[2000])
    assert cart_set.size() == 2001 * 6000
    assert family.count_members({values[3000]}, {values[10], values[9000], values[5]}) == (
        (3000 - 10) * (9000 - 3000))
    first = next(family.members_by_size(frozenset({values[2000], values[4000]})))
    assert first == frozenset(values[2000:4001])
    assert family.count_containing(frozenset()) == 10_000 * 10_001 // 2
    assert time.perf_counter() - started < 1.0


def test_representatives_are_one_certain_value_and_every_other_value_in_order():
    family = IntervalFamily(SIZES)
    assert family.representative_values(frozenset(), frozenset()) == ['s', 'm', 'l', 'xl']
    assert family.representative_values({'l', 'm'}, {'xl'}) == ['m', 's', 'xl']
    assert family.description() == {'cart_set': 'interval'}


def test_collapse_cannot_happen_within_interval_families():
    space = CartesianSpace(Primitive('grip', (SIZES, _order(3, 'width'))),
                           tuple(CartSet(IntervalFamily(v)) for v in (SIZES, _order(3, 'width'))))
    for instance in product(SIZES.values, ('width0', 'width2')):
        space = space.successor(instance)
        assert space.ambiguity().value >= 1
    assert space.ambiguity().value == 1   # only the full ranges are left


# Twins: a space with interval families and the same space with every range listed by hand.


def _twin_spaces(primitive: Primitive, intervals: list[bool]) -> tuple:
    ours, listed = [], []
    for value_set, interval in zip(primitive.value_sets, intervals):
        if interval:
            ours.append(IntervalFamily(value_set))
            listed.append(oracles.ranges_as_explicit(value_set))
        else:
            ours.append(PowerSetFamily(value_set))
            listed.append(PowerSetFamily(value_set))
    return tuple(CartesianSpace(primitive, tuple(CartSet(f) for f in families))
                 for families in (ours, listed))


@st.composite
def twins(draw):
    """Draw a primitive with 1-3 ordered parameters, twin learners taught the same things."""
    k = draw(st.integers(1, 3))
    value_sets = tuple(ValueSet(f'p{i}', tuple(draw(st.permutations(
        [f'v{i}{j}' for j in range(draw(st.integers(1, 4)))])))) for i in range(k))
    primitive = Primitive('grip', value_sets)
    intervals = [True] + [draw(st.booleans()) for _ in range(k - 1)]
    spaces = _twin_spaces(primitive, intervals)
    relevant = {p: draw(st.sampled_from([0.2, 0.5, 0.8])) for p in primitive.parameters}
    preference = Preference(draw(st.sampled_from([0.0, 0.0, 0.2])), relevant, 'p0')
    learners = [IntentionLearner(primitive, s, preference=preference) for s in spaces]
    instances = list(product(*(v.values for v in value_sets)))
    demos = draw(st.lists(st.sampled_from(instances), max_size=3))
    negatives = [n for n in draw(st.lists(st.sampled_from(instances), max_size=3))
                 if n not in demos]
    confirmed = [c for c in draw(st.lists(st.sampled_from(instances), max_size=2))
                 if c not in negatives]
    for learner in learners:
        for d in demos:
            learner.demonstrate(primitive.named(d))
        for c in confirmed:
            learner.feedback(primitive.named(c), True)
        for n in negatives:
            learner.feedback(primitive.named(n), False)
    candidates = draw(st.lists(st.sampled_from(instances), min_size=1, max_size=4))
    return learners, instances, candidates, demos, negatives


def _posterior(learner):
    try:
        posterior = learner.posterior()
        posterior.normaliser    # refuses when nothing has weight
        return posterior
    except PosteriorUnavailable as refused:
        return str(refused)


@settings(max_examples=250, deadline=None)
@given(twins())
def test_interval_and_explicit_twins_have_the_same_ambiguity_and_supports(case):
    (ours, listed), instances, _, demos, negatives = case
    assert ours.report().ambiguity.value == listed.report().ambiguity.value
    assert [c.size.value for c in ours.report().cart_sets] == [
        c.size.value for c in listed.report().cart_sets]
    for x in instances:
        assert ours.hypotheses.support(x) == listed.hypotheses.support(x), x
        assert ours.hypotheses.most_specific(x) == listed.hypotheses.most_specific(x), x
    counted = with_negatives(ours.space, negatives)
    assert counted.ambiguity().value == with_negatives(listed.space, negatives).ambiguity().value
    assert counted.ambiguity().value == len(oracles.hypotheses(
        ours.initial_space, list(ours.positives), negatives))
    if counted.ambiguity().value:
        a, b = (_outcome(x.hypotheses.best_instance) for x in (ours, listed))
        if _comparable(a, b):
            assert a == b


@settings(max_examples=250, deadline=None)
@given(twins())
def test_interval_and_explicit_twins_have_the_same_posterior(case):
    (ours, listed), instances, _, _, _ = case
    mine, theirs = _posterior(ours), _posterior(listed)
    if isinstance(theirs, str):
        assert mine == theirs
        return
    assert mine.entropy_bits() == pytest.approx(theirs.entropy_bits(), abs=1e-9)
    assert mine.normaliser.log_total == pytest.approx(theirs.normaliser.log_total, abs=1e-9)
    for x in instances:
        assert mine.predictive(x) == pytest.approx(theirs.predictive(x), abs=1e-9), x
    a, b = mine.summary(), theirs.summary()
    assert a.most_probable == b.most_probable
    assert a.most_probable_probability == pytest.approx(b.most_probable_probability, abs=1e-9)
    best, other = (_outcome(x.best_instance) for x in (mine, theirs))
    if _comparable(best, other):
        assert best == (other[0], pytest.approx(other[1]))
    assert ours.report().posterior.entropy_bits == pytest.approx(
        listed.report().posterior.entropy_bits, abs=1e-9)


def _outcome(ask) -> tuple:
    """Return what ``ask()`` answers, or ('refused', why) when it refuses as too complex."""
    try:
        return ask()
    except ComplexityError as refused:
        return 'refused', str(refused)


def _comparable(a, b) -> bool:
    """
    Tell whether two outcomes are answers to compare; a refusal must ask for candidates.

    The explicit twin tries every value where the interval family tries one per class, so
    either may run out of exact comparisons first: that is a refusal, never another answer.
    """
    for outcome in (a, b):
        if isinstance(outcome, tuple) and outcome[:1] == ('refused',):
            assert 'give candidates' in outcome[1]
            return False
    return True


def _hypotheses(explanations) -> list[tuple]:
    return [(tuple(s.values for s in h.parameter_sets), h.size) for h in explanations.hypotheses]


@settings(max_examples=200, deadline=None)
@given(twins(), st.integers(1, 8))
def test_interval_and_explicit_twins_explain_the_same_members(case, limit):
    (ours, listed), instances, _, _, _ = case
    mine, theirs = _posterior(ours), _posterior(listed)
    if isinstance(theirs, str):
        return
    a, b = explain(mine, limit), explain(theirs, limit)
    assert _hypotheses(a) == _hypotheses(b)
    assert [h.probability for h in a.hypotheses] == pytest.approx(
        [h.probability for h in b.hypotheses], abs=1e-9)
    assert a.truncated == b.truncated
    containing = instances[0]
    assert _hypotheses(explain(mine, limit, containing)) == _hypotheses(
        explain(theirs, limit, containing))


def _words(message: str) -> str:
    """Drop the rounded numbers of a message (two float paths may round 0.59375 apart)."""
    return re.sub(r'\d+\.\d+', '#', message)


def _tied_groups(ranking) -> list[frozenset]:
    """Group a ranking into runs of candidates whose confidences agree within 1e-9."""
    groups: list[list[int]] = []
    last = None
    for index in ranking.order:
        confidence = ranking.confidence[index]
        if last is None or abs(confidence - last) > 1e-9:
            groups.append([])
            last = confidence
        groups[-1].append(index)
    return [frozenset(g) for g in groups]


def _gain_groups(suggestions) -> list[frozenset]:
    """Group ranked suggestions into runs whose information gains agree within 1e-9."""
    groups: list[list[int]] = []
    last = None
    for s in suggestions.ranked:
        if last is None or not abs(s.information_gain_bits - last) <= 1e-9:
            groups.append([])
            last = s.information_gain_bits
        groups[-1].append(s.index)
    return [frozenset(g) for g in groups]


@settings(max_examples=200, deadline=None)
@given(twins())
def test_interval_and_explicit_twins_choose_and_suggest_alike(case):
    (ours, listed), _, candidates, _, _ = case
    for strategy in STRATEGIES:
        for given_candidates in (candidates, []):
            a, b = (_outcome(lambda x=x: choose_with(
                strategy, x.hypotheses, x.positives, x.posterior, given_candidates))
                for x in (ours, listed))
            if not _comparable(a, b):
                continue
            assert (a.success, _words(a.message), a.chosen_candidate, a.assignment) == (
                b.success, _words(b.message), b.chosen_candidate, b.assignment), strategy
            assert a.confidence == pytest.approx(b.confidence, abs=1e-9)
            assert _tied_groups(a.ranking) == _tied_groups(b.ranking), strategy
            assert list(a.ranking.confidence) == pytest.approx(list(b.ranking.confidence),
                                                               abs=1e-9)
    for criterion in ('ambiguity', 'entropy'):
        try:
            a = suggest(ours, candidates, criterion)
        except Exception as refused:     # the same refusal for both, or none
            with pytest.raises(type(refused)) as same:
                suggest(listed, candidates, criterion)
            assert str(same.value) == str(refused)
            continue
        b = suggest(listed, candidates, criterion)
        if criterion == 'ambiguity':   # exact fractions: the same order, ties by index
            assert [s.index for s in a.ranked] == [s.index for s in b.ranked], criterion
        else:                          # floats: the same order up to ties within 1e-9
            assert _gain_groups(a) == _gain_groups(b), criterion
        assert {s.index: s.expected_ambiguity for s in a.ranked} == {
            s.index: s.expected_ambiguity for s in b.ranked}
        gains = {s.index: s.information_gain_bits for s in b.ranked}
        assert [s.information_gain_bits for s in a.ranked] == pytest.approx(
            [gains[s.index] for s in a.ranked], abs=1e-9, nan_ok=True)
        top = _gain_groups(b)[0] if criterion == 'entropy' and b.ranked else frozenset()
        if len(top) > 1:   # a float tie at the top: either tied candidate may be named first
            assert a.ranked[0].index in top
            assert re.sub(r'candidate \d+', '#', _words(a.message)) == re.sub(
                r'candidate \d+', '#', _words(b.message))
        else:
            assert _words(a.message) == _words(b.message)


@settings(max_examples=150, deadline=None)
@given(twins())
def test_suggestions_without_candidates_rank_every_class_of_an_order_exactly(case):
    (ours, listed), instances, _, _, _ = case
    a, b = suggest(ours, [], 'ambiguity'), suggest(listed, [], 'ambiguity')
    if not ours.hypotheses.ambiguity().value:
        assert [s.expected_ambiguity for s in a.ranked + b.ranked] == [None] * len(
            a.ranked + b.ranked)
        return
    assert sorted(s.expected_ambiguity for s in a.ranked)[0] == min(
        s.expected_ambiguity for s in suggest(listed, instances, 'ambiguity').ranked)
    assert a.ranked[0].expected_ambiguity == b.ranked[0].expected_ambiguity


def _sizes_learner(noise: float = 0.0) -> IntentionLearner:
    """Return a learner of the shipped sizes example (size believed relevant: 0.9)."""
    config = {'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['type', 'colour', 'size'], 'noise': noise,
        'type': {'values': ['cube', 'ball']}, 'colour': {'values': ['red', 'green', 'blue']},
        'size': {'values': ['s', 'm', 'l', 'xl'], 'cart_set': 'interval',
                 'prior_relevant': 0.9}}}
    return primitives_config(config)['grip'].learner()


@pytest.mark.parametrize('size, expected', [
    (('m', 'l'), 'grip a green ball of size m to l'),
    (('s', 'm', 'l', 'xl'), 'grip a green ball of any size'),
    (('s', 'm', 'l'), 'grip a green ball of size at most l'),
    (('m', 'l', 'xl'), 'grip a green ball of size at least m'),
    (('m',), 'grip a green ball of size m'),
    (('s',), 'grip a green ball of size s'),
])
def test_an_interval_reads_as_a_range(size, expected):
    learner = _sizes_learner()
    members = (frozenset({'ball'}), frozenset({'green'}), frozenset(size))
    families = [c.family for c in learner.initial_space.cart_sets]
    assert cartesian_phrase(learner.primitive, members, 'type', families) == expected


def test_ranges_read_beside_wildcards_and_without_a_noun():
    learner = _sizes_learner()
    families = [c.family for c in learner.initial_space.cart_sets]
    everything = frozenset({'red', 'green', 'blue'})
    read = [cartesian_phrase(learner.primitive, members, noun, families) for members, noun in [
        ((frozenset({'ball'}), everything, frozenset({'m', 'l'})), 'type'),
        ((frozenset({'cube', 'ball'}), everything, frozenset({'l', 'xl'})), 'type'),
        ((frozenset({'ball'}), frozenset({'green'}), frozenset({'s', 'm'})), ''),
    ]]
    assert read == ['grip a ball of any colour and of size m to l',
                    'grip an object of any colour and of size at least l',
                    'grip with type ball and colour green and size at most m']
    # Without the families (or for any other family) the values read as a list, as before.
    assert cartesian_phrase(learner.primitive, (frozenset({'ball'}), frozenset({'green'}),
                                                frozenset({'m', 'l'})), 'type') == (
        'grip a green ball with size m or l')


def test_explanations_and_the_report_read_ranges():
    learner = _sizes_learner()
    learner.demonstrate({'type': 'ball', 'colour': 'green', 'size': 'm'})
    learner.demonstrate({'type': 'ball', 'colour': 'green', 'size': 'l'})
    assert learner.report().posterior.most_probable == 'grip a green ball of size m to l'
    found = explain(learner.posterior(), 4)
    assert [h.phrase for h in found.hypotheses][0] == 'grip a green ball of size m to l'
    assert all('size' in h.phrase and ' or l' not in h.phrase for h in found.hypotheses)
    assert [s.ordered for s in found.hypotheses[0].parameter_sets] == [False, False, True]
    assert sum(h.probability for h in found.hypotheses) < 1


def test_the_journal_fingerprint_records_the_family_and_the_order():
    from lfd_ambiguity.core.persistence.fingerprint import describe, differences, fingerprint
    config = {'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['type', 'size'], 'type': {'values': ['cube', 'ball']},
        'size': {'values': ['s', 'm', 'l', 'xl'], 'cart_set': 'interval'}}}
    ordered = describe(primitives_config(config)['grip'])
    assert ordered['parameters'][1] == {'name': 'size', 'values': ['s', 'm', 'l', 'xl'],
                                        'cart_set': 'interval'}
    config['grip']['size']['values'] = ['m', 's', 'l', 'xl']
    reordered = describe(primitives_config(config)['grip'])
    assert fingerprint(reordered) != fingerprint(ordered)
    assert [d.split(':')[0] for d in differences('grip', ordered, reordered)] == [
        'grip.size.values']
    del config['grip']['size']['cart_set']
    config['grip']['size']['values'] = ['s', 'm', 'l', 'xl']
    assert [d.split(':')[0] for d in differences('grip', ordered, describe(
        primitives_config(config)['grip']))] == ['grip.size.cart_set']


@settings(max_examples=150, deadline=None)
@given(st.integers(3, 14), st.sampled_from([0.05, 0.2, 0.6]), st.sampled_from([0.1, 0.5, 0.9]),
       st.lists(st.integers(0, 13), max_size=8))
def test_every_value_near_the_most_probable_one_is_kept_for_the_intent(
        n, noise, relevant, shown):
    from lfd_ambiguity.core.bayes.interval_sums import IntervalWeights
    from lfd_ambiguity.core.bayes.member_weights import Evidence
    values = _order(n)
    counts: dict = {}
    for k in shown:
        counts[values.values[k % n]] = counts.get(values.values[k % n], 0) + 1
    weights = IntervalWeights(IntervalFamily(values), relevant, Evidence(n, counts, noise))
    logs = [weights.measure(frozenset((v,)), frozenset()).log_total for v in values.values]
    top = max(logs)
    tolerance = 1e-9
    near = [v for v, m in zip(values.values, logs) if top - m <= tolerance * max(1.0, abs(top))]
    kept = weights.likely_values(list(values.values), tolerance)
    assert set(near) <= set(kept) and list(kept) == [v for v in values.values if v in kept]
    exact = oracles.weights(CartesianSpace(Primitive('p', (values,)), (CartSet(IntervalFamily(
        values)),)), [relevant], noise, [(v,) for v, c in counts.items() for _ in range(c)],
        exact=True)
    share = {v: sum(w for h, w in exact.items() if v in h[0]) for v in values.values}
    assert max(share, key=lambda v: share[v]) in kept       # the first exact maximum
