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
Hypothesis spaces: the unrestricted space (Definition 4) and Cartesian spaces (Definition 7).

Both are immutable; ``successor`` applies one demonstration (Definition 8 for the unrestricted
space, Algorithm 1 for Cartesian spaces) and returns H_{j+1}, so a learner can keep history.
"""

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Optional

from .ambiguity import Ambiguity
from .cart_sets import CartSet, Subset
from .persistent_sets import PersistentSet
from .value_sets import Instance, Primitive
from ..limits import EXACT_HALF_BEYOND

#: Most instances whose support one space remembers (bounded: instance spaces can be huge).
SUPPORT_MEMO_SIZE = 4096


class HypothesisSpace(ABC):
    """The current hypothesis space H_j of one primitive."""

    kind: str = ''
    primitive: Primitive

    @abstractmethod
    def successor(self, demonstration: Instance) -> 'HypothesisSpace':
        """Return H_{j+1}: the hypotheses of H_j that contain the demonstration."""

    @abstractmethod
    def ambiguity(self) -> Ambiguity:
        """|H_j| (Definition 5), exact."""

    @abstractmethod
    def support(self, instance: Instance) -> Fraction:
        """Share of the remaining hypotheses that contain ``instance`` (0 when collapsed)."""

    @abstractmethod
    def most_specific(self, instance: Instance) -> Optional[tuple[Subset, ...]]:
        """Smallest remaining hypothesis containing ``instance``, per parameter; None if none."""

    @abstractmethod
    def best_instance(self) -> Instance:
        """Return an instance with the highest support (ties broken by value-set order)."""

    def memo(self, name: str) -> dict:
        """
        Return this space's memo ``name`` (empty at first): what is worked out for one state.

        A space never changes (a new state is a new space), so nothing kept outlives its state.
        """
        kept = self.__dict__.get(name)
        if kept is None:
            kept = {}
            object.__setattr__(self, name, kept)   # the spaces are frozen dataclasses
        return kept


@dataclass(frozen=True)
class UnrestrictedSpace(HypothesisSpace):
    """
    Ĥ = 2^I minus the empty set; after demonstrations D, the supersets of D.

    |Ĥ_0| = 2^|I| - 1 and |Ĥ_j| = 2^(|I| - |D|) once D (the distinct demonstrated instances)
    is non-empty.
    """

    primitive: Primitive
    demonstrated: PersistentSet[Instance] = field(default_factory=PersistentSet)
    kind = 'unrestricted'

    def __post_init__(self) -> None:
        if not isinstance(self.demonstrated, PersistentSet):
            object.__setattr__(self, 'demonstrated', PersistentSet(self.demonstrated))

    def successor(self, demonstration: Instance) -> 'UnrestrictedSpace':
        if demonstration in self.demonstrated:
            return self
        return UnrestrictedSpace(self.primitive, self.demonstrated.add(demonstration))

    def ambiguity(self) -> Ambiguity:
        free = self.primitive.instance_space_size - len(self.demonstrated)
        return Ambiguity.power_of_two(free, minus_one=not self.demonstrated)

    def support(self, instance: Instance) -> Fraction:
        if instance in self.demonstrated:
            return Fraction(1)
        free = self.primitive.instance_space_size - len(self.demonstrated)
        # Half of the 2^free supersets of D contain a further instance; with D empty the
        # empty set is excluded from the total but never contains the instance.
        if self.demonstrated:
            return Fraction(1, 2)
        if free > EXACT_HALF_BEYOND:    # skip building two huge integers
            return Fraction(1, 2)
        return Fraction(1 << (free - 1), (1 << free) - 1)

    def most_specific(self, instance: Instance) -> Optional[tuple[Subset, ...]]:
        members = self.demonstrated.frozen() | {instance}
        return tuple(frozenset(i[k] for i in members) for k in range(len(instance)))

    def best_instance(self) -> Instance:
        if self.demonstrated:
            # Demonstrated instances are in every remaining hypothesis (support 1).
            return min(self.demonstrated, key=self.primitive.order_key)
        return tuple(v.values[0] for v in self.primitive.value_sets)


@dataclass(frozen=True)
class CartesianSpace(HypothesisSpace):
    """H = C_1 x ... x C_k (Definition 7), updated by Algorithm 1 (Theorem 1)."""

    primitive: Primitive
    cart_sets: tuple[CartSet, ...]
    kind = 'cartesian'

    def successor(self, demonstration: Instance) -> 'CartesianSpace':
        cart_sets = tuple([c.successor(d) for c, d in zip(self.cart_sets, demonstration)])
        if all(new is old for new, old in zip(cart_sets, self.cart_sets)):
            return self   # nothing new demonstrated: H_{j+1} = H_j, and the same object
        following = object.__new__(type(self))    # the fields need no checking
        object.__setattr__(following, 'primitive', self.primitive)
        object.__setattr__(following, 'cart_sets', cart_sets)
        return following

    def ambiguity(self) -> Ambiguity:
        cached = self.__dict__.get('_ambiguity')
        if cached is None:
            cached = Ambiguity.product([c.size_ambiguity() for c in self.cart_sets])
            object.__setattr__(self, '_ambiguity', cached)   # immutable space: computed once
        return cached

    def support(self, instance: Instance) -> Fraction:
        # Exact shares already computed for this (immutable) space, which is reused for as
        # long as demonstrations change nothing: robots ask about the same instances again.
        supports = self.memo('_supports')
        share = supports.get(instance)
        if share is not None:
            return share
        share = Fraction(1)
        for cart_set, value in zip(self.cart_sets, instance):
            total = cart_set.size()
            if total == 0:
                share = Fraction(0)
                break
            share *= Fraction(cart_set.count_with(value), total)
        if len(supports) >= SUPPORT_MEMO_SIZE:
            supports.clear()
        supports[instance] = share
        return share

    def most_specific(self, instance: Instance) -> Optional[tuple[Subset, ...]]:
        chosen = []
        for cart_set, value in zip(self.cart_sets, instance):
            member = cart_set.family.smallest_containing(cart_set.demonstrated.frozen() | {value})
            if member is None:
                return None
            chosen.append(member)
        return tuple(chosen)

    def best_instance(self) -> Instance:
        # Support factorises over parameters, so per-parameter maxima give the global one.
        return tuple(c.best_value() for c in self.cart_sets)
