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

"""Exact ties: every strategy ranks by exact values, equal ones by index (issue 12)."""

from collections import Counter
from fractions import Fraction

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import primitives_config, TeachingSession
from lfd_ambiguity.core.acting.exact_posterior import (as_fraction, ExactPosterior,
                                                       ExactWeights, RELATIVE_ERROR,
                                                       symmetry_classes)
from lfd_ambiguity.core.acting.explanations import explain
from lfd_ambiguity.core.acting.suggestions import suggest
from lfd_ambiguity.core.feedback.budget import check_deadline, ComplexityError
from lfd_ambiguity.core.feedback.hypothesis_search import best_by_bound
from lfd_ambiguity.core.spaces.hypothesis_spaces import CartesianSpace
import oracles
import pytest
from test_strategies import _choose, learners


def _explicit_x(prior_relevant: float = 0.8) -> TeachingSession:
    return TeachingSession(primitives_config({'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['x'],
        'x': {'values': ['a', 'b', 'c'], 'prior_relevant': prior_relevant,
              'cart_set': 'explicit', 'members': ['a', 'a, b, c', 'c', 'a, b', 'b']}}}))


def test_bayesian_breaks_an_exact_tie_by_index_not_by_float_rounding():
    # P(a) = P(b) = 1 - rho/3 = 11/15 exactly; the floats differ in the last place.
    session = _explicit_x()
    choice = session.choose('grip', [[('x', 'a')], [('x', 'b')], [('x', 'c')]], 'bayesian')
    assert choice.chosen_candidate == 0
    assert choice.ranking.order == (0, 1, 2)
    assert choice.ranking.confidence[0] == choice.ranking.confidence[1] == float(
        Fraction(11, 15))
    flipped = session.choose('grip', [[('x', 'b')], [('x', 'a')]], 'bayesian')
    assert flipped.chosen_candidate == 0 and flipped.ranking.order == (0, 1)


def test_without_candidates_and_in_the_intent_an_exact_tie_goes_to_the_first_value():
    session = _explicit_x()
    choice = session.choose('grip', strategy='bayesian')
    assert [p.value for p in choice.assignment] == ['a']
    assert choice.confidence == float(Fraction(11, 15))
    assert session.intent('grip').chosen == {'x': 'a'}


def test_exact_predictive_reads_the_configured_decimals():
    posterior = _explicit_x().learner('grip').posterior()
    exact = ExactPosterior(posterior)
    assert [exact.predictive((v,)) for v in 'abc'] == [
        Fraction(11, 15), Fraction(11, 15), Fraction(1, 3)]


def _exact_weights(learner, space, negatives) -> dict:
    """Weigh every hypothesis in fractions, as the learner's posterior should."""
    relevant = [learner.preference.relevance(p) for p in learner.primitive.parameters]
    return oracles.weights(space, relevant, learner.preference.noise,
                           list(learner.demonstrated.elements()), list(learner.confirmed),
                           negatives, exact=True)


@settings(max_examples=200, deadline=None)
@given(learners())
def test_exact_predictive_is_the_enumerated_fraction(case):
    learner, space, _, _, candidates, _, negatives = case
    exact_weights = _exact_weights(learner, space, negatives)
    if not exact_weights:
        return
    exact = ExactPosterior(learner.posterior())
    for x in candidates:
        assert exact.predictive(x) == oracles.predictive(space, exact_weights, x), x


@settings(max_examples=200, deadline=None)
@given(learners())
def test_bayesian_ranking_is_the_exact_order_ties_by_index(case):
    learner, space, _, _, candidates, _, negatives = case
    exact_weights = _exact_weights(learner, space, negatives)
    if not exact_weights:
        return
    p = [oracles.predictive(space, exact_weights, x) for x in candidates]
    choice = _choose(learner, 'bayesian', candidates)
    expected = sorted(range(len(candidates)), key=lambda k: (p[k] == 0, -p[k], k))
    assert list(choice.ranking.order) == expected
    assert choice.chosen_candidate == (expected[0] if p[expected[0]] else -1)


@settings(max_examples=200, deadline=None)
@given(learners())
def test_instances_of_one_symmetry_class_have_the_same_enumerated_predictive(case):
    # The shortcut that ranks exact ties at |V| = 10^4 without summing fractions.
    learner, space, _, _, candidates, _, negatives = case
    exact_weights = _exact_weights(learner, space, negatives)
    if not exact_weights:
        return
    posterior = learner.posterior()
    by_class: dict = {}
    for x, name in zip(candidates, symmetry_classes(posterior, candidates)):
        by_class.setdefault(name, set()).add(oracles.predictive(space, exact_weights, x))
    assert all(len(values) == 1 for values in by_class.values()), by_class


