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
Posterior weights of the small families: single values or the wildcard, and explicit lists.

Their members are few (|V| + 1 for H'' and H''', a hand-written list for an explicit cart
set), so each is weighed on its own; for H'' and H''' the values nobody demonstrated form one
group, so a value set of 10^4 values costs as much as its demonstrated values.
"""

import math
from typing import Hashable, Iterator, Sequence

from .member_weights import (every_value, Evidence, Member, MemberWeights, NEG_INF, pool,
                             Scored, value_positions)
from ..feedback.semirings import WeightSum


class SingleOrWildcardWeights(MemberWeights):
    """Single values, and the wildcard V when ``wildcard`` (the paper's H'' and H''')."""

    def __init__(self, values: Sequence[Hashable], wildcard: bool, relevant: float,
                 evidence: Evidence) -> None:
        self.values = tuple(values)
        self.wildcard = wildcard and len(self.values) > 1
        self.evidence = evidence
        n = len(self.values)
        self._log_single = (math.log(relevant) if self.wildcard else 0.0) - math.log(n)
        self._log_wildcard = math.log(1 - relevant) if self.wildcard else NEG_INF
        self._all = every_value(self.values)
        self._position = value_positions(self.values)
        self._forget()

    def _forget(self) -> None:
        self._last: tuple = (None, [])

    def log_prior(self, member: Member) -> float:
        if len(member) == 1 and len(self.values) > 0:
            return self._log_single
        return self._log_wildcard

    def _single(self, value: Hashable) -> float:
        return self._log_single + self.evidence.log_likelihood(
            1, self.evidence.counts.get(value, 0))

    def _listed(self, required: Member, forbidden: Member) -> list:
        """Return the parts, kept for the last (R, X): a report measures, then streams."""
        if self._last[0] != (required, forbidden):
            self._last = ((required, forbidden), list(self._parts(required, forbidden)))
        return self._last[1]

    def _parts(self, required: Member, forbidden: Member):
        """
        Yield (log count, log weight, values) for the members; values None is the wildcard.

        The values nobody demonstrated weigh alike: one part, whose values (a set to skip
        in value-set order) are listed only when a stream reaches them.
        """
        if required & forbidden:
            return
        if len(required) == 1:
            (value,) = required
            yield 0.0, self._single(value), (value,)
        elif not required:
            counted = sorted((v for v in self.evidence.counts if v not in forbidden),
                             key=self._position.__getitem__)
            for v in counted:
                yield 0.0, self._single(v), (v,)
            others = len(self.values) - len(forbidden) - len(counted)
            if others:
                yield math.log(others), self._single(None), frozenset(forbidden) | set(counted)
        if self.wildcard and not forbidden:
            yield 0.0, self._log_wildcard + self.evidence.log_likelihood(
                len(self.values), self.evidence.n), None

    def measure(self, required: Member, forbidden: Member) -> WeightSum:
        return pool([(lc + lw, lw) for lc, lw, _ in self._listed(required, forbidden)])

    def stream(self, required: Member, forbidden: Member) -> Iterator[Scored]:
        parts = sorted(self._listed(required, forbidden), key=lambda p: -p[1])
        for _, log_w, values in parts:
            if log_w == NEG_INF:
                continue
            if values is None:
                yield log_w, self._all
            elif isinstance(values, tuple):
                yield log_w, frozenset(values)
            else:       # every value but these, in value-set order
                for v in self.values:
                    if v not in values:
                        yield log_w, frozenset((v,))


class ListedWeights(MemberWeights):
    """A short explicit list of members (an explicit cart set), weighted one by one."""

    def __init__(self, members: Sequence[Member], universe: int, relevant: float,
                 evidence: Evidence) -> None:
        self.members = tuple(members)
        self.evidence = evidence
        others = [m for m in self.members if len(m) != universe]
        has_wildcard = len(others) < len(self.members)
        sizes = {len(m) for m in others}
        by_size = {s: sum(1 for m in others if len(m) == s) for s in sizes}
        rest = relevant if has_wildcard else 1.0
        self._priors = {}
        for m in self.members:
            if len(m) == universe:
                self._priors[m] = math.log(1 - relevant) if others else 0.0
            else:
                self._priors[m] = math.log(rest) - math.log(len(sizes)) - math.log(
                    by_size[len(m)])
        self._forget()

    def _forget(self) -> None:
        self._last: tuple = (None, [])

    def log_prior(self, member: Member) -> float:
        return self._priors.get(member, NEG_INF)

    def _scored(self, required: Member, forbidden: Member) -> list[Scored]:
        """Weigh the members containing R and avoiding X, kept for the last (R, X)."""
        if self._last[0] != (required, forbidden):
            self._last = ((required, forbidden), [
                (self.log_weight(m), m) for m in self.members
                if required <= m and not m & forbidden])
        return self._last[1]

    def measure(self, required: Member, forbidden: Member) -> WeightSum:
        return pool([(w, w) for w, _ in self._scored(required, forbidden)])

    def stream(self, required: Member, forbidden: Member) -> Iterator[Scored]:
        for log_w, member in sorted(self._scored(required, forbidden), key=lambda s: -s[0]):
            if log_w > NEG_INF:
                yield log_w, member
