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
The posterior predictive in exact or rigorously bounded arithmetic, to rank near-tied instances.

The posterior is computed in log-space floats (:mod:`posterior`): two instances of exactly
equal probability can come out one rounding step apart, and a ranking by those floats would
break the tie by rounding rather than by index. Here the same model is summed again: the prior
relevance and the noise rate are read as the decimals they were written as (0.8 is 4/5), each
member's weight is prior x likelihood, and negatives go through the same programme as the count
(:mod:`negatives`). First in binary floating point of PRECISION bits: every quantity is a sum of
products of positive numbers, so the result is within RELATIVE_ERROR of the true value, which
separates any two values that differ at all beyond that; only values that still overlap (in
practice exact ties) are summed in fractions. Past the compute budget the request is refused
(too_complex); a float order is never passed off as exact.
"""

from contextlib import contextmanager
from dataclasses import replace
from fractions import Fraction
import math
from math import comb
from numbers import Real
from typing import Callable, Hashable, Iterator, Mapping, Optional, Sequence
from weakref import WeakKeyDictionary

import gmpy2

from ..bayes.interval_sums import IntervalWeights
from ..bayes.member_lists import ListedWeights, SingleOrWildcardWeights
from ..bayes.member_weights import Evidence, MemberWeights, PowerSetWeights
from ..bayes.posterior import Posterior
from ..bayes.ties import near_ties
from ..feedback.budget import check_deadline
from ..feedback.negatives import constrained_total
from ..feedback.semirings import CountSemiring
from ..spaces.value_sets import Instance

__all__ = ['as_fraction', 'class_scores', 'decimal_fraction', 'exact_hypothesis_order',
           'exact_order_keys', 'exact_scores', 'ExactPosterior', 'ExactWeights', 'first_of_each',
           'mirror_class', 'parameter_weights', 'probability_score', 'symmetry_classes']

Values = frozenset[Hashable]
Number = Callable[[Real], Real]
#: Bits of the bounded arithmetic. Each operation rounds by at most 2^-PRECISION relative and
#: all terms are positive, so n operations err by at most about n 2^-PRECISION: far below
#: RELATIVE_ERROR for any count of operations a compute budget allows.
PRECISION = 320
RELATIVE_ERROR = Fraction(1, 1 << 200)


def decimal_fraction(x: float) -> Fraction:
    """Read a configured probability as the decimal it was written as (0.8 -> 4/5)."""
    return Fraction(repr(float(x)))


def _exact(x: Real) -> Real:
    return x


def _bounded(x: Real) -> Real:
    return gmpy2.mpfr(x)


def as_fraction(x: Real) -> Fraction:
    """Return a float, bounded float or fraction as the exact fraction it is."""
    return Fraction(x) if isinstance(x, (int, Fraction)) else Fraction(*x.as_integer_ratio())


def _precise():
    """Return the context of the bounded arithmetic (PRECISION bits, this thread)."""
    return gmpy2.context(gmpy2.get_context(), precision=PRECISION)


@contextmanager
def _no_context() -> Iterator[None]:
    yield


def _likelihood(evidence: Evidence, noise: Fraction, size: int, inside: int,
                number: Number = _exact) -> Real:
    """Strong sampling with noise: n demonstrations, ``inside`` of them in a member of ``size``."""
    outside = evidence.n - inside
    if outside and not noise:
        return 0
    universe = evidence.universe
    return (number((1 - noise) / size + noise / universe) ** inside
            * number(noise / universe) ** outside)


class ExactWeights:
    """
    One parameter's member weights: measure(R, X) as MemberWeights has it, exactly.

    With ``bounded`` the sums are in PRECISION-bit floats (within RELATIVE_ERROR) instead of
    fractions: far cheaper, and enough to order any two values that are not equal.
    """

    def __init__(self, weights: MemberWeights, relevant: Optional[float],
                 bounded: bool = False) -> None:
        self.weights = weights
        self.evidence = weights.evidence
        self.noise = decimal_fraction(self.evidence.noise)
        self.relevant = None if relevant is None else decimal_fraction(relevant)
        self.bounded = bounded
        self.number: Number = _bounded if bounded else _exact
        self._cache: dict[tuple, Real] = {}
        self._members: dict[tuple[int, int], Real] = {}

    def measure(self, required: Values, forbidden: Values) -> Real:
        """Return the total weight of the members containing R and avoiding X."""
        key = (required, forbidden)
        if key not in self._cache:
            if self.bounded:
                with _precise():
                    self._cache[key] = self._measure(required, forbidden)
            else:
                self._cache[key] = self._measure(required, forbidden)
        return self._cache[key]

    def member(self, member: Values) -> Real:
        """Return the weight (prior x likelihood) of one member, exactly or bounded."""
        inside = sum(c for v, c in self.evidence.counts.items() if v in member)
        key = (len(member), inside)   # what a member's weight depends on
        if key not in self._members:
            self._members[key] = self._member(member)
        return self._members[key]

    def _member(self, member: Values) -> Real:
        w = self.weights
        if isinstance(w, PowerSetWeights):   # a single term of the sum over sizes
            counts, universe, size = self.evidence.counts, self.evidence.universe, len(member)
            with _precise() if self.bounded else _no_context():
                return self.number(self._size_prior(universe, size, comb(
                    universe, size))) * _likelihood(self.evidence, self.noise, size, sum(
                        c for v, c in counts.items() if v in member), self.number)
        if isinstance(w, ListedWeights):
            universe = frozenset().union(*w.members)
        elif isinstance(w, SingleOrWildcardWeights):
            universe = frozenset(w.values)
        else:
            universe = frozenset(w.family.value_set.values)
        return self.measure(member, universe - member)   # no other member holds it and no more

    def _weigh(self, members, prior) -> Real:
        total, number = 0, self.number
        counts = self.evidence.counts
        for k, member in enumerate(members):
            if k % 256 == 0:
                check_deadline('the exact posterior')
            inside = sum(c for v, c in counts.items() if v in member)
            total += number(prior(member)) * _likelihood(self.evidence, self.noise,
                                                         len(member), inside, number)
        return total

    def _measure(self, required: Values, forbidden: Values) -> Real:
        if required & forbidden:
            return 0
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

    def _power_set(self, required: Values, forbidden: Values) -> Real:
        """Sum by classes that weigh alike: demonstrated values picked, and how many others."""
        counts, evidence, universe = self.evidence.counts, self.evidence, self.evidence.universe
        if not self.noise:
            if any(v in forbidden for v in counts):
                return 0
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
        if self.bounded:
            return self._bounded_power_set(len(required), others, inside0, ways)
        total = 0
        for (t, c), number in ways.items():
            first = len(required) + t
            # number x comb(others, j) and comb(universe, size), both stepped exactly with j.
            picked, subsets = number, comb(universe, first)
            for j in range(others + 1):
                if j % 256 == 0:
                    check_deadline('the exact posterior')
                size = first + j
                if size:
                    total += picked * self._size_prior(universe, size, subsets) * _likelihood(
                        evidence, self.noise, size, inside0 + c)
                picked = picked * (others - j) // (j + 1)
                subsets = subsets * (universe - size) // (size + 1)
        return total

    def _bounded_power_set(self, required: int, others: int, inside0: int,
                           ways: dict[tuple[int, int], int]) -> Real:
        """Sum as :meth:`_power_set` does, in PRECISION-bit floats: positive terms only."""
        mpfr, universe, n = gmpy2.mpfr, self.evidence.universe, self.evidence.n
        noise, relevant = self.noise, self.relevant
        uniform = relevant is None or universe == 1   # Ĥ: uniform over sizes
        per_subset = mpfr(Fraction(1, universe) if uniform else relevant / (universe - 1))
        wildcard = None if uniform else mpfr(1 - relevant)
        kept, spread = mpfr(1 - noise), mpfr(noise / universe)
        by_picked: dict[int, list[tuple[int, int]]] = {}   # t -> (inside, ways)
        for (t, c), number in ways.items():
            if noise or inside0 + c == n:   # without noise every demonstration must be inside
                by_picked.setdefault(t, []).append((inside0 + c, number))
        total = mpfr(0)
        for t, classes in by_picked.items():
            first = required + t
            outside = [spread ** (n - inside) * number for inside, number in classes]
            # comb(others, j) and comb(universe, size), stepped with j.
            picked, subsets = mpfr(1), mpfr(comb(universe, first))
            for j in range(others + 1):
                if j % 256 == 0:
                    check_deadline('the exact posterior')
                size = first + j
                if size:
                    prior = wildcard if size == universe and wildcard is not None else (
                        per_subset / subsets)
                    base = kept / size + spread
                    total += picked * prior * sum(
                        base ** inside * rest for (inside, _), rest in zip(classes, outside))
                picked = picked * (others - j) / (j + 1)
                subsets = subsets * (universe - size) / (size + 1)
        return total

    def _size_prior(self, universe: int, size: int, subsets: int) -> Fraction:
        """Return the prior of one subset of ``size`` (one of ``subsets``): relevance or Ĥ."""
        relevant = self.relevant
        if relevant is None or universe == 1:   # Ĥ: uniform over sizes
            return Fraction(1, universe * subsets)
        if size == universe:
            return 1 - relevant
        return relevant / ((universe - 1) * subsets)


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


def parameter_weights(posterior: Posterior, bounded: bool) -> list[ExactWeights]:
    """
    Return the exact (or bounded) weights of each parameter of a posterior (Ĥ: one).

    Kept while the posterior lives, so requests on one state share their sums.
    """
    kept = _kept.setdefault(posterior, {})
    if bounded not in kept:
        if not posterior.cartesian:
            kept[bounded] = [ExactWeights(posterior.parameters[0].weights, None, bounded)]
        else:
            kept[bounded] = [
                ExactWeights(p.weights, posterior.preference.relevance(v.parameter), bounded)
                for p, v in zip(posterior.parameters, posterior.primitive.value_sets)]
    return kept[bounded]


_kept: 'WeakKeyDictionary[Posterior, dict[bool, list[ExactWeights]]]' = WeakKeyDictionary()


class ExactPosterior:
    """The predictive p(x in h | data) of one posterior, in fractions (or bounded floats)."""

    def __init__(self, posterior: Posterior, bounded: bool = False) -> None:
        self.posterior = posterior
        self.bounded = bounded
        self.exact = parameter_weights(posterior, bounded)
        self._z: Optional[Real] = None

    def mass(self, extra: Optional[Instance] = None) -> Real:
        """Return the unnormalised mass of the hypotheses (containing ``extra``, if given)."""
        posterior = self.posterior
        terms = [replace(t, measure=w.measure)
                 for t, w in zip(posterior._terms(extra), self.exact)]
        if not self.bounded:
            return constrained_total(terms, posterior._negatives(), CountSemiring())
        with _precise():
            return constrained_total(terms, posterior._negatives(), CountSemiring())

    def normaliser(self) -> Real:
        """Return the evidence Z (computed once)."""
        if self._z is None:
            self._z = self.mass()
        return self._z

    def predictive(self, instance: Instance) -> Fraction:
        """Return p(instance in h | data) as a fraction (0 when nothing has weight)."""
        z = as_fraction(self.normaliser())
        return as_fraction(self.mass(instance)) / z if z else Fraction(0)


def exact_order_keys(count: int, bounded: Callable[[int], Real],
                     exact: Callable[[int], Real]) -> list[Fraction]:
    """
    Return per item a fraction ordered as the items' true values, equal exactly when they are.

    ``bounded(i)`` is item i's value within RELATIVE_ERROR (positive sums in PRECISION bits),
    ``exact(i)`` the value itself. Items whose bounds overlap a neighbour's are weighed
    exactly; the others keep their bounded value, which no other item's true value crosses.
    """
    approx = [as_fraction(bounded(i)) for i in range(count)]
    keys = list(approx)
    order = sorted(range(count), key=approx.__getitem__)
    margin = 2 * RELATIVE_ERROR
    cluster = order[:1]
    for before, i in zip(order, order[1:]):
        if approx[i] and approx[before] * (1 + margin) >= approx[i] * (1 - margin):
            cluster.append(i)   # the bounds overlap: only exact values can order these
            continue
        _weigh_exactly(cluster, keys, exact)
        cluster = [i]
    _weigh_exactly(cluster, keys, exact)
    return keys


def _weigh_exactly(cluster: Sequence[int], keys: list, exact: Callable[[int], Real]) -> None:
    if len(cluster) > 1:
        for i in cluster:
            keys[i] = as_fraction(exact(i))


def first_of_each(classes: Sequence[Hashable], indices: Optional[Sequence[int]] = None
                  ) -> dict[Hashable, int]:
    """Map each class to the index of its first member (``indices[i]`` for item i, if given)."""
    first: dict[Hashable, int] = {}
    for i, name in enumerate(classes):
        first.setdefault(name, i if indices is None else indices[i])
    return first


def exact_scores(posterior: Posterior, instances: Sequence[Instance],
                 probabilities: Sequence[float]) -> list[Real]:
    """
    Return the predictives of near-tied instances, ordered exactly, equal ones equal.

    One instance per symmetry class is weighed (bounded, then exactly where needed); the
    scores are fractions within RELATIVE_ERROR of the true predictive (their floats are what
    is published), or the given float itself when every instance is in one class.
    """
    return class_scores(posterior, instances, probabilities,
                        lambda bounded, k: bounded.mass(instances[k]),
                        lambda exact, k: exact.mass(instances[k]))


def class_scores(posterior: Posterior, instances: Sequence[Instance], floats: Sequence[Real],
                 bounded_mass: Callable[['ExactPosterior', int], Real],
                 exact_mass: Callable[['ExactPosterior', int], Real]) -> list[Real]:
    """
    Return per near-tied instance a mass over Z (at most 1), ordered exactly, equal ones equal.

    ``bounded_mass(posterior, k)`` and ``exact_mass(posterior, k)`` give instance k's mass
    from a bounded and an exact :class:`ExactPosterior`; one instance per symmetry class is
    weighed, and when every instance is in one class the given floats stand.
    """
    classes = symmetry_classes(posterior, instances)
    first = first_of_each(classes)
    if len(first) == 1:
        return [floats[0]] * len(instances)
    chosen = list(first.values())
    bounded, exact = ExactPosterior(posterior, bounded=True), ExactPosterior(posterior)
    keys = exact_order_keys(len(chosen), lambda i: bounded_mass(bounded, chosen[i]),
                            lambda i: exact_mass(exact, chosen[i]))
    z = as_fraction(bounded.normaliser())
    score = {name: min(Fraction(1), key / z) for name, key in zip(first, keys)}
    return [score[name] for name in classes]


def exact_hypothesis_order(posterior: Posterior, hypotheses: Sequence[tuple],
                           probabilities: Sequence[float]) -> list[tuple[tuple, float]]:
    """
    Order found hypotheses (best first, by float) exactly; equal ones keep the search's order.

    A member's weight depends only on its size and how many demonstrations it holds (the prior
    by size, the likelihood by both): one exact term per such class and parameter
    (:meth:`ExactWeights.member`), so a near-tied run is sorted by the exact products of
    those. Each exact weight publishes one probability, kept non-increasing down the list (a
    rounding step at most).
    """
    exact = parameter_weights(posterior, False)
    signatures = [_signature(exact, h) for h in hypotheses]

    def weight(k: int) -> Real:
        total = 1
        for w, m in zip(exact, hypotheses[k]):
            total = total * w.member(m)
        return total
    keys: list[tuple] = [(-p, 0) for p in probabilities]
    for group in near_ties(probabilities):
        group = sorted(group)
        first = first_of_each([signatures[k] for k in group], group)   # one per class
        found = {s: weight(k) for s, k in first.items()} if len(first) > 1 else dict.fromkeys(
            first, 0)
        for k in group:   # one run: one place (its best float), then the exact order
            keys[k] = (-probabilities[group[0]], -found[signatures[k]])
    order = sorted(range(len(hypotheses)), key=lambda k: (keys[k], k))
    result, last, published = [], math.inf, {}
    for k in order:
        last = published.setdefault(keys[k], min(last, probabilities[k]))
        result.append((hypotheses[k], last))
    return result


def _signature(weights: Sequence[ExactWeights], hypothesis: tuple) -> tuple:
    """Return what a hypothesis's weight depends on: per member its size and demonstrations."""
    return tuple((len(m), sum(c for v, c in w.evidence.counts.items() if v in m))
                 for w, m in zip(weights, hypothesis))


