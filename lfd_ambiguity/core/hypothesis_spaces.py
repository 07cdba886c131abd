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
from .value_sets import Instance, Primitive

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


@dataclass(frozen=True)
class UnrestrictedSpace(HypothesisSpace):
    """
    Ĥ = 2^I minus the empty set; after demonstrations D, the supersets of D.

    |Ĥ_0| = 2^|I| - 1 and |Ĥ_j| = 2^(|I| - |D|) once D (the distinct demonstrated instances)
    is non-empty.
    """

    primitive: Primitive
    demonstrated: frozenset[Instance] = frozenset()
    kind = 'unrestricted'

    def successor(self, demonstration: Instance) -> 'UnrestrictedSpace':
        if demonstration in self.demonstrated:
            return self
        return UnrestrictedSpace(self.primitive, self.demonstrated | {demonstration})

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
        if free > 4096:
            # 2^(free-1) / (2^free - 1) exceeds 1/2 by less than 2^-4096: below what any
            # float confidence can show, so skip building two huge integers.
            return Fraction(1, 2)
        return Fraction(1 << (free - 1), (1 << free) - 1)

    def most_specific(self, instance: Instance) -> Optional[tuple[Subset, ...]]:
        members = self.demonstrated | {instance}
        return tuple(frozenset(i[k] for i in members) for k in range(len(instance)))

    def best_instance(self) -> Instance:
        value_sets = self.primitive.value_sets
        if self.demonstrated:
            # Demonstrated instances are in every remaining hypothesis (support 1).
            return min(self.demonstrated, key=lambda i: tuple(
                v.position(x) for v, x in zip(value_sets, i)))
        return tuple(v.values[0] for v in value_sets)


@dataclass(frozen=True)
class CartesianSpace(HypothesisSpace):
    """H = C_1 x ... x C_k (Definition 7), updated by Algorithm 1 (Theorem 1)."""

    primitive: Primitive
    cart_sets: tuple[CartSet, ...]
    kind = 'cartesian'
    #: Exact results already computed for this (immutable) space: it is reused for as long
    #: as demonstrations change nothing, and robots ask about the same instances again.
    _ambiguity: list = field(default_factory=list, init=False, repr=False, compare=False)
    _supports: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def successor(self, demonstration: Instance) -> 'CartesianSpace':
        cart_sets = tuple(c.successor(d) for c, d in zip(self.cart_sets, demonstration))
        if all(new is old for new, old in zip(cart_sets, self.cart_sets)):
            return self   # nothing new demonstrated: H_{j+1} = H_j, and the same object
        return CartesianSpace(self.primitive, cart_sets)

    def ambiguity(self) -> Ambiguity:
        if not self._ambiguity:
            self._ambiguity.append(
                Ambiguity.product(Ambiguity.of(c.size()) for c in self.cart_sets))
        return self._ambiguity[0]

    def support(self, instance: Instance) -> Fraction:
        share = self._supports.get(instance)
        if share is not None:
            return share
        share = Fraction(1)
        for cart_set, value in zip(self.cart_sets, instance):
            total = cart_set.size()
            if total == 0:
                share = Fraction(0)
                break
            share *= Fraction(cart_set.count_with(value), total)
        if len(self._supports) >= SUPPORT_MEMO_SIZE:
            self._supports.clear()
        self._supports[instance] = share
        return share

    def most_specific(self, instance: Instance) -> Optional[tuple[Subset, ...]]:
        chosen = []
        for cart_set, value in zip(self.cart_sets, instance):
            member = cart_set.family.smallest_containing(cart_set.demonstrated | {value})
            if member is None:
                return None
            chosen.append(member)
        return tuple(chosen)

    def best_instance(self) -> Instance:
        # Support factorises over parameters, so per-parameter maxima give the global one.
        return tuple(max(c.family.value_set.values, key=c.count_with) for c in self.cart_sets)
