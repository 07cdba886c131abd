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

from contextlib import contextmanager
from dataclasses import dataclass, field
import re
from typing import Any, Iterator, Mapping, Optional
import unicodedata

from .bayes.preference import Preference, preference_config
from .errors import ConfigError
from .learner import IntentionLearner
from .limits import MAX_PAIRS, MAX_TEXT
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


def is_name(text: Any) -> bool:
    """Say whether ``text`` is a valid primitive or parameter name."""
    return isinstance(text, str) and len(text) <= MAX_TEXT and bool(_NAME.match(text))


def _name(text: Any, what: str) -> str:
    if isinstance(text, str) and len(text) > MAX_TEXT:
        raise ConfigError(f'{what} {text[:20]!r}... is {len(text)} characters long (limit '
                          f'{MAX_TEXT}: no message could name it); shorten it',
                          'oversized_string')
    if not isinstance(text, str) or not _NAME.match(text):
        raise ConfigError(f'{what} {text!r} is not a valid name (letters, digits, underscores; '
                          'starting with a letter)', 'bad_name')
    return text


def _checked_values(values: list[str], where: str) -> None:
    """Refuse a value no demonstration could give: oversized, not text, or untrimmed."""
    for position, value in enumerate(values):
        if len(value) > MAX_TEXT:
            raise ConfigError(f'{where}.values: a value is {len(value)} characters long '
                              f'(limit {MAX_TEXT}: it could never be demonstrated)',
                              'oversized_string')
        if value != value.strip():
            raise ConfigError(f'{where}.values[{position}] {value!r} has leading or trailing '
                              f'whitespace; write {value.strip()!r}', 'untrimmed_value')
        if not value.isprintable():
            raise ConfigError(f'{where}.values[{position}] {value!r} is not printable text '
                              '(a control or invisible character, or a lone surrogate); write '
                              'the value as plain text', 'bad_text')


def _normalised_twice(values: tuple[str, ...], where: str) -> None:
    """Refuse two values that differ only in case or Unicode form: a teacher means one."""
    seen: dict[str, int] = {}
    for position, value in enumerate(values):
        key = unicodedata.normalize('NFC', value).casefold()
        if key in seen:
            first = seen[key]
            raise ConfigError(
                f'{where}.values: {values[first]!r} (position {first}) and {value!r} '
                f'(position {position}) differ only in case or Unicode form; keep one',
                'duplicate_value')
        seen[key] = position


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


def unlisted_setting(name: str, key: str, setting: str, parameters: list[str]) -> ConfigError:
    """Return the refusal of ``<name>.<key>.<setting>`` where ``key`` is not a listed parameter."""
    return ConfigError(f'{name}.{key}.{setting}: {key!r} is not in {name}.parameters '
                       f'({", ".join(parameters)}); add it there or drop its {setting}',
                       'unlisted_bins' if setting == 'bins' else 'unlisted_parameter')


def _check_unlisted(name: str, section: Mapping[str, Any], parameters: list[str]) -> None:
    """Refuse a section of settings for a parameter that ``parameters`` does not list."""
    for key, value in section.items():
        if isinstance(value, Mapping) and value and key not in parameters:
            setting = 'bins' if value.get('bins') is not None else str(next(iter(value)))
            raise unlisted_setting(name, str(key), setting, parameters)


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
    if len(parameters) > MAX_PAIRS:
        raise ConfigError(
            f'{name}.parameters lists {len(parameters)} parameters (limit {MAX_PAIRS} per '
            f'demonstration: every demonstration of {name} would be refused); split {name} '
            f'into primitives of at most {MAX_PAIRS} parameters', 'too_many_parameters')
    value_sets, families = [], []
    for parameter in parameters:
        where = f'{name}.{_name(parameter, f"{name}: parameter")}'
        psection = _section(section, parameter, name)
        values = _strings(psection.get('values'), f'{where}.values',
                          ' (ROS drops an empty list [] from a params file; a value set needs '
                          'at least one value)')
        _checked_values(values, where)
        edges = bin_edges(psection.get('bins'), where)
        try:
            value_set = ValueSet(parameter, tuple(values), edges)
        except ConfigError as error:   # name the setting: grip.size.bins
            if error.reason != 'bad_bins':
                raise
            detail = str(error).split(': ', 1)[1]
            raise ConfigError(f'{where}.bins: {detail}', 'bad_bins') from None
        _normalised_twice(value_set.values, where)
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
    primitive = Primitive(name, tuple(value_sets))
    _check_unlisted(name, section, parameters)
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