def symmetry_classes(posterior: Posterior, instances: Sequence[Instance]) -> list[tuple]:
    """
    Name, per instance, the class of instances exactly as probable as it by symmetry.

    A value every member with weight holds (certain) weighs as any other certain value of its
    parameter. In a symmetric family (and in Ĥ) two values with the same count of
    demonstrations, neither in a negative, can be swapped without changing any weight, so
    their predictives are equal exactly; in an ordered family a value and its mirror image
    when the evidence reads alike reversed (:func:`mirror_class`); other values stand for
    themselves.
    """
    negatives = posterior._negatives()
    swappable = [p.family is None or p.family.symmetric for p in posterior.parameters]
    in_negatives = [frozenset(n[k] for n in negatives) for k in range(len(swappable))]
    mirrored = [mirror_class(p.family, p.weights.evidence.counts, p.hard, negatives, k)
                for k, p in enumerate(posterior.parameters)]
    classes = []
    for instance in instances:
        key = posterior._key(instance)
        classes.append(tuple(
            _CERTAIN if value in p.hard
            else (_SWAPPABLE, p.weights.evidence.counts.get(value, 0))
            if swappable[k] and value not in in_negatives[k]
            else mirrored[k](value) if mirrored[k] is not None else value
            for k, (p, value) in enumerate(zip(posterior.parameters, key))))
    return classes


