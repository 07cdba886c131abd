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
The noisy power-set sum over sizes without the (count inside, size) grid, with a bounded error.

With noise eps a member holding the r hard values and all but a set Q of the W free
demonstrated values (|Q| = q, o demonstrations in Q) and j anonymous values has size
s = r + W - q + j and weighs prior(s) a(s)^(n - o) b^o, a(s) = (1 - eps)/s + eps/N, b = eps/N.
With x(s) = b / a(s) < 1 the members of size s sum to

    prior(s) a(s)^n  sum_q C(m, s - r - W + q)  sum_o N[q][o] x(s)^o,

where m is the number of anonymous values and N[q][o] counts the q-subsets of W whose counts
sum to o: a table independent of s (built per count class, not per value). The inner sums of
every size are one matrix product of the table with the powers of x; the rows past Q and the
columns past o_min(q) + K are left out, each bounded (a q+1-subset is a q-subset and one more
value, so the rows fall at least as fast as (W - q)/(q + 1) x^c_min (m - j)/(j + 1), which
decreases in q; a row's columns fall like x^k under C(W, q)). Every term is positive (no
cancellation); the log counts come from lgamma, the sums are NumPy's. The bound of the
left-out mass and of this method's rounding is measured on every call; past
:data:`~size_sums.SIZE_SUM_ERROR` the caller sums the grid instead (nothing is rounded
silently). Sizes below r + W (members leaving out some free value) keep every row.

