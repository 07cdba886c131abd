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
Cart-set families (paper, Definition 6), counted symbolically.

A cart set C_i is a family of non-empty subsets of the value set V_i. Algorithm 1 keeps, after
each demonstration, only the members that contain the demonstrated value, so after any sequence
the cart set is exactly "the members of the initial family that contain every value demonstrated
so far". A family therefore only needs to count (and, when small, list) its members containing
a given set of values: a power set over 100 values is never enumerated.
"""

from abc import ABC, abstractmethod
from dataclasses import dataclass
from itertools import combinations
from typing import Iterator, Optional, Sequence

from .errors import ConfigError
from .value_sets import ValueSet

Subset = frozenset[str]


class CartSetFamily(ABC):
    """The initial cart set C_{i,0} of one parameter."""

    #: Name used in configuration and messages.
    name: str = ''

    def __init__(self, value_set: ValueSet) -> None:
        self.value_set = value_set

    @abstractmethod
    def count_containing(self, required: Subset) -> int:
        """Count the members that contain every value in ``required``."""

    @abstractmethod
    def members_containing(self, required: Subset) -> Iterator[Subset]:
        """Members containing ``required``; may be astronomically many, for small families."""

    @abstractmethod
    def smallest_containing(self, required: Subset) -> Optional[Subset]:
        """Return the most specific member containing ``required`` (ties: value-set order)."""

    def __repr__(self) -> str:
        return f'{type(self).__name__}({self.value_set.parameter!r}, n={len(self.value_set)})'


class PowerSetFamily(CartSetFamily):
    """All non-empty subsets of V (the paper's H'): 2^|V| - 1 members."""

    name = 'power_set'

    def count_containing(self, required: Subset) -> int:
        free = len(self.value_set) - len(required)
        return (1 << free) - (0 if required else 1)

    def members_containing(self, required: Subset) -> Iterator[Subset]:
        rest = [v for v in self.value_set.values if v not in required]
        for size in range(len(rest) + 1):
            for extra in combinations(rest, size):
                member = required.union(extra)
                if member:
                    yield member

    def smallest_containing(self, required: Subset) -> Optional[Subset]:
        return required if required else frozenset(self.value_set.values[:1])


class ValueOrWildcardFamily(CartSetFamily):
    """Each single value, or the wildcard '?' = V (the paper's H'', after Mitchell)."""

    name = 'value_or_wildcard'

    def _members(self) -> list[Subset]:
        everything = frozenset(self.value_set.values)
        singles = [frozenset((v,)) for v in self.value_set.values]
        return singles if len(everything) == 1 else singles + [everything]

    def count_containing(self, required: Subset) -> int:
        n = len(self.value_set)
        wildcard = 1 if n > 1 else 0
        if not required:
            return n + wildcard
        if len(required) == 1:
            return 1 + wildcard
        return 1

    def members_containing(self, required: Subset) -> Iterator[Subset]:
        if len(required) <= 1:
            return (m for m in self._members() if required <= m)
        return iter([frozenset(self.value_set.values)])

    def smallest_containing(self, required: Subset) -> Optional[Subset]:
        if len(required) == 1:
            return required
        if not required:
            return frozenset(self.value_set.values[:1])
        return frozenset(self.value_set.values)


class SingletonFamily(CartSetFamily):
    """Only single values (the paper's H'''): one demonstration settles the parameter."""

    name = 'singletons'

    def count_containing(self, required: Subset) -> int:
        if not required:
            return len(self.value_set)
        return 1 if len(required) == 1 else 0

    def members_containing(self, required: Subset) -> Iterator[Subset]:
        if not required:
            return (frozenset((v,)) for v in self.value_set.values)
        return iter([required] if len(required) == 1 else [])

    def smallest_containing(self, required: Subset) -> Optional[Subset]:
        if not required:
            return frozenset(self.value_set.values[:1])
        return required if len(required) == 1 else None


class ExplicitFamily(CartSetFamily):
    """A hand-written list of value subsets (any cart set allowed by Definition 6)."""

    name = 'explicit'

    def __init__(self, value_set: ValueSet, members: Sequence[Sequence[str]]) -> None:
        super().__init__(value_set)
        parameter = value_set.parameter
        if not members:
            raise ConfigError(f'explicit cart set of {parameter!r} has no members',
                              'empty_cart_set')
        seen: list[Subset] = []
        for member in members:
            subset = frozenset(member)
            if not subset:
                raise ConfigError(f'explicit cart set of {parameter!r} has an empty member',
                                  'empty_member')
            if len(subset) != len(member):
                raise ConfigError(
                    f'explicit cart set of {parameter!r}: member {list(member)} repeats a value',
                    'duplicate_value')
            outside = [v for v in member if v not in value_set]
            if outside:
                raise ConfigError(
                    f'explicit cart set of {parameter!r}: {", ".join(map(repr, outside))} '
                    f'not in its value set', 'member_outside_value_set')
            if subset in seen:
                raise ConfigError(
                    f'explicit cart set of {parameter!r} lists {sorted(subset)} twice',
                    'duplicate_member')
            seen.append(subset)
        self.members = tuple(seen)

    def count_containing(self, required: Subset) -> int:
        return sum(1 for m in self.members if required <= m)

    def members_containing(self, required: Subset) -> Iterator[Subset]:
        return (m for m in self.members if required <= m)

    def smallest_containing(self, required: Subset) -> Optional[Subset]:
        best: Optional[Subset] = None
        for m in self.members:
            if required <= m and (best is None or len(m) < len(best)):
                best = m
        return best


#: Families selectable by name in configuration.
FAMILIES: dict[str, type[CartSetFamily]] = {
    f.name: f for f in (PowerSetFamily, ValueOrWildcardFamily, SingletonFamily)
}


@dataclass(frozen=True)
class CartSet:
    """The cart set C_{i,j}: the family's members containing every demonstrated value."""

    family: CartSetFamily
    demonstrated: Subset = frozenset()

    def successor(self, value: str) -> 'CartSet':
        """Algorithm 1 for one parameter: C_{i,j+1} = {e in C_{i,j} | d_i in e}."""
        if value in self.demonstrated:
            return self
        return CartSet(self.family, self.demonstrated | {value})

    def size(self) -> int:
        """|C_{i,j}|, exact."""
        return self.family.count_containing(self.demonstrated)

    def count_with(self, value: str) -> int:
        """How many members of C_{i,j} also contain ``value``."""
        return self.family.count_containing(self.demonstrated | {value})

    def members(self) -> Iterator[Subset]:
        """Enumerate C_{i,j}; only for small families (tests, explanations)."""
        return self.family.members_containing(self.demonstrated)

    @property
    def parameter(self) -> str:
        """Name of the parameter this cart set belongs to."""
        return self.family.value_set.parameter
