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

"""Declare the node's ROS parameters and turn them into the core's configuration mapping."""

import os
from typing import Any

from rcl_interfaces.msg import ParameterDescriptor
from rclpy.exceptions import InvalidParameterTypeException, ParameterUninitializedException
from rclpy.node import Node
from rclpy.parameter import Parameter

from .core import ConfigError, default_journal_path
from .core.config import SPACE_KINDS
from .core.strategies import DEFAULT_STRATEGY, STRATEGIES


def _declare(node: Node, name: str, kind: Parameter.Type, description: str,
             default: Any = None, read_only: bool = True) -> Any:
    descriptor = ParameterDescriptor(description=description, read_only=read_only)
    try:
        if default is None:
            node.declare_parameter(name, kind, descriptor)
        else:
            node.declare_parameter(name, default, descriptor)
    except InvalidParameterTypeException as error:
        # The params file gave e.g. an integer where a list of strings belongs.
        raise ConfigError(f'{name}: wrong type ({error.args[0]})', 'bad_type') from None
    try:
        return node.get_parameter(name).value
    except ParameterUninitializedException:
        return None  # the core reports what is missing, by name


def _declare_number(node: Node, name: str, description: str, default: float) -> Any:
    """Declare a number that may be written 0 or 0.0 in YAML; the core checks its range."""
    descriptor = ParameterDescriptor(description=description, read_only=True,
                                     dynamic_typing=True)
    return node.declare_parameter(name, default, descriptor).value


def declare_choose_strategy(node: Node) -> str:
    """Declare ``choose_strategy``, the strategy of a choose_parameters request without one."""
    return _declare(node, 'choose_strategy', Parameter.Type.STRING,
                    f'Default choose_parameters strategy: one of {", ".join(STRATEGIES)}.',
                    DEFAULT_STRATEGY)


def declare_primitives(node: Node) -> dict[str, Any]:
    """
    Declare ``primitives`` and every per-primitive parameter; return the nested mapping.

    Learning depends on value sets and spaces, so all of them are read-only: changing one
    would silently invalidate what was learned.
    """
    mapping: dict[str, Any] = {}
    primitives = _declare(node, 'primitives', Parameter.Type.STRING_ARRAY,
                          'Names of the behaviour primitives to learn, e.g. [grip].')
    mapping['primitives'] = list(primitives) if primitives is not None else None
    for primitive in mapping['primitives'] or []:
        section: dict[str, Any] = {}
        mapping[primitive] = section
        section['space'] = _declare(
            node, f'{primitive}.space', Parameter.Type.STRING,
            f'Hypothesis space of {primitive}: one of {", ".join(SPACE_KINDS)}.', 'power_set')
        parameters = _declare(node, f'{primitive}.parameters', Parameter.Type.STRING_ARRAY,
                              f'Ordered parameter names of {primitive}.')
        section['parameters'] = list(parameters) if parameters is not None else None
        section['noise'] = _declare_number(
            node, f'{primitive}.noise', f'Chance that a demonstrated value of {primitive} is '
            'recognition noise, in [0, 1); 0 makes demonstrations hard constraints.', 0.0)
        section['noun_parameter'] = _declare(
            node, f'{primitive}.noun_parameter', Parameter.Type.STRING,
            f'Parameter of {primitive} naming the object in explanations (default type).', '')
        for parameter in section['parameters'] or []:
            prefix = f'{primitive}.{parameter}'
            values = _declare(node, f'{prefix}.values', Parameter.Type.STRING_ARRAY,
                              f'Value set of {parameter}.')
            section[parameter] = {
                'values': list(values) if values is not None else None,
                'cart_set': _declare(
                    node, f'{prefix}.cart_set', Parameter.Type.STRING,
                    f'Cart-set family of {parameter}; empty means the primitive space.', ''),
            }
            section[parameter]['prior_relevant'] = _declare_number(
                node, f'{prefix}.prior_relevant', f'Prior probability that {parameter} '
                'matters (its member is not the wildcard), in (0, 1).', 0.5)
            # Declared for every parameter, so members set without cart_set: explicit is
            # refused by the core instead of being silently ignored.
            members = _declare(node, f'{prefix}.members', Parameter.Type.STRING_ARRAY,
                               f'Explicit cart set of {parameter}: comma-separated subsets.')
            section[parameter]['members'] = list(members) if members is not None else None
    return mapping


def declare_node_settings(node: Node) -> dict[str, Any]:
    """Declare where learning is journaled and how often /diagnostics is published."""
    journal_path = _declare(
        node, 'journal_path', Parameter.Type.STRING,
        'SQLite journal of every accepted event, replayed at start; empty disables it '
        '(learning then dies with the process).', str(default_journal_path()))
    period = _declare(node, 'diagnostics_period', Parameter.Type.DOUBLE,
                      'Seconds between /diagnostics messages; 0 disables them.', 1.0)
    if period < 0:
        raise ConfigError(f'diagnostics_period: must be >= 0, got {period}', 'bad_value')
    return {'journal_path': os.path.expanduser(journal_path) if journal_path else '',
            'diagnostics_period': period}
