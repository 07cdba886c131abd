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

"""Near-ties found one way on every scale: the same as the three ways they replace."""

from fractions import Fraction
import math

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core.acting.exact_posterior import near_ties as old_near_ties
from lfd_ambiguity.core.bayes.ties import near_best, near_ties, TIE_TOLERANCE


def _old_intent_near(masses):
    """Find the intent's near-ties of log masses as intents._first_best did."""
    top = max(masses)
    return [k for k, m in enumerate(masses) if top - m <= TIE_TOLERANCE * max(1.0, abs(top))]


def _old_posterior_near(probabilities):
    """Find the best instance's near-ties as posterior._near_best's filter did."""
    top = max(probabilities)
    return [k for k, p in enumerate(probabilities)
            if p >= top - TIE_TOLERANCE * abs(top) and (p > 0 or top == 0)]


def _old_explanation_ties(edge, beyond):
    """Count the hypotheses past the cut that tie its edge, as explanations did."""
    return sum(1 for p in beyond if edge - p <= TIE_TOLERANCE * edge)


def _around(base: float, steps: list[int]) -> list[float]:
    """Values a few tolerances (and rounding steps) around ``base``: near-ties and not."""
    return [base * (1 + s * TIE_TOLERANCE / 4) if s % 3 else math.nextafter(base, s)
            for s in steps]


probabilities = st.one_of(
    st.lists(st.floats(0, 1), min_size=1, max_size=12),
    st.builds(_around, st.floats(1e-300, 1),
              st.lists(st.integers(-9, 9), min_size=1, max_size=12)),
    st.lists(st.sampled_from([0.0, 1.0, 0.5, 11 / 15, 1 - 1e-10]), min_size=1, max_size=8))
logs = st.one_of(
    st.lists(st.floats(-1e6, 0), min_size=1, max_size=12),
    st.builds(lambda base, steps: [base + s * TIE_TOLERANCE / 4 * max(1, abs(base))
                                   for s in steps],
              st.floats(-1e4, 0), st.lists(st.integers(-9, 9), min_size=1, max_size=12)))


@settings(max_examples=2000, deadline=None)
@given(probabilities)
def test_near_ties_of_probabilities_are_the_old_groups(values):
    assert near_ties(values) == old_near_ties(values)
    exact = [Fraction(v) for v in values]
    assert near_ties(exact) == old_near_ties(exact)


@settings(max_examples=2000, deadline=None)
@given(probabilities)
def test_near_best_of_probabilities_is_the_old_best_instance_filter(values):
    # The old filter rounded top - TIE_TOLERANCE x top before comparing: within a rounding
    # step of that edge it may call the other way (the edge itself is a tolerance, not a tie).
    top = max(values)
    same = [k for k, p in enumerate(values) if not _on_the_edge(p, top)]
    assert [k for k in near_best(values) if k in same] == [
        k for k in _old_posterior_near(values) if k in same]


def _on_the_edge(p: float, top: float) -> bool:
    """Tell whether ``p`` lies within a few rounding steps of top - TIE_TOLERANCE x top."""
    edge = Fraction(top) - Fraction(TIE_TOLERANCE) * Fraction(top)
    return abs(Fraction(p) - edge) <= 4 * Fraction(math.ulp(top))


@settings(max_examples=2000, deadline=None)
@given(logs)
def test_near_best_of_log_masses_is_the_old_intent_filter(masses):
    assert near_best(masses, 'log') == _old_intent_near(masses)


@settings(max_examples=2000, deadline=None)
@given(probabilities)
def test_near_best_past_the_cut_counts_the_old_explanation_ties(values):
    edge, beyond = max(values), sorted(values, reverse=True)[1:]
    assert len(near_best([edge] + beyond)) - 1 == _old_explanation_ties(edge, beyond)
