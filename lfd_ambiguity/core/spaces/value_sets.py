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

"""Value sets, primitives and instances (paper, Definitions 1 and 2)."""

from collections import abc
from dataclasses import dataclass, field
from math import prod
from typing import Iterable, Mapping, Sequence

from ..errors import ConfigError, DemonstrationError

#: An instance: one value per parameter, in the primitive's parameter order.
Instance = tuple[str, ...]
#: Most validated (named values, instance) pairs one primitive remembers.
VALIDATED_MEMO_SIZE = 4096


@dataclass(frozen=True)
class ValueSet:
    """The finite set V_i of values one parameter can take, in a fixed order."""

    parameter: str
    values: tuple[str, ...]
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

    def __len__(self) -> int:
        return len(self.values)

    def __contains__(self, value: object) -> bool:
        return value in self._index

    def position(self, value: str) -> int:
        """Return the position of ``value`` in the value set (its order of declaration)."""
        return self._index[value]

    def ordered(self, values: Iterable[str]) -> tuple[str, ...]:
        """Return ``values`` sorted in value-set order, for stable, readable output."""
        return tuple(sorted(values, key=self._index.__getitem__))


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
            if value not in known[name]:
                raise DemonstrationError(
                    f'{self.name}: value {value!r} is not in the value set of {name!r} '
                    f'({", ".join(known[name].values)})', 'unknown_value')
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
