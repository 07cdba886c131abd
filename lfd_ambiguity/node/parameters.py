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
Declare the node's ROS parameters with descriptors and guard every later change in one place.

Each parameter is a :class:`ParameterSpec` (type, description, default, read-only, choices,
numeric range). :class:`ParameterGuard` declares specs on a node and installs one
on-set-parameters callback that refuses, with a reason naming the parameter, any change a spec
forbids; rclpy itself refuses read-only, wrong-type and out-of-range changes from the
descriptor. To add a parameter, append a spec to ``NODE_PARAMETERS`` and read it with
``guard.value(name)`` or follow it with ``guard.on_change(name, listener)``.

The specs are also the one list of known keys: :func:`refuse_unknown_keys` refuses any other
key the params files (or ``-p``) give the node, with "did you mean" where a known key is close.
"""

from dataclasses import dataclass, replace
import difflib
import os
import sys
from typing import Any, Callable, Iterable, Optional, Sequence

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.exceptions import (InvalidParameterTypeException, InvalidParameterValueException,
                              ParameterUninitializedException)
from rclpy.node import Node
from rclpy.parameter import Parameter
import yaml

from .spinning import EXECUTOR_KINDS
from ..core.acting.strategies import DEFAULT_STRATEGY, STRATEGIES
from ..core.config import is_name, scan_params_file, SPACE_KINDS, unlisted_setting
from ..core.errors import ConfigError
from ..core.persistence.journal import default_journal_path, DEFAULT_SYNC, SYNC_MODES
from ..core.spaces.ambiguity import MAX_DECIMAL_DIGITS, MAX_PUBLISHED_DIGITS


@dataclass(frozen=True)
class ParameterSpec:
    """One ROS parameter of the node: how it is declared and which values it accepts."""

    name: str
    kind: Parameter.Type
    description: str
    default: Any = None                 # None: no default, the params file must set it
    read_only: bool = True              # True where a change would invalidate learning
    choices: tuple = ()
    integer_range: Optional[tuple[int, int]] = None
    float_range: Optional[tuple[float, float]] = None
    constraints: str = ''
    dynamic_typing: bool = False        # a number that YAML may write as 0 or 0.0
    node_default: Optional['NodeDefault'] = None   # a default that depends on the node
    smallest_nonzero: Optional[float] = None   # 0 or at least this (0 switches it off)

    def descriptor(self) -> ParameterDescriptor:
        """Return the rcl descriptor ``ros2 param describe`` shows."""
        notes = [self.constraints] if self.constraints else []
        if self.choices:
            notes.append('one of: ' + ', '.join(map(str, self.choices)))
        descriptor = ParameterDescriptor(
            name=self.name, type=self.kind.value, description=self.description,
            read_only=self.read_only, additional_constraints='; '.join(notes),
            dynamic_typing=self.dynamic_typing)
        if self.integer_range is not None:
            descriptor.integer_range = [IntegerRange(
                from_value=self.integer_range[0], to_value=self.integer_range[1], step=1)]
        if self.float_range is not None:
            descriptor.floating_point_range = [FloatingPointRange(
                from_value=self.float_range[0], to_value=self.float_range[1], step=0.0)]
        return descriptor

    def problem(self, value: Any) -> Optional[str]:
        """Say why ``value`` is not acceptable, or return None (type is rclpy's job)."""
        if self.choices and value not in self.choices:
            return (f'{value!r} is not one of {", ".join(map(str, self.choices))}')
        numeric = self.integer_range or self.float_range or self.smallest_nonzero is not None
        if numeric and (isinstance(value, bool) or not isinstance(value, (int, float))):
            return f'{value!r} is not a number'
        for bounds in (self.integer_range, self.float_range):
            if bounds is not None and not bounds[0] <= value <= bounds[1]:
                return f'{value!r} is outside [{bounds[0]}, {bounds[1]}]'
        if self.smallest_nonzero is not None and 0 < value < self.smallest_nonzero:
            return (f'{value!r} is below {self.smallest_nonzero} (0 switches it off); give 0 '
                    f'or at least {self.smallest_nonzero}')
        return None


#: What to write for a parameter of each type, said when the params file gives another type.
TYPE_HINTS = {Parameter.Type.STRING: 'a text, quoted where YAML reads a number or a boolean: '
                                     "'5', 'yes'",
              Parameter.Type.STRING_ARRAY: 'a list of texts such as [red, green], quoting '
                                           "those YAML reads as numbers or booleans: ['1', "
                                           "'yes']",
              Parameter.Type.INTEGER: 'a whole number such as 40',
              Parameter.Type.DOUBLE: 'a number with a decimal point such as 1.0',
              Parameter.Type.DOUBLE_ARRAY: 'a list of numbers such as [0.03, 0.06]',
              Parameter.Type.BOOL: 'true or false'}


#: Packages whose Intent message intent/<primitive> can carry (the intent_type parameter).
INTENT_TYPES = ('lfd_ambiguity_msgs', 'hri_actions_msgs')


class NodeDefault:
    """A default computed from the node it is declared on (its name, its namespace)."""

    def value(self, node: Node) -> Any:
        """Return the default for ``node``."""
        raise NotImplementedError

    def taken(self, node: Node, value: Any) -> None:
        """Hear that ``node`` runs with ``value`` (the default or a params file's)."""


#: Stands for the fully qualified node name in the documented journal_path default.
JOURNAL_PLACEHOLDER = '/<namespace>/<node>'


class JournalDefault(NodeDefault):
    """The journal under the fully qualified node name, so two robots never share one."""

    def value(self, node: Node) -> str:
        """Return $ROS_HOME/lfd_ambiguity/<namespace>/<node>/journal.sqlite3 for ``node``."""
        return str(default_journal_path(node=node.get_fully_qualified_name()))

    def taken(self, node: Node, value: Any) -> None:
        """Warn when the default is used while a journal sits at the pre-namespace default."""
        old = str(default_journal_path())
        if value != self.value(node) or not os.path.exists(old) or os.path.exists(value):
            return
        node.get_logger().warning(
            f'journal_path: starting a new journal {value}, but {old} (the default before '
            'the journal was kept per node) exists and is not replayed; to keep what it '
            f'learned, stop the node and move it: mkdir -p {os.path.dirname(value)} && '
            f'mv {old} {value} (or start with -p journal_path:={old})')


#: Shortest diagnostics period: a faster timer would spend a core on /diagnostics alone.
MIN_DIAGNOSTICS_PERIOD = 0.1

#: Node-wide parameters (the per-primitive ones come from :func:`primitive_specs`).
NODE_PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec('executor', Parameter.Type.STRING,
                  'Executor the node spins on: single_threaded (rclpy default) or events '
                  "(rclpy's experimental EventsExecutor).",
                  'single_threaded', choices=EXECUTOR_KINDS),
    ParameterSpec('demonstration_log', Parameter.Type.STRING,
                  'Which demonstrations are logged: refused (warnings only) or all (also each '
                  'accepted one, at info, with the ambiguity left).',
                  'refused', read_only=False, choices=('refused', 'all')),
    ParameterSpec('max_decimal_digits', Parameter.Type.INTEGER,
                  'Longest exact ambiguity sent in decimal; a longer one is sent with '
                  'decimal_omitted true (log2_ambiguity stays exact). Changing it republishes.',
                  MAX_DECIMAL_DIGITS, read_only=False, integer_range=(1, MAX_PUBLISHED_DIGITS)),
    ParameterSpec('choose_strategy', Parameter.Type.STRING,
                  'Strategy of a choose_parameters request that names none. Changing it '
                  'changes no learning, only how the robot acts.',
                  DEFAULT_STRATEGY, read_only=False, choices=STRATEGIES),
    ParameterSpec('journal_path', Parameter.Type.STRING,
                  'SQLite journal of every accepted event, replayed at start; empty disables '
                  'it (learning then dies with the process); a relative path is taken '
                  'under $ROS_HOME (default ~/.ros). Default: '
                  '$ROS_HOME/lfd_ambiguity/<namespace>/<node>/journal.sqlite3, one per node.',
                  str(default_journal_path(node=JOURNAL_PLACEHOLDER)),
                  node_default=JournalDefault()),
    ParameterSpec('journal_sync', Parameter.Type.STRING,
                  'Durability of each journal commit: full (SQLite synchronous=FULL, an fsync '
                  'per commit: survives a power cut) or normal (WAL with synchronous=NORMAL: '
                  'survives a crash or SIGKILL of the node, may lose the last commits to a '
                  'power cut).', DEFAULT_SYNC, choices=tuple(SYNC_MODES)),
    ParameterSpec('diagnostics_period', Parameter.Type.DOUBLE,
                  'Seconds between /diagnostics messages; 0 disables them.', 1.0,
                  float_range=(0.0, 3600.0), smallest_nonzero=MIN_DIAGNOSTICS_PERIOD,
                  constraints=f'0 or at least {MIN_DIAGNOSTICS_PERIOD}', dynamic_typing=True),
    ParameterSpec('demonstration_topics', Parameter.Type.STRING_ARRAY,
                  'Topics of the behaviour recognisers (vision, speech, a pendant): each is '
                  'subscribed like demonstrations; ids are unique across all of them.',
                  ['demonstrations']),
    ParameterSpec('intent_type', Parameter.Type.STRING,
                  'Message type of intent/<primitive>: lfd_ambiguity_msgs/Intent, or '
                  "ROS4HRI's hri_actions_msgs/Intent where that package is installed.",
                  'lfd_ambiguity_msgs', choices=INTENT_TYPES),
)


