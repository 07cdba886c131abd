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
The posterior of a Cartesian space, kept parameter by parameter: the one representation.

Without negatives the prior and the likelihood factorise over the parameters, so the evidence
Z is the product of per-parameter sums, the entropy the sum of per-parameter entropies, and the
most probable hypothesis takes the heaviest member of every cart set. Each parameter keeps its
value counts up to date (O(1) per demonstration) and what only depends on the configuration
(the prior tables, for the power set the closed forms of :mod:`power_set_sums`), so the report
published after each demonstration costs a few short sums. :class:`~posterior.Posterior` asks
the same factors for its per-parameter weights, and runs the exact programme of
:mod:`~lfd_ambiguity.core.feedback.negatives` over them only when negatives need it.
"""

from dataclasses import dataclass
from functools import lru_cache, singledispatch
from itertools import islice
import math
from typing import Hashable, Iterable, Mapping, Optional, Sequence

from .family_weights import family_weights
from .member_weights import (every_value, Evidence, Member, MemberWeights, no_weight,
                             POSTERIOR_MAX_UNIVERSE, Scored, shallow_copy, value_set_too_large)
from .noisy_sums import most_shown_first, noisy_by_size
from .power_set_sums import noise_free_power_set, noisy_power_set
from .preference import Preference
from ..feedback.semirings import WeightSum
from ..spaces.cart_sets import CartSetFamily, PowerSetFamily
from ..spaces.hypothesis_spaces import CartesianSpace
from ..spaces.value_sets import Instance, Primitive

_EMPTY: frozenset = frozenset()
_LN2 = math.log(2)


def effective_hypotheses(bits: float) -> float:
    """
    Return 2^bits, the number of equally likely hypotheses as uncertain (inf past 2^1023).

    >>> effective_hypotheses(3.0), effective_hypotheses(2000.0)
    (8.0, inf)
    """
    return 2.0 ** bits if bits < 1024 else math.inf


@dataclass(frozen=True)
class PosteriorSummary:
    """Entropy, effective hypotheses and the most probable hypothesis (None and nan if none)."""

    #: log Z, the posterior's normaliser (Posterior.normaliser.log_total).
    log_evidence: float
    entropy_bits: float
    effective_hypotheses: float
    #: The most probable hypothesis: one member per parameter (Cartesian), or the set of
    #: instances (unrestricted space); None when no hypothesis has weight.
    most_probable: Optional[tuple[Member, ...]]
    most_probable_probability: float


#: How many (family, prior, noise) weights without evidence are kept (families by identity).
PRIORS_KEPT = 256


@lru_cache(maxsize=PRIORS_KEPT)
def prior_weights(family: CartSetFamily, relevant: float, noise: float) -> MemberWeights:
    """
    Return the family's weights without evidence, built once per (family, prior, noise).

    The prior tables are shared by every factor of that family (each weighs them by its own
    counts via with_evidence).
    """
    return family_weights(family, relevant, Evidence(len(family.value_set.values), {}, noise))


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
        # The prior tables (built once, on first use) and the weights of the current counts.
        self._template: Optional[MemberWeights] = None
        self._weights: Optional[MemberWeights] = None

    def demonstrate(self, value: Hashable, times: int = 1) -> None:
        """Count ``times`` more demonstrations of ``value``."""
        seen = self.counts.get(value, 0)
        self.counts[value] = seen + times
        self.n += times
        self._weights = None
        if not seen and self.noise == 0 and value not in self.hard:
            self.hard = self.hard | {value}

    def confirm(self, value: Hashable) -> None:
        """Require ``value`` in every member (a confirmed attempt held it)."""
        if value not in self.hard:
            self.hard = self.hard | {value}

    def snapshot(self) -> 'ParameterFactor':
        """Return a copy that later counts leave as it is (the tables and weights shared)."""
        copied = shallow_copy(self)
        copied.counts = dict(self.counts)
        return copied

    def weights(self) -> MemberWeights:
        """Return the members weighed by the current counts (the prior tables are shared)."""
        if self._weights is None:
            if self._template is None:
                self._template = prior_weights(self.family, self.relevant, self.noise)
            self._weights = self._template.with_evidence(
                Evidence(self.universe, self.counts, self.noise))
        return self._weights

    def measure(self) -> WeightSum:
        """Return the weight of the members holding the hard values, as Posterior.total's."""
        return self.weights().measure(self.hard, _EMPTY)

    def heaviest(self) -> Optional[Scored]:
        """Return the first member of Posterior.top's stream (after ``measure``), or None."""
        return next(self.weights().stream(self.hard, _EMPTY), None)

    def most_shown(self) -> Hashable:
        """
        Return the value of a symmetric family most probably in the cart set, none certain.

        Swapping two values maps the members holding one but not the other onto each other
        with the same prior, and with noise (prior relevance and noise below 1) every such
        member has weight, so the more often shown value is strictly more probable and equally
        shown ones tie exactly: the first of the most shown, in value-set order (without
        demonstrations, the first value). O(|demonstrated values|), never a sum or a scan of V.
        """
        shown = {v: c for v, c in self.counts.items() if c > 0}
        if not shown:
            return self.values[0]
        most = max(shown.values())
        return min((v for v, c in shown.items() if c == most),
                   key=self.family.value_set.position)