The sizes from M on, M the power of two >= max(k^2, 16) for the k = r + W named values, are
summed in closed form (:func:`_tail`): the count ratio C(N - k, s - k + q) / C(N, s) is the
polynomial P_{k-q}(s) P_q(N - s) / P_k(N) (falling factorials) and a(s)^(n-o) b^o a positive
combination of powers s^-e, so the tail is a combination of power sums over s >= M cached per
universe, noise and power; its rounding (the polynomials may cancel) is bounded on every call
from the same combination with absolute coefficients, and past the bound every size is summed.
Per call that costs O(W n (k + sum of counts)) and the sizes below M, nothing over |V|; a total
n of demonstrations not seen before in that universe adds one pass over the sizes, cached.
"""

from functools import lru_cache
import math
from typing import Hashable, Mapping, Optional, Sequence

import numpy as np

from .member_weights import check_grid, Member, size_arrays
from .size_sums import log_factorial_table, SIZE_SUM_ERROR
from .tail_sums import (power_sums_between, SUM_ERROR, tail_polynomials,
                        tail_start, TERM_ERROR)
from ..feedback.semirings import WeightSum

_EPS = float(np.finfo(float).eps)
#: Most table entries times sizes one sum may multiply (else the grid).
MAX_PRODUCT_CELLS = 4_000_000
#: Largest relative mass left out of a truncated row or column.
_LEFT_OUT = 1e-17
#: Terms this far (log) below the largest are dropped, each at most e^_FLUSH of it.
_FLUSH = -700.0
_FLUSHED = math.exp(_FLUSH)
_TINY = 1e-300


@lru_cache(maxsize=256)
def subset_table(counts: tuple[int, ...]) -> np.ndarray:
    """
    Return T[q, o]: how many q-subsets of values with these counts hold o demonstrations.

    Built per class of equal counts ((1 + v y^c)^k expanded by binomials), in floats: every
    entry is a sum of positive integers, exact below 2^53 and within a few ulps above.
    """
    total = sum(counts)
    table = np.zeros((len(counts) + 1, total + 1))
    table[0, 0] = 1.0
    filled = 0
    for count in sorted(set(counts)):
        times = counts.count(count)
        grown = np.zeros_like(table)
        for j in range(times + 1):
            grown[j:filled + j + 1, j * count:] += math.comb(times, j) * table[
                :filled + 1, :total + 1 - j * count]
        table, filled = grown, filled + times
    table.flags.writeable = False
    return table


def _exp_normal(logs: np.ndarray) -> np.ndarray:
    """Return exp(logs) (logs <= 0), the terms below e^-700 as 0: subnormals are slow."""
    return np.exp(np.where(logs < _FLUSH, -np.inf, logs))


def noisy_size_sum(universe: int, relevant: Optional[float], noise: float, hard: int,
                   hard_count: int, free: Sequence[int]) -> Optional[WeightSum]:
    """
    Return the total weight (and mean log weight) of the noisy members holding ``hard`` values.

    ``hard_count`` demonstrations fall on the hard values, ``free`` lists the counts of the
    other demonstrated values; ``relevant`` None gives every size the same mass (Ĥ). As the
    grid of :class:`~member_weights.PowerSetWeights` sums it, with an error within
    SIZE_SUM_ERROR; None when that bound cannot be met or the product is too big. The sizes
    from M on are summed in closed form (:func:`_tail`) when its measured bound allows, else
    one by one.
    """
    free = tuple(sorted(free))
    start = tail_start(universe, hard + len(free))
    summed = None if start is None else _size_sum(universe, relevant, noise, hard, hard_count,
                                                  free, start)
    return summed if summed is not None else _size_sum(universe, relevant, noise, hard,
                                                       hard_count, free, None)


def _size_sum(universe: int, relevant: Optional[float], noise: float, hard: int,
              hard_count: int, free: tuple[int, ...], start: Optional[int]
              ) -> Optional[WeightSum]:
    """Sum as :func:`noisy_size_sum`, the sizes from ``start`` on in closed form (None: none)."""
    width = len(free)
    named = hard + width
    others = universe - named
    n = hard_count + sum(free)
    first = max(hard, 1)
    if others < 0 or first > universe - 1 or noise <= 0:
        return None
    log_prior, log_a = size_arrays(universe, relevant, noise)
    log_b = math.log(noise / universe)
    table = subset_table(free)
    rows = np.arange(width + 1)
    # o_min(q): the q smallest counts; the columns are counted from it.
    low = np.concatenate(([0], np.cumsum(free, dtype=np.int64)))
    high = np.concatenate(([0], np.cumsum(free[::-1], dtype=np.int64)))
    lf = log_factorial_table(universe)
    parts = []
    tail = None if start is None else _tail(universe, relevant, noise, named, n, table, start)
    if start is not None and tail is None:
        return None
    # With a closed-form tail the sizes below M are few: one part keeps every row.
    ranges = ((first, min(named, universe), width + 1), (max(named, first), universe, None)) if (
        tail is None) else ((first, start, width + 1),)
    for begin, stop, keep in ranges:
        if begin >= stop:
            continue
        found = _part(begin, stop, keep, table, (low, high), rows, free, others, named, n,
                      log_prior, log_a, log_b, lf)
        if found is None:
            return None
        parts.append(found + (found[3],))
    if tail is not None:
        parts.append(tail)
    wild = float(log_prior[universe]) + n * float(log_a[universe])
    top = max([p[0] for p in parts] + [wild])
    shares = [math.exp(p[0] - top) for p in parts]
    total = sum(p[1] * f for p, f in zip(parts, shares)) + math.exp(wild - top)
    weighted = sum(p[2] * f for p, f in zip(parts, shares)) + wild * math.exp(wild - top)
    mean = weighted / total
    # Each part's relative errors reach Z and the sum of w log w through its shares of them;
    # every log weight is <= 0, so both are sums of one sign and the mean (their ratio) is off
    # by at most the two relative errors together.
    error = sum(p[3] * p[1] * f for p, f in zip(parts, shares)) / total
    error_weighted = sum(p[4] * abs(p[2]) * f for p, f in zip(parts, shares)) / max(
        abs(weighted), _TINY)
    if error > SIZE_SUM_ERROR or error + error_weighted + 4 * _EPS > SIZE_SUM_ERROR:
        return None
    return WeightSum(top + math.log(total), mean)


def _tail(universe: int, relevant: Optional[float], noise: float, named: int, n: int,
          table: np.ndarray, start: int) -> Optional[tuple[float, float, float, float, float]]:
    """
    Sum the sizes M..N-1 in closed form: (scale, total, total x mean log, both relative errors).

    The members of size s holding the k = r + W named values but a set Q of q free ones number
    C(N - k, s - k + q), and C(N - k, s - k + q) / C(N, s) = P_{k-q}(s) P_q(N - s) / P_k(N);
    a(s)^(n-o) b^o = sum_e C(n - o, e) (1 - eps)^e s^-e b^(n-e), every term positive. So the
    tail is a combination of power sums U(p) = sum_{s>=M} (s/M)^-p (and the same times log C(N,
    s) and log a(s)), cached per universe, noise and p: O(W n (k + |table|)) per call, none over
    the sizes. The polynomial rows may cancel; each combination is also summed with absolute
    coefficients, which bounds its rounding, and the bound is returned (None: not positive).
    """
    width = table.shape[0] - 1
    r0, r_choose, r_a, a0, a_choose, a_a, base, top, largest = _tail_rows(
        universe, noise, named, width, n, start)
    kept, kept_in, kept_out = _binomial_columns(n, table.shape[1])
    nb, nb_in, nb_out = table @ kept, table @ kept_in, table @ kept_out
    if relevant is None or universe == 1:
        log_rho = -math.log(universe)
    else:
        log_rho = math.log(relevant) - math.log(universe - 1)
    log_falling = math.fsum(math.log(universe - i) for i in range(named))    # log P_k(N)
    log_b = math.log(noise / universe)
    total = float((base * nb * r0).sum())
    first = log_rho * r0 - r_choose                 # sum of w (log rho - log C(N, s)) <= 0
    weighted = float((base * (nb * first + nb_in * r_a + nb_out * (log_b * r0))).sum())
    if not total > 0 or not weighted < 0:
        return None
    # Rounding: the power sums (as size_sums models them), each combination (its absolute
    # coefficients), the exponentials of the log scales and the sums over o, e and q.
    spread = max(named, n) * math.log(universe / start)
    combine = TERM_ERROR * spread + SUM_ERROR + (named + 4) * _EPS
    scales = 4 * _EPS * (largest + abs(top) + 2 * math.lgamma(n + 1) + 2) + (
        table.shape[1] + 4) * _EPS
    cells = base.size
    error = float((base * nb * (a0 * combine + np.abs(r0) * scales)).sum()) + (
        cells + 2) * _EPS * total + cells * _FLUSHED
    error_weighted = float((base * (
        nb * ((abs(log_rho) * a0 + a_choose) * (combine + 8 * _EPS) + np.abs(first) * scales)
        + nb_in * (a_a * (combine + 8 * _EPS) + np.abs(r_a) * scales)
        + nb_out * abs(log_b) * (a0 * combine + np.abs(r0) * scales))).sum()) + (
        3 * cells + 4) * _EPS * abs(weighted) + cells * _FLUSHED
    return (top + log_rho - log_falling, total, weighted, error / total,
            error_weighted / -weighted)


@lru_cache(maxsize=256)
def _tail_rows(universe: int, noise: float, named: int, width: int, n: int, start: int):
    """
    Return what the tail takes from (N, eps, k, W, n) alone, cached (a stream repeats them).

    R[q, e] = sum_j c[q, j] U(e - j) for U and its log C(N, s) and log a(s) weighted forms,
    the same with |c[q, j]| (the rounding bound), and the row and column scales
    (M^(k-q) N^q C(n, e) ((1 - eps)/M)^e b^(n-e), over their largest, and its log).
    """
    signed, absolute = tail_polynomials(universe, named, start)
    signed, absolute = signed[:width + 1], absolute[:width + 1]
    # U(e - j) for e = 0..n, j = 0..k: p runs from -k to n.
    sums = power_sums_between(universe, start, noise, -named, n)
    index = np.arange(n + 1)[None, :] - np.arange(named + 1)[:, None] + named
    u0, u_choose, u_a = (sums[:, k][index] for k in range(3))
    lf = log_factorial_table(n)
    e = np.arange(n + 1)
    q = np.arange(width + 1)
    log_m = math.log(start)
    log_base = ((named - q) * log_m + q * math.log(universe))[:, None] + (
        lf[n] - lf[e] - lf[n - e] + e * (math.log(1 - noise) - log_m)
        + (n - e) * math.log(noise / universe))[None, :]
    top = float(log_base.max())
    return (signed @ u0, signed @ u_choose, signed @ u_a, absolute @ u0, absolute @ u_choose,
            absolute @ -u_a, _exp_normal(log_base - top), top, float(np.abs(log_base).max()))


@lru_cache(maxsize=256)
def _binomial_columns(n: int, columns: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return K[o, e] = C(n - o, e) / C(n, e) for o < ``columns``, and K (n - o), K o."""
    lf = log_factorial_table(n)
    outside = np.arange(columns)
    e = np.arange(n + 1)
    inner = (n - outside)[:, None]
    with np.errstate(invalid='ignore'):
        log_k = np.where(e[None, :] <= inner, lf[np.maximum(inner, 0)]
                         - lf[np.maximum(inner - e[None, :], 0)] - lf[n] + lf[n - e][None, :],
                         -math.inf)
    kept = _exp_normal(log_k)
    return kept, kept * inner, kept * outside[:, None]


