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

"""The interval family's closed form over sizes against every range listed, in fractions."""

from fractions import Fraction
import math
import random

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import CartesianSpace, CartSet, Primitive
from lfd_ambiguity.core.acting.intents import factorised_best_instance
from lfd_ambiguity.core.bayes import interval_sums, range_sums
from lfd_ambiguity.core.bayes.interval_sums import IntervalWeights
from lfd_ambiguity.core.bayes.member_weights import Evidence
from lfd_ambiguity.core.bayes.posterior_factors import PosteriorFactors
from lfd_ambiguity.core.bayes.preference import Preference
from lfd_ambiguity.core.bayes.size_sums import SIZE_SUM_ERROR
from lfd_ambiguity.core.spaces.cart_sets import IntervalFamily
from lfd_ambiguity.core.spaces.value_sets import ValueSet
import numpy as np
import oracles
import pytest

_EMPTY: frozenset = frozenset()


def _order(n: int) -> ValueSet:
    return ValueSet('x', tuple(f'v{k}' for k in range(n)))


def _exact(values: ValueSet, relevant: float, noise: float, counts: dict) -> dict:
    """Every range's exact weight (prior x likelihood), from the oracle."""
    space = CartesianSpace(Primitive('p', (values,)), (CartSet(IntervalFamily(values)),))
    shown = [(v,) for v, c in counts.items() for _ in range(c)]
    return {h[0]: w for h, w in oracles.weights(space, [relevant], noise, shown,
                                                exact=True).items()}


def _log(x: Fraction) -> float:
    return float(oracles._ln(x)) if x else -math.inf


def _counts(values: ValueSet, shown: list[int]) -> dict:
    counts: dict = {}
    for k in shown:
        v = values.values[k % len(values)]
        counts[v] = counts.get(v, 0) + 1
    return counts


@pytest.fixture
def closed_form_always(monkeypatch):
    """Take the closed form however small the value set (it pays only past RUN_CELLS)."""
    monkeypatch.setattr(interval_sums, 'RUN_CELLS', 0)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 12), st.sampled_from([0.0, 0.05, 0.3]), st.sampled_from([0.2, 0.8]),
       st.lists(st.integers(0, 11), max_size=7), st.randoms(use_true_random=False))
def test_the_closed_form_is_within_its_bound_of_the_exact_sums_of_every_range(
        n, noise, relevant, shown, rng):
    interval_sums.RUN_CELLS, saved = 0, interval_sums.RUN_CELLS
    try:
        values = _order(n)
        counts = _counts(values, shown)
        exact = _exact(values, relevant, noise, counts)
        weights = IntervalWeights(IntervalFamily(values), relevant, Evidence(n, counts, noise))
        queries = [(_EMPTY, _EMPTY)]
        for _ in range(4):
            required = frozenset(rng.sample(values.values, rng.randint(0, min(n, 2))))
            rest = [v for v in values.values if v not in required]
            forbidden = rng.sample(rest, rng.randint(0, min(len(rest), 2)))
            queries.append((required, frozenset(forbidden)))
        for (required, forbidden), (total, error) in zip(queries, weights.bounded_measures(
                queries)):
            fitting = {m: w for m, w in exact.items() if required <= m and not m & forbidden}
            z = sum(fitting.values(), Fraction(0))
            assert error is not None and 0 <= error <= SIZE_SUM_ERROR
            if not z:
                assert total.log_total == -math.inf
                continue
            assert abs(total.log_total - _log(z)) <= error + 1e-15 * abs(_log(z))
            mean = sum(float(w / z) * _log(w) for w in fitting.values())
            assert total.mean_log == pytest.approx(mean, rel=1e-10, abs=1e-10)
            # The heaviest range: the smaller first, then the earlier start.
            top = max(fitting.values())
            best = min((m for m, w in fitting.items() if w == top),
                       key=lambda m: (len(m), min(values.position(v) for v in m)))
            log_w, member = next(weights.stream(required, forbidden))
            assert member == best
            assert log_w == pytest.approx(_log(top), abs=1e-9)
    finally:
        interval_sums.RUN_CELLS = saved


