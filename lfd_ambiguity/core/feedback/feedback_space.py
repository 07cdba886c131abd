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
The hypothesis space after teacher feedback: H_j minus every hypothesis containing a negative.

Positive feedback is a demonstration (Algorithm 1). Negative feedback keeps the base space and
a set N of instances the intention must not contain. For the unrestricted space the count stays
closed-form, |Ĥ| = 2^(|I| - |D| - |N|) (minus 1 while D is empty); for Cartesian spaces it is the
exact programme of :mod:`negatives`. Support, the most specific hypothesis and the best instance
account for the negatives exactly.
"""

from dataclasses import dataclass, field
from fractions import Fraction
from itertools import product
from math import log, prod
from threading import Lock
from typing import Iterable, Optional

from .hypothesis_search import best_by_bound, best_first
from .negatives import ComplexityError, constrained_total, normalise, ParameterTerms
from .semirings import CountSemiring
from ..limits import BEST_INSTANCE_BUDGET, EXACT_HALF_BEYOND
from ..spaces.ambiguity import Ambiguity
from ..spaces.cart_sets import Subset
from ..spaces.hypothesis_spaces import CartesianSpace, HypothesisSpace, UnrestrictedSpace
from ..spaces.value_sets import Instance, Primitive


#: Recent Cartesian spaces after negatives kept with their counts (a verdict's check counts,
#: the report after it asks again).
_RECENT_SPACES = 8
_recent: dict[tuple[int, frozenset], 'CartesianFeedbackSpace'] = {}
_recent_lock = Lock()


def with_negatives(space: HypothesisSpace, negatives: Iterable[Instance]) -> HypothesisSpace:
    """Return ``space`` without the hypotheses containing a negative (itself if there is none)."""
    negatives = frozenset(negatives)
    if not negatives:
        return space
    if isinstance(space, CartesianSpace):
        key = (id(space), negatives)
        with _recent_lock:
            found = _recent.get(key)
            if found is None or found.base is not space:
                found = _recent[key] = CartesianFeedbackSpace(space.primitive, space, negatives)
                while len(_recent) > _RECENT_SPACES:
                    del _recent[next(iter(_recent))]
        return found
    if isinstance(space, UnrestrictedSpace):
        return UnrestrictedFeedbackSpace(space.primitive, space, negatives)
    raise TypeError(f'no negative feedback for {type(space).__name__}')


@dataclass(frozen=True)
class UnrestrictedFeedbackSpace(HypothesisSpace):
    """Ĥ after demonstrations D and negatives N: subsets of I minus N that contain D."""

    primitive: Primitive
    base: UnrestrictedSpace
    negatives: frozenset[Instance]
    kind = 'unrestricted'

    @property
    def _free(self) -> int:
        return self.primitive.instance_space_size - len(self.base.demonstrated) - len(
            self.negatives)

    def successor(self, demonstration: Instance) -> 'UnrestrictedFeedbackSpace':
        return UnrestrictedFeedbackSpace(self.primitive, self.base.successor(demonstration),
                                         self.negatives)

    def ambiguity(self) -> Ambiguity:
        if self.base.demonstrated & self.negatives:
            return Ambiguity.of(0)    # a hypothesis cannot hold and avoid the same instance
        return Ambiguity.power_of_two(self._free, minus_one=not self.base.demonstrated)

    def support(self, instance: Instance) -> Fraction:
        if instance in self.negatives or self.ambiguity().collapsed:
            return Fraction(0)
        if instance in self.base.demonstrated:
            return Fraction(1)
        if self.base.demonstrated:
            return Fraction(1, 2)
        free = self._free
        if free > EXACT_HALF_BEYOND:    # as in UnrestrictedSpace
            return Fraction(1, 2)
        return Fraction(1 << (free - 1), (1 << free) - 1)

    def most_specific(self, instance: Instance) -> Optional[tuple[Subset, ...]]:
        if instance in self.negatives:
            return None
        return self.base.most_specific(instance)

    def best_instance(self) -> Instance:
        if self.base.demonstrated:
            return self.base.best_instance()
        for instance in product(*(v.values for v in self.primitive.value_sets)):
            if instance not in self.negatives:
                return instance
        return self.base.best_instance()    # collapsed: every instance is negative


@dataclass(frozen=True)
class CartesianFeedbackSpace(HypothesisSpace):
    """A Cartesian space minus the hypotheses that contain a negative; counted exactly."""

    primitive: Primitive
    base: CartesianSpace
    negatives: frozenset[Instance]
    _counts: dict = field(default_factory=dict, compare=False, hash=False, repr=False)
    kind = 'cartesian'

    def _terms(self, extra: Optional[Instance] = None) -> list[ParameterTerms[int]]:
        terms = []
        for k, cart_set in enumerate(self.base.cart_sets):
            hard = cart_set.demonstrated | ({extra[k]} if extra is not None else set())
            family = cart_set.family
            terms.append(ParameterTerms(frozenset(hard), family.count_members,
                                        family.count_members,
                                        frozenset() if family.symmetric else None))
        return terms

    def _count(self, extra: Optional[Instance] = None) -> int:
        if extra not in self._counts:
            self._counts[extra] = constrained_total(self._terms(extra), self.negatives,
                                                    CountSemiring())
        return self._counts[extra]

    def successor(self, demonstration: Instance) -> 'CartesianFeedbackSpace':
        return CartesianFeedbackSpace(self.primitive, self.base.successor(demonstration),
                                      self.negatives)

    def ambiguity(self) -> Ambiguity:
        return Ambiguity.of(self._count())

    def support(self, instance: Instance) -> Fraction:
        total = self._count()
        return Fraction(self._count(instance), total) if total else Fraction(0)

    def most_specific(self, instance: Instance) -> Optional[tuple[Subset, ...]]:
        if not self._count(instance):
            return None
        terms = self._terms(instance)
        norm = normalise(terms, self.negatives)
        # Smallest first: a hypothesis's score is -log of its size, summed over parameters.
        streams = [((-log(len(m)), m) for m in c.family.members_by_size(t.hard, f))
                   for c, t, f in zip(self.base.cart_sets, terms, norm.forbidden)]
        found = best_first(streams, norm.joint, 1)
        if not found.hypotheses:
            raise ComplexityError('the most specific remaining hypothesis is too deep to find')
        return found.hypotheses[0][1]

    def best_instance(self) -> Instance:
        choices = [self._representatives(k) for k in range(len(self.base.cart_sets))]
        if prod(len(c) for c in choices) > BEST_INSTANCE_BUDGET:
            raise ComplexityError('too many distinct values in the negatives to find the '
                                  'most supported instance; give candidates instead')
        terms = self._terms()
        norm = normalise(terms, self.negatives)
        total = self._count()
        if not total:
            return self.base.best_instance()

        def upper(x: Instance) -> Fraction:
            # Dropping the joint negatives can only add hypotheses: a bound on the support.
            return min(Fraction(1), Fraction(prod(c.family.count_members(
                t.hard | {v}, f) for c, t, v, f in zip(
                    self.base.cart_sets, terms, x, norm.forbidden)), total))
        return best_by_bound(list(product(*choices)), upper, self.support)[0]

    def _representatives(self, k: int) -> list[str]:
        """One value per class of equally supported values: demonstrated first, then in order."""
        cart_set = self.base.cart_sets[k]
        return cart_set.family.representative_values(cart_set.demonstrated,
                                                     {n[k] for n in self.negatives})