def _part(begin: int, end: int, keep: Optional[int], table, bounds, rows, free, others: int,
          named: int, n: int, log_prior, log_a, log_b: float, lf
          ) -> Optional[tuple[float, float, float, float]]:
    """Sum the sizes begin..end-1: (scale, total, total x mean log, relative error)."""
    low, high = bounds
    width = len(free)
    sizes = np.arange(begin, end)
    la = log_a[begin:end]
    base = log_prior[begin:end] + n * la
    lx = log_b - la                             # log x(s) < 0
    x_top = math.exp(float(lx.max()))
    depth = keep if keep is not None else min(width + 1, 8)
    while True:
        q = rows[:depth]
        j = sizes[None, :] - named + q[:, None]      # anonymous values held
        live = (j >= 0) & (j <= others)
        # Columns: enough that the left-out powers weigh below _LEFT_OUT of the first.
        log_rows = lf[width] - lf[q] - lf[width - q]
        spare = (float(log_rows.max()) - math.log(_LEFT_OUT) - math.log1p(-x_top)) / (
            -math.log(x_top))
        # No row holds more than o_max(q) - o_min(q) + 1 columns (the q most shown values).
        widest = int((high[q] - low[q]).max())
        span = int(min(n, widest, max(1, math.ceil(spare)))) + 1
        if depth * span * len(sizes) > MAX_PRODUCT_CELLS:
            return None
        columns = np.arange(span)
        index = np.minimum(low[q][:, None] + columns[None, :], table.shape[1] - 1)
        coefficients = np.where(low[q][:, None] + columns[None, :] < table.shape[1],
                                table[q[:, None], index], 0.0)
        powers = np.empty((span, len(sizes)))
        powers[0] = 1.0
        if span > 1:
            powers[1:] = np.exp(lx)[None, :]
            np.cumprod(powers[1:], axis=0, out=powers[1:])
        held_o = coefficients * (low[q][:, None] + columns[None, :])
        sums, outside = coefficients @ powers, held_o @ powers      # sums >= 1 where live
        # log C(m, j) along j = s - r - W + q: one vector, each row a window of it.
        first_j = begin - named
        held = np.arange(first_j, first_j + len(sizes) + depth - 1)
        inside_m = (held >= 0) & (held <= others)
        line = np.full(len(held), -np.inf)
        picked = held[inside_m]
        line[inside_m] = lf[others] - lf[picked] - lf[others - picked]
        log_choose = np.lib.stride_tricks.sliding_window_view(line, len(sizes))[:depth]
        with np.errstate(divide='ignore', invalid='ignore'):
            terms = log_choose + low[q][:, None] * lx[None, :] + np.log(sums)
        weights = base[None, :] + terms
        scale = float(weights.max())
        if scale == -math.inf:
            return scale, 0.0, 0.0, 0.0
        mass = _exp_normal(weights - scale)
        total = float(mass.sum())
        left_out = 0.0
        if keep is None and depth < width + 1:
            # Rows past the last: at most its mass times r / (1 - r), r bounding their ratio.
            last = depth - 1
            jl = j[last]
            ratio = np.maximum(0.0, ((width - last) / (last + 1)) * np.exp(free[0] * lx) * (
                (others - jl) / (jl + 1.0)))
            worst = float(ratio.max())
            left_out = math.inf if worst >= 0.5 else float(
                (mass[last] * ratio / (1 - ratio)).sum()) / total
            if left_out > SIZE_SUM_ERROR / 100:
                depth = min(width + 1, depth * 2)
                continue
        break
    # Sum of w log w: log w = base + o log x, and the o-weighted sums are ``outside``.
    with np.errstate(invalid='ignore', divide='ignore'):
        share_out = np.where(live, outside / np.where(live, sums, 1.0), 0.0)
    weighted = float((mass * base[None, :]).sum() + (mass * share_out * lx[None, :]).sum())
    # Rounding of this method (powers, products, sums of positive terms); the log counts
    # themselves are as the grid's (a few ulps of log N!, from lgamma: never a cumulative sum).
    rounding = 16 * _EPS * (2 * span + depth + 8) + 2 * _EPS * len(sizes) + mass.size * _FLUSHED
    return scale, total, weighted, left_out + width * _LEFT_OUT + rounding


