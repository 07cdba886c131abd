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

"""The noisy power-set sums by size (no grid) against exact rationals and the grid itself."""

from fractions import Fraction
import math
from unittest import mock

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core.bayes import noisy_sums, tail_sums
from lfd_ambiguity.core.bayes.member_weights import PowerSetWeights
from lfd_ambiguity.core.bayes.noisy_sums import (most_shown_first, noisy_heaviest,
                                                 noisy_size_sum, subset_table)
from lfd_ambiguity.core.bayes.posterior_factors import PowerSetFactor
from lfd_ambiguity.core.bayes.preference import Preference
from lfd_ambiguity.core.learner import IntentionLearner
from lfd_ambiguity.core.spaces.cart_sets import CartSet, PowerSetFamily
from lfd_ambiguity.core.spaces.hypothesis_spaces import CartesianSpace
from lfd_ambiguity.core.spaces.value_sets import Primitive, ValueSet
import oracles
import pytest


def _log(x: Fraction) -> float:
    """Return the natural log of a positive fraction of any size (no float underflow)."""
    return math.log(x.numerator) - math.log(x.denominator)


def exact_sums(universe: int, relevant: float, noise: float, hard: dict, free: list[int]
               ) -> tuple[float, float]:
    """Return log Z and the mean log weight of the members holding ``hard``, in fractions."""
    values = ValueSet('p', tuple(f'v{k}' for k in range(universe)))
    shown = [v for v, c in hard.items() for _ in range(c)]
    shown += [values.values[len(hard) + k] for k, c in enumerate(free) for _ in range(c)]
    names = frozenset(values.values[:len(hard)])
    classes = [(number, w) for held, number, w in oracles.parameter_classes(
        PowerSetFamily(values), relevant, noise, shown, names) if held == names and w]
    total = sum(number * w for number, w in classes)
    mean = sum(float(number * w / total) * _log(w) for number, w in classes)
    return _log(total), mean


def test_the_subset_table_counts_subsets_by_demonstrations_held():
    table = subset_table((1, 1, 2))
    assert table[0].tolist() == [1, 0, 0, 0, 0]
    assert table[1].tolist() == [0, 2, 1, 0, 0]      # {a}, {b} hold 1; {c} holds 2
    assert table[2].tolist() == [0, 0, 1, 2, 0]      # {a, b}: 2; {a, c}, {b, c}: 3
    assert table[3].tolist() == [0, 0, 0, 0, 1]


@settings(max_examples=120, deadline=None)
@given(universe=st.integers(10, 40), free=st.lists(st.integers(1, 4), min_size=1, max_size=12),
       hard=st.lists(st.integers(0, 3), max_size=2),
       noise=st.sampled_from([0.01, 0.05, 0.2, 0.6]), relevant=st.sampled_from([0.1, 0.5, 0.9]))
def test_the_noisy_sum_by_size_is_the_exact_rational_sum(universe, free, hard, noise, relevant):
    free = free[:universe - len(hard)]
    hard_counts = {f'v{k}': c for k, c in enumerate(hard)}
    got = noisy_size_sum(universe, relevant, noise, len(hard), sum(hard), free)
    assert got is not None      # small sets always meet the bound
    log_total, mean_log = exact_sums(universe, relevant, noise, hard_counts, sorted(free))
    assert abs(got.log_total - log_total) <= 1e-10
    assert abs(got.mean_log - mean_log) <= 1e-10 * max(1.0, abs(mean_log))


@settings(max_examples=40, deadline=None)
@given(universe=st.sampled_from([12, 30, 300, 1000]),
       shown=st.lists(st.integers(0, 20), min_size=9, max_size=40),
       confirmed=st.lists(st.integers(0, 25), max_size=2),
       noise=st.sampled_from([0.05, 0.3]), relevant=st.sampled_from([0.2, 0.5, 0.9]))
def test_a_noisy_factor_past_eight_free_values_is_the_grids_total_and_first_member(
        universe, shown, confirmed, noise, relevant):
    values = ValueSet('p', tuple(f'v{k}' for k in range(universe)))
    factor = PowerSetFactor(PowerSetFamily(values), relevant, noise)
    for k in shown:
        factor.demonstrate(values.values[k % universe])
    for k in confirmed:
        factor.confirm(values.values[k % universe])
    got = factor.measure()
    grid = factor.weights()
    with mock.patch.object(noisy_sums, 'noisy_size_sum', lambda *args: None):   # the grid
        expected = grid.with_evidence(grid.evidence).measure(factor.hard, frozenset())
    alike = grid.measure(factor.hard, frozenset())        # as choose and explain sum it
    assert abs(alike.log_total - got.log_total) <= 1e-12 * max(1.0, abs(got.log_total))
    assert abs(got.log_total - expected.log_total) <= 1e-9
    assert abs(got.mean_log - expected.mean_log) <= 1e-9 * max(1.0, abs(expected.mean_log))
    log_w, member = next(grid.stream(factor.hard, frozenset()))
    assert factor.heaviest() == (log_w, member)      # the same member, the same float


def test_the_heaviest_noisy_member_holds_the_first_of_the_most_shown_values():
    free = ['a', 'b', 'c', 'd']
    counts = {'a': 1, 'b': 3, 'c': 1, 'd': 3}
    assert most_shown_first(free, counts, 3) == ['b', 'd', 'a']
    assert most_shown_first(free, counts, 1) == ['b']
    assert most_shown_first(free, counts, 0) == []
    assert most_shown_first(free, counts, 4) == free
    log_w, size, held = noisy_heaviest(10_000, 0.5, 0.05, 0, 0, [1, 3, 1, 3])
    assert (size, held) == (4, 4) and log_w < 0     # every shown value and nothing else