class ParameterGuard:
    """The specs a node declared, and the one callback that checks every change against them."""

    def __init__(self, node: Node) -> None:
        self.node = node
        self.specs: dict[str, ParameterSpec] = {}
        self._listeners: dict[str, list[Callable[[Any], None]]] = {}
        node.add_on_set_parameters_callback(self.validate)
        node.add_post_set_parameters_callback(self._changed)

    def declare(self, spec: ParameterSpec) -> Any:
        """Declare ``spec`` on the node; return its value (None when unset and no default)."""
        self.specs[spec.name] = spec
        if self.node.has_parameter(spec.name):   # a lifecycle node configured again
            return self.value(spec.name)
        initial = spec.kind if spec.default is None else spec.default
        if spec.node_default is not None:
            initial = spec.node_default.value(self.node)
        if self._given_empty(spec.name):
            raise empty_list(spec.name, 'give at least one item' if spec.default is None else
                             f'remove the key for its default {initial!r}')
        try:
            self.node.declare_parameter(spec.name, initial, spec.descriptor())
        except (InvalidParameterValueException, InvalidParameterTypeException) as error:
            reason = _reason(error, spec.name)
            if not reason.startswith(f'{spec.name}: '):
                reason = f'{spec.name}: {reason}'
            if 'expecting type' in reason and spec.kind in TYPE_HINTS:
                reason += f'; write {TYPE_HINTS[spec.kind]}'
            raise ConfigError(reason, 'invalid_parameter') from None
        value = self.value(spec.name)
        if spec.node_default is not None:
            spec.node_default.taken(self.node, value)
        return value

    def declare_if_set(self, spec: ParameterSpec) -> Any:
        """
        Declare ``spec`` only if the params file sets it; return its value or None.

        A declared parameter without a value makes rclpy answer nothing to a get_parameters
        request naming it, so ``ros2 param dump`` would print ``ros__parameters: {}``.
        """
        given = self.overrides().get(spec.name)
        if given is None:
            return None
        if given.type_ == Parameter.Type.NOT_SET:
            raise empty_list(spec.name, 'remove the key, or give at least one item')
        # A value, not a type: rclpy cannot declare a dynamically typed one (bins) by type.
        return self.declare(replace(spec, default=given.value))

    def overrides(self) -> dict[str, Parameter]:
        """Return what the params files and ``-p`` give the node, by parameter name."""
        # rclpy has no public accessor for the overrides (params file, -p) of a node.
        return self.node._parameter_overrides

    def _given_empty(self, name: str) -> bool:
        given = self.overrides().get(name)
        return given is not None and given.type_ == Parameter.Type.NOT_SET

    def declare_all(self, specs: Iterable[ParameterSpec]) -> dict[str, Any]:
        """Declare several specs; return their values by name."""
        return {spec.name: self.declare(spec) for spec in specs}

    def value(self, name: str) -> Any:
        """Return the current value of a declared parameter (None when unset)."""
        try:
            return self.node.get_parameter(name).value
        except ParameterUninitializedException:
            return None

    def on_change(self, name: str, listener: Callable[[Any], None]) -> None:
        """Call ``listener(new_value)`` after each accepted change of ``name``."""
        self._listeners.setdefault(name, []).append(listener)

    def validate(self, parameters: list[Parameter]) -> SetParametersResult:
        """On-set-parameters callback: refuse the whole change if any value is invalid."""
        for parameter in parameters:
            spec = self.specs.get(parameter.name)
            if spec is None or parameter.type_ == Parameter.Type.NOT_SET:
                continue   # not ours (e.g. use_sim_time); rclpy refuses undeclaring
            problem = spec.problem(parameter.value)
            if problem is not None:
                return SetParametersResult(successful=False,
                                           reason=f'{parameter.name}: {problem}')
        return SetParametersResult(successful=True)

    def _changed(self, parameters: list[Parameter]) -> None:
        for parameter in parameters:
            for listener in self._listeners.get(parameter.name, ()):
                listener(parameter.value)