def _explicit_x_and_y() -> TeachingSession:
    return TeachingSession(primitives_config({'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['x', 'y'],
        'x': {'values': ['a', 'b', 'c'], 'prior_relevant': 0.8,
              'cart_set': 'explicit', 'members': ['a', 'a, b, c', 'c', 'a, b', 'b']},
        'y': {'values': ['p', 'q']}}}))


def test_bayesian_without_candidates_after_negatives_breaks_an_exact_tie_by_value_order():
    # (a, q) and (b, q) are both in the intention with probability 11/21 exactly; the floats
    # of the programme over the negatives made (b, q) look a rounding step likelier.
    session = _explicit_x_and_y()
    for negative in (('b', 'p'), ('a', 'p')):
        session.feedback('grip', [('x', negative[0]), ('y', negative[1])], False)
    choice = session.choose('grip', strategy='bayesian')
    assert [p.value for p in choice.assignment] == ['a', 'q']
    assert choice.confidence == float(Fraction(11, 21))
    assert session.intent('grip').chosen == {'x': 'a', 'y': 'q'}


def _first_key(learner):
    """Order instances as the search does: certain values first, then value-set order."""
    primitive = learner.primitive
    if not isinstance(learner.initial_space, CartesianSpace):
        return primitive.order_key
    certain = [set() for _ in primitive.parameters]
    for x in list(learner.confirmed) + (
            list(learner.demonstrated) if not learner.preference.noise else []):
        for k, value in enumerate(x):
            certain[k].add(value)
    return lambda x: tuple((value not in certain[k], primitive.value_sets[k].position(value))
                           for k, value in enumerate(x))


@settings(max_examples=200, deadline=None)
@given(learners())
def test_bayesian_without_candidates_is_the_first_of_the_enumerated_most_probable(case):
    learner, space, _, _, _, _, negatives = case
    exact_weights = _exact_weights(learner, space, negatives)
    if not exact_weights:
        return
    p = {x: oracles.predictive(space, exact_weights, x) for x in oracles.all_instances(space)}
    top = max(p.values())
    first = min((x for x in p if p[x] == top), key=_first_key(learner))
    choice = _choose(learner, 'bayesian', [])
    assert tuple(a.value for a in choice.assignment) == first
    assert choice.confidence == pytest.approx(float(top), abs=1e-12)


def test_suggest_by_entropy_ranks_equal_gains_by_index():
    # P(a) = P(b) = 11/15 and P(c) = 1/3: c splits best; a and b teach exactly as much.
    session = _explicit_x()
    result = session.suggest('grip', [[('x', v)] for v in 'acab'], 'entropy')
    assert [s.index for s in result.ranked] == [1, 0, 2, 3]
    gains = [s.information_gain_bits for s in result.ranked]
    assert gains[1] == gains[2] == gains[3] < gains[0]
    assert 'candidate 1 of 4' in result.message


@settings(max_examples=200, deadline=None)
@given(learners())
def test_suggest_by_entropy_is_the_exact_order_of_the_answers_entropy(case):
    # The answer is a function of the intention, so its information gain is H2(p): ordered
    # as q = min(p, 1 - p), a fraction; equal q tie (lower index first) and publish one gain.
    learner, space, _, _, candidates, _, negatives = case
    exact_weights = _exact_weights(learner, space, negatives)
    if not exact_weights:
        return
    q = [min(p, 1 - p) for p in (oracles.predictive(space, exact_weights, x)
                                 for x in candidates)]
    ranked = suggest(learner, candidates, 'entropy').ranked
    assert [s.index for s in ranked] == sorted(range(len(candidates)), key=lambda k: (-q[k], k))
    gains = {}
    for s in ranked:
        assert gains.setdefault(q[s.index], s.information_gain_bits) == s.information_gain_bits
    published = [s.information_gain_bits for s in ranked]
    assert published == sorted(published, reverse=True)


def _exact_sums_spend_the_budget(monkeypatch):
    """Make every sum in fractions (not the bounded one) run until the budget is spent."""
    measure = ExactWeights._measure

    def slow(self, required, forbidden):
        if not getattr(self, 'bounded', False):
            while True:
                check_deadline('the exact posterior')
        return measure(self, required, forbidden)
    monkeypatch.setattr(ExactWeights, '_measure', slow)


