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
The posterior over hypotheses (preference bias): size principle, priors, noise, feedback.

p(h | data) is proportional to prior(h) x likelihood(demonstrations | h), restricted to the
hypotheses that contain every confirmed attempt and no attempt the teacher called wrong. For a
Cartesian space the prior and the (per-value) noise model factorise over parameters, so without
negatives every quantity is a product of per-parameter closed forms (:mod:`member_weights`);
negatives go through the same exact programme as the count (:mod:`negatives`). The unrestricted
space is the power set of I: one "parameter" whose values are the instances, every size
equally likely a priori. A Cartesian posterior is built on the per-parameter factors of
:mod:`posterior_factors` (the one representation); the exact programme over them runs only
when there are negatives. Demonstrations are strong samples (the teacher picked them from the
intention); confirmed attempts were picked by the robot, so they only constrain membership.
"""

from dataclasses import dataclass
from functools import cached_property
from itertools import product
import math
from typing import Hashable, Mapping, Optional, Sequence

from .family_weights import family_weights
from .member_weights import (Evidence, MemberWeights, no_weight, POSTERIOR_MAX_UNIVERSE,
                             PosteriorUnavailable, PowerSetWeights, value_set_too_large)
from .posterior_factors import effective_hypotheses, PosteriorFactors, PosteriorSummary
from .preference import Preference
from .ties import near_best, TIE_TOLERANCE
from ..feedback import budget
from ..feedback.budget import check_deadline, compute_budget, optional
from ..feedback.hypothesis_search import best_first, Found
from ..feedback.negatives import ComplexityError, constrained_total, normalise, ParameterTerms
from ..feedback.semirings import WeightSemiring, WeightSum
from ..limits import BEST_INSTANCE_BUDGET
from ..spaces.cart_sets import CartSetFamily, power_set_count
from ..spaces.hypothesis_spaces import CartesianSpace, HypothesisSpace
from ..spaces.value_sets import Instance, Primitive

_LN2 = math.log(2)
_EMPTY: frozenset = frozenset()
#: How far a float upper bound may fall below the float it bounds (rounding).
_BOUND_SLACK = 1e-12

__all__ = ['effective_hypotheses', 'family_weights', 'no_weight', 'Observations', 'Posterior',
           'POSTERIOR_MAX_UNIVERSE', 'PosteriorSummary', 'PosteriorUnavailable',
           'TIE_TOLERANCE', 'value_set_too_large']


@dataclass(frozen=True)
class Observations:
    """What the teacher said so far: demonstrations (with repeats), confirmations, negatives."""

    demonstrated: Mapping[Instance, int]
    confirmed: frozenset[Instance] = frozenset()
    negatives: frozenset[Instance] = frozenset()


@dataclass(frozen=True)
class _Parameter:
    weights: MemberWeights
    hard: frozenset
    family: Optional[CartSetFamily]
    values: Sequence[Hashable]


class Posterior:
    """The posterior of one primitive's current state; each query is exact closed form."""

    def __init__(self, primitive: Primitive, initial_space: HypothesisSpace,
                 preference: Preference, observations: Observations,
                 factors: Optional[PosteriorFactors] = None) -> None:
        """``factors``: those of exactly these demonstrations and confirmations (copied)."""
        self.primitive = primitive
        self.preference = preference
        self.observations = observations
        noise = preference.noise
        demos = observations.demonstrated
        self.cartesian = isinstance(initial_space, CartesianSpace)
        self.parameters: list[_Parameter] = []
        #: Per parameter, the weight of the members holding its hard values (no negatives).
        self._parts: dict[int, WeightSum] = {}
        #: The per-parameter factors (Cartesian spaces only).
        self.factors: Optional[PosteriorFactors] = None
        if self.cartesian:
            self.factors = factors.snapshot() if factors is not None else (
                PosteriorFactors.observed(primitive, initial_space, preference, demos,
                                          observations.confirmed))
            if self.factors.too_large:
                raise value_set_too_large(primitive.name)
            self.parameters = [_Parameter(f.weights(), f.hard, f.family, f.values)
                               for f in self.factors.factors]
        else:
            size = primitive.instance_space_size
            if size > POSTERIOR_MAX_UNIVERSE:
                raise PosteriorUnavailable(
                    f'{primitive.name}: the unrestricted space over {size} instances is too '
                    f'large for the posterior (limit {POSTERIOR_MAX_UNIVERSE})')
            instances = _LazyInstances(primitive)
            weights = PowerSetWeights(size, instances.get, None, Evidence(size, demos, noise))
            hard = set(observations.confirmed) | (set(demos) if noise == 0 else set())
            self.parameters.append(_Parameter(weights, frozenset(hard), None, ()))

    def _negatives(self) -> list[tuple]:
        negatives = self.observations.negatives
        return [tuple(n) for n in negatives] if self.cartesian else [(n,) for n in negatives]

    def _key(self, instance: Instance) -> tuple:
        return tuple(instance) if self.cartesian else (instance,)

    def _terms(self, extra: Optional[Instance]) -> list[ParameterTerms[WeightSum]]:
        terms = []
        for p, hard in zip(self.parameters, self._required(extra)):
            if p.family is not None:
                count = p.family.count_members
            else:
                def count(r, x, universe=self.primitive.instance_space_size):
                    return power_set_count(universe, r, x)
            # Values no evidence names weigh alike in a symmetric family (and in Ĥ).
            named = frozenset(p.weights.evidence.counts) if (
                p.family is None or p.family.symmetric) else None
            terms.append(ParameterTerms(hard, p.weights.measure, count, named))
        return terms

    def _required(self, extra: Optional[Instance]) -> list[frozenset]:
        """Per parameter, the values every member holds and ``extra``'s (``p.hard`` if held)."""
        if extra is None:
            return [p.hard for p in self.parameters]
        return [p.hard if v in p.hard else p.hard | {v}
                for p, v in zip(self.parameters, self._key(extra))]

    def total(self, extra: Optional[Instance] = None) -> WeightSum:
        """Posterior mass (unnormalised) of the hypotheses, those containing ``extra`` if given."""
        semiring = WeightSemiring()
        if self.observations.negatives:
            return constrained_total(self._terms(extra), self._negatives(), semiring)
        # No negatives: a product over the parameters, in order, stopping at the first empty;
        # a parameter that already holds extra's value gives the normaliser's part again.
        result = semiring.one
        for k, (p, hard) in enumerate(zip(self.parameters, self._required(extra))):
            if hard is p.hard:
                part = self._parts.get(k)
                if part is None:
                    part = self._parts[k] = p.weights.measure(p.hard, _EMPTY)
            else:
                part = p.weights.measure(hard, _EMPTY)
            result = semiring.mul(result, part)
            if semiring.is_zero(result):
                return semiring.zero
        return result

    def summary(self) -> PosteriorSummary:
        """
        Return entropy and the most probable hypothesis; refuse (PosteriorUnavailable).

        After negatives the sums and the search are optional parts of a report (one compute
        budget, :func:`~lfd_ambiguity.core.feedback.budget.optional`): past it, unavailable.
        """
        if self.factors is not None and not self.observations.negatives:
            return self.factors.summary()
        try:
            with optional():
                log_z = self.normaliser.log_total
                bits = self.entropy_bits()
                found = self.top(1)
        except ComplexityError:
            raise self._beyond_budget() from None
        if not found.hypotheses:
            if found.truncated:     # not collapsed: the search ran out before the first
                raise self._beyond_budget()
            return PosteriorSummary(log_z, bits, effective_hypotheses(bits), None, math.nan)
        score, members = found.hypotheses[0]
        return PosteriorSummary(log_z, bits, effective_hypotheses(bits), members,
                                self.probability(score))

    def _beyond_budget(self) -> PosteriorUnavailable:
        """Return the refusal of a posterior after negatives that the compute budget cannot fit."""
        count = len(self.observations.negatives)
        return PosteriorUnavailable(
            f'{self.primitive.name}: weighing the posterior after {count} wrong '
            f'verdict{"s" if count != 1 else ""} would take more than the compute budget of '
            f'{budget.COMPUTE_BUDGET_SECONDS:g} s (the ambiguity is exact)')

    @cached_property
    def normaliser(self) -> WeightSum:
        """Return the evidence Z with the mean log weight; refuse when nothing has weight."""
        z = self.total()
        if z.log_total == -math.inf:
            raise no_weight(self.primitive.name)
        return z

    def entropy_bits(self) -> float:
        """Entropy of the posterior in bits (float rounding can leave -1e-16; clamped to 0)."""
        z = self.normaliser
        return max(0.0, (z.log_total - z.mean_log) / _LN2)

    def effective_hypotheses(self) -> float:
        """Return 2^entropy, the number of equally likely hypotheses as uncertain (or inf)."""
        return effective_hypotheses(self.entropy_bits())

    def predictive(self, instance: Instance) -> float:
        """Posterior probability that the intention contains ``instance``."""
        return math.exp(self.log_predictive(instance))   # exp(-inf) is 0.0

    def log_predictive(self, instance: Instance) -> float:
        """Return the natural log of :meth:`predictive` (-inf for 0): it never underflows."""
        with_it = self.total(instance).log_total
        return -math.inf if with_it == -math.inf else min(
            0.0, with_it - self.normaliser.log_total)

    def probability(self, log_weight: float) -> float:
        """Normalise one hypothesis's log weight."""
        return math.exp(log_weight - self.normaliser.log_total)

    def top(self, limit: int, containing: Optional[Instance] = None) -> Found:
        """Return the ``limit`` most probable hypotheses (best first), scored by log weight."""
        if not self.observations.negatives:     # no negative: nothing forbidden, none joint
            return best_first([p.weights.search_stream(hard, _EMPTY) for p, hard in zip(
                self.parameters, self._required(containing))], (), limit)
        terms = self._terms(containing)
        norm = normalise(terms, self._negatives())
        if norm.collapsed:
            return Found((), False)
        streams = [p.weights.search_stream(t.hard, f)
                   for p, t, f in zip(self.parameters, terms, norm.forbidden)]
        return best_first(streams, norm.joint, limit)

    def best_instance(self) -> tuple[Instance, float]:
        """
        Return the instance most probably in the intention and that probability.

        Ranked by exact value (near-ties of the floats weighed again, :mod:`exact_posterior`);
        ties prefer values every hypothesis holds (demonstrated), then value-set order.
        """
        self.normaliser   # refuse early when there is no posterior
        if not self.cartesian:
            candidates = list(self.observations.demonstrated) + list(
                self.observations.confirmed)
            anonymous = next((x for x in product(*(v.values for v in self.primitive.value_sets))
                              if x not in self.observations.negatives
                              and x not in candidates), None)
            candidates += [anonymous] if anonymous is not None else []
            candidates.sort(key=self.primitive.order_key)
        else:
            choices = [self._representatives(k) for k in range(len(self.parameters))]
            if math.prod(len(c) for c in choices) > BEST_INSTANCE_BUDGET:
                raise ComplexityError('too many distinct values to find the most probable '
                                      'instance exactly; give candidates instead')
            candidates = list(product(*choices))
            if all(c and c[0] in p.hard for c, p in zip(choices, self.parameters)):
                # Certain in every parameter: probability 1 exactly, and first of equals.
                return candidates[0], self.predictive(candidates[0])
        terms = self._terms(None)
        norm = normalise(terms, self._negatives())
        log_z = self.normaliser.log_total

        def upper(x: Instance) -> float:
            # Dropping the joint negatives can only add mass: a bound on the predictive.
            key = self._key(x)
            log_mass = sum(p.weights.measure(t.hard | {v}, f).log_total for p, t, v, f in zip(
                self.parameters, terms, key, norm.forbidden))
            return min(1.0, math.exp(log_mass - log_z)) if log_mass > -math.inf else 0.0
        with compute_budget():
            near = _near_best(candidates, upper, self.predictive)
            if len(near) == 1:
                return candidates[near[0][0]], near[0][1]
            # The exact sums build on this module, so they are imported where they are used.
            from ..acting.exact_posterior import exact_scores
            scores = exact_scores(self, [candidates[k] for k, _ in near], [p for _, p in near])
        best = max(range(len(near)), key=lambda i: (scores[i], -i))
        return candidates[near[best][0]], float(scores[best])

    def _representatives(self, k: int) -> list[Hashable]:
        """Pick one value per class of equally probable values, certain ones first."""
        p = self.parameters[k]
        marked = set(p.weights.evidence.counts) | {n[k] for n in self.observations.negatives}
        return p.family.representative_values(p.hard, marked)


