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
The posterior predictive as an exact fraction, to rank instances whose floats nearly tie.

The posterior is computed in log-space floats (:mod:`posterior`): two instances of exactly
equal probability can come out one rounding step apart, and a ranking by those floats would
break the tie by rounding rather than by index. Here the same model is summed in fractions:
the prior relevance and the noise rate are read as the decimals they were written as (0.8 is
4/5), each member's weight is prior x likelihood exactly, and negatives go through the same
exact programme as the count (:mod:`negatives`). Only near-tied instances are summed so, under
the compute budget; past it the float order stands.
"""

from dataclasses import replace
from fractions import Fraction
from functools import lru_cache
from math import comb
from typing import Hashable, Optional, Sequence

from ..bayes.interval_sums import IntervalWeights
from ..bayes.member_lists import ListedWeights, SingleOrWildcardWeights
from ..bayes.member_weights import Evidence, MemberWeights, PowerSetWeights
from ..bayes.posterior import Posterior
from ..feedback.budget import check_deadline
from ..feedback.negatives import constrained_total
from ..feedback.semirings import CountSemiring
from ..spaces.value_sets import Instance

Values = frozenset[Hashable]
#: Two float probabilities this close (relative) may be an exact tie: compare them exactly.
TIE_TOLERANCE = 1e-9


def decimal_fraction(x: float) -> Fraction:
    """Read a configured probability as the decimal it was written as (0.8 -> 4/5)."""
    return Fraction(repr(float(x)))


def _likelihood(evidence: Evidence, noise: Fraction, size: int, inside: int) -> Fraction:
    """Strong sampling with noise: n demonstrations, ``inside`` of them in a member of ``size``."""
    outside = evidence.n - inside
    if outside and not noise:
        return Fraction(0)
    universe = evidence.universe
    return ((1 - noise) / size + noise / universe) ** inside * (noise / universe) ** outside


class ExactWeights:
    """One parameter's member weights in fractions: measure(R, X) as MemberWeights has it."""

    def __init__(self, weights: MemberWeights, relevant: Optional[float]) -> None:
        self.weights = weights
        self.evidence = weights.evidence
        self.noise = decimal_fraction(self.evidence.noise)
        self.relevant = None if relevant is None else decimal_fraction(relevant)
        self._cache: dict[tuple, Fraction] = {}

    def measure(self, required: Values, forbidden: Values) -> Fraction:
        """Return the exact total weight of the members containing R and avoiding X."""
        key = (required, forbidden)
        if key not in self._cache:
            self._cache[key] = self._measure(required, forbidden)
        return self._cache[key]

    def _weigh(self, members, prior) -> Fraction:
        total = Fraction(0)
        counts = self.evidence.counts
        for k, member in enumerate(members):
            if k % 256 == 0:
                check_deadline('the exact posterior')
            inside = sum(c for v, c in counts.items() if v in member)
            total += prior(member) * _likelihood(self.evidence, self.noise, len(member), inside)
        return total

    def _measure(self, required: Values, forbidden: Values) -> Fraction:
        if required & forbidden:
            return Fraction(0)
        w = self.weights
        if isinstance(w, PowerSetWeights):
            return self._power_set(required, forbidden)
        if isinstance(w, SingleOrWildcardWeights):
            n, rho = len(w.values), self.relevant
            members = [frozenset((v,)) for v in w.values]
            if w.wildcard:
                members.append(frozenset(w.values))
            fitting = [m for m in members if required <= m and not m & forbidden]

            def prior(m):
                if w.wildcard:
                    return 1 - rho if len(m) == n else rho / n
                return Fraction(1, n)
            return self._weigh(fitting, prior)
        if isinstance(w, ListedWeights):
            return self._weigh([m for m in w.members if required <= m and not m & forbidden],
                               _listed_prior(w.members, self.evidence.universe, self.relevant))
        if isinstance(w, IntervalWeights):
            n, rho = len(w.family.value_set), self.relevant

            def prior(m):
                if n == 1:
                    return Fraction(1)
                return 1 - rho if len(m) == n else rho / (n - 1) / (n - len(m) + 1)
            return self._weigh(w.family.members_by_size(required, forbidden), prior)
        raise TypeError(f'no exact weights for {type(w).__name__}')

    def _power_set(self, required: Values, forbidden: Values) -> Fraction:
        """Sum by classes that weigh alike: demonstrated values picked, and how many others."""
        counts, evidence, universe = self.evidence.counts, self.evidence, self.evidence.universe
        if not self.noise:
            if any(v in forbidden for v in counts):
                return Fraction(0)
            required = required | frozenset(counts)
        free = [counts[v] for v in counts if v not in required and v not in forbidden]
        others = universe - len(required) - len(forbidden) - len(free)
        inside0 = sum(counts.get(v, 0) for v in required)
        ways: dict[tuple[int, int], int] = {(0, 0): 1}   # (picked, demonstrations) -> ways
        for count in free:
            grown = dict(ways)
            for (t, c), number in ways.items():
                grown[t + 1, c + count] = grown.get((t + 1, c + count), 0) + number
            ways = grown
        total = Fraction(0)
        for (t, c), number in ways.items():
            for j in range(others + 1):
                if j % 256 == 0:
                    check_deadline('the exact posterior')
                size = len(required) + t + j
                if size:
                    total += number * comb(others, j) * _size_prior(
                        universe, size, self.relevant) * _likelihood(
                            evidence, self.noise, size, inside0 + c)
        return total


