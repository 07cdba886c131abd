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

"""Brute-force oracles: enumerate every hypothesis of a small space and count or weigh it."""

from dataclasses import dataclass
from decimal import Decimal, localcontext
from fractions import Fraction
from itertools import chain, combinations, product
from math import comb, log2, prod
from typing import Iterable, Optional, Sequence

from hypothesis import strategies as st
from lfd_ambiguity.core import (CartesianSpace, CartSet, ExplicitFamily, FAMILIES, Primitive,
                                UnrestrictedSpace)

Hypothesis = tuple[frozenset, ...]


def drawn_cartesian_space(draw, primitive: Primitive, max_members: int,
                          power_set_above: Optional[int] = None) -> CartesianSpace:
    """Draw a family per parameter (explicit ones with random members) for hypothesis tests."""
    families = []
    for v in primitive.value_sets:
        kind = draw(st.sampled_from(sorted(FAMILIES) + ['explicit']))
        if power_set_above is not None and len(v) > power_set_above:
            kind = 'power_set'
        if kind == 'explicit':
            members = draw(st.lists(st.sets(st.sampled_from(v.values), min_size=1),
                                    min_size=1, max_size=max_members, unique_by=frozenset))
            families.append(ExplicitFamily(v, [sorted(m) for m in members]))
        else:
            families.append(FAMILIES[kind](v))
    return CartesianSpace(primitive, tuple(CartSet(f) for f in families))


def subsets(values: Sequence) -> Iterable[frozenset]:
    """Yield every non-empty subset."""
    return (frozenset(c) for c in chain.from_iterable(
        combinations(values, r) for r in range(1, len(values) + 1)))


def ranges(values: Sequence) -> list[frozenset]:
    """List every non-empty contiguous range of an order, smallest first, then by start."""
    n = len(values)
    return [frozenset(values[a:a + k]) for k in range(1, n + 1) for a in range(n - k + 1)]


def ranges_as_explicit(value_set) -> ExplicitFamily:
    """Return an explicit family listing every range of ``value_set``'s order, as ranges()."""
    return ExplicitFamily(value_set, [sorted(m, key=value_set.position)
                                      for m in ranges(value_set.values)])


def initial_members(space) -> list[list[frozenset]]:
    """List each initial cart set (Cartesian), or the subsets of I (unrestricted)."""
    if isinstance(space, UnrestrictedSpace):
        instances = list(product(*(v.values for v in space.primitive.value_sets)))
        return [list(subsets(instances))]
    return [list(c.family.members_containing(frozenset())) for c in space.cart_sets]


def all_instances(space) -> list[tuple]:
    """List the instance space in value-set order."""
    return list(product(*(v.values for v in space.primitive.value_sets)))


def contains(space, hypothesis: Hypothesis, instance: tuple) -> bool:
    """Tell whether a hypothesis contains an instance."""
    if isinstance(space, UnrestrictedSpace):
        return instance in hypothesis[0]
    return all(v in e for v, e in zip(instance, hypothesis))


def hypotheses(space, positives: Iterable[tuple] = (),
               negatives: Iterable[tuple] = ()) -> list[Hypothesis]:
    """List every hypothesis of the initial space with all positives and no negative."""
    positives, negatives = list(positives), list(negatives)
    return [h for h in product(*initial_members(space))
            if all(contains(space, h, x) for x in positives)
            and not any(contains(space, h, n) for n in negatives)]


def member_prior(members: list[frozenset], member: frozenset, universe: int,
                 relevant: float) -> float:
    """Return the documented prior: wildcard 1-rho, the rest uniform over sizes, members."""
    wildcard = [m for m in members if len(m) == universe]
    others = [m for m in members if len(m) != universe]
    one = type(relevant)(1)     # a fraction for exact weights, else a float
    if not others:
        return one
    rest = relevant if wildcard else one
    if len(member) == universe:
        return 1 - relevant
    sizes = {len(m) for m in others}
    same = sum(1 for m in others if len(m) == len(member))
    return rest / len(sizes) / same


def weights(space, relevant: Sequence[float], noise: float, demonstrations: Sequence[tuple],
            confirmed: Iterable[tuple] = (), negatives: Iterable[tuple] = (),
            exact: bool = False) -> dict[Hypothesis, float]:
    """
    Weigh every hypothesis (unnormalised), straight from the generative model.

    ``exact``: in fractions, reading ``relevant`` and ``noise`` as the decimals written (0.8 is
    4/5), so exact ties stay ties.
    """
    one = Fraction(1) if exact else 1.0
    if exact:
        relevant = [Fraction(repr(float(r))) for r in relevant]
        noise = Fraction(repr(float(noise)))
    members = initial_members(space)
    confirmed, negatives = list(confirmed), list(negatives)
    result = {}
    unrestricted = isinstance(space, UnrestrictedSpace)
    if unrestricted:
        size_i = space.primitive.instance_space_size
    for h in product(*members):
        if not all(contains(space, h, x) for x in confirmed):
            continue
        if any(contains(space, h, n) for n in negatives):
            continue
        if unrestricted:
            e = h[0]
            w = one / size_i / comb(size_i, len(e))
            for x in demonstrations:
                w *= (1 - noise) * (x in e) / len(e) + noise / size_i
        else:
            w = one
            for k, e in enumerate(h):
                universe = len(space.cart_sets[k].family.value_set)
                w *= member_prior(members[k], e, universe, relevant[k])
                for x in demonstrations:
                    w *= (1 - noise) * (x[k] in e) / len(e) + noise / universe
        if w > 0:
            result[h] = w
    return result


