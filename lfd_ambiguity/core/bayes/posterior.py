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
equally likely a priori. Demonstrations are strong samples (the teacher picked them from the
intention); confirmed attempts were picked by the robot, so they only constrain membership.
"""

from collections import Counter
from dataclasses import dataclass
from functools import cached_property
from itertools import product
import math
from typing import Hashable, Mapping, Optional, Sequence

from .member_lists import ListedWeights, SingleOrWildcardWeights
from .member_weights import Evidence, MemberWeights, PosteriorUnavailable, PowerSetWeights
from .preference import Preference
from ..feedback.hypothesis_search import best_by_bound, best_first, contains_any, Found
from ..feedback.member_counts import count_members, power_set_count, representative_values
from ..feedback.negatives import (ComplexityError, constrained_total, normalise, ParameterTerms,
                                  WeightSemiring, WeightSum)
from ..spaces.cart_sets import (CartSetFamily, ExplicitFamily, PowerSetFamily, SingletonFamily,
                                ValueOrWildcardFamily)
from ..spaces.hypothesis_spaces import CartesianSpace, HypothesisSpace
from ..spaces.value_sets import Instance, Primitive

#: Largest value set (or instance space, for Ĥ) whose binomial sums the posterior runs.
POSTERIOR_MAX_UNIVERSE = 20_000
#: Candidate instances the Bayesian best-instance search may score.
BEST_INSTANCE_BUDGET = 4096
_LN2 = math.log(2)

__all__ = ['effective_hypotheses', 'family_weights', 'no_weight', 'Observations', 'Posterior',
           'PosteriorUnavailable', 'value_set_too_large']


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


def family_weights(family: CartSetFamily, relevant: float, evidence: Evidence) -> MemberWeights:
    """Return the weighted members of one cart-set family under ``evidence``."""
    values = family.value_set.values
    if isinstance(family, PowerSetFamily):
        return PowerSetWeights(len(values), lambda: values, relevant, evidence)
    if isinstance(family, (ValueOrWildcardFamily, SingletonFamily)):
        return SingleOrWildcardWeights(values, isinstance(family, ValueOrWildcardFamily),
                                       relevant, evidence)
    members = family.members if isinstance(family, ExplicitFamily) else tuple(
        family.members_containing(frozenset()))
    return ListedWeights(members, len(values), relevant, evidence)


class Posterior:
    """The posterior of one primitive's current state; each query is exact closed form."""

    def __init__(self, primitive: Primitive, initial_space: HypothesisSpace,
                 preference: Preference, observations: Observations) -> None:
        self.primitive = primitive
        self.preference = preference
        self.observations = observations
        noise = preference.noise
        demos = observations.demonstrated
        self.cartesian = isinstance(initial_space, CartesianSpace)
        self.parameters: list[_Parameter] = []
        if self.cartesian:
            for k, cart_set in enumerate(initial_space.cart_sets):
                family = cart_set.family
                counts: Counter = Counter()
                for instance, times in demos.items():
                    counts[instance[k]] += times
                evidence = Evidence(len(family.value_set), counts, noise)
                hard = {x[k] for x in observations.confirmed}
                if noise == 0:
                    hard |= set(counts)
                self.parameters.append(_Parameter(
                    family_weights(family, preference.relevance(cart_set.parameter), evidence),
                    frozenset(hard), family, family.value_set.values))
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
        for p in self.parameters:
            if p.family is not None and len(p.family.value_set) > POSTERIOR_MAX_UNIVERSE:
                raise value_set_too_large(primitive.name)

    def _negatives(self) -> list[tuple]:
        negatives = self.observations.negatives
        return [tuple(n) for n in negatives] if self.cartesian else [(n,) for n in negatives]

    def _key(self, instance: Instance) -> tuple:
        return tuple(instance) if self.cartesian else (instance,)

    def _terms(self, extra: Optional[Instance]) -> list[ParameterTerms[WeightSum]]:
        key = self._key(extra) if extra is not None else None
        terms = []
        for k, p in enumerate(self.parameters):
            hard = p.hard | ({key[k]} if key is not None else frozenset())
            if p.family is not None:
                def count(r, x, family=p.family):
                    return count_members(family, r, x)
            else:
                def count(r, x, universe=self.primitive.instance_space_size):
                    return power_set_count(universe, r, x)
            terms.append(ParameterTerms(frozenset(hard), p.weights.measure, count))
        return terms

    def total(self, extra: Optional[Instance] = None) -> WeightSum:
        """Posterior mass (unnormalised) of the hypotheses, those containing ``extra`` if given."""
        return constrained_total(self._terms(extra), self._negatives(), WeightSemiring())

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
        with_it = self.total(instance).log_total
        return 0.0 if with_it == -math.inf else min(1.0, math.exp(
            with_it - self.normaliser.log_total))

    def probability(self, log_weight: float) -> float:
        """Normalise one hypothesis's log weight."""
        return math.exp(log_weight - self.normaliser.log_total)

    def top(self, limit: int, containing: Optional[Instance] = None) -> Found:
        """Return the ``limit`` most probable hypotheses (best first), scored by log weight."""
        terms = self._terms(containing)
        norm = normalise(terms, self._negatives())
        if norm.collapsed:
            return Found((), False)
        streams = [p.weights.stream(t.hard, f)
                   for p, t, f in zip(self.parameters, terms, norm.forbidden)]
        return best_first(streams, lambda h: contains_any(h, norm.joint), limit)

    def best_instance(self) -> tuple[Instance, float]:
        """
        Return the instance most probably in the intention and that probability.

        Ties prefer values every hypothesis holds (demonstrated), then value-set order.
        """
        self.normaliser   # refuse early when there is no posterior
        if not self.cartesian:
            candidates = list(self.observations.demonstrated) + list(
                self.observations.confirmed)
            anonymous = next((x for x in product(*(v.values for v in self.primitive.value_sets))
                              if x not in self.observations.negatives
                              and x not in candidates), None)
            candidates += [anonymous] if anonymous is not None else []
            order = _positions(self.primitive)
            candidates.sort(key=order)
        else:
            choices = [self._representatives(k) for k in range(len(self.parameters))]
            if math.prod(len(c) for c in choices) > BEST_INSTANCE_BUDGET:
                raise ComplexityError('too many distinct values to find the most probable '
                                      'instance exactly; give candidates instead')
            candidates = list(product(*choices))
        terms = self._terms(None)
        norm = normalise(terms, self._negatives())
        log_z = self.normaliser.log_total

        def upper(x: Instance) -> float:
            # Dropping the joint negatives can only add mass: a bound on the predictive.
            key = self._key(x)
            log_mass = sum(p.weights.measure(t.hard | {v}, f).log_total for p, t, v, f in zip(
                self.parameters, terms, key, norm.forbidden))
            return min(1.0, math.exp(log_mass - log_z)) if log_mass > -math.inf else 0.0
        best, probability = best_by_bound(candidates, upper, self.predictive)
        return best, probability

    def _representatives(self, k: int) -> list[Hashable]:
        """Pick one value per class of equally probable values, certain ones first."""
        p = self.parameters[k]
        marked = set(p.weights.evidence.counts) | {n[k] for n in self.observations.negatives}
        return representative_values(p.family, p.values, p.hard, marked)


def effective_hypotheses(bits: float) -> float:
    """Return 2^bits, the number of equally likely hypotheses as uncertain (inf past 2^1023)."""
    return 2.0 ** bits if bits < 1024 else math.inf


def value_set_too_large(primitive: str) -> PosteriorUnavailable:
    """Return the refusal for a value set past POSTERIOR_MAX_UNIVERSE."""
    return PosteriorUnavailable(f'{primitive}: a value set is too large for the posterior '
                                f'(limit {POSTERIOR_MAX_UNIVERSE})')


def no_weight(primitive: str) -> PosteriorUnavailable:
    """Return the refusal for a state in which no hypothesis has posterior weight."""
    return PosteriorUnavailable(
        f'{primitive}: no hypothesis is consistent with the demonstrations and feedback '
        '(set a noise rate > 0 to tolerate an inconsistent demonstration)')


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


def _positions(primitive: Primitive):
    value_sets = primitive.value_sets
    return lambda x: tuple(v.position(a) for v, a in zip(value_sets, x))
