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
Exact totals over a product of cart sets from which negative instances are removed.

Teacher feedback "that attempt was wrong" removes every hypothesis containing the instance, so
the space is no longer a Cartesian product. Its size (or its posterior mass) is still exact:

1. A negative whose values are, on all parameters but one, in every member (they were
   demonstrated) only forbids its value on that one parameter: the product survives.
2. The remaining "joint" negatives are pruned: one no remaining hypothesis contains is dropped,
   and so is one whose hypotheses all contain another kept negative (A_n within A_m).
3. A dynamic programme runs over the parameters; its state is the set of joint negatives still
   contained in the partial hypothesis (a bit mask), and per parameter the members are grouped
   by which of the alive negatives' values they contain, each group measured in closed form
   (interchangeable values measured once per how many are in or out). The last parameter only
   needs the group avoiding every alive value, so states are pooled by that set first. Terms
   are never signed, so the same programme sums float posterior weights without cancellation
   (:mod:`semirings`).

Exact counting after negatives is #P-hard in general (counting independent sets of a bipartite
graph reduces to it), so some inputs are exponential. Before each parameter the programme
counts the groups it is about to visit and refuses (ComplexityError, too_complex) when they
cannot fit the compute budget (:mod:`budget`); inside it the clock is checked as it goes.
"""

from dataclasses import dataclass
import math
from typing import Callable, Generic, Hashable, Iterable, Optional, Sequence

from .budget import check_deadline, ComplexityError, compute_budget, remaining
from .semirings import M, Semiring

Values = frozenset[Hashable]
#: Member groups the programme visits per second (a conservative rate for its cost estimate).
GROUPS_PER_SECOND = 600_000
#: Groups between two looks at the clock.
CLOCK_EVERY = 2048

__all__ = ['ComplexityError', 'constrained_total', 'normalise', 'NormalisedNegatives',
           'ParameterTerms']


@dataclass(frozen=True)
class ParameterTerms(Generic[M]):
    """One parameter: the values every member must hold, and how to measure member groups."""

    hard: Values
    #: measure(R, X): the measure of the members containing R and avoiding X.
    measure: Callable[[Values, Values], M]
    #: count(R, X): how many of those members have a non-zero measure (exact).
    count: Callable[[Values, Values], int]
    #: None: every value may measure differently. A set: values outside it are
    #: interchangeable, so measure(R, X) depends on them only through how many R and X hold.
    named: Optional[Values] = None


@dataclass(frozen=True)
class NormalisedNegatives:
    """Negatives reduced to forbidden values per parameter plus the truly joint ones."""

    forbidden: tuple[Values, ...]
    joint: tuple[tuple[Hashable, ...], ...]
    #: True when some negative lies in every hypothesis: nothing is left.
    collapsed: bool


def normalise(terms: Sequence[ParameterTerms], negatives: Iterable[Sequence[Hashable]]
              ) -> NormalisedNegatives:
    """Turn negatives into per-parameter forbidden values and pruned joint negatives."""
    forbidden: list[set] = [set() for _ in terms]
    joint: list[tuple] = []
    for negative in sorted(set(map(tuple, negatives)), key=repr):
        free = [i for i, t in enumerate(terms) if negative[i] not in t.hard]
        if not free:
            return NormalisedNegatives(tuple(map(frozenset, forbidden)), (), True)
        if len(free) == 1:
            forbidden[free[0]].add(negative[free[0]])
        else:
            joint.append(negative)
    frozen = tuple(map(frozenset, forbidden))

    def holding(negative: tuple, i: int) -> int:
        return terms[i].count(terms[i].hard | {negative[i]}, frozen[i])

    relevant = [n for n in joint if all(holding(n, i) for i in range(len(terms)))]
    kept: list[tuple] = []
    for index, n in enumerate(relevant):
        check_deadline('pruning the negatives')   # pairs of negatives: quadratic
        subsumed = any(
            all(terms[i].count(terms[i].hard | {n[i], m[i]}, frozen[i]) == holding(n, i)
                for i in range(len(terms)))
            for other, m in enumerate(relevant)
            if other != index and (m in kept or other > index))
        if not subsumed:
            kept.append(n)
    return NormalisedNegatives(frozen, tuple(kept), False)


def constrained_total(terms: Sequence[ParameterTerms[M]], negatives: Iterable[Sequence[Hashable]],
                      semiring: Semiring[M], budget: Optional[int] = None) -> M:
    """
    Measure of the hypotheses (one member per parameter) containing no negative.

    ``budget`` caps the member groups visited (default: what fits the compute budget's time
    left at GROUPS_PER_SECOND); beyond either the cap or the clock: ComplexityError.
    """
    with compute_budget():
        norm = normalise(terms, negatives)
        if norm.collapsed:
            return semiring.zero
        return _Programme(terms, norm, semiring, budget).run()


class _Programme(Generic[M]):
    """The programme over bit masks: negatives alive as bits, open values of one parameter too."""

    def __init__(self, terms: Sequence[ParameterTerms[M]], norm: NormalisedNegatives,
                 semiring: Semiring[M], budget: Optional[int]) -> None:
        self.terms, self.norm, self.semiring = terms, norm, semiring
        self.joint = norm.joint
        self.budget = budget
        self.spent = 0
        self._cache: dict[tuple, M] = {}

    def _refuse(self, groups: int) -> ComplexityError:
        return ComplexityError(
            f'{len(self.joint)} interlocking negative instances would need about {groups} '
            'exact terms to count, more than the compute budget allows; give '
            'demonstrations instead')

    def _afford(self, groups: int) -> None:
        """Refuse before a step whose groups cannot fit the cap or the time left."""
        left = remaining()
        if self.budget is None and math.isinf(left):
            return      # unbounded: replay, or the report of an accepted state
        cap = self.budget if self.budget is not None else int(
            max(left, 0.0) * GROUPS_PER_SECOND)
        if self.spent + groups > cap:
            raise self._refuse(self.spent + groups)

    def _tick(self) -> None:
        self.spent += 1
        if self.spent % CLOCK_EVERY == 0:
            check_deadline('counting after the negatives')

    def _measure(self, i: int, values: Sequence[Hashable], named: Optional[int],
                 inside: int, avoided: int) -> M:
        """Measure the members of parameter i holding ``inside`` and avoiding ``avoided``."""
        if named is None:
            key: tuple = (i, inside, avoided)
        else:   # interchangeable values count only by how many are in or out
            key = (i, inside & named, avoided & named, (inside & ~named).bit_count(),
                   (avoided & ~named).bit_count())
        cached = self._cache.get(key)
        if cached is None:
            term = self.terms[i]
            cached = self._cache[key] = term.measure(
                term.hard | _picked(values, inside),
                _picked(values, avoided) | self.norm.forbidden[i])
        return cached

    def run(self) -> M:
        semiring, joint, terms = self.semiring, self.joint, self.terms
        if not joint:
            result = semiring.one
            for i, term in enumerate(terms):
                result = semiring.mul(result, term.measure(term.hard, self.norm.forbidden[i]))
            return result
        order = sorted(range(len(terms)), key=lambda i: (
            len({n[i] for n in joint} - terms[i].hard), i))
        states: dict[int, M] = {(1 << len(joint)) - 1: semiring.one}
        for position, i in enumerate(order):
            hard = terms[i].hard
            values = sorted({n[i] for n in joint} - hard, key=repr)
            bit = {v: 1 << k for k, v in enumerate(values)}
            value_of = [0 if n[i] in hard else bit[n[i]] for n in joint]
            held_by = [0] * len(values)     # per open value: the negatives naming it
            sure = 0                        # the negatives whose value here is certain
            for a, n in enumerate(joint):
                if n[i] in hard:
                    sure |= 1 << a
                else:
                    held_by[bit[n[i]].bit_length() - 1] |= 1 << a
            named = None if terms[i].named is None else sum(
                bit[v] for v in values if v in terms[i].named)
            opens = _OrTable(value_of)
            if position == len(order) - 1:
                states = self._last(i, values, named, states, sure, opens)
                break
            self._afford(sum(1 << opens.of(alive).bit_count() for alive in states))
            states = self._step(i, values, named, states, sure, opens, _OrTable(held_by))
        return states.get(0, semiring.zero)

    def _step(self, i: int, values: Sequence[Hashable], named: Optional[int],
              states: dict[int, M], sure: int, opens: '_OrTable', held: '_OrTable'
              ) -> dict[int, M]:
        """Split every state by which of its open values the member of parameter i holds."""
        semiring = self.semiring
        following: dict[int, M] = {}
        for alive, acc in states.items():
            open_mask = opens.of(alive)
            kept = alive & sure
            inside = open_mask
            while True:     # every sub-mask of open_mask, open_mask first, 0 last
                self._tick()
                group = self._measure(i, values, named, inside, open_mask ^ inside)
                if not semiring.is_zero(group):
                    still = kept | (alive & held.of(inside))
                    value = semiring.mul(acc, group)
                    previous = following.get(still)
                    following[still] = value if previous is None else semiring.add(
                        previous, value)
                if not inside:
                    break
                inside = (inside - 1) & open_mask
        return following

    def _last(self, i: int, values: Sequence[Hashable], named: Optional[int],
              states: dict[int, M], sure: int, opens: '_OrTable') -> dict[int, M]:
        """Measure the last parameter, which avoids every value alive (states pooled by it)."""
        semiring = self.semiring
        self._afford(len(states))
        pooled: dict[int, M] = {}
        for alive, acc in states.items():
            self._tick()
            if alive & sure:
                continue    # that negative is in every completion
            avoided = opens.of(alive)
            previous = pooled.get(avoided)
            pooled[avoided] = acc if previous is None else semiring.add(previous, acc)
        result = semiring.zero
        for avoided, acc in pooled.items():
            self._tick()
            result = semiring.add(result, semiring.mul(
                acc, self._measure(i, values, named, 0, avoided)))
        return {0: result}


def _picked(values: Sequence[Hashable], mask: int) -> Values:
    """Return the values whose bits are set in ``mask``."""
    picked = []
    while mask:
        low = mask & -mask
        picked.append(values[low.bit_length() - 1])
        mask ^= low
    return frozenset(picked)


class _OrTable:
    """The OR of ``items[a]`` over the set bits a of a mask, by byte-wise lookup tables."""

    def __init__(self, items: Sequence[int]) -> None:
        self._tables = []
        for start in range(0, len(items), 8):
            chunk = items[start:start + 8]
            table = [0] * (1 << len(chunk))
            for mask in range(1, len(table)):
                low = mask & -mask
                table[mask] = table[mask ^ low] | chunk[low.bit_length() - 1]
            self._tables.append(table)

    def of(self, mask: int) -> int:
        """Return the OR over the set bits of ``mask``."""
        result = 0
        for table in self._tables:
            if not mask:
                break
            result |= table[mask & 0xFF]
            mask >>= 8
        return result