def noisy_heaviest(universe: int, relevant: float, noise: float, hard: int, hard_count: int,
                   free: Sequence[int]) -> Optional[tuple[float, int, int]]:
    """
    Return (log weight, size, free values held) of the heaviest noisy member, as the grid's.

    a(s) > b, so a member of size s is heaviest holding the most demonstrations: the hard
    values and the min(s - r, W) most shown free ones. Below r + W that is one candidate per
    size; from r + W on every demonstration is inside and log w is convex in the size (as
    -log C(N, s) and log((1 - eps)/s + eps/N) are), so the ends of the range and the
    wildcard are the candidates. Ties: the smaller size, as the grid's stream. None if no
    size has weight.
    """
    shown = sorted(free, reverse=True)
    top = [0]
    for count in shown:
        top.append(top[-1] + count)
    n = hard_count + top[-1]
    named = hard + len(free)
    log_prior, log_a = size_arrays(universe, relevant, noise)
    log_b = math.log(noise / universe)
    best: Optional[tuple[float, int, int]] = None
    ends = sorted({max(named, 1), universe - 1, universe})
    for size in list(range(max(hard, 1), min(named, universe))) + [
            s for s in ends if max(named, 1) <= s <= universe]:
        held = min(size - hard, len(free))
        inside = hard_count + top[held]
        outside = n - inside
        log_w = float(log_prior[size]) + inside * float(log_a[size]) + (
            outside * log_b if outside else 0.0)
        if log_w > -math.inf and (best is None or log_w > best[0]):
            best = (log_w, size, held)
    return best


