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
The posterior summary of a Cartesian space without negatives, kept parameter by parameter.

Without negatives the prior and the likelihood factorise over the parameters, so the evidence
Z is the product of per-parameter sums, the entropy the sum of per-parameter entropies, and the
most probable hypothesis takes the heaviest member of every cart set. Each parameter keeps its
value counts up to date (O(1) per demonstration) and what only depends on the configuration
(the prior tables, for the noise-free power set the size rows of each number of given values),
so the report published after each demonstration costs a few short sums instead of a
:class:`~posterior.Posterior` rebuilt from every demonstration. The numbers, the tie rules and
the refusals are those of the general path (``entropy_bits`` and ``explain(posterior, 1)``):
the same per-parameter sums, multiplied in the same order.
"""

from dataclasses import dataclass
import math
from typing import Hashable, Optional, Sequence

from .member_weights import Evidence, Member, MemberWeights, Scored
from .posterior import (effective_hypotheses, family_weights, no_weight, POSTERIOR_MAX_UNIVERSE,
                        value_set_too_large)
from .power_set_sums import noise_free_power_set, noisy_power_set
from .preference import Preference
from ..acting.explanations import cartesian_phrase
from ..feedback.negatives import WeightSum
from ..spaces.cart_sets import CartSetFamily, PowerSetFamily
from ..spaces.hypothesis_spaces import CartesianSpace
from ..spaces.value_sets import Instance, Primitive

_EMPTY: frozenset = frozenset()
_LN2 = math.log(2)


@dataclass(frozen=True)
class PosteriorSummary:
    """Entropy, effective hypotheses and the most probable hypothesis ('' and nan if none)."""

    #: log Z, the posterior's normaliser (Posterior.normaliser.log_total).
    log_evidence: float
    entropy_bits: float
    effective_hypotheses: float
    most_probable: str
    most_probable_probability: float


class ParameterFactor:
    """One parameter's part of the posterior: its value counts and what they weigh."""

    def __init__(self, family: CartSetFamily, relevant: float, noise: float) -> None:
        self.family = family
        self.values = family.value_set.values
        self.universe = len(self.values)
        self.relevant = relevant
        self.noise = noise
        self.counts: dict[Hashable, int] = {}
        self.n = 0
        #: Values every member must hold: confirmed ones, and demonstrated ones without noise.
        self.hard: frozenset = _EMPTY
        power_set = isinstance(family, PowerSetFamily)
        self._noise_free_power_set = power_set and noise == 0
        self._noisy_power_set = power_set and noise != 0
        # Weights of the other families, kept for their prior (not built past the limit).
        self._template: Optional[MemberWeights] = None
        if not self._noise_free_power_set and self.universe <= POSTERIOR_MAX_UNIVERSE:
            self._template = family_weights(family, relevant, Evidence(self.universe, {}, noise))
        self._weights: Optional[MemberWeights] = None
        self._size = 0
        self._best: Optional[Scored] = None
        self._anonymous: tuple = (None, 0, ())
        self._member: tuple = (None, 0, _EMPTY)

    def demonstrate(self, value: Hashable) -> None:
        """Count one more demonstration of ``value``."""
        seen = self.counts.get(value, 0)
        self.counts[value] = seen + 1
        self.n += 1
        if not seen and self.noise == 0 and value not in self.hard:
            self.hard = self.hard | {value}

    def confirm(self, value: Hashable) -> None:
        """Require ``value`` in every member (a confirmed attempt held it)."""
        if value not in self.hard:
            self.hard = self.hard | {value}

    def measure(self) -> WeightSum:
        """Return the weight of the members holding the hard values, as Posterior.total's."""
        self._weights = None
        if self._noise_free_power_set:
            total, self._size, log_w = noise_free_power_set(
                self.universe, self.relevant, len(self.hard), self.n)
            self._best = (log_w, _EMPTY) if total.log_total > -math.inf else None
            return total
        if self._noisy_power_set:
            free = self.family.value_set.ordered(v for v in self.counts if v not in self.hard)
            found = noisy_power_set(self.universe, self.relevant, self.noise, self.counts,
                                    self.hard, free, self._anonymous_values)
            if found is not None:
                total, self._best = found
                return total
        self._weights = self._template.with_evidence(
            Evidence(self.universe, self.counts, self.noise))
        return self._weights.measure(self.hard, _EMPTY)

    def heaviest(self) -> Optional[Scored]:
        """Return the first member of Posterior.top's stream (after ``measure``), or None."""
        if self._weights is not None:
            return next(self._weights.stream(self.hard, _EMPTY), None)
        if self._best is None or not self._noise_free_power_set:
            return self._best
        return self._best[0], self._power_member(self._size - len(self.hard))

    def _anonymous_values(self) -> Sequence[Hashable]:
        """Values neither hard nor demonstrated, in value-set order (cached: both only grow)."""
        hard, seen, listed = self._anonymous
        if hard is not self.hard or seen != len(self.counts):
            listed = [v for v in self.values if v not in self.hard and v not in self.counts]
            self._anonymous = (self.hard, len(self.counts), listed)
        return listed

    def _power_member(self, extra: int) -> Member:
        """Return the hard values and the first ``extra`` others in value-set order (cached)."""
        hard, cached_extra, member = self._member
        if hard is not self.hard or cached_extra != extra:
            member = self.hard | frozenset(self._anonymous_values()[:extra])
            self._member = (self.hard, extra, member)
        return member


class PosteriorFactors:
    """The per-parameter factors of one primitive's posterior, updated per demonstration."""

    def __init__(self, primitive: Primitive, space: CartesianSpace,
                 preference: Preference) -> None:
        self.primitive = primitive
        self.noun = preference.noun_parameter
        self.factors = [ParameterFactor(c.family, preference.relevance(c.parameter),
                                        preference.noise) for c in space.cart_sets]
        self._too_large = any(f.universe > POSTERIOR_MAX_UNIVERSE for f in self.factors)
        self._phrase: tuple = (None, '')

    def demonstrate(self, instance: Instance) -> None:
        """Count a demonstration (a strong sample) on every parameter."""
        for factor, value in zip(self.factors, instance):
            factor.demonstrate(value)

    def confirm(self, instance: Instance) -> None:
        """Record a confirmed attempt (a membership constraint, not a sample)."""
        for factor, value in zip(self.factors, instance):
            factor.confirm(value)

    def summary(self) -> PosteriorSummary:
        """Return the posterior summary; refuse (PosteriorUnavailable) as the general path."""
        if self._too_large:
            raise value_set_too_large(self.primitive.name)
        # Posterior.total multiplies the parameters in order and stops at the first empty one.
        log_total = mean_log = 0.0
        for factor in self.factors:
            part = factor.measure()
            if part.log_total == -math.inf:
                raise no_weight(self.primitive.name)
            log_total += part.log_total
            mean_log += part.mean_log
        bits = max(0.0, (log_total - mean_log) / _LN2)
        best = [factor.heaviest() for factor in self.factors]
        if any(b is None for b in best):
            return PosteriorSummary(log_total, bits, effective_hypotheses(bits), '', math.nan)
        score = sum(b[0] for b in best)
        members = tuple(b[1] for b in best)
        if self._phrase[0] != members:
            self._phrase = (members, cartesian_phrase(self.primitive, members, self.noun))
        return PosteriorSummary(log_total, bits, effective_hypotheses(bits), self._phrase[1],
                                math.exp(score - log_total))