def empty_list(name: str, fix: str) -> ConfigError:
    """Return the refusal of ``name: []``: ROS drops an empty list (it has no type)."""
    return ConfigError(f'{name} is not set (ROS drops an empty list [] from a params file: '
                       f'it has no type); {fix}', 'empty_list')


def _reason(error: Exception, name: str) -> str:
    """Return the reason in one of rclpy's parameter exceptions, without its wrapping."""
    text = str(error)
    text = text[:-len(f': {name}')] if text.endswith(f': {name}') else text
    return text.split('Reason: ', 1)[-1]


def primitive_specs(primitive: str) -> tuple[ParameterSpec, ...]:
    """Specs of a primitive's own settings; read-only, their values are checked by the core."""
    return (
        ParameterSpec(f'{primitive}.space', Parameter.Type.STRING,
                      f'Hypothesis space of {primitive}.', 'power_set',
                      constraints='one of: ' + ', '.join(SPACE_KINDS)),
        ParameterSpec(f'{primitive}.parameters', Parameter.Type.STRING_ARRAY,
                      f'Ordered parameter names of {primitive}.'),
        ParameterSpec(f'{primitive}.noise', Parameter.Type.DOUBLE,
                      f'Chance that a demonstrated value of {primitive} is recognition noise, '
                      'in [0, 1); 0 makes demonstrations hard constraints.', 0.0,
                      dynamic_typing=True),
        ParameterSpec(f'{primitive}.noun_parameter', Parameter.Type.STRING,
                      f'Parameter of {primitive} naming the object in explanations '
                      '(default type).', ''),
    )