def test_a_noisy_report_over_ten_thousand_values_builds_no_grid(monkeypatch):
    values = tuple(f'v{k}' for k in range(10_000))
    primitive = Primitive('grip', (ValueSet('type', values), ValueSet('colour', values)))
    space = CartesianSpace(primitive, tuple(CartSet(PowerSetFamily(v))
                                            for v in primitive.value_sets))
    learner = IntentionLearner(primitive, space, preference=Preference(0.05))

    def no_grid(*args):
        raise AssertionError('the noisy report summed the (count inside, size) grid')
    monkeypatch.setattr(PowerSetWeights, '_compute_grid', no_grid)
    for j in range(24):     # 12 distinct values per parameter, each shown twice
        learner.demonstrate({'type': f'v{j % 12}', 'colour': f'v{(5 * j) % 12}'})
        report = learner.report()
        assert report.posterior.available and report.posterior.entropy_bits > 0
        assert learner.intent().chosen['type'] == 'v0'    # the first of the most shown


def _sized(monkeypatch) -> list[tuple[int, int]]:
    """Record the size ranges summed one by one (the closed-form tail is not one of them)."""
    ranges: list[tuple[int, int]] = []
    part = noisy_sums._part

    def recorded(begin, end, *args):
        ranges.append((begin, end))
        return part(begin, end, *args)
    monkeypatch.setattr(noisy_sums, '_part', recorded)
    return ranges


@settings(max_examples=40, deadline=None)
@given(universe=st.sampled_from([40, 70, 100]),
       free=st.lists(st.integers(1, 4), max_size=7), hard=st.lists(st.integers(0, 3), max_size=1),
       noise=st.sampled_from([0.01, 0.05, 0.2, 0.6]), relevant=st.sampled_from([0.1, 0.5, 0.9]))
def test_the_sizes_past_k_squared_are_summed_in_closed_form_and_exactly(
        universe, free, hard, noise, relevant):
    start = noisy_sums.tail_start(universe, len(hard) + len(free))
    if start is None:       # k^2 reaches |V|: nothing to sum in closed form
        assert 2 * (len(hard) + len(free)) ** 2 > universe - 1
        return
    with pytest.MonkeyPatch.context() as monkeypatch:
        ranges = _sized(monkeypatch)
        got = noisy_size_sum(universe, relevant, noise, len(hard), sum(hard), free)
    assert got is not None and ranges and max(end for _, end in ranges) <= start
    log_total, mean_log = exact_sums(universe, relevant, noise,
                                     {f'v{k}': c for k, c in enumerate(hard)}, sorted(free))
    assert abs(got.log_total - log_total) <= 1e-10
    assert abs(got.mean_log - mean_log) <= 1e-10 * max(1.0, abs(mean_log))


def test_over_ten_thousand_values_no_size_past_m_is_summed_one_by_one(monkeypatch):
    ranges = _sized(monkeypatch)
    free = [2, 2, 2, 1, 1, 1, 1, 1, 1]     # 12 demonstrations of 9 values, as bench-core's 7
    got = noisy_size_sum(10_000, 0.5, 0.05, 0, 0, free)
    assert got is not None and max(end for _, end in ranges) <= 128     # M = 128 for k = 9
    monkeypatch.setattr(noisy_sums, 'tail_start', lambda *args: None)
    every = noisy_size_sum(10_000, 0.5, 0.05, 0, 0, free)
    assert max(end for _, end in ranges) == 10_000
    assert abs(got.log_total - every.log_total) <= 1e-10
    assert abs(got.mean_log - every.mean_log) <= 1e-10 * abs(every.mean_log)


def test_a_closed_form_past_its_error_bound_gives_way_to_the_sum_of_every_size(monkeypatch):
    free = [3, 1, 1, 2]
    monkeypatch.setattr(noisy_sums, 'tail_start', lambda *args: None)
    every = noisy_size_sum(5_000, 0.9, 0.2, 1, 2, free)
    monkeypatch.undo()
    assert noisy_size_sum(5_000, 0.9, 0.2, 1, 2, free) != every      # the closed form's floats
    ranges = _sized(monkeypatch)
    monkeypatch.setattr(noisy_sums, 'TERM_ERROR', 1e-6)     # a model of its rounding too big
    assert noisy_size_sum(5_000, 0.9, 0.2, 1, 2, free) == every
    assert ranges[-1][1] == 5_000


def test_the_tail_polynomials_are_the_exact_falling_factorial_products():
    universe, named = 300, 5
    start = noisy_sums.tail_start(universe, named)
    signed, absolute = tail_sums.tail_polynomials(universe, named, start)
    for q in range(named + 1):
        for s in (start, 200, universe - 1):
            exact = math.perm(s, named - q) * math.perm(universe - s, q)
            scale = start ** (named - q) * universe ** q
            value = sum(Fraction(c) * Fraction(s, start) ** j for j, c in enumerate(signed[q]))
            assert abs(value * scale - exact) <= 1e-12 * sum(
                abs(Fraction(c)) * Fraction(s, start) ** j for j, c in enumerate(signed[q])
            ) * scale
    assert (absolute == abs(signed)).all()
