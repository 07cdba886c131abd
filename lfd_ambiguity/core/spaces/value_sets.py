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
Value sets, primitives and instances (paper, Definitions 1 and 2).

A value set may carry numeric bin ``edges``, one fewer than its values: a number given as text
(``'0.047'``) then names the value of the bin it falls in, before anything else sees it, so
learning, the journal and replay only ever hold value names.
"""

from bisect import bisect_right
from collections import abc
from dataclasses import dataclass, field
from math import isfinite, prod
import re
from typing import Iterable, Mapping, Optional, Sequence

from ..errors import ConfigError, DemonstrationError

#: An instance: one value per parameter, in the primitive's parameter order.
Instance = tuple[str, ...]
#: Most validated (named values, instance) pairs one primitive remembers.
VALIDATED_MEMO_SIZE = 4096
#: A number as text, decimal or scientific, with optional sign and surrounding whitespace; no
#: digit separators, no hexadecimal ("nan", "inf" are recognised separately, to refuse them).
_NUMBER = re.compile(r'\s*[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\s*')
_NOT_FINITE = re.compile(r'\s*[+-]?(?:nan|inf|infinity)\s*', re.IGNORECASE)


#: Most values a refusal lists: it is logged and answered once per refused input.
LISTED_VALUES = 12


def listed(values: Sequence[str], limit: int = LISTED_VALUES) -> str:
    """List values for a message, the first ``limit`` of a large value set and how many more."""
    if len(values) <= limit:
        return ', '.join(values)
    return f'{", ".join(values[:limit])}, ... ({len(values) - limit} more)'


@dataclass(frozen=True)
class ValueSet:
    """The finite set V_i of values one parameter can take, in a fixed order."""

    parameter: str
    values: tuple[str, ...]
    #: Numeric bin edges, strictly ascending, one fewer than ``values`` (empty: not binned).
    #: Value k names the numbers in [edges[k-1], edges[k]); below the first edge is the first
    #: value, at or above the last edge the last value.
    bins: tuple[float, ...] = ()
    _index: dict[str, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.parameter:
            raise ConfigError('a parameter name is empty', 'empty_name')
        if not self.values:
            raise ConfigError(f'value set of parameter {self.parameter!r} is empty',
                              'empty_value_set')
        index: dict[str, int] = {}
        for position, value in enumerate(self.values):
            if not isinstance(value, str) or not value:
                raise ConfigError(
                    f'value set of parameter {self.parameter!r} has an empty or non-string '
                    f'value at position {position}', 'bad_value')
            if value in index:
                raise ConfigError(
                    f'value set of parameter {self.parameter!r} lists {value!r} twice',
                    'duplicate_value')
            index[value] = position
        object.__setattr__(self, '_index', index)
        if self.bins:
            self._check_bins()

    def _check_bins(self) -> None:
        where = f'bins of parameter {self.parameter!r}'
        if len(self.bins) != len(self.values) - 1:
            edges = f'{len(self.bins)} edge' + ('' if len(self.bins) == 1 else 's')
            raise ConfigError(
                f'{where}: {edges} for {len(self.values)} values (need one fewer edge than '
                f'values: {len(self.values) - 1})', 'bad_bins')
        for position, edge in enumerate(self.bins):
            if isinstance(edge, bool) or not isinstance(edge, (int, float)) \
                    or not isfinite(edge):
                raise ConfigError(f'{where}: edge {position} ({edge!r}) is not a finite number',
                                  'bad_bins')
        for position, (low, high) in enumerate(zip(self.bins, self.bins[1:])):
            if not low < high:
                raise ConfigError(
                    f'{where}: edges must be strictly ascending, but edge {position + 1} '
                    f'({high!r}) is not above edge {position} ({low!r})', 'bad_bins')

    def __len__(self) -> int:
        return len(self.values)

    def __contains__(self, value: object) -> bool:
        return value in self._index

    def position(self, value: str) -> int:
        """Return the position of ``value`` in the value set (its order of declaration)."""
        return self._index[value]

    def ordered(self, values: Iterable[str]) -> tuple[str, ...]:
        """Return ``values`` (a subset) sorted in value-set order, for stable, readable output."""
        if isinstance(values, (set, frozenset)) and len(values) == len(self.values):
            return self.values      # all of V: already in order (a wildcard is never sorted)
        return tuple(sorted(values, key=self._index.__getitem__))

    def binned(self, text: str) -> str:
        """
        Return the value whose bin a number as text falls in (check it with ``refusal``).

        >>> size = ValueSet('size', ('s', 'm', 'l', 'xl'), (0.03, 0.06, 0.10))
        >>> [size.binned(t) for t in ('0.0299', '0.03', ' 4.7e-2 ', '0.1', '7')]
        ['s', 'm', 'm', 'xl', 'xl']
        """
        return self.values[bisect_right(self.bins, float(text))]

    def refusal(self, text: object) -> Optional[tuple[str, str]]:
        """
        Say why ``text`` names no value of this set, as (message, reason), or return None.

        A value name always wins; with bins, a finite number as text names its bin.
        """
        if isinstance(text, str) and text in self._index:
            return None
        if not self.bins:
            return (f'value {text!r} is not in the value set of {self.parameter!r} '
                    f'({listed(self.values)})', 'unknown_value')
        if isinstance(text, str) and _NUMBER.fullmatch(text):
            if isfinite(float(text)):
                return None
            return (f'value {text!r} of {self.parameter!r} is too large to be a finite '
                    f'number (bins {self.bins_text()})', 'not_a_finite_number')
        if isinstance(text, str) and _NOT_FINITE.fullmatch(text):
            return (f'value {text!r} of {self.parameter!r} is not a finite number; give a '
                    f'number or a bin name (bins {self.bins_text()})', 'not_a_finite_number')
        return (f'value {text!r} of {self.parameter!r} is neither a bin name nor a number '
                f'(bins {self.bins_text()})', 'not_in_bins')

    def bins_text(self) -> str:
        """Describe the bins, e.g. ``s < 0.03 <= m < 0.06 <= l < 0.1 <= xl``."""
        parts = [self.values[0]]
        for edge, value in zip(self.bins, self.values[1:]):
            parts.append(f'< {edge!r} <= {value}')
        return ' '.join(parts)

    def numeric_range(self, value: str) -> str:
        """
        Return the numbers a binned value stands for, e.g. ``'[0.03, 0.06)'``; '' unbinned.

        >>> size = ValueSet('size', ('s', 'm', 'l', 'xl'), (0.03, 0.06, 0.10))
        >>> [size.numeric_range(v) for v in ('s', 'm', 'xl')]
        ['(-inf, 0.03)', '[0.03, 0.06)', '[0.1, inf)']
        """
        if not self.bins:
            return ''
        position = self._index[value]
        low = f'[{self.bins[position - 1]!r}' if position else '(-inf'
        high = f'{self.bins[position]!r})' if position < len(self.bins) else 'inf)'
        return f'{low}, {high}'


@dataclass(frozen=True)
class Primitive:
    """A behaviour primitive with its ordered parameters, each with a value set."""

    name: str
    value_sets: tuple[ValueSet, ...]
    _by_name: dict[str, ValueSet] = field(init=False, repr=False, compare=False)
    #: Named values already validated, with their instance (bounded: see ``instance``).
    _valid: dict[tuple, Instance] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, '_by_name', {v.parameter: v for v in self.value_sets})
        object.__setattr__(self, '_valid', {})
        if not self.name:
            raise ConfigError('a primitive name is empty', 'empty_name')
        if not self.value_sets:
            raise ConfigError(f'primitive {self.name!r} has no parameters', 'no_parameters')
        names = [v.parameter for v in self.value_sets]
        for name in names:
            if names.count(name) > 1:
                raise ConfigError(f'primitive {self.name!r} lists parameter {name!r} twice',
                                  'duplicate_parameter')

    @property
    def parameters(self) -> tuple[str, ...]:
        """Parameter names in order."""
        return tuple(v.parameter for v in self.value_sets)

    @property
    def instance_space_size(self) -> int:
        """|I|, the product of the value-set sizes (Definition 2)."""
        return prod(len(v) for v in self.value_sets)

    def instance(self, pairs: Sequence[tuple[str, str]] | Mapping[str, str]) -> Instance:
        """
        Validate named parameter values and return the instance in parameter order.

        Refuses unknown, missing or duplicated parameters and values outside a value set,
        naming the offending parameter and value.
        """
        items = tuple(pairs.items()) if isinstance(pairs, abc.Mapping) else tuple(pairs)
        try:
            known_instance = self._valid.get(items)
        except TypeError:   # unhashable pieces: validate (and refuse) without the memo
            return self._validate(items)
        if known_instance is not None:   # teachers repeat themselves: validated before
            return known_instance
        instance = self._validate(items)
        if len(self._valid) >= VALIDATED_MEMO_SIZE:
            self._valid.clear()
        self._valid[items] = instance
        return instance

    def _validate(self, items: tuple) -> Instance:
        by_name: dict[str, str] = {}
        known = self._by_name
        for name, value in items:
            if not name:
                raise DemonstrationError(
                    f'{self.name}: a parameter has an empty name', 'empty_name')
            if name not in known:
                raise DemonstrationError(
                    f'{self.name}: unknown parameter {name!r} '
                    f'(expected {", ".join(self.parameters)})', 'unknown_parameter')
            if name in by_name:
                raise DemonstrationError(
                    f'{self.name}: parameter {name!r} is given twice', 'duplicate_parameter')
            value_set = known[name]
            if value not in value_set:   # a number of a binned parameter, or refused
                refusal = value_set.refusal(value)
                if refusal is not None:
                    raise DemonstrationError(f'{self.name}: {refusal[0]}', refusal[1])
                value = value_set.binned(value)
            by_name[name] = value
        missing = [p for p in self.parameters if p not in by_name]
        if missing:
            raise DemonstrationError(
                f'{self.name}: missing parameter(s) {", ".join(missing)}', 'missing_parameter')
        return tuple(by_name[p] for p in self.parameters)

    def order_key(self, instance: Instance) -> tuple[int, ...]:
        """
        Return the sort key of an instance in value-set order (parameter by parameter).

        >>> grip = Primitive('grip', (ValueSet('type', ('cube', 'ball')),
        ...                           ValueSet('colour', ('red', 'green'))))
        >>> sorted([('ball', 'red'), ('cube', 'green')], key=grip.order_key)
        [('cube', 'green'), ('ball', 'red')]
        """
        return tuple(v.position(a) for v, a in zip(self.value_sets, instance))

    def named(self, instance: Instance) -> dict[str, str]:
        """Return the instance as a parameter-name to value mapping."""
        return dict(zip(self.parameters, instance))