#: Where a params file holds a node's parameters, below the node's key.
PARAMETERS_KEY = 'ros__parameters'
_YAML_TAGS = 'tag:yaml.org,2002:'


def _read_params_file(path: str) -> str:
    """Return the text of a params file, or refuse one that cannot be read as UTF-8."""
    try:
        with open(path, 'rb') as stream:
            data = stream.read()
    except OSError as error:
        raise ConfigError(f'{path}: cannot read it: {error.strerror}', 'unreadable_file') \
            from None
    try:
        return data.decode('utf-8')
    except UnicodeDecodeError as error:
        line = data[:error.start].count(b'\n') + 1
        raise ConfigError(f'{path}: malformed YAML: not valid UTF-8 (line {line}, byte '
                          f'{error.start}); save the file as UTF-8', 'malformed_yaml') from None


@contextmanager
def _refusing_malformed_yaml(path: str) -> Iterator[None]:
    """Refuse what PyYAML cannot parse (or what nests too deeply) as malformed YAML."""
    import yaml  # local: the pure core needs PyYAML only for params files
    try:
        yield
    except yaml.YAMLError as error:
        raise ConfigError(f'{path}: malformed YAML: {error}', 'malformed_yaml') from None
    except RecursionError:
        raise ConfigError(f'{path}: malformed YAML: nested too deeply', 'malformed_yaml') \
            from None


def _compose(text: str, path: str) -> tuple[Any, dict[int, str]]:
    """Compose YAML ``text`` into nodes; return the root and the explicit tag of each node."""
    import yaml  # local: the pure core needs PyYAML only for params files

    class Composer(yaml.SafeLoader):
        """A loader that only composes, noting every tag written in the file."""

        def __init__(self, stream: str) -> None:
            super().__init__(stream)
            self.tags: dict[int, str] = {}

        def compose_node(self, parent: Any, index: Any) -> Any:
            event = self.peek_event()
            if isinstance(event, yaml.AliasEvent):
                raise ConfigError(f'a YAML alias (*{event.anchor}): rcl does not read aliases; '
                                  f'write the value out (in {path} line '
                                  f'{event.start_mark.line + 1})', 'yaml_alias')
            node = super().compose_node(parent, index)
            if getattr(event, 'tag', None) is not None:
                self.tags[id(node)] = event.tag
            return node

    with _refusing_malformed_yaml(path):
        loader = Composer(text)
        try:
            return loader.get_single_node(), loader.tags
        finally:
            loader.dispose()


