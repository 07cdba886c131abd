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
Count the members of a cart set that contain some values and avoid others, in closed form.

Negative feedback forbids values, so counting needs "members containing R and avoiding X",
not only the ``count_containing(R)`` of Definition 6. The three named families have closed
forms; an explicit family is a short list and is scanned; any other family falls back to
inclusion-exclusion over ``count_containing``, exact but exponential in |X|.
"""

from itertools import combinations
from typing import Hashable, Iterable

from ..spaces.cart_sets import (CartSetFamily, ExplicitFamily, PowerSetFamily, SingletonFamily,
                                ValueOrWildcardFamily)

Values = frozenset[Hashable]


def power_set_count(universe: int, required: Values, forbidden: Values) -> int:
    """Count non-empty subsets of a ``universe``-sized set containing R and avoiding X."""
    if required & forbidden:
        return 0
    free = universe - len(required) - len(forbidden)
    return (1 << free) - (0 if required else 1)


def _single_count(universe: int, required: Values, forbidden: Values) -> int:
    """Count singletons {v} with R within {v} and v outside X."""
    if len(required) > 1 or required & forbidden:
        return 0
    return 1 if required else universe - len(forbidden)


def count_members(family: CartSetFamily, required: Iterable[Hashable],
                  forbidden: Iterable[Hashable] = ()) -> int:
    """Count the members e of ``family`` with R a subset of e and e disjoint from X."""
    required, forbidden = frozenset(required), frozenset(forbidden)
    size = len(family.value_set)
    if isinstance(family, PowerSetFamily):
        return power_set_count(size, required, forbidden)
    if isinstance(family, SingletonFamily):
        return _single_count(size, required, forbidden)
    if isinstance(family, ValueOrWildcardFamily):
        if size == 1:   # the only member is {v}, which is also V
            return _single_count(size, required, forbidden)
        wildcard = 0 if forbidden else 1
        return _single_count(size, required, forbidden) + wildcard
    if isinstance(family, ExplicitFamily):
        return sum(1 for m in family.members if required <= m and not m & forbidden)
    return _inclusion_exclusion(family, required, forbidden)


def _inclusion_exclusion(family: CartSetFamily, required: Values, forbidden: Values) -> int:
    """Sum (-1)^|U| count_containing(R + U) over U within X: any family, 2^|X| terms."""
    if required & forbidden:
        return 0
    total = 0
    values = sorted(forbidden, key=repr)
    for size in range(len(values) + 1):
        sign = -1 if size % 2 else 1
        for extra in combinations(values, size):
            total += sign * family.count_containing(required | frozenset(extra))
    return total


#: Families whose members treat values not yet told apart alike (so one stands for all).
SYMMETRIC_FAMILIES = (PowerSetFamily, ValueOrWildcardFamily, SingletonFamily)


def representative_values(family: CartSetFamily, values: Iterable[Hashable],
                          hard: Values, marked: Values) -> list[Hashable]:
    """
    Pick one value per class of values that count (or weigh) alike, certain ones first.

    In a symmetric family a value's share depends only on whether it is certain (``hard``:
    in every remaining member), marked (named by evidence or a negative), or neither: one
    certain value, every marked one and one unmarked one cover every class. Other families
    keep every value, certain ones first.
    """
    if not isinstance(family, SYMMETRIC_FAMILIES):
        return sorted(values, key=lambda v: v not in hard)
    hard_first, picked, hard_seen, anonymous_seen = [], [], False, False
    for v in values:
        if v in hard:
            if not hard_seen:
                hard_first.append(v)
            hard_seen = True
        elif v in marked:
            picked.append(v)
        elif not anonymous_seen:
            picked.append(v)
            anonymous_seen = True
    return hard_first + picked
