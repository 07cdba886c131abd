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
An interval family's posterior sums in closed form over sizes: one block of values at a time.

A range of size k holding m of the n demonstrations weighs f_m(k) b^(n - m), with f_m(k) =
prior(k) a(k)^m. The ranges covering exactly one block of demonstrated values (or none, in a
gap between them) have their start in one run of positions and their end in another: a
rectangle, whose ranges of size k number a trapezoid in k (pieces of slope +1, 0 and -1). So a
block weighs sum_k count(k) f_m(k) over at most three k-ranges. Each f_m is kept as a pyramid
of aligned sums (every 2^j consecutive sizes: their sum, and the sums weighted by the distance
to either end of the run), so any k-range under any of those slopes is a sum of at most
2 log2 n stored positive numbers: nothing cancels, and the rounding is bounded per call
(:data:`~size_sums.SIZE_SUM_ERROR`; past it the caller sums its runs of starts instead). The
pyramids depend on (n, rho, noise, m) only and are shared by every later state.
"""

from collections import OrderedDict
from functools import lru_cache
import math
import threading
from typing import Optional

import numpy as np

from .member_weights import NEG_INF
from .size_sums import SIZE_SUM_ERROR
from ..feedback.semirings import WeightSum

_EPS = float(np.finfo(float).eps)
#: Absolute error of one scaled term whose float underflowed (subnormal or 0), generously.
_TINY = 2.0 ** -1000
#: Bytes the pyramids of one universe may hold (least recently used ones are rebuilt).
TABLE_BYTES = 64 << 20
#: Most blocks one closed-form sum weighs (beyond it the caller's runs are cheaper).
MAX_BLOCKS = 200_000
#: Most pyramids (distinct counts inside) one universe keeps.
MAX_ROWS = 1024
_QUANTITIES = 6     # f: sum, left-weighted, right-weighted; the same for f x (-log f)


class SizeTables:
    """The log prior and log a(k) of one universe by size, and the pyramids of its f_m."""

    def __init__(self, n: int, relevant: float, noise: float) -> None:
        self.n = n
        # Log prior of one range by size 1..n (index 0 unused), in the explicit family's terms.
        self.log_prior = np.array([NEG_INF] + [
            (math.log(1 - relevant) if k == n else
             math.log(relevant) - math.log(n - 1) - math.log(n - k + 1)) if n > 1 else 0.0
            for k in range(1, n + 1)])
        self.log_a = np.array([0.0] + [math.log((1 - noise) / k + noise / n)
                                       for k in range(1, n + 1)])
        for table in (self.log_prior, self.log_a):
            table.flags.writeable = False
        self.log_b = math.log(noise / n) if noise > 0 else NEG_INF
        size = 1 << max(1, n.bit_length())     # a power of two above every size
        self.width = size
        self.levels = size.bit_length()          # level j: aligned runs of 2^j sizes
        self.offsets = np.array([2 * size - (2 * size >> j) for j in range(self.levels)])
        self._level = np.arange(self.levels, dtype=np.int64)
        self._run_sizes = 1 << self._level      # sizes in one aligned run of each level
        #: Added before the shifts of the pieces' low and high (ceil of low, floor of high + 1).
        self._rounding = np.array((self._run_sizes - 1, np.ones_like(self._level)))[:, None, :]
        row_bytes = _QUANTITIES * 2 * size * 8
        self.capacity = max(8, min(MAX_ROWS, TABLE_BYTES // row_bytes))
        self._store = np.zeros((0, 2 * size, _QUANTITIES))
        self._row_of = np.full(0, -1, dtype=np.int64)     # count inside -> row (-1: none)
        self._rows: 'OrderedDict[int, int]' = OrderedDict()
        #: Held while rows are looked up, built or read (several sessions may share a universe).
        self.lock = threading.Lock()
        self.shift = np.zeros(0)
        #: Per row: relative error of a term, and the largest -log f_m (for f x -log f).
        self.term_error = np.zeros(0)
        self.largest_log = np.zeros(0)
        # The exponents' own float error: each log table entry is a few roundings of logs.
        self._log_error = 4 * _EPS * (float(np.abs(self.log_prior[1:]).max()) + 4)
        self._a_error = 4 * _EPS * (float(np.abs(self.log_a[1:]).max()) + 4)

    def rows(self, counts: np.ndarray) -> Optional[np.ndarray]:
        """Return the store row of each count inside (built on first use), or None: too many."""
        if len(counts) and counts.max() < len(self._row_of):
            rows = self._row_of[counts]
            if rows.min() >= 0:
                for m in set(counts.tolist()):
                    self._rows.move_to_end(m)
                return rows
        distinct = np.unique(counts)
        if len(distinct) > self.capacity:
            return None
        for m in distinct.tolist():
            if m in self._rows:
                self._rows.move_to_end(m)
            else:
                self._build(m, distinct)
        return self._row_of[counts]

    def _build(self, m: int, keep: np.ndarray) -> int:
        """Fill a free (or the least recently used, not in ``keep``) row with f_m's pyramid."""
        if len(self._rows) < self.capacity:
            row = len(self._rows)
            if row == len(self._store):     # grow by doubling, up to the capacity
                grown = min(self.capacity, max(8, 2 * row))
                self._store = np.concatenate((self._store, np.zeros(
                    (grown - row,) + self._store.shape[1:])))
                for name in ('shift', 'term_error', 'largest_log'):
                    setattr(self, name, np.concatenate((getattr(self, name),
                                                        np.zeros(grown - row))))
        else:
            old = next(k for k in self._rows if k not in set(keep.tolist()))
            row = self._rows.pop(old)
            self._row_of[old] = -1
        exponent = self.log_prior[1:] + m * self.log_a[1:]
        shift = float(exponent.max())
        f = np.zeros(self.width)
        f[1:self.n + 1] = np.exp(exponent - shift)
        g = np.zeros(self.width)
        g[1:self.n + 1] = f[1:self.n + 1] * -exponent
        store = self._store[row]
        for base, values in ((0, f), (3, g)):
            total, left, right = values, np.zeros(self.width), np.zeros(self.width)
            for j in range(self.levels):
                start = self.offsets[j]
                store[start:start + len(total), base] = total
                store[start:start + len(total), base + 1] = left
                store[start:start + len(total), base + 2] = right
                if len(total) == 1:
                    break
                half = float(1 << j)
                a, b = total[0::2], total[1::2]
                left = left[0::2] + left[1::2] + half * b
                right = right[0::2] + right[1::2] + half * a
                total = a + b
        self.shift[row] = shift
        # The exponent's error (log tables, m products, the shift), then exp's own.
        self.term_error[row] = (self._log_error + m * self._a_error + 4 * _EPS * (
            abs(shift) + abs(exponent).max()) + 4 * _EPS) * 1.01
        self.largest_log[row] = float(-exponent.min())
        self._rows[m] = row
        if m >= len(self._row_of):
            self._row_of = np.concatenate((self._row_of, np.full(
                max(m + 1, 2 * len(self._row_of)) - len(self._row_of), -1, dtype=np.int64)))
        self._row_of[m] = row
        return row

    def piece_sums(self, rows: np.ndarray, low: np.ndarray, high: np.ndarray,
                   slope: np.ndarray, anchor: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """
        Return per piece sum_k count(k) f(k) and sum_k count(k) f(k) (-log f(k)), k = low..high.

        count(k) = anchor + (k - low) for slope +1, anchor + (high - k) for -1, anchor for 0;
        each piece is a sum of stored positive numbers (the aligned runs that tile low..high).
        """
        return self.stacked_piece_sums(rows, np.array((low, high, slope, anchor)))

    def stacked_piece_sums(self, rows: np.ndarray, columns: np.ndarray
                           ) -> tuple[np.ndarray, np.ndarray]:
        """Return :meth:`piece_sums` of the pieces whose low, high, slope, anchor are rows."""
        # Per level j: lo = ceil(low / 2^j), hi = floor((high + 1) / 2^j), the aligned runs
        # lo..hi-1 within low..high; at each level the left end's run when lo is odd, then
        # the right end's when hi is odd (side 0, then 1), as a segment tree takes them.
        ends = (columns[:2, :, None] + self._rounding) >> self._level
        side, piece, level = np.nonzero((ends[0] < ends[1]) & (ends & 1 == 1))
        index = ends[side, piece, level] - side
        first = index << level
        flat = self._store.reshape(-1, _QUANTITIES)     # row r, place i: r x 2 width + i
        picked = flat[rows[piece] * (2 * self.width) + self.offsets[level] + index]  # runs x 6
        low, high, slope, anchor = columns[:, piece]
        up, down = slope > 0, slope < 0
        to_low = np.where(up, first - low, 0)
        to_high = np.where(down, high - first - self._run_sizes[level] + 1, 0)
        times = anchor + to_low + to_high
        # Both quantities (f, f x -log f) at once: columns 0, 3 the sums, 1, 4 and 2, 5 the
        # sums weighted by the distance to the left and to the right end.
        run = times[:, None] * picked[:, 0::3] + np.where(up[:, None], picked[:, 1::3], np.where(
            down[:, None], picked[:, 2::3], 0.0))
        pieces = len(rows)
        return (np.bincount(piece, run[:, 0], minlength=pieces),
                np.bincount(piece, run[:, 1], minlength=pieces))

    def pyramid_error(self) -> float:
        """Relative rounding of one piece's sums: the pyramid's levels and the query's sum."""
        return (12 * self.levels + 16) * _EPS


@lru_cache(maxsize=16)
def size_tables(n: int, relevant: float, noise: float) -> SizeTables:
    """Return the tables of one universe (depend on n, rho and the noise only), kept."""
    return SizeTables(n, relevant, noise)


@lru_cache(maxsize=64)
def _quantity_offsets(queries: int) -> np.ndarray:
    """Return 0, q, 2q, 3q as a column: the bins of four quantities of q queries."""
    offsets = np.arange(0, 4 * queries, queries)[:, None]
    offsets.flags.writeable = False
    return offsets


@lru_cache(maxsize=64)
def _pairs(w: int) -> tuple[np.ndarray, np.ndarray]:
    """Return every i <= j below w (read only)."""
    i, j = np.triu_indices(w)
    i.flags.writeable = j.flags.writeable = False
    return i, j


def demonstrated_blocks(positions: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """
    Return every gap and every block i..j of the demonstrated values (in order) as one table.

    A range covers exactly the block i..j when it starts after the (i-1)-th value and at most
    at the i-th, and ends at least at the j-th and before the (j+1)-th; a range within the gap
    t (before the t-th value) starts and ends in it. Rows: earliest and latest start, earliest
    and latest end, count inside, and the first and last value index of the entry (a gap t:
    t and t - 1), so that a window holding the values low..high-1 takes the entries whose
    first index is >= low and last < high. The gaps come first, then the blocks.
    """
    i, j = _pairs(len(positions))
    total = np.concatenate(([0], np.cumsum(counts)))
    gap_first = np.concatenate(([0], positions + 1)).astype(np.int64)
    gap_last = np.concatenate((positions - 1, [_FAR])).astype(np.int64)
    t = np.arange(len(gap_first))
    table = np.concatenate((
        np.array((gap_first, gap_last, gap_first, gap_last, 0 * t, t, t - 1)),
        np.array((gap_first[i], positions[i], positions[j], gap_last[j + 1],
                  total[j + 1] - total[i], i, j), dtype=np.int64)), axis=1)
    table.flags.writeable = False
    return table


_FAR = 1 << 62      # beyond any position
#: Per trapezoid segment (rising, flat, falling): its slope.
_SLOPES = np.array([[1], [0], [-1]])


def window_pieces(positions: np.ndarray, blocks: np.ndarray, first: np.ndarray,
                  last: np.ndarray, span_first: np.ndarray, span_last: np.ndarray,
                  query: np.ndarray) -> np.ndarray:
    """
    Return the pieces of the ranges within windows first..last holding span_first..span_last.

    Windows without a span have span_first = _FAR, span_last = -_FAR (every range). Rows:
    per piece its sizes low..high, the count of ranges of each size (``anchor`` + (k - low)
    for slope +1, ``anchor`` + (high - k) for -1, ``anchor`` for 0), how many ranges it holds,
    the demonstrations inside each, where its ranges start and end at the earliest (size k
    starts at max(start, end - k + 1) at the earliest) and its query. Only the demonstrated
    values within a window count: a range covers one block of them, or a part of one gap.
    """
    low = np.searchsorted(positions, first)
    high = np.searchsorted(positions, last, side='right')
    entry, w = np.nonzero((blocks[5][:, None] >= low) & (blocks[6][:, None] < high))
    s_lo, s_hi, e_lo, e_hi, held = blocks[:5, entry]
    first, last, span_first, span_last, query = first[w], last[w], span_first[w], span_last[w], (
        query[w])
    # Earliest and latest start and end within the window and around its span (for a block
    # its values lie within the window already: the window's bounds change nothing there).
    start = np.maximum(s_lo, first)
    end_last = np.minimum(e_hi, last)
    start_last = np.minimum(np.minimum(s_hi, last), span_first)
    end = np.maximum(np.maximum(e_lo, first), span_last)
    # A gap in a window without a span: every range within it, L - k + 1 of size k.
    within = (entry <= len(positions)) & (span_first == _FAR)
    rectangle = np.array((start, start_last, end, end_last, held, query))
    triangles = rectangle[:, within] if within.any() else None
    start, start_last, end, end_last, held, asked = rectangle[
        :, ~within & (start <= start_last) & (end <= end_last)]
    wa, we = start_last - start, end_last - end
    smallest, largest = np.minimum(wa, we), np.maximum(wa, we)
    k_min = end - start_last + 1
    ramp = smallest * (smallest + 1) // 2
    # Rising (empty when one side is a single position), flat, falling: low > high is empty.
    trapezoid = np.empty((9, 3, len(k_min)), dtype=np.int64)
    trapezoid[0, 0] = k_min
    np.add(k_min, smallest, out=trapezoid[0, 1])
    np.add(k_min, largest + 1, out=trapezoid[0, 2])
    np.subtract(trapezoid[0, 1], 1, out=trapezoid[1, 0])
    np.add(k_min, largest, out=trapezoid[1, 1])
    np.add(trapezoid[1, 1], smallest, out=trapezoid[1, 2])     # end_last - start + 1
    trapezoid[2] = _SLOPES
    trapezoid[3] = 1
    np.add(smallest, 1, out=trapezoid[3, 1])
    trapezoid[4, 0] = trapezoid[4, 2] = ramp
    np.multiply(largest - smallest + 1, trapezoid[3, 1], out=trapezoid[4, 1])
    trapezoid[5:] = np.array((held, start, end, asked))[:, None]
    pieces = trapezoid.reshape(9, -1)
    if triangles is not None:
        gap_start, gap_end, gap_asked = triangles[0], triangles[3], triangles[5]
        length = gap_end - gap_start + 1
        ones = np.ones_like(length)
        pieces = np.concatenate((pieces, np.array((
            ones, length, -ones, ones, length * (length + 1) // 2, 0 * ones, gap_start,
            gap_start, gap_asked))), axis=1)
    return pieces[:, pieces[0] <= pieces[1]]


def closed_sums(tables: SizeTables, n: int, columns: np.ndarray,
                query: np.ndarray, queries: int
                ) -> list[Optional[tuple[WeightSum, float]]]:
    """
    Return per query the total weight of its pieces (:func:`window_pieces`), its log's bound.

    Piece p belongs to query ``query[p]``; each range holding m of the n demonstrations
    weighs f_m(k) b^(n - m). None for a query whose bound (on log Z, or relative on the mean
    log weight) passes SIZE_SUM_ERROR, or every query when the tables cannot hold the counts:
    the caller sums its runs instead.
    """
    if tables.log_b == NEG_INF:     # without noise only the ranges holding every one weigh
        keep = columns[5] == n
        columns, query = columns[:, keep], query[keep]
    ranges, inside = columns[4], columns[5]
    empty: list[Optional[tuple[WeightSum, float]]] = [(WeightSum(NEG_INF, 0.0), 0.0)] * queries
    if not len(inside):
        return empty
    with tables.lock:   # a row is rebuilt in place when evicted: read it while it is ours
        rows = tables.rows(inside)
        if rows is None:
            return [None] * queries
        weighted, weighted_g = tables.stacked_piece_sums(rows, columns[:4])
        shift, term_error = tables.shift[rows], float(tables.term_error[rows].max())
        largest = float(tables.largest_log[rows].max())
    # Without noise every piece left holds all n (keep above): nothing is missed.
    missed = (n - inside) * tables.log_b if tables.log_b > NEG_INF else np.zeros(len(inside))
    exponent = shift + missed
    # One error state for the whole: log 0 = -inf, exp's overflow and 0 x inf are handled.
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        scaled = np.log(weighted) + exponent
        if queries == 1:
            top = np.array([scaled.max()])
        else:
            top = np.full(queries, NEG_INF)
            np.maximum.at(top, query, scaled)
        shown = np.isfinite(top)
        offset = np.where(shown, top, 0.0)[query]
        factor = np.exp(exponent - offset)
        # Per piece its weight, its weight times -log w (both terms >= 0), the absolute error
        # of its terms that underflowed, and whether it holds a range: summed per query.
        terms = np.array((weighted, weighted_g - weighted * missed, ranges * _TINY, ranges > 0))
        terms[:3] *= factor
        total, mean_sum, tiny_sum, pieces = np.bincount(
            (query + _quantity_offsets(queries)).ravel(), terms.ravel(),
            minlength=4 * queries).reshape(4, queries)
        # Rounding, relative per term (the terms' exponents, the pyramid, the scales: at most
        # the largest of each), and absolute for the terms that underflowed.
        relative = term_error + tables.pyramid_error() + 4 * _EPS * (
            float(np.abs(exponent).max()) + float(np.abs(offset).max()) + 4)
        largest -= float(missed.min())
        mean = -mean_sum / total
        error_log = 1.01 * (relative + tiny_sum / total + (pieces + 4) * _EPS)
        error_mean = 1.01 * ((mean_sum * relative + tiny_sum * (1 + largest) + total * 4 * _EPS
                              * (largest + 4)) / total + np.abs(mean) * error_log) + (
            8 * _EPS * np.abs(mean))
        log_total = top + np.log(total)
    # Kept: a positive total within both bounds; empty: no range at all; else None (runs).
    kept = shown & (total > 0) & (error_log <= SIZE_SUM_ERROR) & (
        error_mean <= SIZE_SUM_ERROR * np.maximum(1.0, np.abs(mean)))
    columns = zip(log_total.tolist(), mean.tolist(), error_log.tolist(), kept.tolist(),
                  pieces.tolist(), empty)
    return [(WeightSum(lt, m), e) if k else None if p else nothing
            for lt, m, e, k, p, nothing in columns]


def heaviest_range(tables: SizeTables, n: int, columns: np.ndarray
                   ) -> Optional[tuple[float, int, int]]:
    """
    Return (log weight, size, start) of the heaviest range of the pieces, or None.

    log prior(k) + m log a(k) is convex in k below n (both terms are), so over a piece's sizes
    the heaviest is at an end (or the full range, k = n, whose prior is 1 - rho). Ties: the
    smaller range, then the earlier start, as the runs' stream has them; the float is the runs'.
    """
    low, high, _, _, ranges, inside, start, end = columns[:8]
    some = ranges > 0
    low, high, inside, start, end = low[some], high[some], inside[some], start[some], end[some]
    universe = tables.n
    candidates = [(low, start, end, inside), (high, start, end, inside)]
    below = (high == universe) & (high - 1 >= low)
    candidates.append(((high - 1)[below], start[below], end[below], inside[below]))
    size, first, last, held = (np.concatenate([c[i] for c in candidates]) for i in range(4))
    outside = n - held
    if tables.log_b > NEG_INF:
        missed = outside * tables.log_b
    else:   # without noise a range missing a demonstration weighs nothing
        missed = np.where(outside == 0, 0.0, NEG_INF)
    weights = tables.log_prior[size] + (held * tables.log_a[size] + missed)
    if not len(weights) or weights.max() == NEG_INF:
        return None
    starts = np.maximum(first, last - size + 1)
    best = np.flatnonzero(weights == weights.max())
    pick = best[np.lexsort((starts[best], size[best]))[0]]
    return float(weights[pick]), int(size[pick]), int(starts[pick])
