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
Sums over the sizes M..N-1 of a falling-factorial polynomial times powers, in closed form.

A count ratio such as C(N - k, s - k + q) / C(N, s) is P_{k-q}(s) P_q(N - s) / P_k(N), P_j
the falling factorial: a polynomial of degree k in s. Times s^-p and summed over the sizes
from M on it is a combination of the power sums U(p) = sum_{s=M}^{N-1} (s/M)^-p (and the same
times log C(N, s) and log a(s), for mean log weights), which depend on (N, M, noise, p) only:
computed once and shared by every parameter of that universe and every later state. From
M >= k^2 on the falling factorial P_{k-q}(s) cancels by at most 2 e^(1/2) (as in
:mod:`size_sums`); P_q(N - s) may cancel more near s = N, so every user also sums the
combination with absolute coefficients and bounds its rounding from that, per call.
:mod:`noisy_sums` sums the noisy power set's sizes this way, :func:`avoiding_size_sum` the
noise-free members that avoid forbidden values (after a wrong verdict).
"""

from functools import lru_cache
import math
from typing import Optional

import numpy as np

from .size_sums import log_choose_table, log_factorial_table, SIZE_SUM_ERROR, stirling_coefficients
from ..feedback.semirings import WeightSum

_EPS = float(np.finfo(float).eps)
#: Relative error of one cached power sum per unit of |p| log(N / M), and beyond it (as
#: :mod:`size_sums` models its own: exp, lgamma and NumPy's pairwise summation, generously).
TERM_ERROR, SUM_ERROR = 4 * _EPS, 512 * _EPS


def tail_start(universe: int, named: int) -> Optional[int]:
    """
    Return M, the first size summed in closed form (a power of two >= max(k^2, 16)), or None.

    From M >= k^2 on the falling factorials of the expansion cancel little (as in
    :mod:`size_sums`); None when M leaves no tail or the scaled power sums would overflow.
    """
    start = 1 << (max(16, named * named) - 1).bit_length()
    if start >= universe - 1 or named * math.log(universe / start) > 600:
        return None
    return start


@lru_cache(maxsize=16)
def _tail_logs(universe: int, start: int, noise: float) -> np.ndarray:
    """Return the rows log(s/M), log C(N, s) and log a(s) over s = M..N-1."""
    sizes = np.arange(start, universe)
    logs = np.vstack((np.log(sizes.astype(float)) - math.log(start),
                      log_choose_table(universe)[start:universe],
                      np.log((1 - noise) / sizes + noise / universe)))
    logs.flags.writeable = False
    return logs


@lru_cache(maxsize=4096)
def tail_power_sums(universe: int, start: int, noise: float, p: int
                    ) -> tuple[float, float, float]:
    """Sum (s/M)^-p times 1, log C(N, s) and log a(s) over s = M..N-1 (scaled: no overflow)."""
    logs = _tail_logs(universe, start, noise)
    scaled = np.exp(-p * logs[0])
    return float(scaled.sum()), float(logs[1] @ scaled), float(logs[2] @ scaled)


@lru_cache(maxsize=256)
def tail_polynomials(universe: int, named: int, start: int) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the rows q = 0..k of P_{k-q}(s) P_q(N - s) in powers of s/M, over M^(k-q) N^q.

    P_j is the falling factorial; row q + 1 is row q divided by (s - k + q + 1) (exactly, by
    synthetic division) times (N - q - s), in integers; each coefficient is rounded once to a
    float (Python's int division rounds correctly). Also returns their absolute values.
    """
    row = list(stirling_coefficients(named))
    rows = []
    for q in range(named + 1):
        scale = start ** (named - q) * universe ** q
        rows.append([c * start ** j / scale for j, c in enumerate(row)])
        if q == named:
            break
        root = named - q - 1              # divide by (s - root): P_{k-q} = P_{k-q-1} (s - root)
        quotient = [0] * named
        carry = 0
        for j in range(named, 0, -1):
            carry = row[j] + root * carry
            quotient[j - 1] = carry
        assert row[0] + root * carry == 0, 'the falling factorial has the root'
        row = [(universe - q) * c for c in quotient] + [0]     # times (N - q - s)
        for j, c in enumerate(quotient):
            row[j + 1] -= c
    signed = np.array(rows)
    signed.flags.writeable = False
    absolute = np.abs(signed)
    absolute.flags.writeable = False
    return signed, absolute


@lru_cache(maxsize=1024)
def power_sums_between(universe: int, start: int, noise: float, low: int, high: int
                       ) -> np.ndarray:
    """Return the rows (U, U log C, U log a) for p = low..high, one row per p."""
    sums = np.array([tail_power_sums(universe, start, noise, p) for p in range(low, high + 1)])
    sums.flags.writeable = False
    return sums


#: How many forbidden-value sums are kept: one per (|V|, prior, base, forbidden, demonstrations).
AVOIDING_SUMS_KEPT = 4096