def entropy_bits(weights_by_h: dict) -> float:
    """Return the entropy of the normalised weights, in bits."""
    total = sum(weights_by_h.values())
    return -sum(w / total * log2(w / total) for w in weights_by_h.values() if w > 0)


def predictive(space, weights_by_h: dict, instance: tuple) -> float:
    """Return the posterior probability that the intention contains ``instance``."""
    total = sum(weights_by_h.values())
    return sum(w for h, w in weights_by_h.items() if contains(space, h, instance)) / total


def size_of(space, hypothesis: Hypothesis) -> int:
    """Count the instances in a hypothesis."""
    return len(hypothesis[0]) if isinstance(space, UnrestrictedSpace) else prod(
        len(e) for e in hypothesis)


def smallest(space, candidates: list[Hypothesis]) -> Optional[Hypothesis]:
    """Return the smallest hypothesis (fewest instances), or None."""
    return min(candidates, key=lambda h: size_of(space, h)) if candidates else None


# Exact posterior sums for spaces too large to list hypothesis by hypothesis. Every member of a
# cart set is weighed from the generative model in exact fractions; a power set's members are
# counted by classes that weigh alike (which values the feedback names, size, demonstrations
# inside); the negatives are removed by inclusion-exclusion, and logarithms taken at 60 digits.

#: Digits of the logarithms in the exact entropy.
DIGITS = 60


def _ln(x: Fraction) -> Decimal:
    with localcontext() as context:
        context.prec = DIGITS
        return Decimal(x.numerator).ln() - Decimal(x.denominator).ln()


def _decimal(x: Fraction) -> Decimal:
    with localcontext() as context:
        context.prec = DIGITS
        return Decimal(x.numerator) / Decimal(x.denominator)


def _likelihood(size: int, inside: int, n: int, universe: int, noise: Fraction) -> Fraction:
    """Strong sampling with noise: n demonstrations, ``inside`` of them in a member of ``size``."""
    return ((1 - noise) / size + noise / universe) ** inside * (noise / universe) ** (n - inside)


def _power_set_prior(universe: int, size: int, relevant: Fraction) -> Fraction:
    if universe == 1:
        return Fraction(1)
    if size == universe:
        return 1 - relevant
    return relevant / (universe - 1) / comb(universe, size)


def parameter_classes(family, relevant: float, noise: float, shown: Sequence,
                      named: Iterable) -> list[tuple[frozenset, int, Fraction]]:
    """
    Weigh one parameter's members exactly: (values of ``named`` held, how many, weight each).

    ``shown`` lists the demonstrated value of every demonstration (with repeats), ``named`` the
    values feedback names (only whether a member holds those matters for containment).
    """
    values = family.value_set.values
    universe = len(values)
    relevant, noise = Fraction(relevant), Fraction(noise)
    named = frozenset(named)
    n = len(shown)
    counts = {v: sum(1 for x in shown if x == v) for v in values}
    if family.name != 'power_set':
        members = list(family.members_containing(frozenset()))
        return [(m & named, 1, Fraction(member_prior(members, m, universe, relevant))
                 * _likelihood(len(m), sum(counts[v] for v in m), n, universe, noise))
                for m in members]
    demonstrated = [v for v in values if counts[v] and v not in named]
    anonymous = universe - len(named) - len(demonstrated)
    ways = {(0, 0): 1}     # (values picked, demonstrations inside) -> how many ways
    for v in demonstrated:
        grown = dict(ways)
        for (t, c), number in ways.items():
            grown[t + 1, c + counts[v]] = grown.get((t + 1, c + counts[v]), 0) + number
        ways = grown
    classes: dict[tuple, int] = {}
    for held in subsets(sorted(named)):
        for (t, c), number in ways.items():
            for j in range(anonymous + 1):
                key = (held, len(held) + t + j, sum(counts[v] for v in held) + c)
                classes[key] = classes.get(key, 0) + number * comb(anonymous, j)
    for t_c, number in ways.items():     # nothing named held
        for j in range(anonymous + 1):
            if t_c[0] + j:
                key = (frozenset(), t_c[0] + j, t_c[1])
                classes[key] = classes.get(key, 0) + number * comb(anonymous, j)
    return [(held, number, _power_set_prior(universe, size, relevant)
             * _likelihood(size, inside, n, universe, noise))
            for (held, size, inside), number in classes.items()]


