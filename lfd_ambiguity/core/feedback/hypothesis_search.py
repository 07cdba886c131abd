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
Scored = tuple[float, Member]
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


def listed(member: 'Member | Complement') -> Member:
    """Return ``member`` as a frozenset (a Complement is listed, a frozenset is itself)."""
    return member.listed() if isinstance(member, Complement) else member


class LazyList:
    """A stream materialised on demand, so a search can index deeper members as needed."""

    def __init__(self, stream: Iterator[Scored]) -> None:
        self._stream = stream
        self._items: list[Scored] = []

    def get(self, index: int) -> Optional[Scored]:
        """Return item ``index``, or None past the end."""
        while len(self._items) <= index:
            item = next(self._stream, None)
            if item is None:
                return None
            self._items.append(item)
        return self._items[index]


@dataclass(frozen=True)
class Found:
    """The best hypotheses, best first, each with its score; truncated if the budget ran out."""

    hypotheses: tuple[tuple[float, tuple[Member, ...]], ...]
    truncated: bool


def best_first(streams: Sequence[Iterator[Scored]],
               reject: Callable[[tuple[Member, ...]], bool], limit: int,
               budget: int = SEARCH_BUDGET) -> Found:
    """
    Return up to ``limit`` best hypotheses not rejected (each stream best first).

    Truncated when ``budget`` pops or the compute budget (:mod:`budget`) ran out.
    """
    with compute_budget():
        return _best_first(streams, reject, limit, budget)


def _best_first(streams: Sequence[Iterator[Scored]],
                reject: Callable[[tuple[Member, ...]], bool], limit: int, budget: int) -> Found:
    lists = [LazyList(s) for s in streams]
    start = tuple(0 for _ in lists)
    firsts = [lst.get(0) for lst in lists]
    if limit <= 0 or any(f is None for f in firsts):
        return Found((), False)
    heap = [(-sum(f[0] for f in firsts), start)]
    seen = {start}
    found: list[tuple[float, tuple[Member, ...]]] = []
    pops = 0
    while heap and len(found) < limit:
        pops += 1
        if pops > budget or (pops % CLOCK_EVERY == 0 and expired()):
            return Found(tuple(found), True)
        negative_score, index = heapq.heappop(heap)
        members = tuple(lst.get(k)[1] for lst, k in zip(lists, index))
        if not reject(members):
            found.append((-negative_score, tuple(map(listed, members))))
        for axis in range(len(lists)):
            step = index[:axis] + (index[axis] + 1,) + index[axis + 1:]
            if step in seen:
                continue
            items = [lst.get(k) for lst, k in zip(lists, step)]
            if items[axis] is None:
                continue
            seen.add(step)
            heapq.heappush(heap, (-sum(item[0] for item in items), step))
    return Found(tuple(found), False)


def contains_any(members: Sequence[Member], negatives: Sequence[Sequence[Hashable]]) -> bool:
    """Tell whether the hypothesis (one member per parameter) contains one of the negatives."""
    return any(all(v in m for v, m in zip(n, members)) for n in negatives)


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
