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

"""The closed-form sums over sizes (flat in |V|) against exact rationals and the direct sums."""

from fractions import Fraction
from itertools import islice
import math

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import (CartesianSpace, CartSet, DemonstrationError, IntentionLearner,
                                PowerSetFamily, Primitive, TeachingSession, ValueSet)
from lfd_ambiguity.core.bayes import member_weights, size_sums
from lfd_ambiguity.core.bayes.member_weights import every_value, Evidence, PowerSetWeights
from lfd_ambiguity.core.bayes.power_set_sums import noise_free_power_set
from lfd_ambiguity.core.bayes.preference import Preference
from lfd_ambiguity.core.bayes.size_sums import (noise_free_size_sum, SIZE_SUM_ERROR,
                                                stirling_coefficients)
from lfd_ambiguity.core.config import PrimitiveConfig
import pytest


def exact_sizes(universe: int, relevant: float, b: int, n: int) -> tuple[float, float]:
    """Return log Z and the mean log weight from exact rationals, size by size."""
    rho = Fraction(relevant)
    terms = []
    for size in range(max(b, 1), universe + 1):
        if size < universe:
            weight = rho / ((universe - 1) * math.comb(universe, size) * Fraction(size) ** n)
        else:
            weight = (1 - rho) / Fraction(universe) ** n
        terms.append((math.comb(universe - b, size - b) * weight, weight))
    total = sum(t for t, _ in terms)

    def log(x: Fraction) -> float:
        return math.log(x.numerator) - math.log(x.denominator)
    return log(total), math.fsum(float(t / total) * log(w) for t, w in terms)


def term_by_term(universe: int, relevant: float, b: int, n: int) -> tuple[float, float]:
    """Return log Z and the mean log weight summed size by size in floats (math.lgamma)."""
    lg = math.lgamma
    logs, weights = [], []
    for size in range(max(b, 1), universe + 1):
        if size < universe:
            log_w = (math.log(relevant) - math.log(universe - 1) - n * math.log(size)
                     - (lg(universe + 1) - lg(size + 1) - lg(universe - size + 1)))
        else:
            log_w = math.log(1 - relevant) - n * math.log(universe)
        logs.append(lg(universe - b + 1) - lg(size - b + 1) - lg(universe - size + 1) + log_w)
        weights.append(log_w)
    top = max(logs)
    shares = [math.exp(x - top) for x in logs]
    total = math.fsum(shares)
    return top + math.log(total), math.fsum(s * w for s, w in zip(shares, weights)) / total


def assert_close_sums(got, log_total: float, mean_log: float) -> None:
    """Check a WeightSum within the closed form's promised error (and float noise)."""
    assert got.log_total == pytest.approx(log_total, abs=2 * SIZE_SUM_ERROR)
    assert got.mean_log == pytest.approx(mean_log, rel=2 * SIZE_SUM_ERROR,
                                         abs=2 * SIZE_SUM_ERROR)


def test_stirling_coefficients_expand_the_falling_factorial():
    for b in range(8):
        coefficients = stirling_coefficients(b)
        for s in range(12):
            assert sum(c * s ** k for k, c in enumerate(coefficients)) == math.prod(
                range(s - b + 1, s + 1))


@settings(max_examples=60, deadline=None)
@given(universe=st.integers(70, 300), relevant=st.sampled_from([0.1, 0.5, 0.9, 0.999]),
       b=st.integers(0, 12), extra=st.integers(0, 30))
def test_closed_size_sum_is_the_exact_rational_sum(universe, relevant, b, extra):
    n = max(0, b + extra - 6)      # fewer demonstrations than hard values (confirmations) too
    got = noise_free_size_sum(universe, relevant, b, n)
    log_total, mean_log = exact_sizes(universe, relevant, b, n)
    if got is not None:
        assert_close_sums(got, log_total, mean_log)
    # Either way the factor's sum (closed form, or every size when its bound fails) is exact.
    assert_close_sums(noise_free_power_set(universe, relevant, b, n)[0], log_total, mean_log)


@pytest.mark.parametrize('universe', [10_000, 20_000])
@pytest.mark.parametrize('relevant', [0.1, 0.5, 0.999])
def test_closed_size_sum_at_ten_thousand_values_needs_no_pass_over_the_sizes(universe, relevant):
    for b, n in [(0, 0), (1, 1), (3, 3), (8, 8), (8, 40), (2, 300), (20, 20), (40, 5)]:
        got = noise_free_size_sum(universe, relevant, b, n)
        assert got is not None, (b, n)      # the closed form applies: no sum over |V| sizes
        if universe == 10_000:
            assert_close_sums(got, *term_by_term(universe, relevant, b, n))


