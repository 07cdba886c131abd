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
The ROS 2 node: demonstrations in, latched ambiguity and intent out, choose_parameters on request.

A thin adapter: it validates nothing itself, it translates messages and delegates to
:mod:`lfd_ambiguity.core`. Every entity it has (publishers, subscriptions, services, the
diagnostics timer) is created from one table, :meth:`AmbiguityParts.entities`, on the names,
types and QoS of :mod:`.interfaces`; every callback is a pure handler of :mod:`.message_handlers`.
:class:`AmbiguityParts` is the one implementation of both executables: the plain node runs its
configure and activate at start, the managed one (:mod:`.lifecycle_node`) on each transition.
"""

from dataclasses import dataclass
from itertools import groupby
import sys
import time
from typing import Any, Callable, Iterable, Optional

from builtin_interfaces.msg import Time
from lfd_ambiguity_msgs.msg import Demonstration, Feedback
import rclpy
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.clock_type import ClockType
from rclpy.event_handler import EventHandler
from rclpy.exceptions import InvalidTopicNameException
from rclpy.logging import LoggingSeverity
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.validate_topic_name import validate_topic_name

from . import message_handlers
from .conversion import AmbiguityMessages, IntentMessages
from .diagnostics import diagnostic_array
from .interfaces import (ambiguity_topic, CHOOSE_PARAMETERS, demonstration_topic, DIAGNOSTICS,
                         EXPLAIN_HYPOTHESES, FEEDBACK, GIVE_FEEDBACK, intent_message_type,
                         intent_topic, Interface, RESET, SUGGEST_DEMONSTRATION)
from .memory import give_back_freed_memory, SIZE_REASONS, use_node_profiles
from .message_handlers import Outcome, RefusalLog
from .parameters import check_params_files, declare_primitives, NODE_PARAMETERS, ParameterGuard
from .spinning import release, spin_until_shutdown
from .stopping import leave, STOP, stoppable
from ..core import (ConfigError, DEMONSTRATION, Journal, JournalError, primitives_config,
                    SpaceReport, TeachingSession)
from ..core.persistence.journal import resolve_journal_path
from ..core.session import OUTCOMES

#: Most demonstrations taken and journaled in one commit (bounds the latency of the first).
MAX_BURST = 256
#: Most taken at once after a burst that was mostly refused: refusals share no commit, and a
#: short burst lets the services answer in between (a flood of bad input must not stall them).
REFUSED_BURST = 16
#: Seconds between two walks of the QoS event handlers (EventGate), and how long each lasts.
EVENT_PERIOD, EVENT_WINDOW = 1.0, 0.05
#: Most short bursts taken in one callback during a refusal flood, the waiting requests
#: answered after each: an executor wake-up (a new wait set) costs more than a short burst,
#: and the executor answers a service only after the subscriptions of its wake-up.
REFUSED_ROUNDS = 16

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
    name: str = ''

    @property
    def key(self) -> str:
        """Name the entity by its interface (a timer by its name)."""
        return self.interface.name if self.interface is not None else self.name


class IntakeGate(MutuallyExclusiveCallbackGroup):
    """
    The callback group of the demonstration and feedback subscriptions, open while active.

    Closed, the executor takes nothing from them: their readers hold one burst (the Fast DDS
    profile) and the peers' reliable writers keep the rest, so nothing is lost until activation.
    """

    def __init__(self) -> None:
        super().__init__()
        self.open = False

    def can_execute(self, entity: Any) -> bool:
        """Let the executor take from a subscription only while the gate is open."""
        return self.open and super().can_execute(entity)


class EventGate(MutuallyExclusiveCallbackGroup):
    """
    The callback group of the node's QoS event handlers, open for a moment each period.

    rclpy gives every publisher and subscription handlers (incompatible QoS, incompatible
    type) that the executor walks on each wake-up; their events wait in rcl until taken, so
    walking them once a period (EVENT_PERIOD) still logs every warning, at most that late.
    """

    def __init__(self, window: float = EVENT_WINDOW,
                 clock: Callable[[], float] = time.monotonic) -> None:
        super().__init__()
        self.window = window
        self._clock = clock
        self._until = 0.0

    def take(self, waitables: Iterable[Any]) -> int:
        """Move every QoS event handler among ``waitables`` into this group; return how many."""
        moved = 0
        for waitable in waitables:
            if isinstance(waitable, EventHandler) and waitable.callback_group is not self:
                waitable.callback_group = self
                self.add_entity(waitable)
                moved += 1
        return moved

    def unlock(self) -> None:
        """Let the executor walk the handlers for the next ``window`` seconds."""
        self._until = self._clock() + self.window

    def can_execute(self, entity: Any) -> bool:
        """Let the executor wait on and take the handlers only while open."""
        return self._clock() < self._until and super().can_execute(entity)


def checked_topics(topics: Optional[list[str]]) -> tuple[str, ...]:
    """Return the demonstration topics, or refuse none, a repeated or an invalid name."""
    names = tuple(topics or ())
    if not names:
        raise ConfigError('demonstration_topics is empty: name at least one topic, e.g. '
                          '[demonstrations]', 'invalid_parameter')
    for name in names:
        if names.count(name) > 1:
            raise ConfigError(f'demonstration_topics names {name!r} twice: list each '
                              'topic once', 'invalid_parameter')
        try:
            validate_topic_name(name)
        except InvalidTopicNameException as error:
            raise ConfigError(f'demonstration_topics: {name!r} is not a valid topic name '
                              f'({str(error).splitlines()[0]})', 'invalid_parameter') from None
    return names


class AmbiguityParts:
    """
    What both executables do, in lifecycle steps; mixed into a Node or a LifecycleNode.

    configure reads the configuration, opens and replays the journal and creates every
    entity; activate takes demonstrations and answers; deactivate stops both, keeping what
    the subscriptions hold; cleanup destroys the entities and closes the journal.
    """

    session: Optional[TeachingSession] = None

    def _prepare(self) -> None:
        """Set up what lives as long as the node: the parameter guard and the intake gate."""
        self.parameters = ParameterGuard(self)
        self.executor_kind: str = self.parameters.declare(NODE_PARAMETERS[0])
        self._active = False
        self._gate = IntakeGate()
        self._events = EventGate()
        self._created: dict[str, tuple[str, Any]] = {}
        self._held: list[tuple[Optional[str], Any]] = []
        self._refusals = RefusalLog()
        self._burst_limits: dict[str, int] = {}   # per topic: short after a refused burst
        self._oversized = False   # input refused for its size since the heap was given back
        self._state_topics: dict[str, tuple[str, str]] = {}   # per primitive: its two topics
        self.parameters.on_change('demonstration_log', self._set_demonstration_log)
        self.parameters.on_change('max_decimal_digits', self._set_max_decimal_digits)
        self.parameters.on_change('choose_strategy', self._set_choose_strategy)

    def configure(self) -> None:
        """Read the configuration, open and replay the journal, create every entity."""
        check_params_files(sys.argv)   # rcl read them already, ignoring tags and more
        settings = self.parameters.declare_all(NODE_PARAMETERS)
        self._log_accepted = settings['demonstration_log'] == 'all'
        self._max_decimal_digits: int = settings['max_decimal_digits']
        self._intent_type = intent_message_type(settings['intent_type'])
        self._topics = checked_topics(settings['demonstration_topics'])
        configs = primitives_config(declare_primitives(self, self.parameters))
        journal_path = resolve_journal_path(settings['journal_path'])
        journal = (Journal(journal_path, sync=settings['journal_sync'], log=self._journal_log)
                   if journal_path else None)
        try:
            # Replays the journal: the state every subscriber saw before a crash.
            self.session = TeachingSession(configs, journal,
                                           choose_strategy=settings['choose_strategy'],
                                           interrupted=STOP)
        except BaseException:
            if journal is not None:
                journal.close()
            raise
        self._messages = AmbiguityMessages()
        self._intents = IntentMessages()
        self.topic_counts = {topic: dict.fromkeys(OUTCOMES, 0) for topic in self._topics}
        try:
            for entity in self.entities(settings['diagnostics_period']):
                self._created[entity.key] = (entity.role, self._create(entity))
            self._events.take(self.waitables)   # walked only when its timer opens it
        except BaseException:
            self.cleanup()
            raise
        if journal is None:
            self.get_logger().warning('journal disabled (journal_path is empty): what is '
                                      'learned is lost when the node stops')
        else:
            self._log_start(self.session)
        self.get_logger().info('learning ' + ', '.join(
            f'{r.primitive} ({r.space_kind}, demonstrations {r.demonstrations}, '
            f'ambiguity {r.ambiguity})'
            for r in map(self.session.report, self.session.primitives)))

    def _log_start(self, session: TeachingSession) -> None:
        """Say what the start-up rebuilt: from a snapshot and the events after it, or all."""
        path, logger = session.journal.path, self.get_logger()
        if session.snapshot_note:
            logger.warning(f'journal {path}: {session.snapshot_note}; every event was '
                           'replayed instead')
        source = (f' ({session.replayed - session.tail} from the snapshot at event '
                  f'#{session.restored_from}, {session.tail} after it)'
                  if session.restored_from else '')
        logger.info(f'journal {path}: replayed {session.replayed} events{source} in '
                    f'{session.start_seconds:.3f} s')

    def activate(self) -> None:
        """Publish the latched states, take what the subscriptions hold, answer requests."""
        self._active = True
        self._gate.open = True
        self._publish_all()
        held, self._held = self._held, []
        # Taken while inactive by an executor blind to the gate (EventsExecutor): in order,
        # each run of one topic as bursts, as the subscription would have given them.
        for topic, run in groupby(held, key=lambda item: item[0]):
            msgs = [msg for _, msg in run]
            if topic is None:
                for msg in msgs:
                    self._on_feedback(msg)
                continue
            for start in range(0, len(msgs), MAX_BURST):
                self._intake(topic, msgs[start:start + MAX_BURST])

    def deactivate(self) -> None:
        """Stop taking demonstrations and answering; the subscriptions keep their queues."""
        self._active = False
        self._gate.open = False

    def cleanup(self) -> None:
        """Destroy every entity of the table and close the journal (releasing its lock)."""
        self.deactivate()
        for role, created in reversed(list(self._created.values())):
            self._destroy(role, created)
        self._created = {}
        if self.session is not None:
            self.session.close()
            self.session = None

    def entities(self, diagnostics_period: float) -> tuple[Entity, ...]:
        """Return the table of every entity the node has, in creation order."""
        handlers = message_handlers
        timer = Entity(TIMER, callback=self.publish_diagnostics, period=diagnostics_period,
                       name='diagnostics')
        return (
            *(Entity(PUBLISHER, ambiguity_topic(name)) for name in self.session.primitives),
            *(Entity(PUBLISHER, intent_topic(name, self._intent_type))
              for name in self.session.primitives),
            Entity(PUBLISHER, DIAGNOSTICS),
            *(Entity(SUBSCRIPTION, demonstration_topic(topic), self._demonstrated_on(topic))
              for topic in self._topics),
            Entity(SUBSCRIPTION, FEEDBACK, self._on_feedback),
            Entity(SERVICE, CHOOSE_PARAMETERS, self._served(handlers.on_choose)),
            Entity(SERVICE, RESET, self._served(handlers.on_reset)),
            Entity(SERVICE, GIVE_FEEDBACK, self._served(
                lambda session, request, response: handlers.on_give_feedback(
                    session, request, response, self.get_clock().now().to_msg()))),
            Entity(SERVICE, EXPLAIN_HYPOTHESES, self._served(handlers.on_explain)),
            Entity(SERVICE, SUGGEST_DEMONSTRATION, self._served(handlers.on_suggest)),
            *((timer,) if diagnostics_period > 0 else ()),   # 0 disables /diagnostics
            Entity(TIMER, callback=self._events.unlock, period=EVENT_PERIOD, name='qos_events'),
        )

    def _create(self, entity: Entity) -> Any:
        """Create one entity of the table on this node."""
        interface = entity.interface
        if entity.role == PUBLISHER:
            return self._create_publisher(interface)
        if entity.role == SUBSCRIPTION:
            return self.create_subscription(interface.type_, interface.name, entity.callback,
                                            interface.qos, callback_group=self._gate)
        if entity.role == SERVICE:
            return self.create_service(interface.type_, interface.name, entity.callback)
        return self.create_timer(entity.period, entity.callback)

    def _create_publisher(self, interface: Interface) -> Publisher:
        return self.create_publisher(interface.type_, interface.name, interface.qos)

    def _destroy(self, role: str, created: Any) -> None:
        """Destroy one entity :meth:`_create` made."""
        if role == PUBLISHER:
            self._destroy_publisher(created)
        elif role == SUBSCRIPTION:
            self.destroy_subscription(created)
        elif role == SERVICE:
            self.destroy_service(created)
        else:
            self.destroy_timer(created)

    def _destroy_publisher(self, publisher: Publisher) -> None:
        self.destroy_publisher(publisher)

    def _entity(self, key: str) -> Any:
        return self._created[key][1]

    @property
    def _diagnostics(self) -> Publisher:
        return self._entity(DIAGNOSTICS.name)

    def inactive_reason(self) -> str:
        """Say why a request is refused while inactive, and the way out."""
        return (f'the node is inactive: activate it with ros2 lifecycle set '
                f'{self.get_fully_qualified_name()} activate')

    def _served(self, handler: ServiceHandler) -> Callable[[Any, Any], Any]:
        """Make a service callback of a pure handler: it fills, the node logs and publishes."""
        def serve(request: Any, response: Any) -> Any:
            if not self._active:
                response.success = False
                response.message = self.inactive_reason()
                for index in ('chosen_candidate', 'best'):
                    if hasattr(response, index):
                        setattr(response, index, -1)
                self._handled(Outcome('warning', f'refused request: {response.message}',
                                      refusal=('request', 'inactive')))
                return response
            self._handled(handler(self.session, request, response))
            self._give_back_after_oversized()
            return response
        return serve

    def _publish(self, report: SpaceReport) -> None:
        if not self._active:
            return   # activate publishes every latched state
        name = report.primitive
        keys = self._state_topics.get(name)
        if keys is None:
            keys = self._state_topics[name] = (ambiguity_topic(name).name,
                                               intent_topic(name).name)
        self._send(self._entity(keys[0]), self._messages.message(
            report, self._stamp(), self._max_decimal_digits))
        self._send(self._entity(keys[1]),
                   self._intents.message(self.session.intent(name), self._intent_type))

    def _stamp(self) -> Time:
        """
        Return the node clock's time now, as a message.

        While ROS time is not active (use_sim_time false) the node's ROS clock reads the
        system clock, which ``time.time_ns`` reads without rclpy's Time objects in between.
        """
        clock = self.get_clock()
        if clock.clock_type != ClockType.ROS_TIME or clock.ros_time_is_active:
            return clock.now().to_msg()
        sec, nanosec = divmod(time.time_ns(), 1_000_000_000)
        return Time(sec=sec, nanosec=nanosec)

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
        if self.session is not None:
            for name in self.session.primitives:
                self._publish(self.session.report(name))

    def _set_demonstration_log(self, value: str) -> None:
        self._log_accepted = value == 'all'

    def _set_max_decimal_digits(self, value: int) -> None:
        self._max_decimal_digits = value
        self._publish_all()

    def _set_choose_strategy(self, value: str) -> None:
        if self.session is not None:
            self.session.choose_strategy = value

    def _journal_log(self, level: str, text: str) -> None:
        """Log what the journal reports: a new journal (WARN), a removal or loss (ERROR)."""
        if level == 'error':
            self.get_logger().error(text)
        else:
            self.get_logger().warning(text)

    def _handled(self, outcome: Outcome) -> None:
        # One call site per severity: rclpy refuses a call site whose severity changes.
        logger = self.get_logger()
        if outcome.refusal is not None:   # at most one line per kind a second, the rest counted
            line = self._refusals.line(outcome)
            if line is not None:
                logger.warning(line)
                self._refusals.said(outcome.refusal)
            self._oversized = self._oversized or outcome.refusal[1] in SIZE_REASONS
        elif outcome.level == 'warning':
            logger.warning(outcome.text)
        elif outcome.level == 'info':
            logger.info(outcome.text)
        elif logger.is_enabled_for(LoggingSeverity.DEBUG):   # built only if logged
            logger.debug(outcome.text)
        self._log_overdue_refusals()
        if outcome.report is not None:
            self._publish(outcome.report)   # only after the journal committed the event

    def _log_overdue_refusals(self) -> None:
        """Say how many refusals of a kind that went quiet were held back since its line."""
        for line in self._refusals.overdue():
            self.get_logger().warning(line)

    def _give_back_after_oversized(self) -> None:
        """Return freed heap to the system after input refused for its size (megabytes)."""
        if self._oversized:
            self._oversized = False
            give_back_freed_memory()

    def _demonstrated_on(self, topic: str) -> Callable[[Demonstration], None]:
        """Return the subscription callback of one demonstration topic."""
        def on_demonstration(msg: Demonstration) -> None:
            if not self._active:   # only an executor that ignores the gate gets here
                self._held.append((topic, msg))
                return
            # Group commit: take what the subscription already holds, journal it in one commit.
            subscription = self._entity(topic)
            burst = [msg]
            for _ in range(REFUSED_ROUNDS):
                limit = self._burst_limits.get(topic, MAX_BURST)
                while len(burst) < limit:
                    with subscription.handle:
                        taken = subscription.handle.take_message(subscription.msg_type, False)
                    if taken is None:
                        break
                    burst.append(taken[0])
                refused = self._intake(topic, burst)
                mostly_refused = 2 * refused > len(burst)
                self._burst_limits[topic] = REFUSED_BURST if mostly_refused else MAX_BURST
                full = len(burst) == limit
                burst.clear()   # freed before the heap is given back
                self._give_back_after_oversized()
                if not mostly_refused or STOP():
                    break
                self._serve_waiting()   # a flood's requests never wait behind it
                if not full:
                    break
        return on_demonstration

    def _serve_waiting(self) -> None:
        """
        Answer the requests already waiting, service by service, between a flood's bursts.

        rclpy's executor serves a service only after every subscription of its wake-up, so a
        refusal flood would keep requests waiting; this second path has these limits: only
        after a mostly refused burst; at most REFUSED_BURST requests per service (a flood of
        requests cannot stall the demonstrations); the executor's own callbacks and
        ``send_response``, on its thread; services only. A request taken here is simply not
        there for the executor (EventsExecutor included).
        """
        for role, service in list(self._created.values()):
            if role != SERVICE:
                continue
            for _ in range(REFUSED_BURST):
                with service.handle:
                    request, header = service.handle.service_take_request(
                        service.srv_type.Request)
                if header is None:
                    break
                response = service.callback(request, service.srv_type.Response())
                try:
                    service.send_response(response, header)
                except RuntimeError:   # rclpy shut down under the callback (Ctrl-C)
                    if self.context.ok():
                        raise
                    return

    def _intake(self, topic: str, burst: list[Demonstration]) -> int:
        """Apply a burst of one topic with one journal commit, count it; return the refused."""
        before = self.session.outcomes(DEMONSTRATION)
        for outcome in message_handlers.on_demonstrations(self.session, burst,
                                                          self._log_accepted):
            self._handled(outcome)
        after = self.session.outcomes(DEMONSTRATION)
        counts = self.topic_counts[topic]
        for outcome, count in after.items():
            counts[outcome] += count - before[outcome]
        return after['refused'] - before['refused']

    def _on_feedback(self, msg: Feedback) -> None:
        if not self._active:
            self._held.append((None, msg))
            return
        self._handled(message_handlers.on_feedback(self.session, msg))
        self._give_back_after_oversized()

    def publish_diagnostics(self) -> None:
        """Publish counters and journal health on /diagnostics; log refusals held back."""
        self._log_overdue_refusals()
        self._send(self._diagnostics, diagnostic_array(
            self.session, self.get_name(), self.get_clock().now().to_msg(), self.topic_counts))

    def destroy_node(self) -> None:
        """Close the journal (releasing its lock) with the node."""
        if self.session is not None:
            self.session.close()
        super().destroy_node()


class AmbiguityNode(AmbiguityParts, Node):
    """Learns the teacher's intention per primitive and publishes the ambiguity left."""

    def __init__(self, **kwargs) -> None:
        Node.__init__(self, 'ambiguity_node', **kwargs)
        self._prepare()
        self.configure()
        self.activate()


