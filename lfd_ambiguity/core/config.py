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
Build primitives and their initial hypothesis spaces from a ROS-style parameter mapping.

The mapping is what a params YAML holds under ``<node>: ros__parameters:`` (see
config/grip.yaml)::

    primitives: [grip]
    grip:
      space: power_set          # unrestricted | power_set | value_or_wildcard | singletons
      parameters: [type, colour]
      type: {values: [cube, ball]}
      colour: {values: [red, green, blue], cart_set: value_or_wildcard}

Preference bias (optional, :mod:`preference`): ``noise``, ``noun_parameter`` and per
parameter ``prior_relevant``.

A parameter's ``cart_set`` overrides the primitive's ``space`` for that parameter (Cartesian
spaces only); ``cart_set: explicit`` takes ``members``, each a comma-separated value subset
(``members: ['red', 'red, green', 'red, green, blue']``): non-empty, inside the value set, no
value twice in a member and no member twice.

A parameter's ``bins`` (numeric edges, strictly ascending, one fewer than ``values``) lets a
demonstration, a verdict or a candidate give a number as text for it: ``size: {values: [s, m,
l, xl], bins: [0.03, 0.06, 0.10]}`` reads ``'0.047'`` as ``m`` (see config/sizes.yaml).
"""

from dataclasses import dataclass, field
import re
from typing import Any, Mapping

from .bayes.preference import Preference, preference_config
from .errors import ConfigError
from .learner import IntentionLearner
from .limits import MAX_TEXT
from .spaces.cart_sets import CartSet, CartSetFamily, ExplicitFamily, FAMILIES
from .spaces.hypothesis_spaces import CartesianSpace, HypothesisSpace, UnrestrictedSpace
from .spaces.value_sets import Primitive, ValueSet

SPACE_KINDS = ('unrestricted',) + tuple(FAMILIES)
_NAME = re.compile(r'^[A-Za-z][A-Za-z0-9_]*$')
WILDCARD_TOKEN = '?'


@dataclass(frozen=True)
class PrimitiveConfig:
    """A primitive with the initial hypothesis space it learns in."""

    primitive: Primitive
    initial_space: HypothesisSpace
    preference: Preference = field(default_factory=Preference)

    def learner(self) -> IntentionLearner:
        """Return a fresh learner for this primitive."""
        return IntentionLearner(self.primitive, self.initial_space, preference=self.preference)


def _name(text: Any, what: str) -> str:
    if not isinstance(text, str) or not _NAME.match(text):
        raise ConfigError(f'{what} {text!r} is not a valid name (letters, digits, underscores; '
                          'starting with a letter)', 'bad_name')
    return text


def _strings(value: Any, what: str, hint: str = '') -> list[str]:
    if value is None:
        raise ConfigError(f'{what} is not set{hint}', 'missing_setting')
    if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
        raise ConfigError(f'{what} must be a list of strings, got {value!r}', 'bad_type')
    return list(value)


def _section(mapping: Mapping[str, Any], key: str, what: str) -> Mapping[str, Any]:
    section = mapping.get(key)
    if not isinstance(section, Mapping):
        raise ConfigError(f'{what}: missing section {key!r}', 'missing_section')
    return section


def bin_edges(raw: Any, where: str) -> tuple[float, ...]:
    """Parse ``bins``: a list of numbers (integers allowed), or nothing for no bins."""
    if raw is None:
        return ()
    if not isinstance(raw, (list, tuple)) or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw):
        raise ConfigError(f'{where}.bins must be a list of numbers, got {raw!r}', 'bad_type')
    if not raw:
        raise ConfigError(f'{where}.bins is empty; leave it out for no bins', 'bad_bins')
    return tuple(float(v) for v in raw)


def unlisted_bins(name: str, key: str, parameters: list[str]) -> ConfigError:
    """Return the refusal of ``<name>.<key>.bins`` where ``key`` is not a listed parameter."""
    return ConfigError(f'{name}.{key}.bins: {key!r} is not in {name}.parameters '
                       f'({", ".join(parameters)}); add it there or drop its bins',
                       'unlisted_bins')


def _check_unlisted_bins(name: str, section: Mapping[str, Any], parameters: list[str]) -> None:
    for key, value in section.items():
        if isinstance(value, Mapping) and value.get('bins') is not None \
                and key not in parameters:
            raise unlisted_bins(name, key, parameters)


def explicit_members(value_set: ValueSet, raw: Any, where: str) -> ExplicitFamily:
    """Parse ``members`` (each a comma-separated value subset) into a validated family."""
    texts = _strings(raw, f'{where}.members')
    with_comma = [v for v in value_set.values if ',' in v]
    if with_comma:
        raise ConfigError(
            f'{where}.members: value {with_comma[0]!r} contains a comma, so no member can name '
            'it (members are comma-separated); rename the value', 'comma_in_value')
    members = []
    for position, text in enumerate(texts):
        tokens = [token.strip() for token in text.split(',')]
        if len(tokens) > 1 and '' in tokens:
            raise ConfigError(f'{where}.members[{position}] {text!r}: an empty value between '
                              'commas', 'empty_value_in_member')
        members.append([] if tokens == [''] else tokens)
    try:
        return ExplicitFamily(value_set, members)
    except ConfigError as error:
        raise ConfigError(f'{where}.members: {error}', error.reason) from None


def _family(value_set: ValueSet, kind: str, section: Mapping[str, Any],
            where: str) -> CartSetFamily:
    if kind == ExplicitFamily.name:
        return explicit_members(value_set, section.get('members'), where)
    if section.get('members') is not None:
        raise ConfigError(f'{where}.members is set but the cart set is {kind!r}; set '
                          f'{where}.cart_set: explicit to use it', 'members_without_explicit')
    if kind not in FAMILIES:
        raise ConfigError(
            f'{where}: unknown cart set {kind!r} (expected one of '
            f'{", ".join(list(FAMILIES) + [ExplicitFamily.name])})', 'unknown_cart_set')
    if kind == 'value_or_wildcard' and WILDCARD_TOKEN in value_set:
        raise ConfigError(f'{where}: value {WILDCARD_TOKEN!r} clashes with the wildcard token',
                          'wildcard_clash')
    return FAMILIES[kind](value_set)


def primitive_config(name: str, section: Mapping[str, Any]) -> PrimitiveConfig:
    """Build one primitive and its initial space from its parameter section."""
    space = section.get('space', 'power_set')
    if space not in SPACE_KINDS:
        raise ConfigError(f'{name}.space: unknown hypothesis space {space!r} '
                          f'(expected one of {", ".join(SPACE_KINDS)})', 'unknown_space')
    parameters = _strings(section.get('parameters'), f'{name}.parameters')
    value_sets, families = [], []
    for parameter in parameters:
        where = f'{name}.{_name(parameter, f"{name}: parameter")}'
        psection = _section(section, parameter, name)
        values = _strings(psection.get('values'), f'{where}.values',
                          ' (ROS drops an empty list [] from a params file; a value set needs '
                          'at least one value)')
        for value in values:
            if len(value) > MAX_TEXT:
                raise ConfigError(f'{where}.values: a value is {len(value)} characters long '
                                  f'(limit {MAX_TEXT}: it could never be demonstrated)',
                                  'oversized_string')
        edges = bin_edges(psection.get('bins'), where)
        try:
            value_set = ValueSet(parameter, tuple(values), edges)
        except ConfigError as error:   # name the setting: grip.size.bins
            if error.reason != 'bad_bins':
                raise
            detail = str(error).split(': ', 1)[1]
            raise ConfigError(f'{where}.bins: {detail}', 'bad_bins') from None
        value_sets.append(value_set)
        override = psection.get('cart_set') or ''
        if not isinstance(override, str):
            raise ConfigError(f'{where}.cart_set must be a string, got {override!r}', 'bad_type')
        if space == 'unrestricted':
            if override or psection.get('members') is not None:
                raise ConfigError(f'{where}.cart_set: the unrestricted space has no cart sets',
                                  'cart_set_in_unrestricted')
            continue
        families.append(_family(value_set, override or space, psection, where))
    _check_unlisted_bins(name, section, parameters)
    primitive = Primitive(name, tuple(value_sets))
    preference = preference_config(name, section, parameters)
    if space == 'unrestricted':
        return PrimitiveConfig(primitive, UnrestrictedSpace(primitive), preference)
    return PrimitiveConfig(primitive, CartesianSpace(
        primitive, tuple(CartSet(f) for f in families)), preference)


def primitives_config(mapping: Any) -> dict[str, PrimitiveConfig]:
    """Build every primitive listed under ``primitives``; raise ConfigError naming the fault."""
    if not isinstance(mapping, Mapping):
        raise ConfigError(f'configuration must be a mapping, got {type(mapping).__name__}',
                          'not_a_mapping')
    names = _strings(mapping.get('primitives'), 'primitives',
                     ' (a params file needs /**: ros__parameters: primitives: [...])')
    if not names:
        raise ConfigError('primitives: no primitive configured', 'no_primitives')
    configs: dict[str, PrimitiveConfig] = {}
    for name in names:
        _name(name, 'primitive')
        if name in configs:
            raise ConfigError(f'primitives: {name!r} is listed twice', 'duplicate_primitive')
        configs[name] = primitive_config(name, _section(mapping, name, 'configuration'))
    return configs


def load_params_file(path: str, node_name: str = 'ambiguity_node') -> dict[str, Any]:
    """Read the ``ros__parameters`` of ``node_name`` (or ``/**``) from a ROS params YAML."""
    import yaml  # local: the pure core needs PyYAML only for this helper
    try:
        with open(path, encoding='utf-8') as stream:
            document = yaml.safe_load(stream)
    except OSError as error:
        raise ConfigError(f'{path}: cannot read it: {error.strerror}', 'unreadable_file') \
            from None
    except (yaml.YAMLError, UnicodeDecodeError) as error:
        raise ConfigError(f'{path}: malformed YAML: {error}', 'malformed_yaml') from None
    except RecursionError:
        raise ConfigError(f'{path}: malformed YAML: nested too deeply', 'malformed_yaml') \
            from None
    if not isinstance(document, Mapping):
        raise ConfigError(f'{path}: not a ROS parameters file (top level is not a mapping)',
                          'not_a_mapping')
    for key in (node_name, '/' + node_name, '/**'):
        section = document.get(key)
        if isinstance(section, Mapping) and isinstance(section.get('ros__parameters'), Mapping):
            return dict(section['ros__parameters'])
    raise ConfigError(f'{path}: no ros__parameters for node {node_name!r} or /**',
                      'missing_section')