def parameter_specs(primitive: str, parameter: str) -> tuple[ParameterSpec, ...]:
    """
    Specs of one parameter of a primitive: values, cart_set, members, prior_relevant.

    ``members`` is read for every parameter, so members set without ``cart_set: explicit``
    is refused by the core instead of being silently ignored; it is declared only when set.
    """
    prefix = f'{primitive}.{parameter}'
    specs = [
        ParameterSpec(f'{prefix}.values', Parameter.Type.STRING_ARRAY,
                      f'Value set of {parameter}.'),
        ParameterSpec(f'{prefix}.cart_set', Parameter.Type.STRING,
                      f'Cart-set family of {parameter}; empty means the primitive space.', '',
                      constraints='empty, explicit or one of: ' + ', '.join(SPACE_KINDS[1:])),
    ]
    specs.append(ParameterSpec(f'{prefix}.members', Parameter.Type.STRING_ARRAY,
                               f'Explicit cart set of {parameter}: comma-separated subsets.',
                               constraints='declared only when set'))
    specs.append(ParameterSpec(f'{prefix}.prior_relevant', Parameter.Type.DOUBLE,
                               f'Prior probability that {parameter} matters (its member is '
                               'not the wildcard), in (0, 1).', 0.5, dynamic_typing=True))
    specs.append(bins_spec(prefix))
    return tuple(specs)


def bins_spec(prefix: str) -> ParameterSpec:
    """Spec of ``<primitive>.<parameter>.bins``, declared only when the params file sets it."""
    return ParameterSpec(f'{prefix}.bins', Parameter.Type.DOUBLE_ARRAY,
                         f'Numeric bin edges of {prefix.split(".", 1)[1]}, strictly '
                         'ascending, one fewer than its values: a number given as text '
                         'then names the value of its bin.',
                         constraints='declared only when set', dynamic_typing=True)


