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
The node's interfaces for acting under ambiguity: teacher feedback, explanations, suggestions.

A thin adapter like the rest of the node: it translates messages and delegates to the
TeachingSession; every verdict goes through the session's journaled event path (message_handlers).
"""

from fractions import Fraction
from typing import Callable, Optional, Sequence

from lfd_ambiguity_msgs.msg import (Feedback, HypothesisExplanation, ParameterSet,
                                    SuggestedDemonstration)
from lfd_ambiguity_msgs.srv import ExplainHypotheses, GiveFeedback, SuggestDemonstration
from rclpy.node import Node

from . import message_handlers
from .conversion import instance_msg, pairs
from .interfaces import FEEDBACK_QOS
from ..core import LfdError, SpaceReport, TeachingSession
from ..core.acting.explanations import Explanations
from ..core.acting.suggestions import Suggestions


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


class ActingInterfaces:
    """The feedback topic and the give_feedback, explain and suggest services of a node."""

    def __init__(self, node: Node, session: TeachingSession,
                 handled: Callable[[message_handlers.Outcome], None]) -> None:
        self.node = node
        self.session = session
        self.handled = handled   # logs an outcome and publishes its state, as the node does
        node.create_subscription(Feedback, 'feedback', self._on_feedback, FEEDBACK_QOS)
        node.create_service(GiveFeedback, 'give_feedback', self._on_give_feedback)
        node.create_service(ExplainHypotheses, 'explain_hypotheses', self._on_explain)
        node.create_service(SuggestDemonstration, 'suggest_demonstration', self._on_suggest)

    def _refused(self, what: str, error: LfdError) -> str:
        self.node.get_logger().warning(f'refused {what}: {error}')
        return str(error)

    def _on_feedback(self, msg: Feedback) -> None:
        self.handled(message_handlers.on_feedback(self.session, msg))

    def _on_give_feedback(self, request: GiveFeedback.Request,
                          response: GiveFeedback.Response) -> GiveFeedback.Response:
        self.handled(message_handlers.on_give_feedback(
            self.session, request, response, self.node.get_clock().now().to_msg()))
        return response

    def _on_explain(self, request: ExplainHypotheses.Request,
                    response: ExplainHypotheses.Response) -> ExplainHypotheses.Response:
        try:
            result = self.session.explain(request.primitive, request.top_n,
                                          pairs(request.containing))
        except LfdError as error:
            response.success = False
            response.message = self._refused('explain_hypotheses request', error)
            return response
        learner = self.session.learner(request.primitive)
        fill_explanations(response, result, learner.report(), learner.primitive.parameters)
        return response

    def _on_suggest(self, request: SuggestDemonstration.Request,
                    response: SuggestDemonstration.Response) -> SuggestDemonstration.Response:
        try:
            result = self.session.suggest(request.primitive,
                                          [pairs(c.parameters) for c in request.candidates],
                                          request.criterion)
        except LfdError as error:
            response.success = False
            response.message = self._refused('suggest_demonstration request', error)
            response.best = -1
            return response
        fill_suggestions(response, result, self.session.learner(request.primitive)
                         .primitive.parameters)
        return response
