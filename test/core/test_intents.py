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

"""The intent of a primitive (intent/<primitive>): from the report, against enumeration."""

import math

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import LfdError, primitives_config, TeachingSession
from lfd_ambiguity.core.acting.intents import factorised_best_instance
from lfd_ambiguity.core.bayes.preference import Preference
from lfd_ambiguity.core.learner import IntentionLearner
from lfd_ambiguity.core.spaces.hypothesis_spaces import CartesianSpace
import oracles
import pytest
from test_feedback_exact import _initial, small_spaces


def paper_session(grip_config: dict) -> TeachingSession:
    session = TeachingSession(primitives_config(grip_config))
    for colour in ('green', 'red', 'blue'):   # 21 -> 8 -> 4 -> 2
        session.demonstrate('grip', {'type': 'ball', 'colour': colour})
    return session


def test_after_green_red_and_blue_balls_the_intent_is_a_ball_of_any_colour(grip_config):
    session = paper_session(grip_config)
    intent, report = session.intent('grip'), session.report('grip')
    assert report.ambiguity.value == 2
    assert intent.primitive == 'grip' and intent.note == ''
    assert intent.hypothesis == 'grip a ball of any colour' == report.posterior.most_probable
    assert intent.confidence == report.posterior.most_probable_probability
    assert intent.acceptable == {'type': ('ball',), 'colour': ('red', 'blue', 'green')}
    assert intent.chosen == {'type': 'ball', 'colour': 'red'}   # all certain: the first


def test_before_any_demonstration_the_intent_chooses_acceptable_values(grip_config):
    session = TeachingSession(primitives_config(grip_config))
    intent = session.intent('grip')
    assert intent.hypothesis == session.report('grip').posterior.most_probable != ''
    assert intent.confidence == session.report('grip').posterior.most_probable_probability
    assert set(intent.chosen) == set(intent.acceptable) == {'type', 'colour'}
    for name, accepted in intent.acceptable.items():
        assert intent.chosen[name] in accepted


def test_the_intent_is_kept_until_the_state_changes(grip_config):
    session = paper_session(grip_config)
    kept = session.intent('grip')
    assert session.intent('grip') is kept
    session.demonstrate('grip', {'type': 'cube', 'colour': 'red'})
    changed = session.intent('grip')
    assert changed is not kept
    assert changed.acceptable['type'] == ('cube', 'ball')


def test_an_unknown_primitive_has_no_intent(grip_config):
    session = TeachingSession(primitives_config(grip_config))
    with pytest.raises(LfdError, match='primitive'):
        session.intent('wave')


def test_without_a_posterior_the_intent_says_why_and_has_no_confidence(grip_config):
    grip_config['grip']['colour']['values'] = [f'c{k}' for k in range(20_001)]
    learner = primitives_config(grip_config)['grip'].learner()
    intent = learner.intent()
    assert not learner.report().posterior.available
    assert intent.note == learner.report().posterior.note != ''
    assert (intent.hypothesis, intent.acceptable, intent.chosen, intent.confidence) == (
        '', {}, {}, 0.0)


@st.composite
def learners(draw, negatives_ok: bool = True):
    """Draw a small space, a preference and a learner taught demonstrations and feedback."""
    space, demos, negatives, instances = draw(small_spaces())
    initial = _initial(space)
    parameters = space.primitive.parameters
    relevant = {p: draw(st.sampled_from([0.1, 0.5, 0.9])) for p in parameters}
    noise = draw(st.sampled_from([0.0, 0.0, 0.1, 0.4]))
    learner = IntentionLearner(space.primitive, initial, preference=Preference(noise, relevant))
    confirmed = draw(st.lists(st.sampled_from(instances), max_size=2))
    taught = {'demonstrations': [], 'confirmed': [], 'negatives': []}
    steps = [('demonstrations', d) for d in demos + draw(st.lists(
        st.sampled_from(demos), max_size=3) if demos else st.just([]))]
    steps += [('confirmed', c) for c in confirmed]
    steps += [('negatives', n) for n in negatives] if negatives_ok else []
    for kind, x in steps:
        pairs = dict(zip(parameters, x))
        try:
            if kind == 'demonstrations':
                learner.demonstrate(pairs)
            else:
                learner.feedback(pairs, kind == 'confirmed')
        except LfdError:
            continue
        taught[kind].append(x)
    truth = oracles.weights(initial, [relevant[p] for p in parameters], noise,
                            taught['demonstrations'], taught['confirmed'], taught['negatives'])
    return learner, truth, initial, instances


