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

"""Closed-form sums over sizes past M: noise-free members avoiding forbidden values."""

from fractions import Fraction
from itertools import islice
import math

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core.bayes.member_weights import Evidence, log_factorials, PowerSetWeights
from lfd_ambiguity.core.bayes.tail_sums import avoiding_size_sum, tail_start
from lfd_ambiguity.core.spaces.value_sets import ValueSet
import oracles
import pytest


def _log(x: Fraction) -> float:
    return math.log(x.numerator) - math.log(x.denominator)


@settings(max_examples=40, deadline=None)
@given(universe=st.sampled_from([90, 300, 1000]), base=st.integers(0, 4),
       forbidden=st.integers(1, 3), extra=st.integers(0, 6),
       relevant=st.sampled_from([0.1, 0.5, 0.9]))
def test_the_members_avoiding_forbidden_values_sum_to_the_exact_rational_sum(
        universe, base, forbidden, extra, relevant):
    n = base + extra if base else 0       # every demonstration on a base value
    got = avoiding_size_sum(universe, relevant, base, forbidden, n)
    assert got is not None      # M = 16 leaves a tail in every universe here
    others = universe - base - forbidden
    classes = [(math.comb(others, s - base), oracles._power_set_prior(
        universe, s, Fraction(relevant)) * Fraction(1, s ** n))
        for s in range(max(base, 1), universe - forbidden + 1)]
    total = sum(c * w for c, w in classes)
    mean = sum(float(c * w / total) * _log(w) for c, w in classes)
    assert abs(got.log_total - _log(total)) <= 1e-10
    assert abs(got.mean_log - mean) <= 1e-10 * max(1.0, abs(mean))


def test_no_closed_form_without_a_tail_or_forbidden_value():
    assert tail_start(20, 5) is None and avoiding_size_sum(20, 0.5, 4, 1, 6) is None
    assert avoiding_size_sum(1000, 0.5, 4, 0, 6) is None    # nothing forbidden: size_sums'


@pytest.mark.parametrize('universe', [200, 3000])
def test_a_wrong_verdicts_forbidden_values_are_measured_and_streamed_as_the_grid(
        universe, monkeypatch):
    values = ValueSet('p', tuple(f'v{k}' for k in range(universe)))
    evidence = Evidence(universe, {'v0': 2, 'v3': 1, 'v7': 1}, 0.0)
    weights = PowerSetWeights(universe, lambda: values.values, 0.4, evidence)
    required, forbidden = frozenset({'v0', 'v1'}), frozenset({'v2', 'v9', 'v20'})

    def no_grid(*args):
        raise AssertionError('the (count inside, size) grid was built')
    monkeypatch.setattr(PowerSetWeights, '_compute_grid', no_grid)
    got = weights.measure(required, forbidden)
    first = list(islice(weights.stream(required, forbidden), 40))
    monkeypatch.undo()
    monkeypatch.setattr(PowerSetWeights, '_closed_base', lambda self, r, x: None)   # the grid
    grid = weights.with_evidence(evidence)
    expected = grid.measure(required, forbidden)
    assert abs(got.log_total - expected.log_total) <= 1e-10
    assert abs(got.mean_log - expected.mean_log) <= 1e-10 * abs(expected.mean_log)
    assert first == list(islice(grid.stream(required, forbidden), 40))
    assert all(not m & forbidden and m >= required | {'v3', 'v7'} for _, m in first)


def test_the_size_tables_log_factorials_are_within_a_few_ulps_at_ten_thousand():
    table = log_factorials(10_000)
    worst = max(abs(float(table[k]) - math.lgamma(k + 1)) / math.ulp(max(1.0, table[k]))
                for k in range(0, 10_001, 7))
    assert worst <= 4       # a cumulative sum of logs drifts by tens of ulps here


def test_the_benchmarks_forbidden_value_sum_is_kept_and_the_exact_rational_sum():
    """Nine base values, one forbidden, 12 demonstrations: a head of 119 sizes, then the tail."""
    universe, base, forbidden, n, relevant = 2000, 9, 1, 12, 0.5
    avoiding_size_sum.cache_clear()
    got = avoiding_size_sum(universe, relevant, base, forbidden, n)
    assert avoiding_size_sum(universe, relevant, base, forbidden, n) is got   # kept
    assert tail_start(universe, base + forbidden) == 128
    others = universe - base - forbidden
    classes = [(math.comb(others, s - base), oracles._power_set_prior(
        universe, s, Fraction(relevant)) * Fraction(1, s ** n))
        for s in range(base, universe - forbidden + 1)]
    total = sum(c * w for c, w in classes)
    mean = sum(float(c * w / total) * _log(w) for c, w in classes)
    assert abs(got.log_total - _log(total)) <= 1e-10
    assert abs(got.mean_log - mean) <= 1e-10 * abs(mean)