def test_the_rest_of_the_stream_follows_the_heaviest_range_without_repeating_it(
        closed_form_always):
    values = _order(9)
    counts = {'v2': 2, 'v3': 1, 'v7': 1}
    weights = IntervalWeights(IntervalFamily(values), 0.6, Evidence(9, counts, 0.1))
    streamed = [m for _, m in weights.stream(_EMPTY, _EMPTY)]
    assert len(streamed) == len(set(streamed)) == 9 * 10 // 2
    exact = _exact(values, 0.6, 0.1, counts)
    assert streamed[0] == max(exact, key=lambda m: (exact[m], -len(m), -min(
        values.position(v) for v in m)))
    assert sorted(exact.values(), reverse=True) == [exact[m] for m in streamed]


def test_a_closed_form_past_its_bound_gives_way_to_the_runs_with_the_same_floats(monkeypatch):
    values = _order(600)
    counts = {'v3': 2, 'v40': 1, 'v41': 3, 'v200': 1}
    plain = IntervalWeights(IntervalFamily(values), 0.5, Evidence(600, counts, 0.05))
    closed = plain.bounded_measures([(_EMPTY, _EMPTY), (frozenset({'v41'}), frozenset({'v3'}))])
    assert all(error is not None for _, error in closed)     # 600 x 10 cells: closed form
    monkeypatch.setattr(range_sums, 'SIZE_SUM_ERROR', 0.0)  # no bound can be met now
    forced = IntervalWeights(IntervalFamily(values), 0.5, Evidence(600, counts, 0.05))
    runs = forced.bounded_measures([(_EMPTY, _EMPTY), (frozenset({'v41'}), frozenset({'v3'}))])
    assert [error for _, error in runs] == [None, None]
    assert runs[0][0] == forced._run_measure(_EMPTY, _EMPTY)
    for (a, _), (b, _) in zip(closed, runs):
        assert a.log_total == pytest.approx(b.log_total, abs=1e-10)
        assert a.mean_log == pytest.approx(b.mean_log, rel=1e-10)
    assert next(forced.stream(_EMPTY, _EMPTY)) == next(plain.stream(_EMPTY, _EMPTY))


def test_ten_thousand_values_are_summed_without_a_pass_over_them():
    values = _order(10_000)
    counts = {f'v{k}': 1 + k % 3 for k in range(9)}
    weights = IntervalWeights(IntervalFamily(values), 0.5, Evidence(10_000, counts, 0.05))
    (total, error), = weights.bounded_measures([(_EMPTY, _EMPTY)])
    log_w, member = next(weights.stream(_EMPTY, _EMPTY))
    assert error is not None and error <= SIZE_SUM_ERROR
    assert weights._shown_before is None and weights._last == (None, None)   # no runs built
    runs = weights._run_measure(_EMPTY, _EMPTY)
    assert total.log_total == pytest.approx(runs.log_total, abs=1e-10)
    assert total.mean_log == pytest.approx(runs.mean_log, rel=1e-10)
    assert (log_w, member) == next(weights._run_stream(_EMPTY, _EMPTY, None))


def test_the_pyramid_sums_every_slope_over_any_sizes_within_its_rounding():
    tables = range_sums.size_tables(1000, 0.7, 0.2)
    rng = random.Random(5)
    low = np.array([rng.randint(1, 1000) for _ in range(200)])
    high = np.array([rng.randint(lo, 1000) for lo in low])
    slope, anchor = np.array([rng.choice((-1, 0, 1)) for _ in low]), np.array(
        [rng.randint(1, 50) for _ in low])
    m = np.array([rng.randint(0, 6) for _ in low])
    rows = tables.rows(m)
    f, g = tables.piece_sums(rows, low, high, slope, anchor)
    for p in range(len(low)):
        k = np.arange(low[p], high[p] + 1)
        exponent = tables.log_prior[k] + m[p] * tables.log_a[k]
        terms = np.exp(exponent - tables.shift[rows[p]])
        count = anchor[p] + (k - low[p] if slope[p] > 0 else high[p] - k if slope[p] < 0 else 0)
        direct = math.fsum(count * terms)
        assert abs(f[p] - direct) <= tables.pyramid_error() * direct
        direct_g = math.fsum(count * terms * -exponent)
        assert abs(g[p] - direct_g) <= tables.pyramid_error() * direct_g + 1e-300


def _shares(values: ValueSet, relevant: float, noise: float, counts: dict) -> dict:
    exact = _exact(values, relevant, noise, counts)
    return {v: sum((w for m, w in exact.items() if v in m), Fraction(0)) for v in values.values}


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 30), st.sampled_from([0.05, 0.3]), st.sampled_from([0.3, 0.9]),
       st.lists(st.integers(0, 29), min_size=1, max_size=7))