@stoppable   # SIGINT and SIGTERM exit 0 at any moment, a long replay included
def run(make_node: Callable[[], Node], program: str, args: Optional[list[str]] = None) -> int:
    """Run a node until shut down; a configuration or journal error exits 2, clearly."""
    use_node_profiles()   # before rclpy.init: Fast DDS reads its profile once
    try:
        rclpy.init(args=args)
    except RuntimeError as error:   # rcl's RCLError, e.g. a params file that is not YAML
        print(f'{program}: cannot start: {error}', file=sys.stderr)
        return 2
    try:
        node = make_node()
    except (ConfigError, JournalError) as error:
        what = 'journal error' if isinstance(error, JournalError) else 'configuration error'
        print(f'{program}: {what}: {error}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    except KeyboardInterrupt:      # Ctrl-C while starting (e.g. during a long replay)
        rclpy.try_shutdown()
        return 0
    except Exception:
        rclpy.try_shutdown()
        if STOP():                 # rclpy shut the context down under the start-up
            return 0
        raise
    code = spin_until_shutdown(node, node.executor_kind)
    release(node.context)
    return code


def main(args: Optional[list[str]] = None) -> int:
    """Run the node until shut down; a configuration or journal error exits 2, clearly."""
    return run(AmbiguityNode, 'ambiguity_node', args)


if __name__ == '__main__':
    leave(main())
