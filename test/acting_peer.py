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

"""A test peer that also gives feedback and asks for explanations and suggestions, over DDS."""

from typing import Iterable

from lfd_ambiguity.node.interfaces import FEEDBACK_QOS
from lfd_ambiguity_msgs.msg import Feedback, Instance
from lfd_ambiguity_msgs.srv import (ChooseParameters, ExplainHypotheses, GiveFeedback,
                                    SuggestDemonstration)
from ros_peer import Peer, values


class ActingPeer(Peer):
    """What a teacher's feedback tool and a robot controller would do."""

    def __init__(self, primitives: Iterable[str] = ('grip',)) -> None:
        super().__init__(primitives)
        self.feedback_publisher = self.create_publisher(Feedback, 'feedback', FEEDBACK_QOS)
        self.give_client = self.create_client(GiveFeedback, 'give_feedback')
        self.explain_client = self.create_client(ExplainHypotheses, 'explain_hypotheses')
        self.suggest_client = self.create_client(SuggestDemonstration, 'suggest_demonstration')
        self._verdicts = 0

    def wait_acting_ready(self, primitive: str = 'grip', timeout: float = 20.0):
        """Wait for the node, its feedback subscription and the three new services."""
        state = self.wait_ready(primitive, timeout)
        assert self.spin_until(lambda: self.feedback_publisher.get_subscription_count() > 0
                               and self.give_client.service_is_ready()
                               and self.explain_client.service_is_ready()
                               and self.suggest_client.service_is_ready(), timeout), \
            'acting interfaces did not come up'
        return state

    def publish_feedback(self, correct: bool, primitive: str = 'grip', **named: str) -> None:
        """Publish one verdict on the feedback topic."""
        self._verdicts += 1
        self.feedback_publisher.publish(Feedback(
            stamp=self.get_clock().now().to_msg(), id=f'verdict-{self._verdicts}',
            primitive=primitive, parameters=values(**named), correct=correct))

    def _call(self, client, request, timeout: float = 20.0):
        future = client.call_async(request)
        assert self.spin_until(future.done, timeout), f'{client.srv_name} did not answer'
        return future.result()

    def give_feedback(self, correct: bool, primitive: str = 'grip', **named: str):
        """Call give_feedback."""
        return self._call(self.give_client, GiveFeedback.Request(
            primitive=primitive, parameters=values(**named), correct=correct))

    def choose_with(self, strategy: str, candidates: Iterable[dict] = (),
                    primitive: str = 'grip') -> ChooseParameters.Response:
        """Call choose_parameters with a strategy."""
        return self._call(self.client, ChooseParameters.Request(
            primitive=primitive, strategy=strategy,
            candidates=[Instance(parameters=values(**c)) for c in candidates]))

    def explain(self, top_n: int, primitive: str = 'grip', **containing: str):
        """Call explain_hypotheses."""
        return self._call(self.explain_client, ExplainHypotheses.Request(
            primitive=primitive, top_n=top_n, containing=values(**containing)))

    def suggest(self, candidates: Iterable[dict] = (), criterion: str = '',
                primitive: str = 'grip'):
        """Call suggest_demonstration."""
        return self._call(self.suggest_client, SuggestDemonstration.Request(
            primitive=primitive, criterion=criterion,
            candidates=[Instance(parameters=values(**c)) for c in candidates]))
