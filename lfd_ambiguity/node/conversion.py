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
import json
from typing import Any, NamedTuple, Optional, Sequence

from builtin_interfaces.msg import Time
from lfd_ambiguity_msgs.msg import (Ambiguity as AmbiguityMsg, CartSetState, Demonstration,
                                    Feedback, HypothesisExplanation, Instance as InstanceMsg,
                                    ParameterChoice as ParameterChoiceMsg, ParameterSet,
                                    ParameterValue, SuggestedDemonstration)
from lfd_ambiguity_msgs.srv import ChooseParameters, ExplainHypotheses, SuggestDemonstration

from ..core import CartSetReport, Choice, DEMONSTRATION, Event, FEEDBACK, SpaceReport
from ..core.acting.explanations import Explanations
from ..core.acting.intents import Intent
from ..core.acting.suggestions import Suggestions
from ..core.last_value import equal, LastValue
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


_new = object.__new__
#: Whether rosidl checks field types (ROS_PYTHON_CHECK_FIELDS=1), as its constructor reads it.
_CHECK_FIELDS: bool = CartSetState()._check_fields


def cart_set_state(cart_set: CartSetReport, max_digits: int = MAX_DECIMAL_DIGITS
                   ) -> CartSetState:
    """
    Build the message of one parameter's cart set (its size as a decimal up to max_digits).

    Unchecked (the default), its fields are set directly, past the constructor's keyword
    parsing and property setters: one message per parameter per new value (docs/benchmarks.md).
    """
    size = cart_set.size
    if _CHECK_FIELDS:
        return CartSetState(parameter=cart_set.parameter, family=cart_set.family,
                            size=size.decimal(max_digits) or '', log2_size=size.log2,
                            demonstrated_values=list(cart_set.demonstrated_values))
    state = _new(CartSetState)
    state._check_fields = False
    state._parameter = cart_set.parameter
    state._family = cart_set.family
    state._size = size.decimal(max_digits) or ''
    state._log2_size = size.log2
    state._demonstrated_values = list(cart_set.demonstrated_values)
    return state


def ambiguity_msg(report: SpaceReport, stamp: Time,
                  max_digits: int = MAX_DECIMAL_DIGITS) -> AmbiguityMsg:
    """Build the latched ambiguity message of one primitive (decimals up to ``max_digits``)."""
    msg = AmbiguityMsg(primitive=report.primitive, space_kind=report.space_kind,
                       cart_sets=[cart_set_state(c, max_digits) for c in report.cart_sets])
    _fill_state(msg, report, stamp, max_digits)
    return msg


def _fill_state(msg: AmbiguityMsg, report: SpaceReport, stamp: Time, max_digits: int,
                filled: Optional[SpaceReport] = None) -> None:
    """
    Set every field of ``msg`` that may change without the cart sets changing.

    ``filled``: the report ``msg`` was last filled from (same ``max_digits``): the parts it
    shares with ``report`` (the same ambiguity or posterior report object) are not set again.
    """
    # Not a LastValue: one message is written over in place, part by part. The core hands out
    # the same object for an unchanged part; a new equal one is only set again.
    msg.stamp = stamp
    msg.demonstrations = report.demonstrations
    if filled is None or filled.ambiguity is not report.ambiguity:
        decimal = report.ambiguity.decimal(max_digits)
        msg.ambiguity = decimal or ''
        msg.decimal_omitted = decimal is None
        msg.log2_ambiguity = report.ambiguity.log2
        msg.collapsed = report.collapsed
    if filled is None or filled.positive_feedback != report.positive_feedback or (
            filled.negative_feedback != report.negative_feedback
            or filled.negatives != report.negatives):
        msg.positive_feedback = report.positive_feedback
        msg.negative_feedback = report.negative_feedback
        msg.negatives = report.negatives
    posterior = report.posterior
    if filled is None or filled.posterior is not posterior:
        msg.posterior_available = posterior.available
        msg.posterior_entropy_bits = posterior.entropy_bits
        msg.effective_hypotheses = posterior.effective_hypotheses
        msg.most_probable = posterior.most_probable
        msg.most_probable_probability = posterior.most_probable_probability
        msg.posterior_note = posterior.note