def _given_bins(guard: ParameterGuard, prefix: str) -> Any:
    """Declare and return ``<prefix>.bins`` if the params file sets it; else None, undeclared."""
    return guard.declare_if_set(bins_spec(prefix))


def _strings(value: Any) -> Optional[list[str]]:
    return list(value) if value is not None else None


#: The list of primitives, declared first: every per-primitive parameter is named after one.
PRIMITIVES = ParameterSpec('primitives', Parameter.Type.STRING_ARRAY,
                           'Names of the behaviour primitives to learn, e.g. [grip].')


def declare_primitives(node: Node, guard: Optional[ParameterGuard] = None) -> dict[str, Any]:
    """
    Declare ``primitives`` and every per-primitive parameter; return the nested mapping.

    Learning depends on value sets and spaces, so all of them are read-only: changing one
    would silently invalidate what was learned.
    """
    guard = guard if guard is not None else ParameterGuard(node)
    mapping: dict[str, Any] = {'primitives': _strings(guard.declare(PRIMITIVES))}
    if mapping['primitives'] is None:
        raise ConfigError(primitives_not_set(node.get_fully_qualified_name(), sys.argv),
                          'missing_setting')
    for primitive in mapping['primitives'] or []:
        space, parameters, noise, noun = (guard.declare(s) for s in primitive_specs(primitive))
        section: dict[str, Any] = {'space': space, 'parameters': _strings(parameters),
                                   'noise': noise, 'noun_parameter': noun}
        mapping[primitive] = section
        for parameter in section['parameters'] or []:
            values, cart_set, members, prior, _ = parameter_specs(primitive, parameter)
            values, cart_set = guard.declare(values), guard.declare(cart_set)
            members, prior = guard.declare_if_set(members), guard.declare(prior)
            section[parameter] = {'values': _strings(values), 'cart_set': cart_set,
                                  'members': _strings(members), 'prior_relevant': prior}
            section[parameter]['bins'] = _given_bins(guard, f'{primitive}.{parameter}')
    refuse_unknown_keys(node, guard, mapping)
    return mapping


def _suffixes(specs: Iterable[ParameterSpec], prefix: str) -> list[str]:
    return [spec.name[len(prefix):] for spec in specs]


def _close(name: str, known: Sequence[str]) -> str:
    """Return ``; did you mean 'x'?`` for the known name closest to ``name``, or nothing."""
    close = difflib.get_close_matches(name, known, n=1, cutoff=0.6) \
        or [key for key in known if len(name) > 2 and key.startswith(name)][:1]
    return f'; did you mean {close[0]!r}?' if close else ''


def unknown_key_problem(name: str, mapping: dict[str, Any], node_keys: Sequence[str],
                        node_name: str) -> str:
    """Say why ``name`` is no key of the node (its place in the mapping) and the way out."""
    primitives = mapping['primitives'] or []
    head, _, rest = name.partition('.')
    if not rest:
        return (f'unknown parameter of {node_name}{_close(name, node_keys)} (known: '
                f'{", ".join(node_keys)})')
    if head == 'qos_overrides':
        return 'this node takes no QoS overrides (its QoS is fixed: docs/interfaces.md); drop it'
    owners = [p for p in primitives if head in (mapping[p]['parameters'] or [])]
    if head not in primitives and owners:
        return (f'{head!r} is a parameter of {owners[0]}, not a primitive: indent its section '
                f'under {owners[0]} ({owners[0]}.{name})')
    if head not in primitives:
        return (f'{head!r} is not in primitives ({", ".join(primitives)})'
                f'{_close(head, list(primitives) + list(node_keys))}; add it there or drop '
                f'the {head} section')
    section = mapping[head]
    listed = section['parameters'] or []
    settings = _suffixes(primitive_specs(head), f'{head}.')
    parameter, _, setting = rest.partition('.')
    if not setting:
        return (f'unknown setting of primitive {head!r}{_close(rest, settings + listed)} '
                f'(known: {", ".join(settings)}, and a section per parameter)')
    if parameter not in listed:
        problem = str(unlisted_setting(head, parameter, setting, listed)).split(': ', 1)[1]
        return problem + _close(parameter, listed)
    known = _suffixes(parameter_specs(head, parameter), f'{head}.{parameter}.')
    return (f'unknown setting of parameter {parameter!r} of {head!r}{_close(setting, known)} '
            f'(known: {", ".join(known)})')