def test_a_head_too_spread_for_one_product_is_summed_in_logs_alike():
    head = size_sums._head.__wrapped__
    assert head(20_000, 0.5, 8, 64)[0] == 'product'
    assert head(20_000, 0.5, 120, 16_384)[0] == 'logs'      # log C(s, 120) spans > 600
    for universe, b, n in [(10_000, 8, 8), (10_000, 40, 5), (20_000, 70, 90), (3_000, 2, 400)]:
        start = size_sums._head_start(b)
        product = head(universe, 0.5, b, start)
        assert product[0] == 'product'
        with pytest.MonkeyPatch.context() as patched:
            patched.setattr(size_sums, '_HEAD_SPREAD', -1.0)
            logs = head(universe, 0.5, b, start)
            patched.setattr(size_sums, '_head', lambda *key: logs)
            in_logs = size_sums._head_sum(universe, 0.5, b, start, n)
        assert logs[0] == 'logs'
        with pytest.MonkeyPatch.context() as patched:
            patched.setattr(size_sums, '_head', lambda *key: product)
            as_product = size_sums._head_sum(universe, 0.5, b, start, n)
        assert as_product[0] == pytest.approx(in_logs[0], rel=1e-14, abs=1e-12)
        assert as_product[1] == pytest.approx(in_logs[1], rel=1e-14)


def _weights(universe: int, counts: dict, relevant=0.5) -> PowerSetWeights:
    values = tuple(f'v{k}' for k in range(universe))
    return PowerSetWeights(universe, lambda: values, relevant, Evidence(universe, counts, 0.0))


@settings(max_examples=80, deadline=None)
@given(universe=st.integers(66, 90), shown=st.lists(st.integers(0, 9), max_size=8),
       required=st.sets(st.integers(0, 20), max_size=3),
       relevant=st.sampled_from([None, 0.5, 0.9]))
def test_closed_stream_and_measure_are_the_grids(universe, shown, required, relevant):
    counts: dict = {}
    for k in shown:
        counts[f'v{k}'] = counts.get(f'v{k}', 0) + 1
    want = frozenset(f'v{k}' for k in required)
    weights = _weights(universe, counts, relevant)
    closed = list(islice(weights.stream(want, frozenset()), 40))
    measured = weights.measure(want, frozenset())
    with pytest.MonkeyPatch.context() as patched:
        patched.setattr(PowerSetWeights, '_closed_base', lambda self, r, x: None)
        grid = _weights(universe, counts, relevant)
        listed = list(islice(grid.stream(want, frozenset()), 40))
        direct = grid.measure(want, frozenset())
    assert [m for _, m in closed] == [m for _, m in listed]
    assert [w for w, _ in closed] == pytest.approx([w for w, _ in listed], abs=1e-12)
    assert_close_sums(measured, direct.log_total, direct.mean_log)


def _primitive(size: int) -> tuple[Primitive, CartesianSpace]:
    values = tuple(f'v{k}' for k in range(size))
    primitive = Primitive('grip', (ValueSet('type', ('cube', 'ball', 'cone')),
                                   ValueSet('colour', values), ValueSet('shade', values)))
    return primitive, CartesianSpace(primitive, tuple(
        CartSet(PowerSetFamily(v)) for v in primitive.value_sets))


#: New values, repeated ones, confirmations (hard values beyond the demonstrated) and resets;
#: wrong verdicts take the exact programme over negatives, which has no closed form here.
EVENTS = st.lists(st.tuples(st.sampled_from(['new', 'repeat', 'right', 'reset']),
                            st.integers(0, 5)), max_size=12)


def _apply(learner: IntentionLearner, kind: str, k: int, step: int) -> None:
    pairs = [('type', ('cube', 'ball', 'cone')[k % 3]),
             ('colour', f'v{step if kind == "new" else k}'), ('shade', f'v{k}')]
    try:
        if kind in ('new', 'repeat'):
            learner.demonstrate(pairs)
        elif kind == 'reset':
            learner.reset()
        else:
            learner.feedback(pairs, True)
    except DemonstrationError:
        pass


