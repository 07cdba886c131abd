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

"""
The noise-free power-set sum over sizes in time independent of |V|, with a bounded error.

Without noise every member holding the b hard values (all demonstrated ones among them) weighs
w(s) = rho / ((N - 1) C(N, s)) s^-n by its size s < N, and C(N - b, s - b) members have size
s; the identity C(N - b, s - b) / C(N, s) = C(s, b) / C(N, b) turns the sum into

    Z = rho / ((N - 1) C(N, b) b!) * sum_{s=b}^{N-1} P_b(s) s^-n  +  (1 - rho) N^-n,

with P_b(s) = s (s - 1) ... (s - b + 1) = sum_k c_k s^k (signed Stirling numbers). The sizes
below a start M >= b^2 are summed term by term (a short head); above it the polynomial is
expanded, so the tail is sum_k c_k T(n - k) over power sums T(p) = sum_{s>=M} s^-p that
depend only on (N, M, p): computed once per universe and cached, shared by every parameter of
that size and every later state. Above M >= b^2 the expansion cannot cancel by more than a
factor 2 e^(1/2) (P_b(s) >= s^b / 2 and sum_k |c_k| s^k <= s^b e^(b^2 / 2s)); the cancellation
actually met is measured on every call and, with a floating-point model of the cached sums,
bounds the error of log Z and of the mean log weight; past :data:`SIZE_SUM_ERROR` the caller
sums every size instead (nothing is rounded silently).
"""

from functools import lru_cache
import math
from typing import Optional

import numpy as np

from ..feedback.semirings import WeightSum

#: Largest error allowed in a closed-form sum: absolute in log Z, relative in the mean log
#: weight (whose magnitude, up to |V| log 2, float64 resolves only relatively).
SIZE_SUM_ERROR = 1e-10
#: Fewest sizes summed term by term before the expanded tail.
MIN_HEAD = 16
_EPS = np.finfo(float).eps
#: Relative error of one cached power sum per unit of |p| log(N / M), and beyond it (exp,
#: lgamma and NumPy's pairwise summation, generously).
_TERM_ERROR, _SUM_ERROR = 4 * _EPS, 512 * _EPS


@lru_cache(maxsize=16)
def log_factorial_table(universe: int) -> np.ndarray:
    """Return log k! for k = 0..N, each to a few ulps (math.lgamma, not a cumulative sum)."""
    table = np.array([math.lgamma(k + 1) for k in range(universe + 1)])
    table.flags.writeable = False
    return table


@lru_cache(maxsize=16)
def log_choose_table(universe: int) -> np.ndarray:
    """Return log C(N, s) for s = 0..N, each to a few ulps: log N! - log s! - log (N - s)!."""
    factorial = log_factorial_table(universe)
    table = factorial[universe] - factorial - factorial[::-1]
    table.flags.writeable = False
    return table


@lru_cache(maxsize=256)
def stirling_coefficients(b: int) -> tuple[int, ...]:
    """Return c_0..c_b with s (s - 1) ... (s - b + 1) = sum_k c_k s^k (exact integers)."""
    coefficients = [1]
    for i in range(b):      # multiply by (s - i)
        grown = [0] * (len(coefficients) + 1)
        for k, c in enumerate(coefficients):
            grown[k + 1] += c
            grown[k] -= i * c
        coefficients = grown
    return tuple(coefficients)


@lru_cache(maxsize=4096)
def _tail_sums(universe: int, start: int, p: int) -> tuple[float, float, float]:
    """Sum (s/M)^-p times 1, log s and log C(N, s) over s = M..N-1 (scaled: no overflow)."""
    sizes = np.arange(start, universe, dtype=float)
    log_s = np.log(sizes)
    scaled = np.exp(-p * (log_s - math.log(start)))
    return (float(scaled.sum()), float(scaled @ log_s),
            float(scaled @ log_choose_table(universe)[start:universe]))


#: Widest spread of the head's log(count x prior) the product form takes (then no share
#: underflows: the first size's term stays above e^-SPREAD and what underflows is < e^-708).
_HEAD_SPREAD = 600.0


@lru_cache(maxsize=1024)
def _head(universe: int, relevant: float, b: int, start: int) -> tuple:
    """
    Return the head sizes s = max(b, 1)..M-1 prepared for every n.

    ('product', log(s / first), rows, c, log first): the rows A, A x log weight at n = 0 and
    A x log s with A = count x prior / e^c, so at n the weights are one matrix product with
    (s / first)^-n; ('logs', log s, rows of log(count x prior) and log prior) past the spread.
    """
    first = max(b, 1)
    log_rest = math.log(relevant) - math.log(universe - 1)
    log_choose = log_choose_table(universe)
    sizes = np.arange(first, start, dtype=float)
    log_s = np.log(sizes)
    log_cb = np.array([math.lgamma(s + 1) - math.lgamma(s - b + 1) - math.lgamma(b + 1)
                       for s in range(first, start)])
    log_count = log_rest - float(log_choose[b]) + log_cb     # log(count x prior) at n = 0
    log_prior = log_rest - log_choose[first:start]
    shift = float(log_count.max())
    if shift - float(log_count.min()) > _HEAD_SPREAD:
        rows = np.vstack((log_count, log_prior))
        rows.flags.writeable = False
        return 'logs', log_s, rows
    shares = np.exp(log_count - shift)
    rows = np.vstack((shares, shares * log_prior, shares * log_s))
    log_ratios = log_s - math.log(first)
    rows.flags.writeable = log_ratios.flags.writeable = False
    return 'product', log_ratios, rows, shift, math.log(first)