def names_are_clean(mapping: dict[str, Any]) -> bool:
    """Say whether every listed primitive and parameter name is valid and listed once."""
    primitives = mapping['primitives'] or []
    lists = [primitives] + [mapping[name]['parameters'] or [] for name in set(primitives)]
    return all(len(set(names)) == len(names) and all(map(is_name, names)) for names in lists)


def known_keys(node: Node, mapping: dict[str, Any]) -> set[str]:
    """Return every key the node takes: its specs for ``mapping`` and what rclpy declared."""
    known = {spec.name for spec in NODE_PARAMETERS} | {PRIMITIVES.name}
    known |= set(node._parameters)   # use_sim_time and the like, declared by rclpy itself
    for primitive in mapping['primitives'] or []:
        known |= {spec.name for spec in primitive_specs(primitive)}
        for parameter in mapping[primitive]['parameters'] or []:
            known |= {spec.name for spec in parameter_specs(primitive, parameter)}
    return known


def refuse_unknown_keys(node: Node, guard: ParameterGuard, mapping: dict[str, Any]) -> None:
    """Refuse a key of the params files (or ``-p``) that no spec declares, naming the file."""
    if not names_are_clean(mapping):
        return   # the core names the invalid or repeated name, which explains the rest
    known = known_keys(node, mapping)
    unknown = [name for name in guard.overrides() if name not in known]
    if not unknown:
        return
    unknown.sort(key=lambda name: name.count('.'))   # a typo above explains those below
    node_keys = [spec.name for spec in NODE_PARAMETERS] + [PRIMITIVES.name]
    first = unknown[0]
    problem = unknown_key_problem(first, mapping, node_keys, node.get_fully_qualified_name())
    also = f' (also unknown: {", ".join(unknown[1:6])}{", ..." * (len(unknown) > 6)})' \
        if len(unknown) > 1 else ''
    raise ConfigError(f'{first}: {problem}{also}{given_where(first, sys.argv)}',
                      'unknown_key')


def given_where(name: str, argv: Sequence[str]) -> str:
    """Say where the node was given ``name``: `` (in file line n)``, `` (-p)``, or nothing."""
    found = ''
    for path in params_files(argv):
        try:
            lines = scan_params_file(path)
        except ConfigError:
            continue
        if name in lines:
            found = f' (in {path} line {lines[name]})'
    if not found and any(argument.startswith(f'{name}:=') for argument in argv):
        found = ' (given with -p)'
    return found


def check_params_files(argv: Sequence[str]) -> None:
    """Refuse a params file where rcl reads something else than is written (a tag, a null)."""
    for path in params_files(argv):
        scan_params_file(path)


def params_files(argv: Sequence[str]) -> list[str]:
    """Return the ``--params-file`` paths among the ROS arguments of ``argv``."""
    files, in_ros_args = [], False
    for index, argument in enumerate(argv):
        if argument == '--ros-args':
            in_ros_args = True
        elif argument == '--':
            in_ros_args = False
        elif in_ros_args and argument == '--params-file' and index + 1 < len(argv):
            files.append(argv[index + 1])
    return files


def _top_keys(path: str) -> str:
    """Say which top-level keys the params file at ``path`` has, or why it has none."""
    try:
        with open(path, encoding='utf-8') as stream:
            content = yaml.safe_load(stream)
    except (OSError, yaml.YAMLError) as error:
        return f'{path} cannot be read ({type(error).__name__})'
    if not isinstance(content, dict):
        return f'{path} is not a mapping of node names'
    return f'{path} has keys {", ".join(map(str, content)) or "none"}'


def primitives_not_set(node_name: str, argv: Sequence[str]) -> str:
    """Return why ``primitives`` is unset: which node asked, what the params files had."""
    files = params_files(argv)
    had = '; '.join(map(_top_keys, files)) if files else 'no --params-file was given'
    return (f'primitives is not set for node {node_name} ({had}); key the params file '
            f'/**: (any node) or {node_name}: and give it ros__parameters: primitives: [...]')
