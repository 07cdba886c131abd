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
Preference bias of one primitive (the paper's future work): priors and demonstration noise.

Configured beside the value sets in the params YAML::

    grip:
      noise: 0.05              # eps: chance that a demonstrated value is recognition noise
      noun_parameter: type     # which parameter names the object, for explanations
      colour: {values: [...], prior_relevant: 0.5}   # prior belief that colour matters
"""

from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

from ..errors import ConfigError

DEFAULT_RELEVANT = 0.5


@dataclass(frozen=True)
class Preference:
    """Noise rate, per-parameter prior relevance and the noun used in explanations."""

    noise: float = 0.0
    relevant: Mapping[str, float] = field(default_factory=dict)
    noun_parameter: str = ''

    def relevance(self, parameter: str) -> float:
        """Prior probability that ``parameter`` matters (its member is not the wildcard)."""
        return self.relevant.get(parameter, DEFAULT_RELEVANT)


def _probability(value: Any, where: str, low_open: bool, high_open: bool) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f'{where} must be a number, got {value!r}', 'bad_type')
    value = float(value)
    low_ok = value > 0 if low_open else value >= 0
    high_ok = value < 1 if high_open else value <= 1
    if not (low_ok and high_ok):
        interval = f'{"(" if low_open else "["}0, 1{")" if high_open else "]"}'
        raise ConfigError(f'{where} must lie in {interval}, got {value}', 'out_of_range')
    return value


def preference_config(name: str, section: Mapping[str, Any],
                      parameters: Sequence[str]) -> Preference:
    """Read ``noise``, ``noun_parameter`` and each ``<parameter>.prior_relevant``."""
    noise = _probability(section.get('noise', 0.0), f'{name}.noise', False, True)
    relevant = {}
    for parameter in parameters:
        psection = section.get(parameter)
        if isinstance(psection, Mapping) and psection.get('prior_relevant') is not None:
            relevant[parameter] = _probability(
                psection['prior_relevant'], f'{name}.{parameter}.prior_relevant', True, True)
    noun = section.get('noun_parameter') or ''
    if not isinstance(noun, str) or (noun and noun not in parameters):
        raise ConfigError(f'{name}.noun_parameter: {noun!r} is not a parameter of {name} '
                          f'({", ".join(parameters)})', 'unknown_parameter')
    if not noun:
        noun = next((p for p in ('type', 'object') if p in parameters), '')
    return Preference(noise, relevant, noun)
