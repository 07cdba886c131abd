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
a given set of values: a power set over 10^4 values is never enumerated.

The three named families count from |D| alone (O(1) per update). An explicit family keeps its
surviving members as a bitmask, narrowed by one AND per new demonstrated value.

Every question about a family is a method of its class: counts with required and forbidden
values (negative feedback), members smallest first, the most specific member, which values are
interchangeable, and what a journal fingerprint records. The base class answers by enumerating
``members_containing``, so a new family only has to list its members; the named families
override with closed forms. For example, the power set over three colours:

>>> colours = PowerSetFamily(ValueSet('colour', ('red', 'green', 'blue')))
>>> colours.count_containing({'red'}), colours.count_members({'red'}, {'blue'})
(4, 2)
>>> [sorted(m) for m in colours.members_by_size({'red'}, {'blue'})]
[['red'], ['green', 'red']]
"""

from abc import ABC, abstractmethod
from bisect import bisect_left
from collections.abc import Iterator, Set
from dataclasses import dataclass, field
from itertools import chain, combinations
from typing import Any, Iterable, Optional, Sequence

from .ambiguity import Ambiguity
from .persistent_sets import PersistentSet
from .value_sets import ValueSet
from ..errors import ConfigError

Subset = frozenset[str]
#: What a family is told about the demonstrated values: any set (len, in, iteration).
Values = Set


class CartSetFamily(ABC):
    """The initial cart set C_{i,0} of one parameter."""

    #: Name used in configuration and messages.
    name: str = ''
    #: Whether members treat values not yet told apart alike (so one stands for all of them).
    symmetric: bool = False
    #: Whether members are ranges of the listed order (explanations read them as ranges).
    ordered: bool = False

    def __init__(self, value_set: ValueSet) -> None:
        self.value_set = value_set

    @abstractmethod
    def count_containing(self, required: Values) -> int:
        """Count the members that contain every value in ``required``."""

    @abstractmethod
    def members_containing(self, required: Values) -> Iterator[Subset]:
        """Members containing ``required``; may be astronomically many, for small families."""

    @abstractmethod
    def smallest_containing(self, required: Values) -> Optional[Subset]:
        """Return the most specific member containing ``required`` (ties: value-set order)."""

    def count_members(self, required: Iterable[str], forbidden: Iterable[str] = ()) -> int:
        """Count the members e with ``required`` within e and e disjoint from ``forbidden``."""
        required, forbidden = frozenset(required), frozenset(forbidden)
        return sum(1 for m in self.members_containing(required) if not m & forbidden)

    def members_by_size(self, required: frozenset, forbidden: frozenset = frozenset()
                        ) -> Iterator[Subset]:
        """Members containing ``required`` and avoiding ``forbidden``, smallest first."""
        fitting = [m for m in self.members_containing(required) if not m & forbidden]
        return iter(sorted(fitting, key=len))   # ties: as listed

    def representative_values(self, hard: Values, marked: Values) -> list[str]:
        """
        Pick one value per class of values that count (or weigh) alike, certain ones first.

        In a symmetric family a value's share depends only on whether it is certain (``hard``:
        in every remaining member), marked (named by evidence or a negative), or neither: one
        certain value, every marked one and one unmarked one cover every class. Other families
        keep every value, certain ones first.
        """
        values = self.value_set.values
        if not self.symmetric:
            return sorted(values, key=lambda v: v not in hard)
        # In O(|hard| + |marked|), never a scan of V: the first unmarked value is among the
        # first |hard| + |marked| + 1 values.
        position, inside = self.value_set.position, self.value_set.__contains__
        known = [v for v in hard if inside(v)]
        picked = sorted((v for v in marked if v not in hard and inside(v)), key=position)
        anonymous = next((v for v in values if v not in hard and v not in marked), None)
        if anonymous is not None:
            picked.insert(bisect_left([position(v) for v in picked], position(anonymous)),
                          anonymous)
        return ([min(known, key=position)] if known else []) + picked

    def description(self) -> dict[str, Any]:
        """Return what a journal fingerprint records of this family (plain JSON)."""
        return {'cart_set': self.name}

    # Incremental counting. ``survivors`` summarises the members still in the cart set; the
    # defaults keep none and count from the demonstrated values, which the named families do
    # in O(1) because their counts depend on |D| only.
    def start(self) -> Any:
        """Return the survivors record of the whole family (None: count from the values)."""
        return None   # and keep_containing is then never needed

    def keep_containing(self, survivors: Any, value: str) -> Any:
        """Algorithm 1 on the survivors record: keep the members that contain ``value``."""
        return None

    def count(self, survivors: Any, demonstrated: Values) -> int:
        """Count the members left after ``demonstrated``, given its survivors record."""
        return self.count_containing(demonstrated)

    def size(self, survivors: Any, demonstrated: Values) -> Ambiguity:
        """Return the count as an Ambiguity (symbolic where a closed form allows)."""
        return Ambiguity.of(self.count(survivors, demonstrated))

    def best_value(self, survivors: Any, demonstrated: Values) -> str:
        """Return the value in most remaining members (ties: value-set order)."""
        def count_with(value: str) -> int:
            if value in demonstrated:
                return self.count(survivors, demonstrated)
            return self.count(self.keep_containing(survivors, value), _With(demonstrated, value))
        return max(self.value_set.values, key=count_with)

    def _first_demonstrated(self, demonstrated: Values) -> str:
        """Return the demonstrated value first in value-set order, else the first value."""
        if not demonstrated:
            return self.value_set.values[0]
        return min(demonstrated, key=self.value_set.position)

    def __repr__(self) -> str:
        return f'{type(self).__name__}({self.value_set.parameter!r}, n={len(self.value_set)})'


def power_set_count(universe: int, required: Values, forbidden: Values) -> int:
    """
    Count non-empty subsets of a ``universe``-sized set containing R and avoiding X.

    >>> power_set_count(3, frozenset(), frozenset()), power_set_count(3, {'a'}, {'b'})
    (7, 2)
    """
    if required & forbidden:
        return 0
    free = universe - len(required) - len(forbidden)
    return (1 << free) - (0 if required else 1)


def _single_count(universe: int, required: Values, forbidden: Values) -> int:
    """Count singletons {v} with R within {v} and v outside X."""
    if len(required) > 1 or required & forbidden:
        return 0
    return 1 if required else universe - len(forbidden)


def _singles_by_size(family: CartSetFamily, required: frozenset, forbidden: frozenset,
                     wildcard: bool) -> Iterator[Subset]:
    """Singletons {v} containing R and avoiding X in value-set order, then the wildcard V."""
    values = family.value_set.values
    if len(required) <= 1:
        for v in values:
            if v not in forbidden and required <= {v}:
                yield frozenset((v,))
    if wildcard and len(values) > 1 and not forbidden:
        yield frozenset(values)


class PowerSetFamily(CartSetFamily):
    """All non-empty subsets of V (the paper's H'): 2^|V| - 1 members."""

    name = 'power_set'
    symmetric = True

    def count_containing(self, required: Values) -> int:
        free = len(self.value_set) - len(required)
        return (1 << free) - (0 if required else 1)

    def size(self, survivors: Any, demonstrated: Values) -> Ambiguity:
        free = len(self.value_set.values) - len(demonstrated)
        size = self._sizes.get(free)
        if size is None:    # at most |V| + 1 sizes ever, each computed once
            size = Ambiguity.power_of_two(free, minus_one=free == len(self.value_set.values))
            self._sizes[free] = size
        return size

    def __init__(self, value_set: ValueSet) -> None:
        super().__init__(value_set)
        self._sizes: dict[int, Ambiguity] = {}

    def best_value(self, survivors: Any, demonstrated: Values) -> str:
        # A demonstrated value is in every member left, any other value in half of them.
        return self._first_demonstrated(demonstrated)

    def members_containing(self, required: Values) -> Iterator[Subset]:
        required = frozenset(required)
        rest = [v for v in self.value_set.values if v not in required]
        for size in range(len(rest) + 1):
            for extra in combinations(rest, size):
                member = required.union(extra)
                if member:
                    yield member

    def smallest_containing(self, required: Values) -> Optional[Subset]:
        return frozenset(required) if required else frozenset(self.value_set.values[:1])

    def count_members(self, required: Iterable[str], forbidden: Iterable[str] = ()) -> int:
        return power_set_count(len(self.value_set), frozenset(required), frozenset(forbidden))

    def members_by_size(self, required: frozenset, forbidden: frozenset = frozenset()
                        ) -> Iterator[Subset]:
        if required & forbidden:
            return
        free = [v for v in self.value_set.values if v not in required and v not in forbidden]
        for extra_size in range(len(free) + 1):
            if not required and extra_size == 0:
                continue
            for extra in combinations(free, extra_size):
                yield required | frozenset(extra)


class ValueOrWildcardFamily(CartSetFamily):
    """Each single value, or the wildcard '?' = V (the paper's H'', after Mitchell)."""

    name = 'value_or_wildcard'
    symmetric = True

    def _members(self) -> list[Subset]:
        everything = frozenset(self.value_set.values)
        singles = [frozenset((v,)) for v in self.value_set.values]
        return singles if len(everything) == 1 else singles + [everything]

    def count_containing(self, required: Values) -> int:
        n = len(self.value_set)
        wildcard = 1 if n > 1 else 0
        if not required:
            return n + wildcard
        if len(required) == 1:
            return 1 + wildcard
        return 1

    def best_value(self, survivors: Any, demonstrated: Values) -> str:
        # With one value demonstrated it is in both members left; otherwise all values tie.
        return self._first_demonstrated(demonstrated if len(demonstrated) == 1 else ())

    def members_containing(self, required: Values) -> Iterator[Subset]:
        if len(required) <= 1:
            return (m for m in self._members() if required <= m)
        return iter([frozenset(self.value_set.values)])

    def smallest_containing(self, required: Values) -> Optional[Subset]:
        if len(required) == 1:
            return frozenset(required)
        if not required:
            return frozenset(self.value_set.values[:1])
        return frozenset(self.value_set.values)

    def count_members(self, required: Iterable[str], forbidden: Iterable[str] = ()) -> int:
        required, forbidden = frozenset(required), frozenset(forbidden)
        size = len(self.value_set)
        if size == 1:   # the only member is {v}, which is also V
            return _single_count(size, required, forbidden)
        return _single_count(size, required, forbidden) + (0 if forbidden else 1)

    def members_by_size(self, required: frozenset, forbidden: frozenset = frozenset()
                        ) -> Iterator[Subset]:
        return _singles_by_size(self, required, forbidden, wildcard=True)


class SingletonFamily(CartSetFamily):
    """Only single values (the paper's H'''): one demonstration settles the parameter."""

    name = 'singletons'
    symmetric = True

    def count_containing(self, required: Values) -> int:
        if not required:
            return len(self.value_set)
        return 1 if len(required) == 1 else 0

    def best_value(self, survivors: Any, demonstrated: Values) -> str:
        # One value demonstrated: the only member left; none or several: all values tie.
        return self._first_demonstrated(demonstrated if len(demonstrated) == 1 else ())

    def members_containing(self, required: Values) -> Iterator[Subset]:
        if not required:
            return (frozenset((v,)) for v in self.value_set.values)
        return iter([frozenset(required)] if len(required) == 1 else [])

    def smallest_containing(self, required: Values) -> Optional[Subset]:
        if not required:
            return frozenset(self.value_set.values[:1])
        return frozenset(required) if len(required) == 1 else None

    def count_members(self, required: Iterable[str], forbidden: Iterable[str] = ()) -> int:
        return _single_count(len(self.value_set), frozenset(required), frozenset(forbidden))

    def members_by_size(self, required: frozenset, forbidden: frozenset = frozenset()
                        ) -> Iterator[Subset]:
        return _singles_by_size(self, required, forbidden, wildcard=False)


class ExplicitFamily(CartSetFamily):
    """A hand-written list of value subsets (any cart set allowed by Definition 6)."""

    name = 'explicit'

    def __init__(self, value_set: ValueSet, members: Sequence[Sequence[str]]) -> None:
        super().__init__(value_set)
        parameter = value_set.parameter
        if not members:
            raise ConfigError(f'explicit cart set of {parameter!r} has no members',
                              'empty_cart_set')
        seen: dict[Subset, int] = {}
        for position, member in enumerate(members):
            where = f'explicit cart set of {parameter!r}, member {position} {list(member)}'
            if isinstance(member, str):
                raise ConfigError(f'{where}: a member must be a list of values, not a string',
                                  'bad_type')
            subset = frozenset(member)
            if not subset:
                raise ConfigError(f'{where}: a member is empty (Definition 6 allows only '
                                  'non-empty subsets)', 'empty_member')
            if len(subset) != len(member):
                raise ConfigError(f'{where}: repeats a value', 'duplicate_value')
            outside = [v for v in member if v not in value_set]
            if outside:
                raise ConfigError(
                    f'{where}: {", ".join(map(repr, outside))} not in the value set of '
                    f'{parameter!r} ({", ".join(value_set.values)})', 'member_outside_value_set')
            if subset in seen:
                raise ConfigError(f'{where}: the same subset as member {seen[subset]}',
                                  'duplicate_member')
            seen[subset] = position
        self.members = tuple(seen)
        #: For each value, a bitmask of the members (by position) that contain it.
        self._with: dict[str, int] = {}
        for position, member in enumerate(self.members):
            for value in member:
                self._with[value] = self._with.get(value, 0) | (1 << position)
        self._all = (1 << len(self.members)) - 1

    def _mask(self, required: Values) -> int:
        mask = self._all
        for value in required:
            mask &= self._with.get(value, 0)
            if not mask:
                break
        return mask

    def _listed(self, mask: int) -> Iterator[Subset]:
        return (m for k, m in enumerate(self.members) if mask >> k & 1)

    def count_containing(self, required: Values) -> int:
        return self._mask(required).bit_count()

    def members_containing(self, required: Values) -> Iterator[Subset]:
        return self._listed(self._mask(required))

    def smallest_containing(self, required: Values) -> Optional[Subset]:
        return min(self._listed(self._mask(required)), key=len, default=None)

    def start(self) -> int:
        return self._all

    def keep_containing(self, survivors: int, value: str) -> int:
        return survivors & self._with.get(value, 0)

    def count(self, survivors: int, demonstrated: Values) -> int:
        return survivors.bit_count()

    def description(self) -> dict[str, Any]:
        """Return the family's name and its members, each in value-set order."""
        return {'cart_set': self.name,
                'members': [list(self.value_set.ordered(m)) for m in self.members]}


def _gaps(forbidden: Iterable[int], universe: int) -> Iterator[tuple[int, int]]:
    """Yield the maximal runs (first, last) of positions 0..universe-1 outside ``forbidden``."""
    start = 0
    for position in sorted(set(forbidden)) + [universe]:
        if position > start:
            yield start, position - 1
        start = position + 1


class IntervalFamily(CartSetFamily):
    """
    The non-empty contiguous ranges of an ordered value set: n(n + 1)/2 members.

    The values are listed in their order (sizes s, m, l, xl). A teacher who shows m and l means
    "m to l", never "s or l": after demonstrations spanning positions lo..hi the members left
    are the ranges containing lo..hi, (lo + 1)(n - hi) of them, counted in O(1). A negative
    value bounds the ranges on its side of the span: everything is closed form, never listed.

    >>> sizes = IntervalFamily(ValueSet('size', ('s', 'm', 'l', 'xl')))
    >>> sizes.count_containing(set()), sizes.count_containing({'m'}), sizes.count_members(
    ...     {'m'}, {'xl'})
    (10, 6, 4)
    """

    name = 'interval'
    #: Members read as ranges of the listed order ("of size m to l").
    ordered = True

    def _span(self, required: Values) -> Optional[tuple[int, int]]:
        """Return the first and last position of ``required`` (None when it is empty)."""
        if not required:
            return None
        positions = [self.value_set.position(v) for v in required]
        return min(positions), max(positions)

    def _window(self, span: tuple[int, int], forbidden: Iterable[str]
                ) -> Optional[tuple[int, int]]:
        """Positions a range holding ``span`` may cover: up to the nearest forbidden ones."""
        lo, hi = span
        first, last = 0, len(self.value_set) - 1
        for value in forbidden:
            position = self.value_set.position(value)
            if lo <= position <= hi:
                return None
            if position < lo:
                first = max(first, position + 1)
            else:
                last = min(last, position - 1)
        return first, last

    def windows(self, required: Values, forbidden: Values = frozenset()
                ) -> list[tuple[int, int, Optional[tuple[int, int]]]]:
        """Return (first, last, span) of each run of positions the members may cover."""
        span = self._span(required)
        if span is None:
            positions = [self.value_set.position(v) for v in forbidden]
            return [(a, b, None) for a, b in _gaps(positions, len(self.value_set))]
        window = self._window(span, forbidden)
        return [] if window is None else [(window[0], window[1], span)]

    @staticmethod
    def starts(first: int, last: int, span: Optional[tuple[int, int]], size: int
               ) -> tuple[int, int]:
        """First and last start of a range of ``size`` within first..last holding ``span``."""
        if span is None:
            return first, last - size + 1
        return max(first, span[1] - size + 1), min(span[0], last - size + 1)

    def member(self, start: int, size: int) -> Subset:
        """Return the range of ``size`` values from position ``start``."""
        return frozenset(self.value_set.values[start:start + size])

    def count_members(self, required: Iterable[str], forbidden: Iterable[str] = ()) -> int:
        required = frozenset(required)
        total = 0
        for first, last, span in self.windows(required, frozenset(forbidden)):
            if span is None:
                width = last - first + 1
                total += width * (width + 1) // 2
            else:
                total += (span[0] - first + 1) * (last - span[1] + 1)
        return total

    def count_containing(self, required: Values) -> int:
        return self.count_members(required)

    def members_by_size(self, required: frozenset, forbidden: frozenset = frozenset()
                        ) -> Iterator[Subset]:
        windows = self.windows(required, forbidden)
        if not windows:
            return
        smallest = 1 if windows[0][2] is None else windows[0][2][1] - windows[0][2][0] + 1
        for size in range(smallest, max(b - a + 1 for a, b, _ in windows) + 1):
            for first, last, span in windows:
                low, high = self.starts(first, last, span, size)
                for start in range(low, high + 1):
                    yield self.member(start, size)

    def members_containing(self, required: Values) -> Iterator[Subset]:
        """List the ranges holding ``required``, smallest first (ties: by start)."""
        return self.members_by_size(frozenset(required))

    def smallest_containing(self, required: Values) -> Optional[Subset]:
        span = self._span(required)
        if span is None:
            return frozenset(self.value_set.values[:1])
        return self.member(span[0], span[1] - span[0] + 1)

    def representative_values(self, hard: Values, marked: Values) -> list[str]:
        """
        Pick one certain value, then every value outside the certain span, in order.

        In an order no two values outside the span of ``hard`` count alike in general (how
        many ranges hold a value depends on its distance to the span and to every marked
        value); inside the span every value is in every member, so one stands for them all.
        """
        values = self.value_set.values
        span = self._span(hard)
        if span is None:
            return list(values)
        lo, hi = span
        return [values[lo]] + list(values[:lo]) + list(values[hi + 1:])

    # Survivors: () before any demonstration, else the demonstrated span (lo, hi).
    def start(self) -> tuple:
        return ()

    def keep_containing(self, survivors: tuple, value: str) -> tuple:
        position = self.value_set.position(value)
        if not survivors:
            return position, position
        return min(survivors[0], position), max(survivors[1], position)

    def count(self, survivors: tuple, demonstrated: Values) -> int:
        n = len(self.value_set)
        if not survivors:
            return n * (n + 1) // 2
        return (survivors[0] + 1) * (n - survivors[1])

    def best_value(self, survivors: tuple, demonstrated: Values) -> str:
        # A value of the span is in every range left; before that, (p + 1)(n - p) peaks mid-way.
        values = self.value_set.values
        return values[survivors[0] if survivors else (len(values) - 1) // 2]


#: Families selectable by name in configuration.
FAMILIES: dict[str, type[CartSetFamily]] = {
    f.name: f for f in (PowerSetFamily, ValueOrWildcardFamily, SingletonFamily,
                        IntervalFamily)
}


class _With(Set):
    """``values`` plus one more value, as a set view (no copy)."""

    __slots__ = ('_values', '_extra')

    def __init__(self, values: Values, extra: str) -> None:
        self._values, self._extra = values, extra

    def __contains__(self, item: object) -> bool:
        return item == self._extra or item in self._values

    def __len__(self) -> int:
        return len(self._values) + (0 if self._extra in self._values else 1)

    def __iter__(self) -> Iterator[str]:
        if self._extra in self._values:
            return iter(self._values)
        return chain(self._values, (self._extra,))


#: Marks a CartSet whose survivors record is still to be computed from ``demonstrated``.
_UNSET: Any = object()
_new, _set = object.__new__, object.__setattr__


@dataclass(frozen=True)
class CartSet:
    """
    The cart set C_{i,j}: the family's members containing every demonstrated value.

    >>> colours = CartSet(PowerSetFamily(ValueSet('colour', ('red', 'green', 'blue'))))
    >>> colours.size(), colours.successor('green').size()
    (7, 4)

    ``demonstrated`` is a persistent set, so ``successor`` costs O(1) whatever the size of
    the value set or of what was demonstrated before.
    """

    family: CartSetFamily
    demonstrated: PersistentSet[str] = field(default_factory=PersistentSet)
    survivors: Any = field(default=_UNSET, compare=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.demonstrated, PersistentSet):
            object.__setattr__(self, 'demonstrated', PersistentSet(self.demonstrated))
        if self.survivors is _UNSET:
            survivors = self.family.start()
            for value in self.demonstrated:
                survivors = self.family.keep_containing(survivors, value)
            object.__setattr__(self, 'survivors', survivors)

    def successor(self, value: str) -> 'CartSet':
        """Algorithm 1 for one parameter: C_{i,j+1} = {e in C_{i,j} | d_i in e}."""
        demonstrated = self.demonstrated.add(value)
        if demonstrated is self.demonstrated:
            return self
        # Built directly (no __post_init__): every field is already in its final form.
        following = _new(type(self))
        _set(following, 'family', self.family)
        _set(following, 'demonstrated', demonstrated)
        _set(following, 'survivors', None if self.survivors is None
             else self.family.keep_containing(self.survivors, value))
        return following

    def size(self) -> int:
        """|C_{i,j}|, exact."""
        return self.family.count(self.survivors, self.demonstrated)

    def size_ambiguity(self) -> Ambiguity:
        """|C_{i,j}| as an Ambiguity: symbolic for power sets (2^(|V|-|D|) is never built)."""
        cached = self.__dict__.get('_size')
        if cached is None:
            cached = self.family.size(self.survivors, self.demonstrated)
            object.__setattr__(self, '_size', cached)   # immutable state: computed once
        return cached

    def count_with(self, value: str) -> int:
        """How many members of C_{i,j} also contain ``value``."""
        if value in self.demonstrated:
            return self.size()
        return self.family.count(self.family.keep_containing(self.survivors, value),
                                 _With(self.demonstrated, value))

    def best_value(self) -> str:
        """Return the value in most members of C_{i,j} (ties: value-set order)."""
        return self.family.best_value(self.survivors, self.demonstrated)

    def members(self) -> Iterator[Subset]:
        """Enumerate C_{i,j}; only for small families (tests, explanations)."""
        return self.family.members_containing(self.demonstrated)

    def demonstrated_values(self) -> tuple[str, ...]:
        """Return the demonstrated values in value-set order (O(|D| log |D|), for reports)."""
        return self.family.value_set.ordered(self.demonstrated)

    @property
    def parameter(self) -> str:
        """Name of the parameter this cart set belongs to."""
        return self.family.value_set.parameter
