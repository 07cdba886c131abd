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
What the exact programme of :mod:`negatives` sums: integer counts, or posterior weights.

A semiring says how the measures of member groups multiply across parameters and add within a
state; the same programme then counts hypotheses (:class:`CountSemiring`) or sums their
posterior weights in log form (:class:`WeightSemiring`).

>>> WeightSemiring().mul(WeightSum(1.0, 0.5), WeightSum(2.0, 0.25))
WeightSum(log_total=3.0, mean_log=0.75)
"""

from dataclasses import dataclass
import math
from typing import Protocol, TypeVar

M = TypeVar('M')


class Semiring(Protocol[M]):
    """How measures of member groups multiply across parameters and add within a state."""

    zero: M
    one: M

    def add(self, a: M, b: M) -> M:
        """Measure of the union of two disjoint groups."""

    def mul(self, a: M, b: M) -> M:
        """Measure of the product of two groups on different parameters."""

    def is_zero(self, a: M) -> bool:
        """Tell whether the group is empty (or has no weight)."""


class CountSemiring:
    """Exact integer counts."""

    zero = 0
    one = 1

    def add(self, a: int, b: int) -> int:
        """Add counts."""
        return a + b

    def mul(self, a: int, b: int) -> int:
        """Multiply counts."""
        return a * b

    def is_zero(self, a: int) -> bool:
        """Tell whether the count is zero."""
        return a == 0


@dataclass(frozen=True)
class WeightSum:
    """A posterior mass in log form with the mass-weighted mean of the log weights."""

    log_total: float
    mean_log: float


class WeightSemiring:
    """Sums of positive weights w(h) and of w(h) log w(h), stable in log form."""

    zero = WeightSum(-math.inf, 0.0)
    one = WeightSum(0.0, 0.0)

    def add(self, a: WeightSum, b: WeightSum) -> WeightSum:
        """Pool two masses; the mean of log w is mass-weighted."""
        if a.log_total == -math.inf:
            return b
        if b.log_total == -math.inf:
            return a
        top = max(a.log_total, b.log_total)
        wa, wb = math.exp(a.log_total - top), math.exp(b.log_total - top)
        return WeightSum(top + math.log(wa + wb), (wa * a.mean_log + wb * b.mean_log) / (wa + wb))

    def mul(self, a: WeightSum, b: WeightSum) -> WeightSum:
        """Log weights add across parameters, so do their means."""
        if a.log_total == -math.inf or b.log_total == -math.inf:
            return self.zero
        return WeightSum(a.log_total + b.log_total, a.mean_log + b.mean_log)

    def is_zero(self, a: WeightSum) -> bool:
        """Tell whether no weight is left."""
        return a.log_total == -math.inf