def _near_best(candidates: Sequence[Instance], upper, score) -> list[tuple[int, float]]:
    """
    Return (index, float score) of every candidate within TIE_TOLERANCE of the best, in order.

    ``upper(c)`` bounds ``score(c)`` (within rounding); candidates are scored in order of their
    bound until no bound can come within the tolerance of the best score.
    """
    bounds = [upper(c) for c in candidates]
    scored: dict[int, float] = {}
    top = -math.inf
    for k in sorted(range(len(candidates)), key=lambda k: (-bounds[k], k)):
        check_deadline('comparing the instances left by the negatives')
        if bounds[k] < top * (1 - TIE_TOLERANCE) - _BOUND_SLACK:
            break   # sorted by bound: nothing after can come near the best
        scored[k] = score(candidates[k])
        top = max(top, scored[k])
    indices = sorted(scored)
    return [(indices[i], scored[indices[i]]) for i in near_best([scored[k] for k in indices])]


class _LazyInstances:
    """The instance space in value-set order, listed only when an explanation needs it."""

    def __init__(self, primitive: Primitive) -> None:
        self._primitive = primitive
        self._listed: Optional[list[Instance]] = None

    def get(self) -> list[Instance]:
        """List every instance (at most POSTERIOR_MAX_UNIVERSE of them)."""
        if self._listed is None:
            self._listed = list(product(*(v.values for v in self._primitive.value_sets)))
        return self._listed
