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
:mod:`lfd_ambiguity.core`. Every entity it has (publishers, subscriptions, services, the
diagnostics timer) is created from one table, :meth:`AmbiguityNode.entities`, on the names,
types and QoS of :mod:`.interfaces`; every callback is a pure handler of :mod:`.message_handlers`.
"""

from dataclasses import dataclass
import os
import sys
from typing import Any, Callable, Optional

from lfd_ambiguity_msgs.msg import Demonstration, Feedback
import rclpy
from rclpy.node import Node
from rclpy.publisher import Publisher

from . import message_handlers
from .conversion import AmbiguityMessages
from .diagnostics import diagnostic_array
from .interfaces import (ambiguity_topic, CHOOSE_PARAMETERS, DEMONSTRATIONS, DIAGNOSTICS,
                         EXPLAIN_HYPOTHESES, FEEDBACK, GIVE_FEEDBACK, Interface, RESET,
                         SUGGEST_DEMONSTRATION)
from .message_handlers import Outcome
from .parameters import declare_primitives, NODE_PARAMETERS, ParameterGuard
from .spinning import spin_until_shutdown
from ..core import (ConfigError, Journal, JournalError, primitives_config, SpaceReport,
                    TeachingSession)

#: Most demonstrations taken and journaled in one commit (bounds the latency of the first).
MAX_BURST = 256

PUBLISHER, SUBSCRIPTION, SERVICE, TIMER = 'publisher', 'subscription', 'service', 'timer'
#: A service's pure handler: fills the response, returns what to log and publish.
ServiceHandler = Callable[[TeachingSession, Any, Any], Outcome]


@dataclass(frozen=True)
class Entity:
    """One entity of the node: its role, its interface (none for a timer) and its callback."""

    role: str
    interface: Optional[Interface] = None
    callback: Optional[Callable[..., Any]] = None
    period: float = 0.0

    @property
    def key(self) -> str:
        """Name the entity by its interface (a timer by its role)."""
        return self.interface.name if self.interface is not None else self.role


class AmbiguityNode(Node):
    """Learns the teacher's intention per primitive and publishes the ambiguity left."""

    def __init__(self, **kwargs) -> None:
        super().__init__('ambiguity_node', **kwargs)
        self.parameters = ParameterGuard(self)
        settings = self.parameters.declare_all(NODE_PARAMETERS)
        self.executor_kind: str = settings['executor']
        self._log_accepted = settings['demonstration_log'] == 'all'
        self._max_decimal_digits: int = settings['max_decimal_digits']
        configs = primitives_config(declare_primitives(self, self.parameters))
        journal_path = os.path.expanduser(settings['journal_path'])
        journal = Journal(journal_path) if journal_path else None
        try:
            # Replays the journal: the state every subscriber saw before a crash.
            self.session = TeachingSession(configs, journal,
                                           choose_strategy=settings['choose_strategy'])
        except BaseException:
            if journal is not None:
                journal.close()
            raise
        self._messages = AmbiguityMessages()
        created = {entity.key: self._create(entity)
                   for entity in self.entities(settings['diagnostics_period'])}
        self._ambiguity_publishers: dict[str, Publisher] = {
            name: created[ambiguity_topic(name).name] for name in self.session.primitives}
        self._demonstrations = created[DEMONSTRATIONS.name]
        self._diagnostics = created[DIAGNOSTICS.name]
        if journal is None:
            self.get_logger().warning('journal disabled (journal_path is empty): what is '
                                      'learned is lost when the node stops')
        else:
            self.get_logger().info(f'journal {journal.path}: replayed {self.session.replayed} '
                                   'events')
        self._publish_all()
        self.parameters.on_change('demonstration_log', self._set_demonstration_log)
        self.parameters.on_change('max_decimal_digits', self._set_max_decimal_digits)
        self.parameters.on_change('choose_strategy', self._set_choose_strategy)
        self.get_logger().info('learning ' + ', '.join(
            f'{r.primitive} ({r.space_kind}, demonstrations {r.demonstrations}, '
            f'ambiguity {r.ambiguity})'
            for r in map(self.session.report, self.session.primitives)))

    def entities(self, diagnostics_period: float) -> tuple[Entity, ...]:
        """Return the table of every entity the node has, in creation order."""
        handlers = message_handlers
        timer = Entity(TIMER, callback=self.publish_diagnostics, period=diagnostics_period)
        return (
            *(Entity(PUBLISHER, ambiguity_topic(name)) for name in self.session.primitives),
            Entity(PUBLISHER, DIAGNOSTICS),
            Entity(SUBSCRIPTION, DEMONSTRATIONS, self._on_demonstration),
            Entity(SUBSCRIPTION, FEEDBACK, self._on_feedback),
            Entity(SERVICE, CHOOSE_PARAMETERS, self._served(handlers.on_choose)),
            Entity(SERVICE, RESET, self._served(handlers.on_reset)),
            Entity(SERVICE, GIVE_FEEDBACK, self._served(
                lambda session, request, response: handlers.on_give_feedback(
                    session, request, response, self.get_clock().now().to_msg()))),
            Entity(SERVICE, EXPLAIN_HYPOTHESES, self._served(handlers.on_explain)),
            Entity(SERVICE, SUGGEST_DEMONSTRATION, self._served(handlers.on_suggest)),
            *((timer,) if diagnostics_period > 0 else ()),   # 0 disables /diagnostics
        )

    def _create(self, entity: Entity) -> Any:
        """Create one entity of the table on this node."""
        interface = entity.interface
        if entity.role == PUBLISHER:
            return self.create_publisher(interface.type_, interface.name, interface.qos)
        if entity.role == SUBSCRIPTION:
            return self.create_subscription(interface.type_, interface.name, entity.callback,
                                            interface.qos)
        if entity.role == SERVICE:
            return self.create_service(interface.type_, interface.name, entity.callback)
        return self.create_timer(entity.period, entity.callback)

    def _served(self, handler: ServiceHandler) -> Callable[[Any, Any], Any]:
        """Make a service callback of a pure handler: it fills, the node logs and publishes."""
        def serve(request: Any, response: Any) -> Any:
            self._handled(handler(self.session, request, response))
            return response
        return serve

    def _publish(self, report: SpaceReport) -> None:
        self._send(self._ambiguity_publishers[report.primitive], self._messages.message(
            report, self.get_clock().now().to_msg(), self._max_decimal_digits))

    def _send(self, publisher: Publisher, msg: Any) -> None:
        """
        Publish, unless rclpy shut down under a callback still running (Ctrl-C).

        A publisher is invalid once its context is; what the state counts is already
        journaled, and the next start publishes it latched.
        """
        try:
            publisher.publish(msg)
        except RuntimeError:   # rclpy's RCLError: 'publisher's context is invalid'
            if self.context.ok():
                raise

    def _publish_all(self) -> None:
        for name in self.session.primitives:
            self._publish(self.session.report(name))

    def _set_demonstration_log(self, value: str) -> None:
        self._log_accepted = value == 'all'

    def _set_max_decimal_digits(self, value: int) -> None:
        self._max_decimal_digits = value
        self._publish_all()

    def _set_choose_strategy(self, value: str) -> None:
        self.session.choose_strategy = value

    def _handled(self, outcome: Outcome) -> None:
        # One call site per severity: rclpy refuses a call site whose severity changes.
        logger = self.get_logger()
        if outcome.level == 'warning':
            logger.warning(outcome.text)
        elif outcome.level == 'info':
            logger.info(outcome.text)
        else:
            logger.debug(outcome.text)
        if outcome.report is not None:
            self._publish(outcome.report)   # only after the journal committed the event

    def _on_demonstration(self, msg: Demonstration) -> None:
        # Group commit: take what the subscription already holds, journal it in one commit.
        burst = [msg]
        subscription = self._demonstrations
        while len(burst) < MAX_BURST:
            with subscription.handle:
                taken = subscription.handle.take_message(subscription.msg_type, False)
            if taken is None:
                break
            burst.append(taken[0])
        for outcome in message_handlers.on_demonstrations(self.session, burst,
                                                          self._log_accepted):
            self._handled(outcome)

    def _on_feedback(self, msg: Feedback) -> None:
        self._handled(message_handlers.on_feedback(self.session, msg))

    def publish_diagnostics(self) -> None:
        """Publish counters and journal health on /diagnostics."""
        self._send(self._diagnostics, diagnostic_array(
            self.session, self.get_name(), self.get_clock().now().to_msg()))

    def destroy_node(self) -> None:
        """Close the journal (releasing its lock) with the node."""
        self.session.close()
        super().destroy_node()


def main(args: Optional[list[str]] = None) -> int:
    """Run the node until shut down; a configuration or journal error exits 2, clearly."""
    try:
        rclpy.init(args=args)
    except RuntimeError as error:   # rcl's RCLError, e.g. a params file that is not YAML
        print(f'ambiguity_node: cannot start: {error}', file=sys.stderr)
        return 2
    try:
        node = AmbiguityNode()
    except (ConfigError, JournalError) as error:
        what = 'journal error' if isinstance(error, JournalError) else 'configuration error'
        print(f'ambiguity_node: {what}: {error}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    except KeyboardInterrupt:      # Ctrl-C while starting (e.g. during a long replay)
        rclpy.try_shutdown()
        return 0
    return spin_until_shutdown(node, node.executor_kind)


if __name__ == '__main__':
    sys.exit(main())