def test_the_intent_takes_the_first_exactly_most_probable_value_by_bounded_sums(
        n, noise, relevant, shown):
    interval_sums.RUN_CELLS, saved = 0, interval_sums.RUN_CELLS
    try:
        values = _order(n)
        counts = _counts(values, shown)
        shares = _shares(values, relevant, noise, counts)
        top = max(shares.values())
        first = next(v for v in values.values if shares[v] == top)
        weights = IntervalWeights(IntervalFamily(values), relevant, Evidence(n, counts, noise))
        kept = weights.likely_values(list(values.values), 1e-9)
        assert first in kept and list(kept) == [v for v in values.values if v in kept]
        settled = weights.heaviest_of(kept)
        if settled is not None:     # decided by bounds: the exact maximum, the first of equals
            assert kept[settled] == first
    finally:
        interval_sums.RUN_CELLS = saved


def test_the_intent_over_ten_thousand_values_is_neither_refused_nor_a_scan(monkeypatch):
    values = _order(10_000)
    space = CartesianSpace(Primitive('p', (values,)), (CartSet(IntervalFamily(values)),))
    factors = PosteriorFactors(space.primitive, space, Preference(0.05))
    scanned = []
    runs = IntervalWeights._runs
    monkeypatch.setattr(IntervalWeights, '_runs', lambda self, *a: scanned.append(a) or runs(
        self, *a))
    for value in ('v0', 'v1'):
        factors.demonstrate((value,))
    chosen = []
    for j in range(2, 12):      # after the first the most probable value is a demonstrated one
        factors.demonstrate((f'v{j % 9}',))
        chosen.append(factorised_best_instance(factors)[0])
    assert scanned == []
    assert chosen == ['v1', 'v2', 'v2', 'v3', 'v3', 'v4', 'v4', 'v3', 'v3', 'v2']


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 40), st.lists(st.integers(0, 39), min_size=1, max_size=6))
def test_the_windows_the_intent_gives_its_sums_are_the_familys(n, shown):
    values = _order(n)
    weights = IntervalWeights(IntervalFamily(values), 0.5, Evidence(n, _counts(values, shown),
                                                                    0.05))
    given_windows: dict = {}
    closed = weights._closed

    def checked(queries, known=None):
        given_windows.update(known or {})
        return closed(queries, known)
    weights._closed, weights._closed_pays = checked, lambda: True
    weights.likely_values(list(values.values), 1e-9)
    assert given_windows
    for query, windows in given_windows.items():
        assert windows == weights.family.windows(*query), query


@settings(max_examples=80, deadline=None)
@given(st.integers(2, 25), st.lists(st.integers(0, 24), min_size=1, max_size=5, unique=True),
       st.lists(st.tuples(st.integers(0, 24), st.integers(0, 24), st.integers(0, 24),
                          st.integers(0, 3), st.booleans(), st.integers(0, 2)),
                min_size=1, max_size=5))
def test_the_pieces_of_the_windows_count_every_range_once_by_size_and_count_inside(
        n, shown, windows):
    positions = np.array(sorted(p for p in shown if p < n) or [0], dtype=np.int64)
    counts = np.array([1 + p % 3 for p in positions.tolist()], dtype=np.int64)
    count_at = dict(zip(positions.tolist(), counts.tolist()))
    rows, expected = [], {}
    for a, b, centre, width, spanned, query in windows:
        first, last = sorted((a % n, b % n))
        span = (min(max(centre % n, first), last),) * 2
        span = (span[0], min(last, span[0] + width)) if spanned else None
        rows.append((first, last) + (span or (range_sums._FAR, -range_sums._FAR)) + (query,))
        for start in range(first, last + 1):
            for end in range(start, last + 1):
                if span is None or start <= span[0] and end >= span[1]:
                    held = sum(c for p, c in count_at.items() if start <= p <= end)
                    key = (query, end - start + 1, held)
                    expected[key] = expected.get(key, 0) + 1
    pieces = range_sums.window_pieces(
        positions, range_sums.demonstrated_blocks(positions, counts),
        *np.array(rows, dtype=np.int64).T)
    got: dict = {}
    for low, high, slope, anchor, ranges, held, _, _, query in pieces.T.tolist():
        sizes = range(low, high + 1)
        per_size = [anchor + (k - low if slope > 0 else high - k if slope < 0 else 0)
                    for k in sizes]
        assert sum(per_size) == ranges and min(per_size) > 0
        for k, c in zip(sizes, per_size):
            got[query, k, held] = got.get((query, k, held), 0) + c
    assert got == expected
