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
from fractions import Fraction
from typing import Optional, Sequence

from builtin_interfaces.msg import Time
from lfd_ambiguity_msgs.msg import (Ambiguity as AmbiguityMsg, CartSetState, Demonstration,
                                    Feedback, HypothesisExplanation, Instance as InstanceMsg,
                                    ParameterChoice as ParameterChoiceMsg, ParameterSet,
                                    ParameterValue, SuggestedDemonstration)
from lfd_ambiguity_msgs.srv import ChooseParameters, ExplainHypotheses, SuggestDemonstration

from ..core import Choice, DEMONSTRATION, Event, FEEDBACK, SpaceReport
from ..core.acting.explanations import Explanations
from ..core.acting.suggestions import Suggestions
from ..core.spaces.ambiguity import MAX_DECIMAL_DIGITS


def pairs(values: Sequence[ParameterValue]) -> list[tuple[str, str]]:
    """Named values of a message as (name, value) pairs, duplicates kept for validation."""
    return [(p.name, p.value) for p in values]


def demonstration_event(msg: Demonstration) -> Event:
    """Return the (not yet validated) event a demonstration message asks for."""
    return Event(DEMONSTRATION, msg.primitive, msg.id, {'parameters': pairs(msg.parameters)})


def feedback_event(msg: Feedback) -> Event:
    """Return the (not yet validated) event a verdict of the feedback topic asks for."""
    return Event(FEEDBACK, msg.primitive, msg.id,
                 {'parameters': pairs(msg.parameters), 'correct': bool(msg.correct)})


def instance_msg(named: dict[str, str]) -> InstanceMsg:
    """Build an Instance message from a parameter-name to value mapping."""
    return InstanceMsg(parameters=[ParameterValue(name=k, value=v) for k, v in named.items()])


def ambiguity_msg(report: SpaceReport, stamp: Time,
                  max_digits: int = MAX_DECIMAL_DIGITS) -> AmbiguityMsg:
    """Build the latched ambiguity message of one primitive (decimals up to ``max_digits``)."""
    msg = AmbiguityMsg(
        primitive=report.primitive,
        space_kind=report.space_kind,
        cart_sets=[CartSetState(parameter=c.parameter, family=c.family,
                                size=c.size.decimal(max_digits) or '', log2_size=c.size.log2,
                                demonstrated_values=list(c.demonstrated_values))
                   for c in report.cart_sets])
    _fill_state(msg, report, stamp, max_digits)
    return msg


def _fill_state(msg: AmbiguityMsg, report: SpaceReport, stamp: Time, max_digits: int) -> None:
    """Set every field of ``msg`` that may change without the cart sets changing."""
    decimal = report.ambiguity.decimal(max_digits)
    msg.stamp = stamp
    msg.demonstrations = report.demonstrations
    msg.ambiguity = decimal or ''
    msg.decimal_omitted = decimal is None
    msg.log2_ambiguity = report.ambiguity.log2
    msg.collapsed = report.collapsed
    msg.positive_feedback = report.positive_feedback
    msg.negative_feedback = report.negative_feedback
    msg.negatives = report.negatives
    posterior = report.posterior
    msg.posterior_available = posterior.available
    msg.posterior_entropy_bits = posterior.entropy_bits
    msg.effective_hypotheses = posterior.effective_hypotheses
    msg.most_probable = posterior.most_probable
    msg.most_probable_probability = posterior.most_probable_probability
    msg.posterior_note = posterior.note


class AmbiguityMessages:
    """
    The latched message of each primitive, kept and updated in place for the next publish.

    Rebuilding the nested cart-set states costs more than the rest of the message, and they
    change only when the space does; a published message is already serialised, so reusing
    the object is safe. Every message equals what :func:`ambiguity_msg` would build.
    """

    def __init__(self) -> None:
        self._last: dict[str, tuple[tuple, int, AmbiguityMsg]] = {}

    def message(self, report: SpaceReport, stamp: Time,
                max_digits: int = MAX_DECIMAL_DIGITS) -> AmbiguityMsg:
        """Return the message of ``report``: the kept one updated, or a new one."""
        kept = self._last.get(report.primitive)
        if kept is None or kept[1] != max_digits or kept[0] != report.cart_sets:
            msg = ambiguity_msg(report, stamp, max_digits)
            self._last[report.primitive] = (report.cart_sets, max_digits, msg)
            return msg
        _fill_state(kept[2], report, stamp, max_digits)
        return kept[2]


def fill_choice(response: ChooseParameters.Response, choice: Choice) -> None:
    """
    Copy the core's choice into a ChooseParameters response.

    A binned parameter's numeric range is also said in the message ('; size m is [0.03, 0.06)').

    The ranking goes into primitive arrays (array.array: taken as is by rclpy, copied as one
    block on the wire), never one message per candidate.
    """
    response.success = choice.success
    response.message = choice.message + ''.join(
        f'; {p.name} {p.value} is {p.numeric_range}' for p in choice.assignment
        if p.numeric_range)
    response.assignment = [
        ParameterChoiceMsg(name=p.name, acceptable_values=list(p.acceptable_values),
                           value=p.value, numeric_range=p.numeric_range)
        for p in choice.assignment]
    response.chosen_candidate = choice.chosen_candidate
    response.confidence = choice.confidence
    response.strategy = choice.strategy
    ranking = choice.ranking
    response.ranking = array('i', ranking.order)
    response.candidate_confidence = array('d', ranking.confidence)
    response.candidate_acceptable = list(ranking.acceptable)


def _fraction(value: Optional[Fraction]) -> str:
    if value is None:
        return ''
    return str(value.numerator) if value.denominator == 1 else str(value)


def fill_explanations(response: ExplainHypotheses.Response, result: Explanations,
                      report: SpaceReport, parameters: Sequence[str]) -> None:
    """Copy the core's explanations into an ExplainHypotheses response."""
    response.success = True
    response.message = (f'the {len(result.hypotheses)} most probable hypotheses of '
                        f'{result.primitive!r}')
    response.truncated = result.truncated
    response.ambiguity = report.ambiguity.decimal() or ''
    response.posterior_entropy_bits = report.posterior.entropy_bits
    response.hypotheses = [HypothesisExplanation(
        phrase=h.phrase, probability=h.probability, size=str(h.size),
        parameter_sets=[ParameterSet(name=s.name, values=list(s.values), wildcard=s.wildcard)
                        for s in h.parameter_sets],
        instances=[instance_msg(dict(zip(parameters, x))) for x in h.instances])
        for h in result.hypotheses]


def fill_suggestions(response: SuggestDemonstration.Response, result: Suggestions,
                     parameters: Sequence[str]) -> None:
    """Copy the core's ranked suggestions into a SuggestDemonstration response."""
    response.success = True
    response.message = result.message
    response.criterion = result.criterion
    response.best = result.ranked[0].index if result.ranked else -1
    response.suggestions = [SuggestedDemonstration(
        index=s.index, instance=instance_msg(dict(zip(parameters, s.instance))),
        support=float(s.support), ambiguity_if_shown=s.ambiguity_if_shown.decimal() or '',
        ambiguity_if_wrong=s.ambiguity_if_wrong.decimal() or '',
        expected_ambiguity=_fraction(s.expected_ambiguity),
        expected_log2_ambiguity=s.expected_log2_ambiguity, probability=s.probability,
        expected_entropy_bits=s.expected_entropy_bits,
        information_gain_bits=s.information_gain_bits) for s in result.ranked]
