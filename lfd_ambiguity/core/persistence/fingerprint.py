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
What a journal's events mean depends on the configuration: describe it, to detect a change.

A primitive's description lists its space, its parameters in order, each value set in order
and each cart-set family (explicit members included): everything replay depends on.
"""

import hashlib
from typing import Any, Mapping, Protocol

from .events import canonical_json
from ..spaces.hypothesis_spaces import CartesianSpace, HypothesisSpace
from ..spaces.value_sets import Primitive


class Configured(Protocol):
    """What a description needs of a primitive's configuration (a PrimitiveConfig has it)."""

    primitive: Primitive
    initial_space: HypothesisSpace


def describe(config: Configured) -> dict[str, Any]:
    """Return the plain-JSON description of one primitive's configuration."""
    families = {}
    if isinstance(config.initial_space, CartesianSpace):
        families = {c.parameter: c.family for c in config.initial_space.cart_sets}
    parameters = []
    for value_set in config.primitive.value_sets:
        entry: dict[str, Any] = {'name': value_set.parameter, 'values': list(value_set.values)}
        family = families.get(value_set.parameter)
        if family is not None:
            entry.update(family.description())
        parameters.append(entry)
    return {'space': config.initial_space.kind, 'parameters': parameters}


def fingerprint(description: Any) -> str:
    """Return the SHA-256 of a description's canonical JSON, as hex."""
    return hashlib.sha256(canonical_json(description).encode('utf-8')).hexdigest()


def _flat(description: Mapping[str, Any]) -> dict[str, str]:
    flat = {'space': str(description.get('space')),
            'parameters': ', '.join(p.get('name', '?') for p in description.get('parameters', []))}
    for entry in description.get('parameters', []):
        for key, value in entry.items():
            if key != 'name':
                flat[f'{entry.get("name")}.{key}'] = canonical_json(value)
    return flat


def differences(primitive: str, journaled: Mapping[str, Any],
                configured: Mapping[str, Any]) -> list[str]:
    """Name every setting of ``primitive`` that differs, e.g. ``grip.colour.values: ...``."""
    old, new = _flat(journaled), _flat(configured)
    return [f'{primitive}.{key}: journal has {old.get(key, "(nothing)")}, '
            f'configuration has {new.get(key, "(nothing)")}'
            for key in sorted(set(old) | set(new), key=list({**old, **new}).index)
            if old.get(key) != new.get(key)]