def member_weight(family, relevant: float, noise: float, shown: Sequence,
                  member: frozenset) -> Fraction:
    """Weigh one member of one parameter exactly (prior times likelihood)."""
    values = family.value_set.values
    universe = len(values)
    relevant, noise = Fraction(relevant), Fraction(noise)
    if family.name == 'power_set':
        prior = _power_set_prior(universe, len(member), relevant)
    else:
        prior = Fraction(member_prior(list(family.members_containing(frozenset())), member,
                                      universe, relevant))
    return prior * _likelihood(len(member), sum(1 for x in shown if x in member), len(shown),
                               universe, noise)


@dataclass(frozen=True)
class Truth:
    """The exact posterior of a Cartesian space: evidence Z, entropy, heaviest weight."""

    evidence: Fraction
    entropy_bits: float
    heaviest: Fraction

    def probability(self, weight: Fraction) -> float:
        """Normalise a hypothesis weight."""
        return float(weight / self.evidence)


def exact_posterior(space, relevant: Sequence[float], noise: float,
                    demonstrations: Sequence[tuple], confirmed: Iterable[tuple] = (),
                    negatives: Iterable[tuple] = ()) -> Truth:
    """Return the exact posterior summary of a Cartesian space (Z = 0: nothing has weight)."""
    confirmed, negatives = list(confirmed), sorted(set(negatives))
    k = len(space.cart_sets)
    classes = [parameter_classes(c.family, relevant[i], noise, [d[i] for d in demonstrations],
                                 {x[i] for x in confirmed + negatives})
               for i, c in enumerate(space.cart_sets)]
    logs = [[_ln(w) if w else Decimal(0) for _, _, w in cs] for cs in classes]
    hard = [frozenset(x[i] for x in confirmed) for i in range(k)]
    z, w_log_w = Fraction(0), Decimal(0)
    sums_of: dict[tuple, tuple[Fraction, Decimal]] = {}

    def sums_holding(i: int, required: frozenset) -> tuple[Fraction, Decimal]:
        """Sum w and w ln w over parameter i's members holding ``required``."""
        if (i, required) not in sums_of:
            fits = [(m * w, lg) for (held, m, w), lg in zip(classes[i], logs[i])
                    if required <= held and w]
            with localcontext() as context:
                context.prec = DIGITS
                sums_of[i, required] = (sum((f for f, _ in fits), Fraction(0)),
                                        sum((_decimal(f) * lg for f, lg in fits), Decimal(0)))
        return sums_of[i, required]
    for size in range(len(negatives) + 1):
        for chosen in combinations(negatives, size):
            parts = [sums_holding(i, hard[i] | {n[i] for n in chosen}) for i in range(k)]
            sums, logged = [p[0] for p in parts], [p[1] for p in parts]
            sign = -1 if size % 2 else 1
            z += sign * prod(sums)
            with localcontext() as context:
                context.prec = DIGITS
                w_log_w += sign * sum((logged[i] * _decimal(prod(
                    sums[j] for j in range(k) if j != i)) for i in range(k)), Decimal(0))
    if not z:
        return Truth(Fraction(0), 0.0, Fraction(0))
    best: dict[int, dict[frozenset, Fraction]] = {}
    for i in range(k):
        best[i] = {}
        for held, _, w in classes[i]:
            if hard[i] <= held and w > best[i].get(held, 0):
                best[i][held] = w
    heaviest = max((prod(best[i][h] for i, h in enumerate(choice)) for choice in product(
        *(list(best[i]) for i in range(k))) if not any(
            all(n[i] in h for i, h in enumerate(choice)) for n in negatives)),
        default=Fraction(0))
    with localcontext() as context:
        context.prec = DIGITS
        bits = (_ln(z) - w_log_w / _decimal(z)) / Decimal(2).ln()
    return Truth(z, float(bits), heaviest)


def hypothesis_weight(space, relevant: Sequence[float], noise: float,
                      demonstrations: Sequence[tuple], hypothesis: Hypothesis) -> Fraction:
    """Weigh one Cartesian hypothesis exactly (product of its members' weights)."""
    return prod((member_weight(c.family, relevant[i], noise, [d[i] for d in demonstrations],
                               e) for i, (c, e) in enumerate(zip(space.cart_sets, hypothesis))),
                start=Fraction(1))


__all__ = ['CartesianSpace', 'Primitive', 'contains', 'entropy_bits', 'hypotheses',
           'exact_posterior', 'hypothesis_weight', 'initial_members', 'member_weight',
           'parameter_classes', 'predictive', 'ranges', 'ranges_as_explicit', 'size_of',
           'smallest', 'subsets', 'Truth', 'weights']