class AmbiguityMessages:
    """
    The latched message of each primitive, kept and updated in place for the next publish.

    Rebuilding the nested cart-set states costs more than the rest of the message, and each
    changes only when its parameter's cart set does: the learner hands out the same
    :class:`CartSetReport` object for an unchanged cart set, so a new message takes the kept
    states of those and builds only the others (one pass, nothing re-derived: sizes, decimals
    and values are the report's). A published message is already serialised, so reusing an
    object is safe. Every message equals what :func:`ambiguity_msg` would build.
    """

    def __init__(self) -> None:
        #: Per primitive: the cart sets, max_digits and report the kept message holds.
        self._last: dict[str, tuple[tuple[CartSetReport, ...], int, AmbiguityMsg,
                                    SpaceReport]] = {}

    def message(self, report: SpaceReport, stamp: Time,
                max_digits: int = MAX_DECIMAL_DIGITS) -> AmbiguityMsg:
        """Return the message of ``report``: the kept one updated, or a new one."""
        kept = self._last.get(report.primitive)
        if kept is None or kept[1] != max_digits or len(kept[0]) != len(report.cart_sets):
            msg = ambiguity_msg(report, stamp, max_digits)
        elif kept[0] == report.cart_sets:   # C-level, identical reports compare at once
            msg = kept[2]
            _fill_state(msg, report, stamp, max_digits, kept[3])
        else:
            msg = AmbiguityMsg(
                primitive=report.primitive, space_kind=report.space_kind,
                cart_sets=[state if old is new else cart_set_state(new, max_digits)
                           for state, old, new in zip(kept[2].cart_sets, kept[0],
                                                      report.cart_sets)])
            _fill_state(msg, report, stamp, max_digits)
        self._last[report.primitive] = (report.cart_sets, max_digits, msg, report)
        return msg


class _ChoiceFields(NamedTuple):
    """A choice's response fields that take a pass over its candidates, built once."""

    message: str
    ranking: array
    confidence: array
    acceptable: list


#: The latest choices' response fields, by identity (the core keeps a state's choices).
_FILLED: dict[int, tuple[Choice, _ChoiceFields]] = {}
#: How many choices' fields are held.
FILLED_CHOICES = 16


def _choice_fields(choice: Choice) -> _ChoiceFields:
    held = _FILLED.get(id(choice))
    if held is None or held[0] is not choice:
        ranking = choice.ranking
        fields = _ChoiceFields(
            choice.message + ''.join(f'; {p.name} {p.value} is {p.numeric_range}'
                                     for p in choice.assignment if p.numeric_range),
            array('i', ranking.order), array('d', ranking.confidence), list(ranking.acceptable))
        if len(_FILLED) >= FILLED_CHOICES:
            _FILLED.clear()
        held = _FILLED[id(choice)] = (choice, fields)
    return held[1]


def fill_choice(response: ChooseParameters.Response, choice: Choice) -> None:
    """
    Copy the core's choice into a ChooseParameters response.

    A binned parameter's numeric range is also said in the message ('; size m is [0.03, 0.06)').

    The ranking goes into primitive arrays (array.array: taken as is by rclpy, copied as one
    block on the wire), never one message per candidate; built once per choice (the core gives
    a state's choice again for the same request), each response gets its own copies.
    """
    fields = _choice_fields(choice)
    response.success = choice.success
    response.message = fields.message
    response.assignment = [
        ParameterChoiceMsg(name=p.name, acceptable_values=list(p.acceptable_values),
                           value=p.value, numeric_range=p.numeric_range)
        for p in choice.assignment]
    response.chosen_candidate = choice.chosen_candidate
    response.confidence = choice.confidence
    response.strategy = choice.strategy
    response.ranking = fields.ranking[:]
    response.candidate_confidence = fields.confidence[:]
    response.candidate_acceptable = fields.acceptable[:]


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