@lru_cache(maxsize=4096)
def _size_prior(universe: int, size: int, relevant: Optional[Fraction]) -> Fraction:
    """Return the prior of one subset of ``size``: uniform over sizes (Ĥ), or by relevance."""
    if relevant is None or universe == 1:
        return Fraction(1, universe * comb(universe, size))
    if size == universe:
        return 1 - relevant
    return relevant / (universe - 1) / comb(universe, size)


def _listed_prior(members: Sequence[Values], universe: int, relevant: Fraction):
    """Return the prior of an explicit list: the wildcard 1 - rho, the rest by size, member."""
    others = [m for m in members if len(m) != universe]
    wildcard = len(others) < len(members)
    sizes = {len(m) for m in others}
    rest = relevant if wildcard else Fraction(1)

    def prior(m):
        if len(m) == universe:
            return 1 - relevant if others else Fraction(1)
        return rest / len(sizes) / sum(1 for o in others if len(o) == len(m))
    return prior


class ExactPosterior:
    """The predictive p(x in h | data) of one posterior, summed in fractions."""

    def __init__(self, posterior: Posterior) -> None:
        self.posterior = posterior
        primitive = posterior.primitive
        if posterior.cartesian:
            self.exact = [ExactWeights(p.weights, posterior.preference.relevance(v.parameter))
                          for p, v in zip(posterior.parameters, primitive.value_sets)]
        else:
            self.exact = [ExactWeights(posterior.parameters[0].weights, None)]
        self._z: Optional[Fraction] = None

    def _total(self, extra: Optional[Instance]) -> Fraction:
        """Sum the posterior's terms (the same hard values and counts) in exact weights."""
        posterior = self.posterior
        terms = [replace(t, measure=w.measure)
                 for t, w in zip(posterior._terms(extra), self.exact)]
        return constrained_total(terms, posterior._negatives(), CountSemiring())

    def predictive(self, instance: Instance) -> Fraction:
        """Return p(instance in h | data) exactly (0 when nothing has weight)."""
        if self._z is None:
            self._z = self._total(None)
        if not self._z:
            return Fraction(0)
        return self._total(instance) / self._z


def symmetry_classes(posterior: Posterior, instances: Sequence[Instance]) -> list[tuple]:
    """
    Name, per instance, the class of instances exactly as probable as it by symmetry.

    In a symmetric family (and in Ĥ) two values with the same count of demonstrations and the
    same certainty, neither in a negative, can be swapped without changing any weight, so
    their predictives are equal exactly; other values stand for themselves.
    """
    negatives = posterior._negatives()
    swappable = [p.family is None or p.family.symmetric for p in posterior.parameters]
    in_negatives = [frozenset(n[k] for n in negatives) for k in range(len(swappable))]
    classes = []
    for instance in instances:
        key = posterior._key(instance)
        classes.append(tuple(
            (_SWAPPABLE, p.weights.evidence.counts.get(value, 0), value in p.hard)
            if swappable[k] and value not in in_negatives[k] else value
            for k, (p, value) in enumerate(zip(posterior.parameters, key))))
    return classes


_SWAPPABLE = object()   # a token no value equals: stands for "any value of this class"


def near_ties(values: Sequence[float]) -> list[list[int]]:
    """Group indices whose floats lie within TIE_TOLERANCE of a neighbour (groups of two+)."""
    order = sorted(range(len(values)), key=values.__getitem__)
    groups, current = [], order[:1]
    for before, k in zip(order, order[1:]):
        a, b = values[before], values[k]
        if b - a <= TIE_TOLERANCE * max(abs(a), abs(b)) and b > 0:
            current.append(k)
        else:
            if len(current) > 1:
                groups.append(current)
            current = [k]
    if len(current) > 1:
        groups.append(current)
    return groups