class PowerSetFactor(ParameterFactor):
    """A power-set parameter: its total and heaviest member in closed form, without a grid."""

    def __init__(self, family: CartSetFamily, relevant: float, noise: float) -> None:
        super().__init__(family, relevant, noise)
        #: How the last ``measure`` summed: 'noise_free', 'noisy' or 'weights' (the grid).
        self._summed = ''
        self._size = 0
        self._best: Optional[Scored] = None
        self._anonymous: tuple = (None, 0, [])
        self._member: tuple = (None, 0, _EMPTY)
        #: V as one member (every_value's), once the wildcard is the heaviest.
        self._wildcard: Optional[Member] = None

    def measure(self) -> WeightSum:
        if self.noise == 0:
            total, self._size, log_w = noise_free_power_set(
                self.universe, self.relevant, len(self.hard), self.n)
            self._best = (log_w, _EMPTY) if total.log_total > -math.inf else None
            self._summed = 'noise_free'
            return total
        free = self.family.value_set.ordered(v for v in self.counts if v not in self.hard)
        found = noisy_power_set(self.universe, self.relevant, self.noise, self.counts,
                                self.hard, free, self._anonymous_values)
        if found is None:
            found = self._noisy_by_size(free)
        if found is not None:
            total, self._best = found
            self._summed = 'noisy'
            return total
        self._summed = 'weights'
        return super().measure()

    def _noisy_by_size(self, free: Sequence[Hashable]) -> Optional[tuple[WeightSum, Scored]]:
        """Sum the noisy members by size (:mod:`noisy_sums`), or None: then the grid."""
        found = noisy_by_size(self.universe, self.relevant, self.noise, self.counts, self.hard,
                              heaviest=True)
        if found is None:
            return None
        total, heaviest = found
        if heaviest is None:
            return total, None
        log_w, size, held = heaviest
        if size == self.universe:
            return total, (log_w, every_value(self.values))
        picked = most_shown_first(free, self.counts, held)
        extra = size - len(self.hard) - held
        return total, (log_w, self.hard | frozenset(picked) | frozenset(
            self._anonymous_values(extra)))

    def heaviest(self) -> Optional[Scored]:
        if self._summed == 'weights':
            return super().heaviest()
        if self._best is None or self._summed == 'noisy':
            return self._best
        return self._best[0], self._power_member(self._size - len(self.hard))

    def _anonymous_values(self, extra: int) -> Sequence[Hashable]:
        """Return the first ``extra`` values neither hard nor demonstrated, in value-set order."""
        if not extra:
            return ()
        hard, seen, listed = self._anonymous
        if hard is not self.hard or seen != len(self.counts) or len(listed) < extra:
            # Scan only as far as needed: a short prefix costs its length plus the skips.
            listed = list(islice((v for v in self.values if v not in self.hard
                                  and v not in self.counts), extra))
            self._anonymous = (self.hard, len(self.counts), listed)
        return listed[:extra]

    def _power_member(self, extra: int) -> Member:
        """Return the hard values and the first ``extra`` others in value-set order (cached)."""
        if extra and len(self.hard) + extra == self.universe:    # every value: the wildcard V
            if self._wildcard is None:
                self._wildcard = every_value(self.values)
            return self._wildcard
        hard, cached_extra, member = self._member
        if hard is not self.hard or cached_extra != extra:
            if not extra:
                member = self.hard
            else:
                member = self.hard | frozenset(self._anonymous_values(extra))
            self._member = (self.hard, extra, member)
        return member