def test_an_exact_tie_past_the_budget_is_refused_not_ranked_by_float(monkeypatch):
    _exact_sums_spend_the_budget(monkeypatch)
    learner = _explicit_x().learner('grip')
    for strategy_candidates in ([('a',), ('b',)], []):
        with pytest.raises(ComplexityError) as refused:
            _choose(learner, 'bayesian', strategy_candidates)
        assert refused.value.reason == 'too_complex'
        assert 'compute budget' in str(refused.value) or 's; give' in str(refused.value)
        assert 'demonstrations that tell them apart' in str(refused.value)
    with pytest.raises(ComplexityError) as refused:
        suggest(learner, [('a',), ('b',), ('c',)], 'entropy')
    assert 'use the ambiguity criterion' in str(refused.value)
    intent = learner.intent()
    assert intent.chosen == {} and 'equally probable' in intent.note


def _past_the_count_cap() -> TeachingSession:
    """Leave 66 x 66 classes of values after a negative: more than the best instance tries."""
    values = [f'v{i}' for i in range(70)]
    session = TeachingSession(primitives_config({'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['x', 'y'], 'noise': 0.05,
        'x': {'values': values}, 'y': {'values': values}}}))
    for i in range(65):
        session.demonstrate('grip', [('x', values[i]), ('y', values[i + 1])])
    session.feedback('grip', [('x', 'v0'), ('y', 'v0')], False)
    return session


def test_each_near_tie_refusal_says_word_for_word_what_tied_and_the_way_out(monkeypatch):
    # What a peer reads (docs/acting.md quotes the first): one text per place that refuses.
    tied_values = ('2 values of 3 are equally probable to within 1e-09, and weighing them '
                   'exactly would take more than 0.2 s; give candidates, or demonstrations '
                   'that tell them apart')
    capped = _past_the_count_cap()
    _exact_sums_spend_the_budget(monkeypatch)
    learner = _explicit_x().learner('grip')
    after_negatives = _explicit_x_and_y()
    for negative in (('b', 'p'), ('a', 'p')):
        after_negatives.feedback('grip', [('x', negative[0]), ('y', negative[1])], False)
    refusals = {
        'grip: 2 candidates are equally probable to within 1e-09, and weighing them exactly '
        'would take more than the compute budget; give only one of them, or demonstrations '
        'that tell them apart': lambda: _choose(learner, 'bayesian', [('a',), ('b',)]),
        tied_values: lambda: _choose(learner, 'bayesian', []),
        'grip: 2 candidates teach equally much to within rounding, and weighing them exactly '
        'would take more than the compute budget; give only one of them, or use the '
        'ambiguity criterion': lambda: suggest(learner, [('a',), ('b',), ('c',)], 'entropy'),
        'the exact posterior would take more than the compute budget of 1 s; give candidates '
        'or demonstrations instead': lambda: after_negatives.choose('grip', strategy='bayesian'),
        'too many distinct values to find the most probable instance exactly; give '
        'candidates instead': lambda: capped.choose('grip', strategy='bayesian'),
    }
    for text, attempt in refusals.items():
        with pytest.raises(ComplexityError) as refused:
            attempt()
        assert (str(refused.value), refused.value.reason) == (text, 'too_complex')
    assert learner.intent().note == tied_values


def test_the_support_search_never_skips_a_score_a_rounding_step_above_the_best():
    # Candidate 1 beats candidate 0 by 10^-15: as floats within the old slack, "at most a tie".
    scores = [Fraction(1, 2), Fraction(1, 2) + Fraction(1, 10 ** 15)]
    bounds = [Fraction(3, 5), scores[1]]
    best, score = best_by_bound([0, 1], bounds.__getitem__, scores.__getitem__)
    assert (best, score) == (1, scores[1])


@settings(max_examples=200, deadline=None)
@given(learners())
def test_the_bounded_sums_are_within_their_error_of_the_enumerated_fractions(case):
    # What lets near-ties be ordered without fractions: every bound holds the exact value.
    learner, space, _, _, candidates, _, negatives = case
    exact_weights = _exact_weights(learner, space, negatives)
    if not exact_weights:
        return
    bounded = ExactPosterior(learner.posterior(), bounded=True)
    z = as_fraction(bounded.normaliser())
    for x in candidates:
        p = oracles.predictive(space, exact_weights, x)
        approx = as_fraction(bounded.mass(x)) / z
        assert abs(approx - p) <= 4 * RELATIVE_ERROR * p, x