def _head_sum(universe: int, relevant: float, b: int, start: int, n: int
              ) -> tuple[float, float]:
    """Return the head's log total and mean log weight at n demonstrations, term by term."""
    head = _head(universe, relevant, b, start)
    if head[0] == 'product':
        _, log_ratios, rows, shift, log_first = head
        total, weighted, logs = (rows @ np.exp(log_ratios * -n)).tolist()
        return shift - n * log_first + math.log(total), (weighted - n * logs) / total
    _, log_s, rows = head
    terms, log_w = rows - n * log_s
    top = float(terms.max())
    shares = np.exp(terms - top)
    total = float(shares.sum())
    return top + math.log(total), float(shares @ log_w) / total


@lru_cache(maxsize=1024)
def _tail_offset(universe: int, relevant: float, b: int, start: int) -> float:
    """Return log(rho / ((N - 1) C(N, b) b!)) + b log M, the tail's constant part."""
    return (math.log(relevant) - math.log(universe - 1) - float(log_choose_table(universe)[b])
            - math.lgamma(b + 1) + b * math.log(start))


def _head_start(b: int) -> int:
    """Return M, the first size of the expanded tail: a power of two >= max(b^2, MIN_HEAD)."""
    return 1 << (max(MIN_HEAD, b * b) - 1).bit_length()


@lru_cache(maxsize=1024)
def _tail_factors(b: int, start: int) -> tuple[tuple[int, float, float], ...]:
    """Return (k, c_k M^(k-b), |c_k M^(k-b)|) for the non-zero Stirling coefficients."""
    scale = math.log(start)
    return tuple((k, c * math.exp((k - b) * scale), abs(c) * math.exp((k - b) * scale))
                 for k, c in enumerate(stirling_coefficients(b)) if c)


@lru_cache(maxsize=1024)
def _constants(universe: int, relevant: float, b: int) -> Optional[tuple]:
    """
    Return what the sum needs besides n, or None when no tail lies below N - 1.

    M, log(N / M), log(rho / (N - 1)), the tail factors and offset, log M, log(1 - rho), log N.
    """
    start = _head_start(b)
    if start >= universe - 1:
        return None
    return (start, math.log(universe / start), math.log(relevant) - math.log(universe - 1),
            _tail_factors(b, start), _tail_offset(universe, relevant, b, start),
            math.log(start), math.log(1 - relevant), math.log(universe))


#: How many closed-form sums are kept: one per (|V|, prior, hard values, demonstrations).
SIZE_SUMS_KEPT = 4096


@lru_cache(maxsize=SIZE_SUMS_KEPT)
def noise_free_size_sum(universe: int, relevant: float, b: int, n: int
                        ) -> Optional[WeightSum]:
    """
    Return the total weight (and mean log weight) of the members holding b given values.

    As :func:`~power_set_sums.noise_free_power_set` sums it over every size, with an error
    within SIZE_SUM_ERROR; None when that bound cannot be met (then sum every size). A pure
    function of its arguments, kept: parameters alike (and choose's candidates) share it.
    """
    constants = _constants(universe, relevant, b)
    if constants is None:
        return None
    start, log_span, log_rest, tail_factors, tail_offset, log_start, log_wild, log_universe = (
        constants)
    if (b - n) * log_span > 600:
        return None
    # The tail: sum_k c_k M^(k-b) U(n-k), U the cached scaled power sums.
    s0 = s1 = a0 = a1 = 0.0
    for k, factor, size in tail_factors:
        u0, u_log, u_choose = _tail_sums(universe, start, n - k)
        bracket = log_rest * u0 - u_choose - n * u_log      # every part <= 0
        s0 += factor * u0
        s1 += factor * bracket
        a0 += size * u0
        a1 -= size * bracket
    if s0 <= 0 or s1 >= 0:
        return None
    factors = len(tail_factors)
    delta = _TERM_ERROR * max(n, abs(n - b)) * log_span + _SUM_ERROR
    relative0 = a0 / s0 * delta + 4 * factors * _EPS
    relative1 = a1 / -s1 * delta + 4 * factors * _EPS
    # log(count x weight) of size s: log_rest - log C(N, b) + log C(s, b) - n log s.
    tail_log = tail_offset - n * log_start + math.log(s0)
    tail_mean = s1 / s0
    head_log, head_mean = _head_sum(universe, relevant, b, start, n)
    # The wildcard (s = N), then the three parts in log space.
    wild_log = log_wild - n * log_universe
    top = max(head_log, tail_log, wild_log)
    head, tail, wild = math.exp(head_log - top), math.exp(tail_log - top), math.exp(
        wild_log - top)
    total = head + tail + wild
    mean = (head * head_mean + tail * tail_mean + wild * wild_log) / total
    # The tail's errors reach log Z and the mean only through its share.
    share_tail = tail / total
    error_log = share_tail * relative0
    error_mean = share_tail * (abs(tail_mean) * (relative0 + relative1)
                               + relative0 * abs(tail_mean - mean))
    if error_log > SIZE_SUM_ERROR or error_mean > SIZE_SUM_ERROR * max(1.0, abs(mean)):
        return None
    return WeightSum(top + math.log(total), mean)