@settings(max_examples=250, deadline=None)
@given(learners())
def test_the_intent_is_the_enumerated_most_probable_hypothesis(case):
    learner, truth, space, instances = case
    intent = learner.intent()
    if not truth or intent.note:   # no posterior, or a best-instance search that gave up
        assert intent.note and (intent.confidence, intent.chosen) == (0.0, {})
        return
    total = sum(truth.values())
    assert intent.confidence == pytest.approx(max(truth.values()) / total, abs=1e-9)
    values = [v.values for v in learner.primitive.value_sets]
    if isinstance(space, CartesianSpace):
        hypothesis = tuple(frozenset(intent.acceptable[v.parameter])
                           for v in learner.primitive.value_sets)
        assert truth[hypothesis] / total == pytest.approx(intent.confidence, abs=1e-9)
    best, _ = learner.posterior().best_instance()
    for k, name in enumerate(learner.primitive.parameters):
        accepted = intent.acceptable[name]
        assert list(accepted) == [x for x in values[k] if x in accepted]   # value-set order
        assert intent.chosen[name] == (best[k] if best[k] in accepted else accepted[0])


@settings(max_examples=300, deadline=None)
@given(learners(negatives_ok=False))
def test_the_factorised_best_instance_is_the_posteriors_and_the_enumerated_best(case):
    learner, truth, space, instances = case
    if not truth or not isinstance(space, CartesianSpace):
        return
    best = factorised_best_instance(learner.posterior().factors)
    assert best == learner.posterior().best_instance()[0]
    exact = {x: oracles.predictive(space, truth, x) for x in instances}
    assert exact[best] == pytest.approx(max(exact.values()), abs=1e-9)
    assert math.isclose(learner.posterior().predictive(best), exact[best], abs_tol=1e-9)


@settings(max_examples=200, deadline=None)
@given(learners(negatives_ok=False))
def test_the_factorised_best_instance_is_the_first_exact_maximum_of_the_predictive(case):
    learner, truth, space, instances = case
    if not truth or not isinstance(space, CartesianSpace):
        return
    parameters = learner.primitive.parameters
    demonstrations = [x for x, times in learner.demonstrated.items() for _ in range(times)]
    exact = oracles.weights(space, [learner.preference.relevance(p) for p in parameters],
                            learner.preference.noise, demonstrations, learner.confirmed,
                            exact=True)
    total = sum(exact.values())
    mass = {x: sum(w for h, w in exact.items() if oracles.contains(space, h, x)) / total
            for x in instances}
    top = max(mass.values())
    factors = learner.posterior().factors
    # Ties: certain values (demonstrated without noise, or confirmed) first, then value order.
    first = min((x for x in instances if mass[x] == top), key=lambda x: tuple(
        (v not in f.hard, f.family.value_set.position(v)) for f, v in zip(factors.factors, x)))
    assert factorised_best_instance(factors) == first


def test_a_noisy_intent_over_ten_thousand_values_takes_the_first_most_shown_value():
    values = [f'v{k}' for k in range(10_000)]
    config = {'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['type', 'colour'], 'noise': 0.05,
        'type': {'values': values},
        'colour': {'values': ['red', 'green'], 'cart_set': 'value_or_wildcard'}}}
    learner = primitives_config(config)['grip'].learner()
    assert learner.intent().chosen == {'type': 'v0', 'colour': 'red'}   # nothing shown yet
    for shown, colour in (('v5', 'green'), ('v3', 'red'), ('v5', 'green'), ('v3', 'red'),
                          ('v7', 'green')):
        learner.demonstrate({'type': shown, 'colour': colour})
    intent = learner.intent()
    assert intent.chosen == {'type': 'v3', 'colour': 'green'}   # v3, v5 twice; green 3 times
    assert intent.note == ''
