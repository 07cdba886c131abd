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
One power-set cart set's posterior total and heaviest member, summed without building keys.

The per-demonstration report needs, per parameter, the weight of the members holding the hard
values and the member :meth:`PowerSetWeights.stream` gives first. These are the same sums as
:class:`~member_weights.PowerSetWeights`, over the same (count inside, size) cells with the
same log weights (so the same ties), but in plain Python over the few live cells instead of a
NumPy grid over all of them: without noise one row of sizes (cached per number of hard values),
with noise the exact subset counts of the few demonstrated values that are free.
"""

from functools import lru_cache
import math
from typing import Callable, Hashable, Mapping, Optional, Sequence

import numpy as np

from .member_weights import (check_grid, log_factorials, Member, NEG_INF, noise_free_row, pool,
                             Scored, size_arrays, SMALL_ROW, subsets_summing)
from .size_sums import noise_free_size_sum
from ..feedback.semirings import WeightSum

#: Most (count inside, size) cells a noisy sum runs in plain Python (else the NumPy grid).
SMALL_CELLS = 512
#: Most free demonstrated values whose subset counts a noisy sum lists (2^8 at most).
SMALL_FREE = 8
#: How many noise-free results are kept: one per (|V|, prior, hard values, demonstrations).
NOISE_FREE_KEPT = 4096


@lru_cache(maxsize=NOISE_FREE_KEPT)
def noise_free_power_set(universe: int, relevant: Optional[float], base: int, n: int
                         ) -> tuple[WeightSum, int, float]:
    """
    Measure the noise-free power-set members holding ``base`` given values, all free otherwise.

    The given values must include every demonstrated one (n demonstrations). Return the total
    (as :meth:`PowerSetWeights.measure`), the heaviest size and its log weight (ties: smaller
    size, as :meth:`PowerSetWeights.stream`). A pure function of its arguments, so kept: the
    parameters of one size with as many hard values share it, in one state and across states.
    """
    others = universe - base
    if others <= SMALL_ROW:
        terms = []
        best, best_size = NEG_INF, 0
        for size, lc, lp, la in _noise_free_cells(universe, relevant, base):
            log_w = lp + n * la
            terms.append((lc + log_w, log_w))
            if log_w > best:
                best, best_size = log_w, size
        return pool(terms), best_size, best
    summed = noise_free_size_sum(universe, relevant, base, n) if relevant is not None else None
    if summed is not None:
        # log w is convex in the size (both -log C(N, s) and -n log s are), so the heaviest
        # size is an end of the range or the wildcard; ties prefer the smaller, as the grid.
        best, best_size = NEG_INF, 0
        for size, log_prior, log_a in _range_ends(universe, relevant, base):
            log_w = log_prior + n * log_a
            if log_w > best:
                best, best_size = log_w, size
        return summed, best_size, best
    log_choose, log_prior, log_a, first = _noise_free_arrays(universe, relevant, base)
    log_weight = log_prior + n * log_a
    terms = log_choose + log_weight
    top = terms.max()
    scaled = np.exp(terms - top)
    total = scaled.sum()
    k = int(np.argmax(log_weight))
    return (WeightSum(float(top + math.log(total)),
                      float((scaled * log_weight).sum() / total)),
            first + k, float(log_weight[k]))


@lru_cache(maxsize=1024)
def _range_ends(universe: int, relevant: float, base: int
                ) -> tuple[tuple[int, float, float], ...]:
    """Return (size, log prior, log a) of the ends of the size range and the wildcard, in order."""
    log_prior, log_a = size_arrays(universe, relevant, 0.0)
    first = max(base, 1)
    return tuple((size, float(log_prior[size]), float(log_a[size]))
                 for size in sorted({first, universe - 1, universe}) if size >= first)


@lru_cache(maxsize=1024)
def _noise_free_cells(universe: int, relevant: Optional[float], base: int
                      ) -> tuple[tuple[int, float, float, float], ...]:
    """Return :func:`noise_free_row` of the members holding ``base`` values (built once)."""
    return noise_free_row(universe, relevant, base, universe - base)


@lru_cache(maxsize=64)
def _noise_free_arrays(universe: int, relevant: Optional[float], base: int):
    """Log C(others, j), log prior and log a by size from base (size 0 left out), first size."""
    others = universe - base
    log_prior, log_a = size_arrays(universe, relevant, 0.0)
    log_fact = log_factorials(others)
    log_choose = log_fact[others] - log_fact - log_fact[::-1]
    skip = 1 if base == 0 else 0
    return log_choose[skip:], log_prior[base + skip:], log_a[base + skip:], base + skip


def noisy_power_set(universe: int, relevant: Optional[float], noise: float,
                    counts: Mapping[Hashable, int], required: Member, free: Sequence[Hashable],
                    anonymous: Callable[[int], Sequence[Hashable]]
                    ) -> Optional[tuple[WeightSum, Scored]]:
    """
    Measure the noisy power-set members holding ``required``, with the heaviest one.

    ``free`` lists the demonstrated values outside ``required`` in value-set order,
    ``anonymous(k)`` the first k values nobody demonstrated outside it. None when the live
    cells are too many for plain Python (the caller then sums the NumPy grid);
    PosteriorUnavailable past the grid limit, as the grid.
    """
    n = sum(counts.values())
    base = len(required)
    inside0 = sum(counts.get(v, 0) for v in required)
    check_grid(n, inside0, universe)
    others = universe - base - len(free)
    if len(free) > SMALL_FREE:
        return None
    free_counts = tuple(counts[v] for v in free)
    subsets = _subset_counts(free_counts)
    if len(subsets) * (others + len(free) + 1) > SMALL_CELLS:
        return None
    log_prior, log_a = size_arrays(universe, relevant, noise)
    log_b = math.log(noise / universe)
    terms = []
    best: Optional[tuple[float, int, int]] = None
    for c in sorted(subsets):
        by_size = subsets[c]
        inside = inside0 + c
        outside = n - inside
        miss = outside * log_b if outside else 0.0
        for size in range(max(base, 1), base + len(free) + others + 1):
            count = sum(number * math.comb(others, size - base - t)
                        for t, number in by_size.items() if 0 <= size - base - t <= others)
            if not count:
                continue
            log_w = float(log_prior[size]) + inside * float(log_a[size]) + miss
            terms.append((math.log(count) + log_w, log_w))
            # Ties as the grid's stream: the smaller size, then fewer demonstrations inside.
            if best is None or log_w > best[0] or (log_w == best[0] and size < best[1]):
                best = (log_w, size, c)
    if best is None:
        return pool(terms), None
    log_w, size, c = best
    for t in range(len(free) + 1):
        extra = size - base - t
        if 0 <= extra <= others and t in subsets[c]:
            picked = next(subsets_summing(tuple(free), free_counts, t, c))
            return pool(terms), (log_w, required | frozenset(picked) | frozenset(
                anonymous(extra)))
    raise AssertionError('a live cell has a member')


def _subset_counts(counts: tuple[int, ...]) -> dict[int, dict[int, int]]:
    """Return {c: {t: number of t-subsets of the positions whose counts sum to c}} (exact)."""
    table: dict[tuple[int, int], int] = {(0, 0): 1}
    for count in counts:
        grown = dict(table)
        for (t, c), number in table.items():
            grown[t + 1, c + count] = grown.get((t + 1, c + count), 0) + number
        table = grown
    by_total: dict[int, dict[int, int]] = {}
    for (t, c), number in table.items():
        by_total.setdefault(c, {})[t] = number
    return by_total