class _Scan:
    """One walk over a composed params file: each parameter's line, or the first defect."""

    def __init__(self, path: str, tags: dict[int, str]) -> None:
        self.path, self.tags = path, tags
        self.lines: dict[str, int] = {}

    def refuse(self, where: str, node: Any, problem: str, reason: str) -> ConfigError:
        """Return the refusal of ``node`` at ``where``, naming the file and the line."""
        return ConfigError(f'{where or "the file"}: {problem} (in {self.path} line '
                           f'{node.start_mark.line + 1})', reason)

    def walk(self, node: Any, where: str, section: Optional[dict[str, int]]) -> None:
        """Check ``node``; ``section`` holds the lines of the parameters of its node key."""
        self.check_tag(where, node)
        if node.id == 'mapping':
            self.walk_mapping(node, where, section)
            return
        if node.id == 'sequence':
            for index, item in enumerate(node.value):
                self.check_tag(f'{where}[{index}]', item)
                if item.id != 'scalar' and section is not None:
                    raise self.refuse(f'{where}[{index}]', item, 'a list or mapping inside a '
                                      'list: a ROS parameter is a flat list of one type and '
                                      'rcl would read only part of it; flatten the list',
                                      'nested_list')
                self.walk(item, f'{where}[{index}]', None)
        else:
            self.check_scalar(where, node)
        if section is not None:
            if where in section:
                raise self.refuse(where, node, f'set twice (first on line {section[where]}); '
                                  'rcl keeps only the last one: keep one', 'duplicate_key')
            section[where] = self.lines[where] = node.start_mark.line + 1

    def check_tag(self, where: str, node: Any) -> None:
        """Refuse a node written with a YAML tag: rcl reads what is beneath, ignoring it."""
        tag = self.tags.get(id(node))
        if tag is not None:
            shown = '!!' + tag[len(_YAML_TAGS):] if tag.startswith(_YAML_TAGS) else tag
            raise self.refuse(where, node, f'YAML tag {shown}: rcl ignores tags and reads what '
                              'is beneath as plain values; remove the tag', 'yaml_tag')

    def walk_mapping(self, node: Any, where: str, section: Optional[dict[str, int]]) -> None:
        seen: dict[str, int] = {}
        for key, value in node.value:
            if key.id != 'scalar':
                raise self.refuse(where, key, 'a key that is a list or mapping; a key is a '
                                  'name', 'bad_key')
            name = key.value
            inner = f'{where}.{name}' if where else name
            if name in seen:
                raise self.refuse(inner, key, f'set twice (first on line {seen[name]}); rcl '
                                  'keeps only the last one: merge them', 'duplicate_key')
            seen[name] = key.start_mark.line + 1
            self.walk(key, inner, None)
            if section is None and name == PARAMETERS_KEY and value.id == 'mapping':
                self.walk(value, '', {})          # a node key's parameters, named by rcl
            else:
                self.walk(value, inner, section)

    def check_scalar(self, where: str, node: Any) -> None:
        """Refuse a YAML null (rcl reads the text) and a NUL character (rcl cuts there)."""
        if node.tag == _YAML_TAGS + 'null' and node.style is None and node.value:
            raise self.refuse(where, node, f'no value (YAML null {node.value!r}): rcl reads it '
                              f'as the text {node.value!r}; give a value, or remove the key for '
                              'its default', 'null_value')
        if '\x00' in node.value:
            raise self.refuse(where, node, 'a NUL character: rcl cuts the text there; remove '
                              'it', 'bad_text')


def scan_params_file(path: str) -> dict[str, int]:
    """
    Refuse what rcl would read differently than written; return each parameter's line.

    Parameters are named as rcl names them (``grip.colour.values``), across every node key of
    the file; the file is refused, naming the key and the line, for a YAML tag, a key set
    twice, a list inside a list, a YAML null or a NUL character.
    """
    return _scan(_read_params_file(path), path)


def _scan(text: str, path: str) -> dict[str, int]:
    root, tags = _compose(text, path)
    scan = _Scan(path, tags)
    try:
        if root is not None:
            scan.walk(root, '', None)
    except RecursionError:
        raise ConfigError(f'{path}: malformed YAML: nested too deeply', 'malformed_yaml') \
            from None
    return scan.lines


def load_params_file(path: str, node_name: str = 'ambiguity_node') -> dict[str, Any]:
    """Read the ``ros__parameters`` of ``node_name`` (or ``/**``) from a ROS params YAML."""
    import yaml  # local: the pure core needs PyYAML only for params files
    text = _read_params_file(path)
    with _refusing_malformed_yaml(path):
        document = yaml.safe_load(text)
    if not isinstance(document, Mapping):
        raise ConfigError(f'{path}: not a ROS parameters file (top level is not a mapping)',
                          'not_a_mapping')
    _scan(text, path)
    for key in (node_name, '/' + node_name, '/**'):
        section = document.get(key)
        if isinstance(section, Mapping) and isinstance(section.get('ros__parameters'), Mapping):
            return dict(section['ros__parameters'])
    raise ConfigError(f'{path}: no ros__parameters for node {node_name!r} or /**',
                      'missing_section')