@singledispatch
def parameter_factor(family: CartSetFamily, relevant: float, noise: float) -> ParameterFactor:
    """Return the factor of one parameter: weighed through :func:`family_weights` by default."""
    return ParameterFactor(family, relevant, noise)


@parameter_factor.register
def _(family: PowerSetFamily, relevant: float, noise: float) -> ParameterFactor:
    return PowerSetFactor(family, relevant, noise)


class PosteriorFactors:
    """The per-parameter factors of one primitive's posterior, updated per demonstration."""

    def __init__(self, primitive: Primitive, space: CartesianSpace,
                 preference: Preference) -> None:
        self.primitive = primitive
        self.factors = [parameter_factor(c.family, preference.relevance(c.parameter),
                                         preference.noise) for c in space.cart_sets]
        self.too_large = any(f.universe > POSTERIOR_MAX_UNIVERSE for f in self.factors)

    @classmethod
    def observed(cls, primitive: Primitive, space: CartesianSpace, preference: Preference,
                 demonstrated: Mapping[Instance, int], confirmed: Iterable[Instance]
                 ) -> 'PosteriorFactors':
        """Return the factors after these demonstrations (with repeats) and confirmations."""
        factors = cls(primitive, space, preference)
        for instance, times in demonstrated.items():
            factors.demonstrate(instance, times)
        for instance in confirmed:
            factors.confirm(instance)
        return factors

    def snapshot(self) -> 'PosteriorFactors':
        """Return a copy of the factors as they are: O(parameters + distinct values)."""
        copied = shallow_copy(self)
        copied.factors = [f.snapshot() for f in self.factors]
        return copied

    def demonstrate(self, instance: Instance, times: int = 1) -> None:
        """Count a demonstration (a strong sample) on every parameter."""
        for factor, value in zip(self.factors, instance):
            factor.demonstrate(value, times)

    def confirm(self, instance: Instance) -> None:
        """Record a confirmed attempt (a membership constraint, not a sample)."""
        for factor, value in zip(self.factors, instance):
            factor.confirm(value)

    def summary(self) -> PosteriorSummary:
        """Return the posterior summary without negatives; refuse (PosteriorUnavailable)."""
        if self.too_large:
            raise value_set_too_large(self.primitive.name)
        # Multiply the parameters in order and stop at the first without weight.
        log_total = mean_log = 0.0
        for factor in self.factors:
            part = factor.measure()
            if part.log_total == -math.inf:
                raise no_weight(self.primitive.name)
            log_total += part.log_total
            mean_log += part.mean_log
        bits = max(0.0, (log_total - mean_log) / _LN2)
        score = 0.0     # the heaviest members' log weights, summed in order
        members = []
        for factor in self.factors:
            best = factor.heaviest()
            if best is None:
                return PosteriorSummary(log_total, bits, effective_hypotheses(bits), None,
                                        math.nan)
            score += best[0]
            members.append(best[1])
        return PosteriorSummary(log_total, bits, effective_hypotheses(bits), tuple(members),
                                math.exp(score - log_total))
