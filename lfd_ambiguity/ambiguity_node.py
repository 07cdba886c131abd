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
The ROS 2 node: demonstrations in, latched ambiguity out, choose_parameters on request.

A thin adapter: it validates nothing itself, it translates messages and delegates to
:mod:`lfd_ambiguity.core`.
"""

from collections import Counter
import sys
from typing import Optional

from lfd_ambiguity_msgs.msg import Ambiguity as AmbiguityMsg, Demonstration
from lfd_ambiguity_msgs.srv import ChooseParameters
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .conversion import ambiguity_msg, fill_choice, pairs
from .core import choose, ConfigError, IntentionLearner, LfdError, primitives_config
from .parameters import declare_primitives

#: Demonstrations must not be dropped: a bare relay with KEEP_LAST(1000) lost most of a
#: 5 000-message burst here, KEEP_ALL none.
DEMONSTRATION_QOS = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                               reliability=ReliabilityPolicy.RELIABLE,
                               durability=DurabilityPolicy.VOLATILE)
#: Latched: a subscriber that joins late still gets each primitive's current state.
AMBIGUITY_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                           reliability=ReliabilityPolicy.RELIABLE,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL)


class AmbiguityNode(Node):
    """Learns the teacher's intention per primitive and publishes the ambiguity left."""

    def __init__(self, **kwargs) -> None:
        super().__init__('ambiguity_node', **kwargs)
        configs = primitives_config(declare_primitives(self))
        self.learners: dict[str, IntentionLearner] = {
            name: config.learner() for name, config in configs.items()}
        self.refused: Counter[str] = Counter()
        self.accepted = 0
        self._ambiguity_publishers = {
            name: self.create_publisher(AmbiguityMsg, f'ambiguity/{name}', AMBIGUITY_QOS)
            for name in self.learners}
        self.create_subscription(Demonstration, 'demonstrations', self._on_demonstration,
                                 DEMONSTRATION_QOS)
        self.create_service(ChooseParameters, 'choose_parameters', self._on_choose)
        for name in self.learners:
            self._publish(name)
        self.get_logger().info(
            'learning ' + ', '.join(
                f'{n} ({l.report().space_kind}, ambiguity {l.report().ambiguity})'
                for n, l in self.learners.items()))

    def _publish(self, name: str) -> None:
        report = self.learners[name].report()
        self._ambiguity_publishers[name].publish(
            ambiguity_msg(report, self.get_clock().now().to_msg()))

    def _refuse(self, what: str, error: LfdError) -> None:
        self.refused[error.reason] += 1
        self.get_logger().warning(f'refused {what}: {error}')

    def _learner(self, name: str) -> IntentionLearner:
        learner = self.learners.get(name)
        if learner is None:
            raise LfdError(f'unknown primitive {name!r} (known: {", ".join(self.learners)})',
                           'unknown_primitive')
        return learner

    def _on_demonstration(self, msg: Demonstration) -> None:
        try:
            learner = self._learner(msg.primitive)
            learner.demonstrate(pairs(msg.parameters))
        except LfdError as error:
            self._refuse(f'demonstration {msg.id!r}', error)
            return
        self.accepted += 1
        self._publish(msg.primitive)

    def _on_choose(self, request: ChooseParameters.Request,
                   response: ChooseParameters.Response) -> ChooseParameters.Response:
        try:
            learner = self._learner(request.primitive)
            candidates = []
            for index, candidate in enumerate(request.candidates):
                try:
                    candidates.append(learner.primitive.instance(pairs(candidate.parameters)))
                except LfdError as error:
                    raise LfdError(f'candidate {index}: {error}', error.reason) from None
        except LfdError as error:
            self._refuse('choose_parameters request', error)
            response.success = False
            response.message = str(error)
            response.chosen_candidate = -1
            return response
        fill_choice(response, choose(learner.space, candidates))
        return response


def main(args: Optional[list[str]] = None) -> int:
    """Run the node until shut down; a configuration error exits 2 with a clear message."""
    rclpy.init(args=args)
    try:
        node = AmbiguityNode()
    except ConfigError as error:
        print(f'ambiguity_node: configuration error: {error}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
