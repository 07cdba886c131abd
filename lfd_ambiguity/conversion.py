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

"""Translate between lfd_ambiguity_msgs messages and the core's plain values."""

from typing import Sequence

from builtin_interfaces.msg import Time
from lfd_ambiguity_msgs.msg import (Ambiguity as AmbiguityMsg, CartSetState, Instance as
                                    InstanceMsg, ParameterChoice as ParameterChoiceMsg,
                                    ParameterValue)
from lfd_ambiguity_msgs.srv import ChooseParameters

from .core import Choice, DemonstrationError, SpaceReport
from .core.ambiguity import MAX_DECIMAL_DIGITS


def pairs(values: Sequence[ParameterValue]) -> list[tuple[str, str]]:
    """Named values of a message as (name, value) pairs, duplicates kept for validation."""
    return [(p.name, p.value) for p in values]


def request_candidates(request: ChooseParameters.Request) -> list[list[tuple[str, str]]]:
    """
    Return a choose_parameters request's candidates as (name, value) pairs, in either form.

    In the compact form equal rows share one pairs list, so the core validates each distinct
    perceived instance once. Raise DemonstrationError for a malformed compact form.
    """
    names, values = request.candidate_parameters, request.candidate_values
    if not names and not values:
        return [pairs(c.parameters) for c in request.candidates]
    if request.candidates:
        raise DemonstrationError('give candidates either as Instance[] or in the compact form '
                                 '(candidate_parameters, candidate_values), not both',
                                 'mixed_candidates')
    width = len(names)
    if width == 0 or len(values) % width:
        raise DemonstrationError(
            f'compact candidates: {len(values)} values do not fill rows of the '
            f'{width} names in candidate_parameters', 'ragged_candidates')
    names = list(names)
    rows: dict[tuple[str, ...], list[tuple[str, str]]] = {}
    out = []
    flat = iter(values)
    for row in zip(*([flat] * width)):   # consecutive groups of ``width`` values
        named = rows.get(row)
        if named is None:
            named = rows[row] = list(zip(names, row))
        out.append(named)
    return out


def instance_msg(named: dict[str, str]) -> InstanceMsg:
    """Build an Instance message from a parameter-name to value mapping."""
    return InstanceMsg(parameters=[ParameterValue(name=k, value=v) for k, v in named.items()])


def ambiguity_msg(report: SpaceReport, stamp: Time,
                  max_digits: int = MAX_DECIMAL_DIGITS) -> AmbiguityMsg:
    """Build the latched ambiguity message of one primitive (decimals up to ``max_digits``)."""
    decimal = report.ambiguity.decimal(max_digits)
    return AmbiguityMsg(
        stamp=stamp,
        primitive=report.primitive,
        space_kind=report.space_kind,
        demonstrations=report.demonstrations,
        ambiguity=decimal or '',
        decimal_omitted=decimal is None,
        log2_ambiguity=report.ambiguity.log2,
        cart_sets=[CartSetState(parameter=c.parameter, family=c.family,
                                size=c.size.decimal(max_digits) or '', log2_size=c.size.log2,
                                demonstrated_values=list(c.demonstrated_values))
                   for c in report.cart_sets],
        collapsed=report.collapsed)


def fill_choice(response: ChooseParameters.Response, choice: Choice) -> None:
    """Copy the core's choice into a ChooseParameters response."""
    response.success = choice.success
    response.message = choice.message
    response.assignment = [
        ParameterChoiceMsg(name=p.name, acceptable_values=list(p.acceptable_values),
                           value=p.value) for p in choice.assignment]
    response.chosen_candidate = choice.chosen_candidate
    response.confidence = choice.confidence