@settings(max_examples=20, deadline=None)
@given(events=EVENTS, relevant=st.sampled_from([0.5, 0.9]))
def test_reports_at_thousands_of_values_are_the_direct_sums_after_every_event(events, relevant):
    primitive, space = _primitive(2_000)
    preference = Preference(0.0, {'colour': relevant})
    fast = IntentionLearner(primitive, space, preference=preference)
    slow = IntentionLearner(primitive, space, preference=preference)
    for step, (kind, k) in enumerate(events):
        _apply(fast, kind, k, step)
        got = fast.report().posterior
        with pytest.MonkeyPatch.context() as patched:    # every size summed, nothing closed-form
            patched.setattr(size_sums, 'noise_free_size_sum', lambda *a: None)
            patched.setattr(member_weights, 'noise_free_size_sum', lambda *a: None)
            patched.setattr('lfd_ambiguity.core.bayes.power_set_sums.noise_free_size_sum',
                            lambda *a: None)
            patched.setattr('lfd_ambiguity.core.bayes.posterior_factors.noise_free_power_set',
                            noise_free_power_set.__wrapped__)     # not the kept results
            _apply(slow, kind, k, step)
            want = slow.report().posterior
        assert (got.available, got.note, got.most_probable) == (
            want.available, want.note, want.most_probable)
        if got.available:
            assert got.entropy_bits == pytest.approx(want.entropy_bits, rel=1e-9, abs=1e-9)
            assert got.most_probable_probability == pytest.approx(
                want.most_probable_probability, rel=1e-9, abs=1e-12)
            assert got.most_probable_members == want.most_probable_members
            for k, member in enumerate(got.most_probable_members):
                values = primitive.value_sets[k].values
                if len(member) == len(values) > 3:   # the wildcard: V itself, never rebuilt
                    assert member is every_value(values)


def test_parameters_of_one_size_share_one_noise_free_sum_and_equal_the_fresh_sum():
    primitive, space = _primitive(3_000)
    learner = IntentionLearner(primitive, space, preference=Preference())
    learner.demonstrate([('type', 'cube'), ('colour', 'v1'), ('shade', 'v2')])
    noise_free_power_set.cache_clear()
    learner.demonstrate([('type', 'ball'), ('colour', 'v7'), ('shade', 'v9')])
    learner.report()
    kept = noise_free_power_set.cache_info()
    # type (3 values) and the two alike parameters of 3 000 values: two sums, one shared.
    assert (kept.misses, kept.hits) == (2, 1)
    for universe, base in [(3, 2), (3_000, 2)]:
        assert noise_free_power_set(universe, 0.5, base, 2) == (
            noise_free_power_set.__wrapped__(universe, 0.5, base, 2))


def test_choose_bayesian_at_ten_thousand_values_is_the_direct_choice():
    def session() -> TeachingSession:
        primitive, space = _primitive(10_000)
        taught = TeachingSession({'grip': PrimitiveConfig(primitive, space, Preference())})
        for k in range(3):
            taught.demonstrate('grip', [('type', 'cube'), ('colour', f'v{k}'),
                                        ('shade', 'v0')])
        return taught
    candidates = [[('type', 'cube'), ('colour', f'v{k}'), ('shade', f'v{k % 2}')]
                  for k in (5, 1, 2)]
    fast = session().choose('grip', candidates, 'bayesian')
    with pytest.MonkeyPatch.context() as patched:
        patched.setattr(PowerSetWeights, '_closed_base', lambda self, r, x: None)
        slow = session().choose('grip', candidates, 'bayesian')
    assert (fast.chosen_candidate, fast.assignment) == (slow.chosen_candidate, slow.assignment)
    assert fast.confidence == pytest.approx(slow.confidence, rel=1e-9)
    assert list(fast.ranking.order) == list(slow.ranking.order)
    assert list(fast.ranking.confidence) == pytest.approx(list(slow.ranking.confidence),
                                                          rel=1e-9)


def test_values_kept_per_sequence_are_bounded_and_rebuilt_alike():
    first = tuple(f'w{k}' for k in range(100))
    member = every_value(first)
    assert member is every_value(first) and member == frozenset(first)
    for k in range(member_weights.PER_VALUES_KEPT + 5):     # Ĥ lists its instances anew
        every_value([f'i{k}', f'j{k}'])
    assert len(member_weights._PER_VALUES) <= member_weights.PER_VALUES_KEPT
    again = every_value(first)
    assert again == member and member_weights.value_positions(first)['w7'] == 7


def test_lazy_combinations_are_itertools_combinations_read_only_as_far_as_needed():
    from itertools import combinations
    from lfd_ambiguity.core.bayes.member_weights import lazy_combinations
    for n in range(8):
        for r in range(1, 6):
            assert list(lazy_combinations(iter(range(n)), r)) == list(
                combinations(range(n), r))
    read = []

    def source():
        for k in range(10 ** 9):
            read.append(k)
            yield k
    assert list(islice(lazy_combinations(source(), 2), 3)) == [(0, 1), (0, 2), (0, 3)]
    assert len(read) <= 5       # not a pass over the (huge) value set
