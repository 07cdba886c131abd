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
Best-first search over a product of cart sets, without enumerating the product.

Each parameter offers its members lazily, best first (smallest first, or heaviest posterior
weight first); the product's score is the sum of the members' scores, so the k best hypotheses
come from a heap over index tuples (the classic k-best of a sum of sorted lists). Hypotheses
that contain a negative are skipped. Used for the most specific remaining hypothesis and for
the top-N explanations. A stream may give a member of nearly every value as a
:class:`Complement`: the search reads only membership, and lists the members it returns.
"""

from dataclasses import dataclass
import heapq
from typing import Callable, Hashable, Iterator, Optional, Sequence

from .budget import check_deadline, ComplexityError, compute_budget, expired

Member = frozenset[Hashable]
#: Hypotheses the search may pop (and reject) before it gives up.
SEARCH_BUDGET = 200_000
#: Pops between two looks at the clock.
CLOCK_EVERY = 512


class Complement:
    """A member holding every value of ``whole`` but ``dropped``, held in O(|dropped|)."""

    __slots__ = ('whole', 'dropped')

    def __init__(self, whole: Member, dropped: Member) -> None:
        self.whole = whole
        #: A subset of ``whole``.
        self.dropped = dropped

    def __contains__(self, value: Hashable) -> bool:
        return value not in self.dropped and value in self.whole

    def __len__(self) -> int:
        return len(self.whole) - len(self.dropped)

    def listed(self) -> Member:
        """Return the member as a frozenset (O(|whole|))."""
        return self.whole - self.dropped


#: What a stream offers: a score and a member, a member of nearly every value as a Complement.
Offered = tuple[float, 'Member | Complement']


def listed(member: 'Member | Complement') -> Member:
    """Return ``member`` as a frozenset (a Complement is listed, a frozenset is itself)."""
    return member.listed() if isinstance(member, Complement) else member


class LazyList:
    """A stream read on demand, each member with the negatives whose value it holds (bits)."""

    def __init__(self, stream: Iterator[Offered], values: Sequence[Hashable]) -> None:
        self._stream = stream
        #: Each value some negative names on this stream's parameter: the bits of those.
        self._bits: dict[Hashable, int] = {}
        for a, v in enumerate(values):
            self._bits[v] = self._bits.get(v, 0) | 1 << a
        self.scores: list[float] = []
        self.members: list['Member | Complement'] = []
        #: Bit a of masks[k]: members[k] holds the value of negative a.
        self.masks: list[int] = []

    def reach(self, index: int) -> bool:
        """Read the stream up to item ``index``; False when it ends before."""
        while len(self.scores) <= index:
            item = next(self._stream, None)
            if item is None:
                return False
            score, member = item
            self.scores.append(score)
            self.members.append(member)
            mask = 0
            for v in (member.intersection(self._bits) if isinstance(member, frozenset) else [
                    v for v in self._bits if v in member]):
                mask |= self._bits[v]
            self.masks.append(mask)
        return True


@dataclass(frozen=True)
class Found:
    """The best hypotheses, best first, each with its score; truncated if the budget ran out."""

    hypotheses: tuple[tuple[float, tuple[Member, ...]], ...]
    truncated: bool


def best_first(streams: Sequence[Iterator[Offered]],
               negatives: Sequence[Sequence[Hashable]], limit: int,
               budget: int = SEARCH_BUDGET) -> Found:
    """
    Return up to ``limit`` best hypotheses holding no negative (each stream best first).

    Ties go to the earlier members (the smaller index tuple). Truncated when ``budget`` pops
    or the compute budget (:mod:`budget`) ran out.
    """
    with compute_budget():
        return _best_first(streams, negatives, limit, budget)


def _best_first(streams: Sequence[Iterator[Offered]],
                negatives: Sequence[Sequence[Hashable]], limit: int, budget: int) -> Found:
    lists = [LazyList(s, [n[axis] for n in negatives]) for axis, s in enumerate(streams)]
    if limit <= 0 or not all(lst.reach(0) for lst in lists):
        return Found((), False)
    start = tuple(0 for _ in lists)
    # Each index tuple is pushed once, from the tuple with its last non-zero index one lower:
    # that one weighs at least as much and sorts first, so the pops come in (weight, index)
    # order, the order a search pushing every neighbour (and remembering them) pops.
    heap = [(-sum([lst.scores[0] for lst in lists]), start, 0)]
    every = (1 << len(negatives)) - 1
    found: list[tuple[float, tuple[Member, ...]]] = []
    pops = 0
    axes = range(len(lists))
    while heap and len(found) < limit:
        pops += 1
        if pops > budget or (pops % CLOCK_EVERY == 0 and expired()):
            return Found(tuple(found), True)
        negative_score, index, last = heapq.heappop(heap)
        held = every
        for lst, k in zip(lists, index):
            held &= lst.masks[k]
        if not held:
            found.append((-negative_score, tuple(
                listed(lst.members[k]) for lst, k in zip(lists, index))))
            if len(found) == limit:
                break       # nothing more is asked: no need to read the streams further
        for axis in axes[last:]:
            k = index[axis] + 1
            if not lists[axis].reach(k):
                continue
            step = index[:axis] + (k,) + index[axis + 1:]
            heapq.heappush(heap, (-sum([lst.scores[j] for lst, j in zip(lists, step)]),
                                  step, axis))
    return Found(tuple(found), False)


def best_by_bound(candidates: Sequence, upper: Callable, exact: Callable,
                  evaluations: Optional[int] = None, slack: float = 0):
    """
    Return (candidate, score) maximising ``exact`` (ties: earliest candidate), bound-pruned.

    ``upper(c) >= exact(c)`` must hold (within ``slack``: 0 for exact fractions, so a score a
    rounding step above the best is never skipped as a tie); candidates are scored exactly in
    order of their bound, and the search stops once no bound can beat or tie the best. It is
    refused (too_complex) past ``evaluations`` exact scores, if given, or the compute budget.
    """
    with compute_budget():
        return _best_by_bound(candidates, upper, exact, evaluations, slack)


def _best_by_bound(candidates: Sequence, upper: Callable, exact: Callable,
                   evaluations: Optional[int], slack: float):
    bounds = [upper(c) for c in candidates]
    order = sorted(range(len(candidates)), key=lambda k: (-bounds[k], k))
    best: Optional[tuple[int, object]] = None
    spent = 0
    for k in order:
        check_deadline('comparing the instances left by the negatives')
        if best is not None:
            top = best[1]
            if bounds[k] < top * (1 - slack) - slack:
                break       # sorted by bound: nothing after can reach the best
            if k > best[0] and bounds[k] <= top * (1 + slack) + slack:
                continue    # could at most tie, and loses the tie to an earlier candidate
        spent += 1
        if evaluations is not None and spent > evaluations:
            raise ComplexityError('the negatives leave too many instances to compare exactly; '
                                  'give candidates instead')
        score = exact(candidates[k])
        if best is None or score > best[1] or (score == best[1] and k < best[0]):
            best = (k, score)
    assert best is not None, 'no candidates'
    return candidates[best[0]], best[1]