@lru_cache(maxsize=1024)
def _avoiding_layout(universe: int, relevant: Optional[float], base: int, forbidden: int
                     ) -> Optional[tuple]:
    """
    Return what :func:`avoiding_size_sum` needs besides n, or None when M leaves no tail.

    M, the tail's two polynomial rows (signed, absolute), the power sums' first p offset, the
    tail's constant log scale, and the head's rows: log count + log rho - log C(N, s) and
    log s per size, with 1, log rho - log C(N, s) and log s as columns for its moments.
    """
    named = base + forbidden
    start = tail_start(universe, named)
    if start is None:
        return None
    signed, absolute = tail_polynomials(universe, named, start)
    rows = np.vstack((signed[forbidden], absolute[forbidden]))
    rows.flags.writeable = False
    if relevant is None or universe == 1:
        log_rho = -math.log(universe)
    else:
        log_rho = math.log(relevant) - math.log(universe - 1)
    log_falling = math.fsum(math.log(universe - i) for i in range(named))
    log_m = math.log(start)
    scale = log_rho - log_falling + base * log_m + forbidden * math.log(universe)
    # The head: C(N - b - x, s - b) members of size s for s = max(b, 1)..M-1.
    lf = log_factorial_table(universe)
    others = universe - named
    sizes = np.arange(max(base, 1), start)
    held = sizes - base
    live = held <= others
    sizes, held = sizes[live], held[live]
    constant = log_rho - log_choose_table(universe)[sizes]
    log_sizes = np.log(sizes.astype(float))
    counted = lf[others] - lf[held] - lf[others - held] + constant
    moments = np.column_stack((np.ones(sizes.size), constant, log_sizes))
    for array in (counted, log_sizes, moments):
        array.flags.writeable = False
    return start, rows, scale, log_rho, log_m, counted, log_sizes, moments


@lru_cache(maxsize=AVOIDING_SUMS_KEPT)
def avoiding_size_sum(universe: int, relevant: Optional[float], base: int, forbidden: int,
                      n: int) -> Optional[WeightSum]:
    """
    Return the weight (and mean log weight) of noise-free members holding b, avoiding x values.

    The b base values hold all n demonstrations, the x > 0 forbidden ones none. The
    C(N - b - x, s - b) members of size s weigh rho_s / C(N, s) s^-n, and their count over
    C(N, s) is P_b(s) P_x(N - s) / P_{b+x}(N); the wildcard holds a forbidden value. The sizes
    below M are summed one by one, the rest in closed form; None when the measured bound
    exceeds SIZE_SUM_ERROR or M leaves no tail (then sum every size). A pure function of its
    arguments, kept (as :func:`~size_sums.noise_free_size_sum`): parameters alike share it.
    """
    if forbidden < 1 or base + forbidden > universe:
        return None
    layout = _avoiding_layout(universe, relevant, base, forbidden)
    if layout is None:
        return None
    start, rows, scale, log_rho, log_m, counted, log_sizes, moments = layout
    named = base + forbidden
    sums = power_sums_between(universe, start, 0.0, n - named, n)[::-1]    # p = n - j
    # U and U log C are positive, U log a = -U log s negative: |sums| @ |row| negates the last.
    (r0, r_choose, r_log), (a0, a_choose, a_log) = (rows @ sums).tolist()
    a_log = -a_log
    scale -= n * log_m
    # log w = log rho - log C(N, s) - n log s; log a(s) = -log s without noise.
    tail_weighted = log_rho * r0 - r_choose + n * r_log
    combine = TERM_ERROR * max(named, n) * math.log(universe / start) + SUM_ERROR + (
        named + 4) * _EPS
    tail_error = a0 * combine + 4 * _EPS * abs(r0)
    tail_weighted_error = (abs(log_rho) * a0 + a_choose + n * a_log) * (combine + 8 * _EPS) + (
        8 * _EPS * abs(tail_weighted))
    if not r0 > 0 or not tail_weighted < 0:
        return None
    terms = counted - n * log_sizes
    top = max(float(terms.max()) if terms.size else -math.inf, scale + math.log(r0))
    # The head's moments: its total, and its weight times log rho - log C(N, s) and log s.
    head_total, head_constant, head_logs = (np.exp(terms - top) @ moments).tolist() if (
        terms.size) else (0.0, 0.0, 0.0)
    tail_share = math.exp(scale - top)
    total = head_total + tail_share * r0
    # Both parts of the head's weighted sum are <= 0: nothing cancels between them.
    weighted = (head_constant - n * head_logs) + tail_share * tail_weighted
    # Every head term is positive (or of one sign), a dot product of m of them within m eps.
    head_error = (terms.size + 8) * _EPS
    error = (tail_share * tail_error + head_error * total) / total
    error_weighted = (tail_share * tail_weighted_error + head_error * abs(weighted)) / abs(
        weighted)
    if error > SIZE_SUM_ERROR or error + error_weighted > SIZE_SUM_ERROR:
        return None
    return WeightSum(top + math.log(total), weighted / total)
