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

from array import array
from typing import Sequence

from builtin_interfaces.msg import Time
from lfd_ambiguity_msgs.msg import (Ambiguity as AmbiguityMsg, CartSetState,
                                    Instance as InstanceMsg,
                                    ParameterChoice as ParameterChoiceMsg, ParameterValue)
from lfd_ambiguity_msgs.srv import ChooseParameters

from .core import Choice, SpaceReport
from .core.ambiguity import MAX_DECIMAL_DIGITS


def pairs(values: Sequence[ParameterValue]) -> list[tuple[str, str]]:
    """Named values of a message as (name, value) pairs, duplicates kept for validation."""
    return [(p.name, p.value) for p in values]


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
        collapsed=report.collapsed,
        positive_feedback=report.positive_feedback,
        negative_feedback=report.negative_feedback,
        negatives=report.negatives,
        posterior_available=report.posterior.available,
        posterior_entropy_bits=report.posterior.entropy_bits,
        effective_hypotheses=report.posterior.effective_hypotheses,
        most_probable=report.posterior.most_probable,
        most_probable_probability=report.posterior.most_probable_probability,
        posterior_note=report.posterior.note)


def fill_choice(response: ChooseParameters.Response, choice: Choice) -> None:
    """
    Copy the core's choice into a ChooseParameters response.

    The ranking goes into primitive arrays (array.array: taken as is by rclpy, copied as one
    block on the wire), never one message per candidate.
    """
    response.success = choice.success
    response.message = choice.message
    response.assignment = [
        ParameterChoiceMsg(name=p.name, acceptable_values=list(p.acceptable_values),
                           value=p.value) for p in choice.assignment]
    response.chosen_candidate = choice.chosen_candidate
    response.confidence = choice.confidence
    response.strategy = choice.strategy
    ranking = choice.ranking
    response.ranking = array('i', ranking.order)
    response.candidate_confidence = array('d', ranking.confidence)
    response.candidate_acceptable = list(ranking.acceptable)
