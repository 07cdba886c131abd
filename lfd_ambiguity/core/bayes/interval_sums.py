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
Posterior weights of an interval family, summed over sizes (never over its n(n + 1)/2 ranges).

A range's weight depends on its size k and on how many demonstrations fall inside it. The
prior is the one an ``explicit`` family listing every range gets: the full range (the
parameter is irrelevant) has 1 - rho, each smaller size rho / (n - 1), shared by its n - k + 1
ranges. For one size the demonstrations inside change only where a range's ends cross a
demonstrated position, so the starts fall into a few runs of equal weight: O(n |W|) runs for
|W| distinct demonstrated values, one per size when every demonstration lies in the required
span (always so without noise).
"""

import math
from typing import Hashable, Iterator, Sequence

import numpy as np

from .member_weights import (Evidence, MAX_GRID_CELLS, Member, MemberWeights, NEG_INF,
                             PosteriorUnavailable, Scored)
from ..feedback.semirings import WeightSum
from ..spaces.cart_sets import IntervalFamily


class IntervalWeights(MemberWeights):
    """The ranges of an ordered value set, weighed by size and demonstrations inside."""

    def __init__(self, family: IntervalFamily, relevant: float, evidence: Evidence) -> None:
        self.family = family
        self.evidence = evidence
        n = len(family.value_set)
        # Log prior of one range by size 1..n (index 0 unused), in the explicit family's terms.
        self._log_prior = np.array([NEG_INF] + [
            (math.log(1 - relevant) if k == n else
             math.log(relevant) - math.log(n - 1) - math.log(n - k + 1)) if n > 1 else 0.0
            for k in range(1, n + 1)])
        noise = evidence.noise
        self._log_a = np.array([0.0] + [math.log((1 - noise) / k + noise / n)
                                        for k in range(1, n + 1)])
        self._forget()

    def _forget(self) -> None:
        self._last: tuple = (None, None)
        position = self.family.value_set.position
        shown = sorted((position(v), c) for v, c in self.evidence.counts.items())
        self._positions = np.array([p for p, _ in shown], dtype=np.int64)
        #: Demonstrations at positions before i, for i = 0..n.
        by_position = np.zeros(len(self.family.value_set) + 1, dtype=np.int64)
        for p, c in shown:
            by_position[p + 1] += c
        self._before = np.cumsum(by_position)

    def log_prior(self, member: Member) -> float:
        return float(self._log_prior[len(member)])

    def _runs(self, required: Member, forbidden: Member):
        """Return the runs (log weight, size, first start, last start) for (R, X), kept."""
        if self._last[0] != (required, forbidden):
            parts = [self._window_runs(*w) for w in self.family.windows(required, forbidden)]
            runs = tuple(np.concatenate([p[i] for p in parts]) if parts else np.empty(0)
                         for i in range(4))
            live = runs[0] > NEG_INF
            self._last = ((required, forbidden), tuple(r[live] for r in runs))
        return self._last[1]

    def _window_runs(self, first: int, last: int, span):
        """Return the runs of the ranges within first..last holding ``span`` (None: any)."""
        smallest = 1 if span is None else span[1] - span[0] + 1
        sizes = np.arange(smallest, last - first + 2)
        if span is None:
            low, high = np.full_like(sizes, first), last - sizes + 1
        else:
            low = np.maximum(first, span[1] - sizes + 1)
            high = np.minimum(span[0], last - sizes + 1)
        keep = low <= high
        sizes, low, high = sizes[keep], low[keep], high[keep]
        positions = self._positions
        n = self.evidence.n
        if span is not None and (not len(positions) or (
                span[0] <= positions[0] and positions[-1] <= span[1])):
            # Every demonstration lies in the span, so in every range: one run per size.
            inside = np.full_like(sizes, n)
            begins, ends, run_sizes = low, high, sizes
        else:
            # The demonstrations inside change only where an end crosses a demonstrated value.
            if len(sizes) * (2 * len(positions) + 2) > MAX_GRID_CELLS:
                raise PosteriorUnavailable(
                    f'{len(positions)} demonstrated values over {len(self.family.value_set)} '
                    f'ordered values exceed the posterior grid limit ({MAX_GRID_CELLS} cells)')
            cuts = np.concatenate([low[:, None], high[:, None] + 1,
                                   np.broadcast_to(positions + 1, (len(sizes), len(positions))),
                                   positions[None, :] - sizes[:, None] + 1], axis=1)
            cuts = np.sort(np.clip(cuts, low[:, None], high[:, None] + 1), axis=1)
            begins, nexts = cuts[:, :-1], cuts[:, 1:]
            run_sizes = np.broadcast_to(sizes[:, None], begins.shape)
            used = nexts > begins
            begins, ends, run_sizes = begins[used], nexts[used] - 1, run_sizes[used]
            inside = self._before[begins + run_sizes] - self._before[begins]
        # As Evidence.log_likelihood and MemberWeights.log_weight, term by term.
        outside = n - inside
        with np.errstate(invalid='ignore'):
            missed = np.where(outside == 0, 0.0, outside * self.evidence._log_b)
        weights = self._log_prior[run_sizes] + (inside * self._log_a[run_sizes] + missed)
        return weights, run_sizes, begins, ends

    def measure(self, required: Member, forbidden: Member) -> WeightSum:
        weights, _, begins, ends = self._runs(required, forbidden)
        if not len(weights):
            return WeightSum(NEG_INF, 0.0)
        terms = np.log(ends - begins + 1) + weights
        top = terms.max()
        scaled = np.exp(terms - top)
        total = scaled.sum()
        return WeightSum(float(top + math.log(total)), float((scaled * weights).sum() / total))

    def stream(self, required: Member, forbidden: Member) -> Iterator[Scored]:
        weights, sizes, begins, ends = self._runs(required, forbidden)
        if not len(weights):
            return
        # Ties: smaller ranges, then earlier starts (the order an explicit list of them has).
        # The heaviest runs first, sorted alone: a report reads one member, not the order of
        # every run; the full order (which starts with the same runs) only if read further.
        heaviest = np.flatnonzero(weights == weights.max())
        first = heaviest[np.lexsort((begins[heaviest], sizes[heaviest]))].tolist()
        yield from self._run_members(first, weights, sizes, begins, ends)
        order = np.lexsort((begins, sizes, -weights))[len(first):].tolist()
        yield from self._run_members(order, weights, sizes, begins, ends)

    def _run_members(self, order, weights, sizes, begins, ends) -> Iterator[Scored]:
        """Yield every member of the runs in ``order``, each run's starts in turn."""
        for k in order:
            log_w, size = float(weights[k]), int(sizes[k])
            for start in range(int(begins[k]), int(ends[k]) + 1):
                yield log_w, self.family.member(start, size)

    def likely_values(self, values: Sequence[Hashable], tolerance: float
                      ) -> Sequence[Hashable]:
        """
        Keep the positions whose share may be the largest, from every position's at once.

        A run of ranges of size k starting at b..e covers position i as often as there are
        starts in [max(b, i - k + 1), min(e, i)]: a trapezoid in i, whose second difference
        is +1 at b and e + k + 1, -1 at e + 1 and b + k. Two cumulative sums of those give
        every position's share in O(runs + n); their rounding is bounded (recursive summation,
        every term >= 0 before the differences) and the bound widens the kept window, so the
        most probable position is always kept. Only the hypotheses holding nothing required
        are weighed here (as an intent's: no value certain).
        """
        n = len(self.family.value_set)
        if len(values) != n or n < 3:
            return values
        weights, sizes, begins, ends = self._runs(frozenset(), frozenset())
        if not len(weights):
            return values
        top = float(weights.max())
        w = np.exp(weights - top)
        ones = np.concatenate((w, -w, -w, w))
        where = np.concatenate((begins, ends + 1, begins + sizes, ends + sizes + 1))
        second = np.bincount(where, weights=ones, minlength=n + 2)
        first = np.cumsum(second)
        share = np.cumsum(first)[:n]
        # Recursive summation: each sum is off by at most (terms) x eps x (sum of |terms|).
        eps = np.finfo(float).eps
        steps = len(ones) + 2 * (n + 2)
        error = 1.01 * steps * eps * (n * 4 * float(w.sum()) + float(np.abs(first).sum()))
        best = float(share.max())
        # The largest share is at least Z / n (each range holds a value) and at most Z.
        log_best = top + math.log(max(best, 1e-300))
        window = tolerance * max(1.0, abs(log_best) + math.log(n)) * 2 + 1e-12
        keep = np.flatnonzero(share >= best * (1 - window) - 2 * error)
        return [values[k] for k in keep.tolist()]
