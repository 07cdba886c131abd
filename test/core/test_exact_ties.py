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

from fractions import Fraction

from hypothesis import given, settings
from lfd_ambiguity.core import primitives_config, TeachingSession
from lfd_ambiguity.core.acting.exact_posterior import ExactPosterior, symmetry_classes
import oracles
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
