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

"""Near-ties, on every scale: floats of exactly equal values are found, far ones are not."""

from fractions import Fraction
import math

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core.bayes.ties import near_best, near_ties, TIE_TOLERANCE
import pytest

TOLERANCE = Fraction(TIE_TOLERANCE)


def _rounded(value: Fraction, steps: int, log: bool = False) -> float:
    """Return the float of ``value`` (or of its log) a few rounding steps off, as sums err."""
    x = math.log(value.numerator) - math.log(value.denominator) if log else float(value)
    for _ in range(abs(steps)):
        x = math.nextafter(x, math.copysign(math.inf, steps))
    return x


#: Exact values, several of them equal, each with how many rounding steps its float is off.
exact_values = st.lists(st.tuples(
    st.fractions(Fraction(1, 10 ** 6), 1, max_denominator=10 ** 6) | st.sampled_from(
        [Fraction(11, 15), Fraction(4, 15), Fraction(1, 3), 1 - TOLERANCE / 3]),
    st.integers(-4, 4)), min_size=1, max_size=10).flatmap(
        lambda picked: st.permutations(picked + picked[:len(picked) // 2]))


def _far_apart(a: Fraction, b: Fraction) -> bool:
    return abs(a - b) > 2 * TOLERANCE * max(a, b)


@settings(max_examples=500, deadline=None)
@given(exact_values)
def test_floats_of_equal_values_fall_in_one_group_and_far_neighbours_never_do(picked):
    exact = [value for value, _ in picked]
    floats = [_rounded(value, steps) for value, steps in picked]
    group_of = {k: g for g, group in enumerate(near_ties(floats)) for k in group}
    for i in range(len(exact)):
        for j in range(i):
            if exact[i] == exact[j] and floats[i] != floats[j]:
                assert group_of.get(i) == group_of.get(j) is not None, (exact[i], floats)
    for group in near_ties(floats):
        for before, k in zip(group, group[1:]):   # neighbours, low to high
            assert not _far_apart(exact[before], exact[k]), (exact[before], exact[k])


@settings(max_examples=500, deadline=None)
@given(exact_values)
def test_fractions_group_exactly_equal_values_and_nothing_farther_than_the_tolerance(picked):
    exact = [value for value, _ in picked]
    groups = near_ties(exact)
    for group in groups:
        for before, k in zip(group, group[1:]):
            assert exact[k] - exact[before] <= TOLERANCE * exact[k]
    grouped = {k for group in groups for k in group}
    assert grouped == {k for k, v in enumerate(exact) if exact.count(v) > 1} | {
        k for k, v in enumerate(exact) if any(
            w != v and abs(w - v) <= TOLERANCE * max(v, w) for w in exact)}


@settings(max_examples=500, deadline=None)
@pytest.mark.parametrize('scale', ['probability', 'log'])
@given(picked=exact_values)
def test_near_best_keeps_every_float_of_the_exact_largest_and_nothing_far_below(scale, picked):
    exact = [value for value, _ in picked]
    floats = [_rounded(value, steps, scale == 'log') for value, steps in picked]
    kept = near_best(floats, scale)
    assert kept == sorted(kept)
    top = max(exact)
    assert {k for k, v in enumerate(exact) if v == top} <= set(kept)
    assert all(not _far_apart(exact[k], top) for k in kept)


def test_exact_zeros_need_no_weighing_yet_tie_a_largest_of_zero():
    assert near_ties([0.0, 0.0, 0.5, 0.5]) == [[2, 3]]
    assert near_ties([Fraction(0), 0.0]) == [] and near_best([]) == []
    assert near_best([0.0, 0.0]) == [0, 1] and near_best([0.0, 1e-300]) == [1]
    assert near_best([-math.inf, -math.inf], 'log') == [0, 1]
    assert near_best([-math.inf, -2.0, -2.0 - 1e-10], 'log') == [1, 2]
    # On the log scale the tolerance is absolute below 1 and relative beyond it.
    assert near_best([-0.5, -0.5 - 2e-9], 'log') == [0]
    assert near_best([-1e4, -1e4 - 5e-6], 'log') == [0, 1]