def most_shown_first(free: Sequence, counts, held: int) -> list:
    """Return the ``held`` most shown of ``free`` (value-set order), the first of equals."""
    if held >= len(free):
        return list(free)
    threshold = sorted((counts[v] for v in free), reverse=True)[held - 1] if held else math.inf
    above = [v for v in free if counts[v] > threshold]
    level = [v for v in free if counts[v] == threshold][:held - len(above)]
    return above + level


def noisy_by_size(universe: int, relevant: Optional[float], noise: float,
                  counts: Mapping[Hashable, int], required: Member, heaviest: bool = False
                  ) -> Optional[tuple[WeightSum, Optional[tuple[float, int, int]]]]:
    """
    Sum the noisy power-set members holding ``required`` by size, with the heaviest if asked.

    The one place that splits the counts into those on the required values and the others'
    (for :class:`~member_weights.PowerSetWeights` and the report's factor alike); refused past
    the grid limit as the grid would be. None: the bound is not met (then sum the grid).
    """
    hard_count = sum(counts.get(v, 0) for v in required)
    check_grid(sum(counts.values()), hard_count, universe)
    shown = [c for v, c in counts.items() if v not in required]
    total = noisy_size_sum(universe, relevant, noise, len(required), hard_count, shown)
    if total is None:
        return None
    return total, (noisy_heaviest(universe, relevant, noise, len(required), hard_count, shown)
                   if heaviest else None)
