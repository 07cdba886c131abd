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
What the node does with each incoming message, without rclpy: translate, delegate, describe.

The node's callbacks only log the returned line and publish the returned state, so these
functions can be driven (and fuzzed) directly with generated messages.
"""

from dataclasses import dataclass
from typing import Optional, Sequence
import uuid

from builtin_interfaces.msg import Time
from lfd_ambiguity_msgs.msg import Demonstration, Feedback
from lfd_ambiguity_msgs.srv import ChooseParameters, GiveFeedback, Reset

from .conversion import ambiguity_msg, fill_choice, pairs
from ..core import (DEMONSTRATION, DemonstrationError, Event, FEEDBACK, LfdError, SpaceReport,
                    TeachingSession)


@dataclass(frozen=True)
class Outcome:
    """What to log (at ``level``) and, when the state changed, what to publish."""

    level: str
    text: str
    report: Optional[SpaceReport] = None


def shown(text: str, limit: int = 80) -> str:
    """Quote untrusted text for a log line, cut to ``limit`` characters."""
    if len(text) <= limit:
        return repr(text)
    return f'{text[:limit]!r}... ({len(text)} characters)'


def on_demonstration(session: TeachingSession, msg: Demonstration,
                     log_accepted: bool = False) -> Outcome:
    """
    Apply one demonstration message: journaled and applied, a duplicate, or refused.

    An accepted one is logged at info when ``log_accepted`` (demonstration_log: all).
    """
    try:
        applied = session.apply(Event(DEMONSTRATION, msg.primitive, msg.id,
                                      {'parameters': pairs(msg.parameters)}))
    except LfdError as error:
        return Outcome('warning', f'refused demonstration {shown(msg.id)}: {error}')
    if applied.duplicate:
        return Outcome('info', f'duplicate demonstration {shown(msg.id)} ignored: '
                               'already applied')
    return Outcome('info' if log_accepted else 'debug',
                   f'accepted demonstration {shown(msg.id)} (journaled as event '
                   f'#{applied.sequence}): {applied.report.primitive} ambiguity '
                   f'{applied.report.ambiguity}', applied.report)


def on_demonstrations(session: TeachingSession, msgs: Sequence[Demonstration],
                      log_accepted: bool = False) -> list[Outcome]:
    """
    Apply a burst of demonstration messages with one journal commit; one Outcome per message.

    Only the last accepted one of each primitive carries the state to publish (the latched
    topic keeps one state): it is the state after the whole burst, which counts every one.
    """
    results = session.apply_many([Event(DEMONSTRATION, m.primitive, m.id,
                                        {'parameters': pairs(m.parameters)}) for m in msgs])
    outcomes = []
    last: dict[str, int] = {}
    for msg, result in zip(msgs, results):
        if isinstance(result, LfdError):
            outcomes.append(Outcome('warning', f'refused demonstration {shown(msg.id)}: '
                                               f'{result}'))
        elif result.duplicate:
            outcomes.append(Outcome('info', f'duplicate demonstration {shown(msg.id)} '
                                            'ignored: already applied'))
        else:
            last[result.report.primitive] = len(outcomes)
            outcomes.append(Outcome('info' if log_accepted else 'debug',
                                    f'accepted demonstration {shown(msg.id)} (journaled as '
                                    f'event #{result.sequence}): {result.report.primitive} '
                                    f'ambiguity {result.report.ambiguity} after its burst of '
                                    f'{len(msgs)}', result.report))
    latest = set(last.values())
    return [o if o.report is None or index in latest else Outcome(o.level, o.text)
            for index, o in enumerate(outcomes)]


def on_feedback(session: TeachingSession, msg: Feedback) -> Outcome:
    """Apply one verdict of the feedback topic: journaled and applied, a duplicate, or refused."""
    verdict = 'right' if msg.correct else 'wrong'
    try:
        applied = session.apply(Event(FEEDBACK, msg.primitive, msg.id,
                                      {'parameters': pairs(msg.parameters),
                                       'correct': bool(msg.correct)}))
    except LfdError as error:
        return Outcome('warning', f'refused feedback {shown(msg.id)}: {error}')
    if applied.duplicate:
        return Outcome('info', f'duplicate feedback {shown(msg.id)} ignored: already applied')
    return Outcome('debug', f'feedback {shown(msg.id)} ({verdict}) journaled as event '
                            f'#{applied.sequence}', applied.report)


def on_give_feedback(session: TeachingSession, request: GiveFeedback.Request,
                     response: GiveFeedback.Response, stamp: Time) -> Outcome:
    """Apply a verdict given through the service; the response carries the resulting state."""
    verdict = 'right' if request.correct else 'wrong'
    try:
        applied = session.apply(Event(FEEDBACK, request.primitive,
                                      request.id or f'anonymous:{uuid.uuid4().hex}',
                                      {'parameters': pairs(request.parameters),
                                       'correct': bool(request.correct)}))
    except LfdError as error:
        response.success = False
        response.message = str(error)
        if request.primitive in session.primitives:
            response.state = ambiguity_msg(session.report(request.primitive), stamp)
        return Outcome('warning', f'refused give_feedback request: {error}')
    response.success = True
    response.state = ambiguity_msg(applied.report, stamp)
    if applied.duplicate:
        response.message = f'feedback {shown(request.id)} was already applied; nothing changed'
        return Outcome('info', response.message)
    response.message = (f'{applied.report.primitive}: attempt marked {verdict}; ambiguity now '
                        f'{applied.report.ambiguity}')
    return Outcome('info', f'{response.message} (journaled as event #{applied.sequence})',
                   applied.report)


def on_choose(session: TeachingSession, request: ChooseParameters.Request,
              response: ChooseParameters.Response) -> Outcome:
    """Fill a choose_parameters response; a bad request gets success false and the reason."""
    try:
        if not (request.candidate_parameters or request.candidate_values):
            choice = session.choose(request.primitive,
                                    [pairs(c.parameters) for c in request.candidates],
                                    request.strategy)
        elif request.candidates:
            session.tally['choose.received'] += 1
            session.tally['choose.refused'] += 1
            raise session.refuse(DemonstrationError(
                'give candidates either as Instance[] or in the compact form '
                '(candidate_parameters, candidate_values), not both', 'mixed_candidates'))
        else:
            choice = session.choose_rows(request.primitive, request.candidate_parameters,
                                         request.candidate_values, request.strategy)
    except LfdError as error:
        response.success = False
        response.message = str(error)
        response.chosen_candidate = -1
        response.strategy = request.strategy
        return Outcome('warning', f'refused choose_parameters request: {error}')
    fill_choice(response, choice)
    return Outcome('debug', f'choose_parameters {shown(request.primitive)}: {choice.message}')


def on_reset(session: TeachingSession, request: Reset.Request,
             response: Reset.Response) -> Outcome:
    """Reset one primitive (journaled); an empty id means the request is not deduplicated."""
    learner = session.learners.get(request.primitive)
    before = learner.demonstrations if learner is not None else 0
    try:
        applied = session.reset(request.primitive, request.id or None)
    except LfdError as error:
        response.success = False
        response.message = str(error)
        return Outcome('warning', f'refused reset request: {error}')
    response.success = True
    response.duplicate = applied.duplicate
    if applied.duplicate:
        response.message = f'reset {shown(request.id)} was already applied; nothing changed'
        return Outcome('info', response.message)
    response.demonstrations_cleared = before
    response.message = (f'{request.primitive}: forgot {before} demonstration(s); ambiguity '
                        f'{applied.report.ambiguity}')
    return Outcome('info', f'reset {response.message} (journaled as event '
                           f'#{applied.sequence})', applied.report)