def mirror_class(family, counts: Mapping, hard: Values = frozenset(),
                 negatives: Sequence[tuple] = (), axis: int = 0) -> Optional[Callable]:
    """
    Return value -> its mirror class in an ordered family whose evidence reads alike reversed.

    Reversing the order maps the ranges onto ranges of the same sizes; when each value has the
    demonstrations of its mirror image, certainty too, and the negatives (at ``axis``) are
    mirrored among themselves, the i-th value and the i-th from the end weigh the same
    exactly. None when the family is not ordered or the evidence is not symmetric.
    """
    if family is None or not family.ordered:
        return None
    value_set = family.value_set
    values, last = value_set.values, len(value_set) - 1

    def mirror(v):
        return values[last - value_set.position(v)]
    if any(counts.get(mirror(v), 0) != c for v, c in counts.items()) or any(
            mirror(v) not in hard for v in hard):
        return None
    listed = set(negatives)
    if any(n[:axis] + (mirror(n[axis]),) + n[axis + 1:] not in listed for n in listed):
        return None
    return lambda v: (_MIRROR, min(value_set.position(v), last - value_set.position(v)))


_SWAPPABLE = object()   # a token no value equals: stands for "any value of this class"
_MIRROR = object()      # a token no value equals: "a value or its mirror image"
_CERTAIN = object()     # a token no value equals: "any value every member with weight holds"


#: Below this a probability's float is subnormal or 0: it is kept as a fraction instead.
_SMALLEST_LOG = -700.0


def probability_score(log_p: float) -> Real:
    """
    Return a probability from its natural log: a float, or a fraction where that would underflow.

    So probabilities of 10^-400 and 10^-500 still rank apart (their floats are both 0.0).
    """
    if log_p >= _SMALLEST_LOG or log_p == -math.inf:
        return math.exp(log_p)
    with _precise():
        return as_fraction(gmpy2.exp(gmpy2.mpfr(log_p)))
