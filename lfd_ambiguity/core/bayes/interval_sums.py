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

from bisect import bisect_left, bisect_right
from itertools import accumulate
import math
from typing import Iterator

from .member_weights import Evidence, Member, MemberWeights, NEG_INF, pool, Scored
from ..feedback.semirings import WeightSum
from ..spaces.cart_sets import IntervalFamily

#: One run of ranges of equal weight: (log weight, size, first start, last start).
Run = tuple[float, int, int, int]


class IntervalWeights(MemberWeights):
    """The ranges of an ordered value set, weighed by size and demonstrations inside."""

    def __init__(self, family: IntervalFamily, relevant: float, evidence: Evidence) -> None:
        self.family = family
        self.evidence = evidence
        n = len(family.value_set)
        #: Log prior of one range, by size 1..n (index 0 unused).
        self._log_prior = [NEG_INF] + [
            (math.log(1 - relevant) if k == n else
             math.log(relevant) - math.log(n - 1) - math.log(n - k + 1)) if n > 1 else 0.0
            for k in range(1, n + 1)]
        self._forget()

    def _forget(self) -> None:
        self._last: tuple = (None, [])
        position = self.family.value_set.position
        shown = sorted((position(v), c) for v, c in self.evidence.counts.items())
        self._positions = [p for p, _ in shown]
        self._prefix = [0] + list(accumulate(c for _, c in shown))

    def log_prior(self, member: Member) -> float:
        return self._log_prior[len(member)]

    def _inside(self, start: int, size: int) -> int:
        """How many demonstrations fall in the range of ``size`` from ``start``."""
        return self._prefix[bisect_right(self._positions, start + size - 1)] - self._prefix[
            bisect_left(self._positions, start)]

    def _runs(self, required: Member, forbidden: Member) -> list[Run]:
        """Return the runs of the ranges holding R and avoiding X, kept for the last (R, X)."""
        if self._last[0] != (required, forbidden):
            self._last = ((required, forbidden), list(self._compute(required, forbidden)))
        return self._last[1]

    def _compute(self, required: Member, forbidden: Member) -> Iterator[Run]:
        likelihood = self.evidence.log_likelihood
        positions = self._positions
        for first, last, span in self.family.windows(required, forbidden):
            # Every demonstration inside the span: inside = n for every range of the window.
            settled = span is not None and (not positions or (
                span[0] <= positions[0] and positions[-1] <= span[1]))
            smallest = 1 if span is None else span[1] - span[0] + 1
            for size in range(smallest, last - first + 2):
                low, high = self.family.starts(first, last, span, size)
                if low > high:
                    continue
                breaks = [low, high + 1]
                if not settled:
                    breaks += [b for p in positions for b in (p + 1, p - size + 1)
                               if low < b <= high]
                breaks = sorted(set(breaks))
                prior = self._log_prior[size]
                for begin, end in zip(breaks, breaks[1:]):
                    inside = self.evidence.n if settled else self._inside(begin, size)
                    yield prior + likelihood(size, inside), size, begin, end - 1

    def measure(self, required: Member, forbidden: Member) -> WeightSum:
        return pool([(math.log(end - begin + 1) + w, w) for w, _, begin, end in self._runs(
            required, forbidden) if w > NEG_INF])

    def stream(self, required: Member, forbidden: Member) -> Iterator[Scored]:
        # Ties: smaller ranges, then earlier starts (the order an explicit list of them has).
        runs = sorted((r for r in self._runs(required, forbidden) if r[0] > NEG_INF),
                      key=lambda r: (-r[0], r[1], r[2]))
        for log_w, size, begin, end in runs:
            for start in range(begin, end + 1):
                yield log_w, self.family.member(start, size)

