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

"""Choose strategies, teacher feedback and suggestions through the learner, against enumeration."""

from fractions import Fraction

from hypothesis import assume, given, settings, strategies as st
from lfd_ambiguity.core import IntentionLearner, LfdError
from lfd_ambiguity.core.acting.strategies import choose_with
from lfd_ambiguity.core.acting.suggestions import suggest
from lfd_ambiguity.core.bayes.preference import Preference
import oracles
import pytest
from test_feedback_exact import _initial, small_spaces


@st.composite
def learners(draw):
    """Draw a learner taught random demonstrations and feedback, with the oracle's view."""
    space, demos, negatives, instances = draw(small_spaces())
    initial = _initial(space)
    primitive = space.primitive
    relevant = {p: draw(st.sampled_from([0.2, 0.5, 0.8])) for p in primitive.parameters}
    noise = draw(st.sampled_from([0.0, 0.0, 0.2]))
    learner = IntentionLearner(primitive, initial, preference=Preference(noise, relevant))
    for d in demos:
        learner.demonstrate(primitive.named(d))
    confirmed = [c for c in draw(st.lists(st.sampled_from(instances), max_size=2))
                 if c not in negatives]
    for c in confirmed:
        learner.feedback(primitive.named(c), True)
    for n in negatives:
        learner.feedback(primitive.named(n), False)
    positives = demos + confirmed
    truth = oracles.hypotheses(initial, positives, negatives)
    weights = oracles.weights(initial, [relevant[p] for p in primitive.parameters], noise,
                              demos, confirmed, negatives)
    candidates = draw(st.lists(st.sampled_from(instances), min_size=1, max_size=4))
    return learner, initial, truth, weights, candidates, positives, negatives


def _choose(learner, strategy, candidates):
    return choose_with(strategy, learner.hypotheses, learner.positives, learner.posterior,
                       candidates)


@settings(max_examples=200, deadline=None)
@given(learners())
def test_support_strategy_ranks_by_the_enumerated_share(case):
    learner, space, truth, _, candidates, _, _ = case
    assume(truth)
    shares = [Fraction(sum(oracles.contains(space, h, x) for h in truth), len(truth))
              for x in candidates]
    choice = _choose(learner, 'support', candidates)
    assert choice.success and choice.strategy == 'support'
    assert [confidence for _, confidence, _ in choice.ranking.scores()] == sorted(
        (float(s) for s in shares), key=lambda s: -s)
    assert list(choice.ranking.confidence) == [float(s) for s in shares]
    best = max(range(len(candidates)), key=lambda k: (shares[k], -k))
    assert choice.chosen_candidate == (best if shares[best] else -1)


@settings(max_examples=200, deadline=None)
@given(learners())
def test_most_specific_accepts_only_the_smallest_remaining_hypothesis(case):
    learner, space, truth, _, candidates, positives, _ = case
    assume(truth)
    choice = _choose(learner, 'most_specific', candidates)
    assert choice.success
    if not positives:
        assert choice.chosen_candidate == -1 and 'nothing demonstrated' in choice.message
        return
    smallest = min(oracles.size_of(space, h) for h in truth)
    finds = [h for h in truth if oracles.size_of(space, h) == smallest]
    accepted = {k for k, _, acceptable in choice.ranking.scores() if acceptable}
    # With ties (explicit families) the strategy picks one of the smallest hypotheses.
    assert any(accepted == {k for k, x in enumerate(candidates) if oracles.contains(space, h, x)}
               for h in finds)
    assert (choice.chosen_candidate == -1) == (not accepted)


@settings(max_examples=200, deadline=None)
@given(learners())
def test_bayesian_strategy_uses_the_enumerated_posterior_predictive(case):
    learner, space, _, weights, candidates, _, _ = case
    choice = _choose(learner, 'bayesian', candidates)
    if not weights:
        assert not choice.success and 'no hypothesis is consistent' in choice.message
        return
    exact = [oracles.predictive(space, weights, x) for x in candidates]
    assert sorted(choice.ranking.order) == list(range(len(candidates)))
    assert list(choice.ranking.confidence) == pytest.approx(exact, abs=1e-9)
    if max(exact) > 1e-9:
        assert exact[choice.chosen_candidate] == pytest.approx(max(exact), abs=1e-9)
    no_candidates = _choose(learner, 'bayesian', [])
    assert no_candidates.confidence == pytest.approx(max(
        oracles.predictive(space, weights, x) for x in oracles.all_instances(space)), abs=1e-9)


@settings(max_examples=150, deadline=None)
@given(learners())
def test_suggestions_match_enumerated_expectations(case):
    learner, space, truth, weights, candidates, positives, negatives = case
    assume(truth)
    ranked = suggest(learner, candidates, 'ambiguity').ranked
    for s in ranked:
        x = candidates[s.index]
        shown = sum(oracles.contains(space, h, x) for h in truth)
        wrong = len(truth) - shown
        assert (s.ambiguity_if_shown.value, s.ambiguity_if_wrong.value) == (shown, wrong)
        assert s.expected_ambiguity == Fraction(shown ** 2 + wrong ** 2, len(truth))
    assert [s.expected_ambiguity for s in ranked] == sorted(s.expected_ambiguity for s in ranked)
    if not weights:
        return
    by_entropy = suggest(learner, candidates, 'entropy').ranked
    h0 = oracles.entropy_bits(weights)
    demos = list(learner.demonstrated.elements())
    parameters = learner.primitive.parameters
    relevant = [learner.preference.relevance(p) for p in parameters]
    confirmed = list(learner.confirmed)
    for s in by_entropy:
        x = candidates[s.index]
        p = oracles.predictive(space, weights, x)
        yes = oracles.weights(space, relevant, learner.preference.noise, demos,
                              confirmed + [x], negatives) if p > 0 else {}
        no = oracles.weights(space, relevant, learner.preference.noise, demos, confirmed,
                             list(negatives) + [x]) if p < 1 else {}
        expected = (p * oracles.entropy_bits(yes) if yes else 0.0) + (
            (1 - p) * oracles.entropy_bits(no) if no else 0.0)
        assert s.information_gain_bits == pytest.approx(h0 - expected, abs=1e-7)
        assert s.information_gain_bits >= -1e-9   # an answer never hurts in expectation
    gains = [s.information_gain_bits for s in by_entropy]
    assert gains == sorted(gains, reverse=True)


def test_contradicting_feedback_is_refused_and_changes_nothing(grip_config):
    from lfd_ambiguity.core import primitives_config
    learner = primitives_config(grip_config)['grip'].learner()
    learner.demonstrate({'type': 'ball', 'colour': 'green'})
    learner.feedback({'type': 'ball', 'colour': 'red'}, False)
    before = learner.report()
    for pairs, correct, reason in [
            ({'type': 'ball', 'colour': 'green'}, False, 'contradicts_demonstration'),
            ({'type': 'ball', 'colour': 'red'}, True, 'contradicts_feedback'),
            ({'type': 'ball', 'colour': 'purple'}, False, 'unknown_value')]:
        with pytest.raises(LfdError) as raised:
            learner.feedback(pairs, correct)
        assert raised.value.reason == reason
    with pytest.raises(LfdError) as raised:
        learner.demonstrate({'type': 'ball', 'colour': 'red'})
    assert raised.value.reason == 'contradicts_feedback'
    assert 'marked wrong' in str(raised.value)
    assert learner.report() == before
    assert (before.negative_feedback, before.negatives, before.ambiguity.value) == (1, 1, 4)
