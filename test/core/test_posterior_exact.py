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

"""The posterior's closed forms against brute-force enumeration of small spaces."""

import math

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core.bayes.posterior import Observations, Posterior, PosteriorUnavailable
from lfd_ambiguity.core.bayes.preference import Preference
import oracles
import pytest
from test_feedback_exact import _initial, small_spaces


@st.composite
def posterior_cases(draw):
    """Draw a small space with random priors, noise, repeated demonstrations, feedback."""
    space, demos, negatives, instances = draw(small_spaces())
    initial = _initial(space)
    parameters = space.primitive.parameters
    relevant = {p: draw(st.sampled_from([0.1, 0.5, 0.9])) for p in parameters}
    noise = draw(st.sampled_from([0.0, 0.0, 0.1, 0.4]))
    repeats = draw(st.lists(st.sampled_from(demos), max_size=3)) if demos else []
    confirmed = draw(st.lists(st.sampled_from(instances), max_size=2))
    confirmed = [c for c in confirmed if c not in negatives]
    demonstrations = demos + repeats
    counts = {}
    for d in demonstrations:
        counts[d] = counts.get(d, 0) + 1
    posterior = Posterior(space.primitive, initial, Preference(noise, relevant),
                          Observations(counts, frozenset(confirmed), frozenset(negatives)))
    truth = oracles.weights(initial, [relevant[p] for p in parameters], noise, demonstrations,
                            confirmed, negatives)
    return posterior, truth, initial, instances


@settings(max_examples=250, deadline=None)
@given(posterior_cases())
def test_entropy_and_predictive_match_enumeration(case):
    posterior, truth, space, instances = case
    if not truth:
        with pytest.raises(PosteriorUnavailable):
            posterior.entropy_bits()
        return
    assert posterior.entropy_bits() == pytest.approx(oracles.entropy_bits(truth), abs=1e-9)
    assert posterior.normaliser.log_total == pytest.approx(math.log(sum(truth.values())),
                                                           rel=1e-9, abs=1e-9)
    for x in instances:
        assert posterior.predictive(x) == pytest.approx(
            oracles.predictive(space, truth, x), abs=1e-9), x


@settings(max_examples=250, deadline=None)
@given(posterior_cases(), st.integers(1, 6))
def test_top_hypotheses_are_the_enumerated_most_probable(case, limit):
    posterior, truth, space, instances = case
    if not truth:
        return
    total = sum(truth.values())
    found = posterior.top(limit)
    assert not found.truncated
    expected = sorted((w / total for w in truth.values()), reverse=True)[:limit]
    got = [posterior.probability(score) for score, _ in found.hypotheses]
    assert got == pytest.approx(expected, abs=1e-9)
    for score, members in found.hypotheses:
        assert truth[members] / total == pytest.approx(posterior.probability(score), abs=1e-9)


@settings(max_examples=150, deadline=None)
@given(posterior_cases())
def test_best_instance_has_the_highest_predictive(case):
    posterior, truth, space, instances = case
    if not truth:
        return
    best, probability = posterior.best_instance()
    exact = {x: oracles.predictive(space, truth, x) for x in instances}
    assert probability == pytest.approx(max(exact.values()), abs=1e-9)
    assert exact[best] == pytest.approx(probability, abs=1e-9)
