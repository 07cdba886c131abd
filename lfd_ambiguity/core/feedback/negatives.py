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
   contained in the partial hypothesis, and per parameter the members are grouped by which of
   the alive negatives' values they contain, each group measured in closed form. The last
   parameter only needs the group avoiding every alive value. Terms are never signed, so the
   same programme sums float posterior weights without cancellation (:mod:`semirings`).

Exact counting after negatives is #P-hard in general (counting independent sets of a bipartite
graph reduces to it), so some inputs are exponential; a budget turns those into a clear
ComplexityError instead of a hung node.
"""

from dataclasses import dataclass
from itertools import combinations
from typing import Callable, Generic, Hashable, Iterable, Sequence

from .semirings import M, Semiring
from ..errors import LfdError

Values = frozenset[Hashable]
#: Member groups the programme may visit before it gives up.
DEFAULT_BUDGET = 1 << 16


class ComplexityError(LfdError):
    """The negatives interlock so much that exact counting would take too long."""

    def __init__(self, message: str) -> None:
        super().__init__(message, 'too_complex')


@dataclass(frozen=True)
class ParameterTerms(Generic[M]):
    """One parameter: the values every member must hold, and how to measure member groups."""

    hard: Values
    #: measure(R, X): the measure of the members containing R and avoiding X.
    measure: Callable[[Values, Values], M]
    #: count(R, X): how many of those members have a non-zero measure (exact).
    count: Callable[[Values, Values], int]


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
        subsumed = any(
            all(terms[i].count(terms[i].hard | {n[i], m[i]}, frozen[i]) == holding(n, i)
                for i in range(len(terms)))
            for other, m in enumerate(relevant)
            if other != index and (m in kept or other > index))
        if not subsumed:
            kept.append(n)
    return NormalisedNegatives(frozen, tuple(kept), False)


def constrained_total(terms: Sequence[ParameterTerms[M]], negatives: Iterable[Sequence[Hashable]],
                      semiring: Semiring[M], budget: int = DEFAULT_BUDGET) -> M:
    """Measure of the hypotheses (one member per parameter) containing no negative."""
    norm = normalise(terms, negatives)
    if norm.collapsed:
        return semiring.zero
    joint = norm.joint
    cache: dict[tuple, M] = {}
    spent = 0

    def measure(i: int, required: Values, avoided: Values) -> M:
        nonlocal spent
        spent += 1
        if spent > budget:
            raise ComplexityError(
                f'{len(joint)} interlocking negative instances would need more than '
                f'{budget} exact terms to count; give demonstrations instead')
        key = (i, required, avoided)
        if key not in cache:
            cache[key] = terms[i].measure(required, avoided | norm.forbidden[i])
        return cache[key]

    order = sorted(range(len(terms)), key=lambda i: (
        len({n[i] for n in joint} - terms[i].hard), i))
    states: dict[int, M] = {(1 << len(joint)) - 1: semiring.one}
    result = semiring.zero
    for position, i in enumerate(order):
        hard = terms[i].hard
        last = position == len(order) - 1
        next_states: dict[int, M] = {}
        for alive, acc in states.items():
            members = [a for a in range(len(joint)) if alive >> a & 1]
            if last:
                if any(joint[a][i] in hard for a in members):
                    continue    # that negative is in every completion
                group = measure(i, hard, frozenset(joint[a][i] for a in members))
                result = semiring.add(result, semiring.mul(acc, group))
                continue
            open_values = sorted({joint[a][i] for a in members} - hard, key=repr)
            for size in range(len(open_values) + 1):
                for chosen in combinations(open_values, size):
                    inside = frozenset(chosen)
                    group = measure(i, hard | inside, frozenset(open_values) - inside)
                    if semiring.is_zero(group):
                        continue
                    still = 0
                    for a in members:
                        if joint[a][i] in hard or joint[a][i] in inside:
                            still |= 1 << a
                    value = semiring.mul(acc, group)
                    previous = next_states.get(still)
                    next_states[still] = value if previous is None else semiring.add(
                        previous, value)
        states = next_states
    return result