#: hri_actions_msgs/Intent's constants our intents use: a teacher not uniquely identified,
#: who showed the behaviour (motion), at the default priority.
INTENT_SOURCE = '__unknown_agent__'
INTENT_MODALITY = 'motion'
INTENT_PRIORITY = 128


def intent_msg(intent: Intent, msg_type: Any) -> Any:
    """
    Build the latched intent/<primitive> message (our Intent or hri_actions_msgs').

    ``data`` holds ``hypothesis``, ``acceptable`` (the values each parameter of that hypothesis
    accepts), ``chosen`` (the value to use per parameter) and ``note`` (why there is none).
    """
    return _intent_msg(intent, msg_type, intent_data(intent))


def intent_data(intent: Intent) -> str:
    """Return the intent's ``data``: its JSON with sorted keys."""
    data = {'hypothesis': intent.hypothesis, 'chosen': dict(intent.chosen),
            'acceptable': {name: list(values) for name, values in intent.acceptable.items()},
            'note': intent.note}
    return json.dumps(data, sort_keys=True)


def _intent_msg(intent: Intent, msg_type: Any, data: str) -> Any:
    return msg_type(action=intent.primitive, data=data, source=INTENT_SOURCE,
                    modality=INTENT_MODALITY, priority=INTENT_PRIORITY,
                    confidence=intent.confidence)


class IntentMessages:
    """
    The latched intent message of each primitive, rebuilt only where its intent changed.

    The same intent (the learner keeps one until the state changes, and most states keep the
    most probable hypothesis) gives the kept message; otherwise each parameter's JSON list of
    acceptable values is reused while its values are the same, and the whole ``data`` while
    every list and the rest are (a large value set's lists are nearly all of it: a new
    confidence then costs no copy). Every message equals what :func:`intent_msg` would build.
    """

    def __init__(self) -> None:
        #: Per (primitive, message type): the last message, by its intent.
        self._last: dict[tuple[str, Any], LastValue[Any]] = {}
        #: Per (primitive, parameter): the JSON entry of its last acceptable values.
        self._lists: dict[tuple[str, str], LastValue[str]] = {}
        #: Per primitive: the entries and the rest ``data`` was joined from, and ``data``.
        self._data_of: dict[str, tuple[list[str], str, str]] = {}

    def message(self, intent: Intent, msg_type: Any) -> Any:
        """Return the message of ``intent``: the kept one, or one built from kept parts."""
        kept = self._last.get((intent.primitive, msg_type))
        if kept is None:
            kept = self._last[intent.primitive, msg_type] = LastValue(equal)
        if kept.holds(intent):
            return kept.value
        return kept.keep(intent, _intent_msg(intent, msg_type, self._data(intent)))

    def _data(self, intent: Intent) -> str:
        """Return what :func:`intent_data` returns, each unchanged acceptable list reused."""
        entries = []
        for name in sorted(intent.acceptable):
            values = tuple(intent.acceptable[name])
            kept = self._lists.get((intent.primitive, name))
            if kept is None:
                kept = self._lists[intent.primitive, name] = LastValue(equal)
            entries.append(kept.value if kept.holds(values) else kept.keep(   # kept whole
                values, f'{json.dumps(name)}: {json.dumps(list(values))}'))
        rest = (f'}}, "chosen": {json.dumps(dict(intent.chosen), sort_keys=True)}, '
                f'"hypothesis": {json.dumps(intent.hypothesis)}, '
                f'"note": {json.dumps(intent.note)}}}')
        joined = self._data_of.get(intent.primitive)
        if joined is not None and joined[1] == rest and len(joined[0]) == len(entries) and all(
                old is new for old, new in zip(joined[0], entries)):
            return joined[2]
        parts = ['{"acceptable": {']
        for entry in entries:
            parts += (entry, ', ')
        if entries:
            parts.pop()   # no comma after the last entry
        parts.append(rest)
        data = ''.join(parts)   # one copy of a large value set's lists, not one per entry
        self._data_of[intent.primitive] = (entries, rest, data)
        return data
