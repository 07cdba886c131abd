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
Scripted demonstrations: the file format the simulated teacher and replays read.

A script is YAML with a list ``demonstrations`` (each a ``primitive`` and a ``parameters``
mapping of name to value) and, optionally, ``candidates``: per primitive, a list of such
mappings saying what the robot perceives when it is asked to act (config/ has an example).
"""

from dataclasses import dataclass, field
from typing import Any, Mapping

from ..errors import ConfigError


@dataclass(frozen=True)
class ScriptedDemonstration:
    """One demonstration of a script, as named values (validated later, by the learner)."""

    primitive: str
    parameters: tuple[tuple[str, str], ...]


@dataclass(frozen=True)
class DemonstrationScript:
    """A teacher's scripted session."""

    demonstrations: tuple[ScriptedDemonstration, ...]
    candidates: Mapping[str, tuple[tuple[tuple[str, str], ...], ...]] = field(
        default_factory=dict)


def _named_values(raw: Any, where: str) -> tuple[tuple[str, str], ...]:
    if not isinstance(raw, Mapping):
        raise ConfigError(f'{where}: parameters must be a mapping of name to value', 'bad_type')
    return tuple((str(k), str(v)) for k, v in raw.items())


def parse_script(document: Any) -> DemonstrationScript:
    """Check the shape of a script document (values are checked by the learner)."""
    if not isinstance(document, Mapping) or not isinstance(
            document.get('demonstrations'), list):
        raise ConfigError('script: expected a mapping with a list "demonstrations"', 'bad_type')
    demonstrations = []
    for index, item in enumerate(document['demonstrations']):
        where = f'script: demonstration {index}'
        if not isinstance(item, Mapping) or not isinstance(item.get('primitive'), str):
            raise ConfigError(f'{where}: needs a "primitive" name', 'bad_type')
        demonstrations.append(ScriptedDemonstration(
            item['primitive'], _named_values(item.get('parameters'), where)))
    candidates = {}
    raw_candidates = document.get('candidates') or {}
    if not isinstance(raw_candidates, Mapping):
        raise ConfigError('script: "candidates" must map primitive names to lists', 'bad_type')
    for primitive, items in raw_candidates.items():
        if not isinstance(items, list):
            raise ConfigError(f'script: candidates of {primitive!r} must be a list', 'bad_type')
        candidates[str(primitive)] = tuple(
            _named_values(c, f'script: candidate {k} of {primitive!r}')
            for k, c in enumerate(items))
    return DemonstrationScript(tuple(demonstrations), candidates)


def load_script(path: str) -> DemonstrationScript:
    """Read a script YAML with a safe loader."""
    import yaml
    with open(path, encoding='utf-8') as stream:
        return parse_script(yaml.safe_load(stream))
