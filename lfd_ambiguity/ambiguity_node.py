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

import sys
from typing import Optional

from lfd_ambiguity_msgs.msg import Ambiguity as AmbiguityMsg, Demonstration
from lfd_ambiguity_msgs.srv import ChooseParameters
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .conversion import ambiguity_msg, fill_choice, pairs
from .core import (ConfigError, DemonstrationError, LfdError, primitives_config, SpaceReport,
                   TeachingSession)
from .parameters import declare_primitives, NODE_PARAMETERS, ParameterGuard
from .spinning import spin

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
        self.parameters = ParameterGuard(self)
        settings = self.parameters.declare_all(NODE_PARAMETERS)
        self.executor_kind: str = settings['executor']
        self._log_accepted = settings['demonstration_log'] == 'all'
        self._max_decimal_digits: int = settings['max_decimal_digits']
        self.session = TeachingSession(primitives_config(
            declare_primitives(self, self.parameters)))
        #: Per primitive: the last report's unchanging parts and the message built from them.
        self._messages: dict[str, tuple[object, object, AmbiguityMsg]] = {}
        self._ambiguity_publishers = {
            name: self.create_publisher(AmbiguityMsg, f'ambiguity/{name}', AMBIGUITY_QOS)
            for name in self.session.primitives}
        self.create_subscription(Demonstration, 'demonstrations', self._on_demonstration,
                                 DEMONSTRATION_QOS)
        self.create_service(ChooseParameters, 'choose_parameters', self._on_choose)
        self._publish_all()
        self.parameters.on_change('demonstration_log', self._set_demonstration_log)
        self.parameters.on_change('max_decimal_digits', self._set_max_decimal_digits)
        self.get_logger().info('learning ' + ', '.join(
            f'{r.primitive} ({r.space_kind}, ambiguity {r.ambiguity})'
            for r in map(self.session.report, self.session.primitives)))

    def _publish(self, report: SpaceReport) -> None:
        # A demonstration that changes no cart set leaves the report's ambiguity and cart
        # sets the same objects: then only the count and the stamp of the message change.
        cached = self._messages.get(report.primitive)
        if cached is not None and cached[0] is report.ambiguity \
                and cached[1] is report.cart_sets:
            msg = cached[2]
            msg.demonstrations = report.demonstrations
            msg.stamp = self.get_clock().now().to_msg()
        else:
            msg = ambiguity_msg(report, self.get_clock().now().to_msg(),
                                self._max_decimal_digits)
            self._messages[report.primitive] = (report.ambiguity, report.cart_sets, msg)
        self._ambiguity_publishers[report.primitive].publish(msg)

    def _publish_all(self) -> None:
        for name in self.session.primitives:
            self._publish(self.session.report(name))

    def _set_demonstration_log(self, value: str) -> None:
        self._log_accepted = value == 'all'

    def _set_max_decimal_digits(self, value: int) -> None:
        self._max_decimal_digits = value
        self._messages.clear()
        self._publish_all()

    def _on_demonstration(self, msg: Demonstration) -> None:
        try:
            report = self.session.demonstrate(msg.primitive, pairs(msg.parameters))
        except LfdError as error:
            self.get_logger().warning(f'refused demonstration {msg.id!r}: {error}')
            return
        self._publish(report)
        if self._log_accepted:
            self.get_logger().info(f'accepted demonstration {msg.id!r}: {report.primitive} '
                                   f'ambiguity {report.ambiguity}')

    def _on_choose(self, request: ChooseParameters.Request,
                   response: ChooseParameters.Response) -> ChooseParameters.Response:
        try:
            if not (request.candidate_parameters or request.candidate_values):
                choice = self.session.choose(
                    request.primitive, [pairs(c.parameters) for c in request.candidates])
            elif request.candidates:
                raise self.session.refuse(DemonstrationError(
                    'give candidates either as Instance[] or in the compact form '
                    '(candidate_parameters, candidate_values), not both', 'mixed_candidates'))
            else:
                choice = self.session.choose_rows(request.primitive,
                                                  request.candidate_parameters,
                                                  request.candidate_values)
        except LfdError as error:
            self.get_logger().warning(f'refused choose_parameters request: {error}')
            response.success = False
            response.message = str(error)
            response.chosen_candidate = -1
            return response
        fill_choice(response, choice)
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
        spin(node, node.executor_kind)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
