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

from lfd_ambiguity.node.interfaces import (EXPLAIN_HYPOTHESES, FEEDBACK, GIVE_FEEDBACK,
                                           SUGGEST_DEMONSTRATION)
from lfd_ambiguity_msgs.srv import (ChooseParameters, ExplainHypotheses, GiveFeedback,
                                    SuggestDemonstration)
from ros_peer import Peer


class ActingPeer(Peer):
    """What a teacher's feedback tool and a robot controller would do."""

    def __init__(self, primitives: Iterable[str] = ('grip',)) -> None:
        super().__init__(primitives)
        self.feedback_publisher = self.client.publisher(FEEDBACK)
        self.acting_clients = [self.client.service(s) for s in (
            GIVE_FEEDBACK, EXPLAIN_HYPOTHESES, SUGGEST_DEMONSTRATION)]
        self._verdicts = 0

    def wait_acting_ready(self, primitive: str = 'grip', timeout: float = 20.0):
        """Wait for the node, its feedback subscription and the three new services."""
        state = self.wait_ready(primitive, timeout)
        assert self.spin_until(lambda: self.feedback_publisher.get_subscription_count() > 0
                               and all(c.service_is_ready() for c in self.acting_clients),
                               timeout), 'acting interfaces did not come up'
        return state

    def publish_feedback(self, correct: bool, primitive: str = 'grip', **named: str) -> None:
        """Publish one verdict on the feedback topic."""
        self._verdicts += 1
        self.client.publish_feedback(primitive, named, correct, f'verdict-{self._verdicts}')

    def give_feedback(self, correct: bool, primitive: str = 'grip',
                      **named: str) -> GiveFeedback.Response:
        """Call give_feedback."""
        return self.client.give_feedback(primitive, named, correct, timeout=20.0)

    def choose_with(self, strategy: str, candidates: Iterable[dict] = (),
                    primitive: str = 'grip') -> ChooseParameters.Response:
        """Call choose_parameters with a strategy."""
        return self.client.choose(primitive, candidates, strategy, timeout=20.0)

    def explain(self, top_n: int, primitive: str = 'grip',
                **containing: str) -> ExplainHypotheses.Response:
        """Call explain_hypotheses."""
        return self.client.explain(primitive, top_n, containing, timeout=20.0)

    def suggest(self, candidates: Iterable[dict] = (), criterion: str = '',
                primitive: str = 'grip') -> SuggestDemonstration.Response:
        """Call suggest_demonstration."""
        return self.client.suggest(primitive, candidates, criterion, timeout=20.0)
