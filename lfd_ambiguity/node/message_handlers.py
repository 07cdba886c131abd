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

Every callback of the node (the demonstrations and feedback topics, all services) is one of
these pure handlers: it fills the response, if any, and returns an :class:`Outcome`; the node
only logs the line and publishes the state. So they can be driven (and fuzzed) directly with
generated messages. Deciding (counting, refusing, ids) is the session's; filling is conversion's.
"""

from dataclasses import dataclass
import time
from typing import Callable, Optional, Sequence

from builtin_interfaces.msg import Time
from lfd_ambiguity_msgs.msg import Demonstration, Feedback
from lfd_ambiguity_msgs.srv import (ChooseParameters, ExplainHypotheses, GiveFeedback, Reset,
                                    SuggestDemonstration)

from .conversion import (ambiguity_msg, demonstration_event, feedback_event, fill_choice,
                         fill_explanations, fill_suggestions, pairs)
from ..core import Applied, LfdError, SpaceReport, TeachingSession

#: Longest refusal text a log line carries: the core's messages are short, a peer's text is not.
MAX_LOGGED = 600
#: Seconds between two log lines of one kind of refusal; the others are counted.
REFUSAL_LOG_PERIOD = 1.0


@dataclass(frozen=True)
class Outcome:
    """
    What to log (at ``level``) and, when the state changed, what to publish.

    ``line`` is the text or a function that builds it, called only if the line is logged (an
    accepted demonstration's line at debug costs nothing). ``refusal`` names a refusal's kind,
    (what was refused, reason code), by which :class:`RefusalLog` limits its lines.
    """

    level: str
    line: str | Callable[[], str]
    report: Optional[SpaceReport] = None
    refusal: Optional[tuple[str, str]] = None

    @property
    def text(self) -> str:
        """Return the line to log, built now if it was deferred."""
        return self.line() if callable(self.line) else self.line


def shown(text: str, limit: int = 80) -> str:
    """Quote untrusted text for a log line, cut to ``limit`` characters."""
    if len(text) <= limit:
        return repr(text)
    return f'{text[:limit]!r}... ({len(text)} characters)'


def clipped(text: str, limit: int = MAX_LOGGED) -> str:
    """Cut a refusal's text to ``limit`` characters for a log line, saying how long it was."""
    if len(text) <= limit:
        return text
    return f'{text[:limit]}... ({len(text)} characters)'


def refused(what: str, error: LfdError, subject: str = '') -> Outcome:
    """Describe a refusal of one ``what`` (``subject`` names it, quoted): a warning by reason."""
    return Outcome('warning', f'refused {what}{subject}: {clipped(str(error))}',
                   refusal=(what, error.reason))


class RefusalLog:
    """
    One warning line per kind of refusal per period; the others are counted, not logged.

    A flood of bad input would otherwise write a line per message (gigabytes an hour): the
    next line of a kind says how many were held back, ``(and N more like it)``, and
    :meth:`overdue` says it for a kind that went quiet. /diagnostics counts every one.
    """

    def __init__(self, period: float = REFUSAL_LOG_PERIOD,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.period = period
        self._clock = clock
        self._last: dict[tuple[str, str], float] = {}
        self._held: dict[tuple[str, str], int] = {}

    def line(self, outcome: Outcome) -> Optional[str]:
        """Return the line to log for a refusal now, or None to hold it back (counted)."""
        kind = outcome.refusal
        now = self._clock()
        last = self._last.get(kind)
        if last is not None and now - last < self.period:
            self._held[kind] = self._held.get(kind, 0) + 1
            return None
        self._last[kind] = now
        held = self._held.pop(kind, 0)
        return outcome.text + (f' (and {held} more like it)' if held else '')

    def said(self, kind: tuple[str, str]) -> None:
        """Start a kind's period again once its line is written, so stamps keep a period apart."""
        self._last[kind] = self._clock()

    def overdue(self) -> list[str]:
        """Say the refusals held back of every kind whose period has passed since its line."""
        if not self._held:
            return []
        now = self._clock()
        lines = []
        for kind, held in list(self._held.items()):
            if now - self._last[kind] >= self.period:
                del self._held[kind]
                self._last[kind] = now
                what, reason = kind
                lines.append(f'refused {what}: {held} more like the last one ({reason}); '
                             f'/diagnostics counts every one as refused.{reason}')
        return lines


def _demonstrated(msg: Demonstration, result: Applied | LfdError, log_accepted: bool,
                  after: str = '') -> Outcome:
    """Describe what became of one demonstration message; ``after`` ends an accepted line."""
    if isinstance(result, LfdError):
        return refused('demonstration', result, f' {shown(msg.id)}')
    if result.duplicate:   # a re-send is routine; /diagnostics counts it as duplicate
        return Outcome('debug', lambda: f'duplicate demonstration {shown(msg.id)} ignored: '
                                        'already applied')
    report = result.report
    return Outcome('info' if log_accepted else 'debug',
                   lambda: f'accepted demonstration {shown(msg.id)} (journaled as event '
                           f'#{result.sequence}): {report.primitive} ambiguity '
                           f'{report.ambiguity}{after}', report)


def on_demonstration(session: TeachingSession, msg: Demonstration,
                     log_accepted: bool = False) -> Outcome:
    """
    Apply one demonstration message: journaled and applied, a duplicate, or refused.

    An accepted one is logged at info when ``log_accepted`` (demonstration_log: all).
    """
    try:
        result = session.apply(demonstration_event(msg))
    except LfdError as error:   # not kept: its traceback would hold the message in a cycle
        return _demonstrated(msg, error, log_accepted)
    return _demonstrated(msg, result, log_accepted)


def on_demonstrations(session: TeachingSession, msgs: Sequence[Demonstration],
                      log_accepted: bool = False) -> list[Outcome]:
    """
    Apply a burst of demonstration messages with one journal commit; one Outcome per message.

    Only the last accepted one of each primitive carries the state to publish (the latched
    topic keeps one state): it is the state after the whole burst, which counts every one.
    """
    results = session.apply_many([demonstration_event(m) for m in msgs])
    after = f' after its burst of {len(msgs)}'
    if len(msgs) == 1:   # one message: it carries its state (no later one to defer to)
        return [_demonstrated(msgs[0], results[0], log_accepted, after)]
    outcomes = [_demonstrated(msg, result, log_accepted, after)
                for msg, result in zip(msgs, results)]
    latest = {o.report.primitive: index for index, o in enumerate(outcomes)
              if o.report is not None}
    keep = set(latest.values())
    return [o if o.report is None or index in keep else Outcome(o.level, o.line)
            for index, o in enumerate(outcomes)]


def on_feedback(session: TeachingSession, msg: Feedback) -> Outcome:
    """Apply one verdict of the feedback topic: journaled and applied, a duplicate, or refused."""
    verdict = 'right' if msg.correct else 'wrong'
    try:
        applied = session.apply(feedback_event(msg))
    except LfdError as error:
        return refused('feedback', error, f' {shown(msg.id)}')
    if applied.duplicate:
        return Outcome('debug', lambda: f'duplicate feedback {shown(msg.id)} ignored: '
                                        'already applied')
    return Outcome('debug', lambda: f'feedback {shown(msg.id)} ({verdict}) journaled as event '
                                    f'#{applied.sequence}', applied.report)


def on_give_feedback(session: TeachingSession, request: GiveFeedback.Request,
                     response: GiveFeedback.Response, stamp: Time) -> Outcome:
    """Apply a verdict given through the service; the response carries the resulting state."""
    verdict = 'right' if request.correct else 'wrong'
    try:
        applied = session.give_feedback(request.primitive, pairs(request.parameters),
                                        bool(request.correct), request.id or None)
    except LfdError as error:
        response.success = False
        response.message = str(error)
        if request.primitive in session.primitives:
            response.state = ambiguity_msg(session.report(request.primitive), stamp)
        return refused('give_feedback request', error)
    response.success = True
    response.state = ambiguity_msg(applied.report, stamp)
    if applied.duplicate:
        response.message = f'feedback {shown(request.id)} was already applied; nothing changed'
        return Outcome('debug', response.message)
    response.message = (f'{applied.report.primitive}: attempt marked {verdict}; ambiguity now '
                        f'{applied.report.ambiguity}')
    return Outcome('info', f'{response.message} (journaled as event #{applied.sequence})',
                   applied.report)


def on_choose(session: TeachingSession, request: ChooseParameters.Request,
              response: ChooseParameters.Response) -> Outcome:
    """Fill a choose_parameters response; a bad request gets success false and the reason."""
    try:
        choice = session.choose(request.primitive,
                                [pairs(c.parameters) for c in request.candidates],
                                request.strategy, request.candidate_parameters,
                                request.candidate_values)
    except LfdError as error:
        response.success = False
        response.message = str(error)
        response.chosen_candidate = -1
        response.strategy = request.strategy
        return refused('choose_parameters request', error)
    fill_choice(response, choice)
    return Outcome('debug', lambda: f'choose_parameters {shown(request.primitive)}: '
                                    f'{choice.message}')


def on_reset(session: TeachingSession, request: Reset.Request,
             response: Reset.Response) -> Outcome:
    """Reset one primitive (journaled); an empty id means the request is not deduplicated."""
    try:
        applied = session.reset(request.primitive, request.id or None)
    except LfdError as error:
        response.success = False
        response.message = str(error)
        return refused('reset request', error)
    response.success = True
    response.duplicate = applied.duplicate
    if applied.duplicate:
        response.message = f'reset {shown(request.id)} was already applied; nothing changed'
        return Outcome('info', response.message)
    response.demonstrations_cleared = applied.demonstrations_cleared
    response.message = (f'{request.primitive}: forgot {applied.demonstrations_cleared} '
                        f'demonstration(s); ambiguity {applied.report.ambiguity}')
    return Outcome('info', f'reset {response.message} (journaled as event '
                           f'#{applied.sequence})', applied.report)


def on_explain(session: TeachingSession, request: ExplainHypotheses.Request,
               response: ExplainHypotheses.Response) -> Outcome:
    """Fill an explain_hypotheses response: the most probable hypotheses with phrases."""
    try:
        result = session.explain(request.primitive, request.top_n, pairs(request.containing))
    except LfdError as error:
        response.success = False
        response.message = str(error)
        return refused('explain_hypotheses request', error)
    fill_explanations(response, result, session.report(request.primitive),
                      session.parameter_names(request.primitive))
    return Outcome('debug', f'explain_hypotheses {shown(request.primitive)}: '
                            f'{response.message}')


def on_suggest(session: TeachingSession, request: SuggestDemonstration.Request,
               response: SuggestDemonstration.Response) -> Outcome:
    """Fill a suggest_demonstration response: what to show next, ranked by expected effect."""
    try:
        result = session.suggest(request.primitive,
                                 [pairs(c.parameters) for c in request.candidates],
                                 request.criterion)
    except LfdError as error:
        response.success = False
        response.message = str(error)
        response.best = -1
        return refused('suggest_demonstration request', error)
    fill_suggestions(response, result, session.parameter_names(request.primitive))
    return Outcome('debug', f'suggest_demonstration {shown(request.primitive)}: '
                            f'{response.message}')