def test_a_value_shown_more_often_wins_a_float_tie_among_a_thousand_values():
    # With noise, v2 (9 demonstrations) is likelier than v1 (8), but both floats are 1.0 and
    # the fractions over 1 000 values exceeded the budget: the float order named v1.
    values = [f'v{i}' for i in range(1000)]
    session = TeachingSession(primitives_config({'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['x', 'y'], 'noise': 0.05,
        'x': {'values': values}, 'y': {'values': ['p', 'q']}}}))
    for value, times in (('v1', 8), ('v2', 9)):
        for _ in range(times):
            session.demonstrate('grip', [('x', value), ('y', 'p')])
    posterior = session.learner('grip').posterior()
    shown = [('v1', 'p'), ('v2', 'p')]
    assert [posterior.predictive(x) for x in shown] == [1.0, 1.0]
    choice = session.choose('grip', [[('x', v), ('y', y)] for v, y in shown], 'bayesian')
    assert choice.chosen_candidate == 1 and choice.ranking.order == (1, 0)
    alone = session.choose('grip', strategy='bayesian')
    assert [p.value for p in alone.assignment] == ['v2', 'p']
    assert session.intent('grip').chosen == {'x': 'v2', 'y': 'p'}
    ranked = session.suggest('grip', [[('x', v), ('y', y)] for v, y in shown], 'entropy').ranked
    assert [s.index for s in ranked] == [0, 1]   # v1, less certain, teaches more
    bounded = ExactPosterior(posterior, bounded=True)
    first, second = (as_fraction(bounded.mass(x)) for x in shown)
    assert second > first * (1 + 4 * RELATIVE_ERROR)   # v2 is likelier, beyond any rounding


def _explained_key(space, explanation) -> tuple:
    if isinstance(space, CartesianSpace):
        return tuple(frozenset(s.values) for s in explanation.parameter_sets)
    return (frozenset(explanation.instances),)


@settings(max_examples=200, deadline=None)
@given(learners(), st.integers(1, 8))
def test_explanations_rank_by_exact_weight_and_equal_ones_publish_one_probability(case, limit):
    learner, space, _, _, _, _, negatives = case
    exact_weights = _exact_weights(learner, space, negatives)
    if not exact_weights:
        return
    total = sum(exact_weights.values())
    listed = explain(learner.posterior(), limit).hypotheses
    weights = [exact_weights[_explained_key(space, e)] for e in listed]
    assert weights == sorted(weights, reverse=True)
    assert len(listed) == min(limit, sum(1 for w in exact_weights.values() if w))
    left_out = Counter(w for w in exact_weights.values() if w) - Counter(weights)
    assert all(w <= weights[-1] for w in left_out)   # the cut keeps the heaviest
    published = [e.probability for e in listed]
    assert published == sorted(published, reverse=True)
    for w, p in zip(weights, published):
        assert p == pytest.approx(float(w / total), rel=1e-9)
        assert p == published[weights.index(w)]   # equal weights, one probability


def test_the_two_middle_sizes_of_an_even_interval_tie_by_their_mirror_image():
    # Reversing the order maps ranges onto ranges: s499 and s500 of 1 000 weigh the same, with
    # no sum over the half million ranges (which the budget would refuse).
    session = TeachingSession(primitives_config({'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['x', 'size'], 'x': {'values': ['a', 'b']},
        'size': {'values': [f's{i}' for i in range(1000)], 'cart_set': 'interval'}}}))
    assert session.intent('grip').chosen == {'x': 'a', 'size': 's499'}
    choice = session.choose('grip', strategy='bayesian')
    assert [p.value for p in choice.assignment] == ['a', 's499']
    tied = session.choose('grip', [[('x', 'a'), ('size', s)] for s in ('s500', 's499')],
                          'bayesian')
    assert tied.chosen_candidate == 0 and tied.ranking.order == (0, 1)
    assert tied.ranking.confidence[0] == tied.ranking.confidence[1]


def test_probabilities_below_the_smallest_float_still_rank_and_are_acceptable():
    # After 1 100 demonstrations of a, any hypothesis holding b or c is below 10^-300: both
    # floats were 0.0, so the two tied by index and neither was acceptable.
    session = TeachingSession(primitives_config({'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['x'], 'noise': 0.05,
        'x': {'values': ['a', 'b', 'c', 'd']}}}))
    session.demonstrate('grip', [('x', 'b')])
    for _ in range(1100):
        session.demonstrate('grip', [('x', 'a')])
    learner = session.learner('grip')
    weights = _exact_weights(learner, learner.initial_space, [])
    p = [oracles.predictive(learner.initial_space, weights, (v,)) for v in 'cb']
    assert 0 < p[0] < p[1] < Fraction(1, 10 ** 300)
    choice = session.choose('grip', [[('x', 'c')], [('x', 'b')]], 'bayesian')
    assert choice.ranking.order == (1, 0) and choice.chosen_candidate == 1
    assert choice.ranking.acceptable == (True, True)
    ranked = session.suggest('grip', [[('x', 'c')], [('x', 'b')]], 'entropy').ranked
    assert [s.index for s in ranked] == [1, 0]   # b is less unlikely: its answer teaches more
