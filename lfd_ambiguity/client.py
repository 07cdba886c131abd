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
A Python client of the ambiguity node: one verb per method, with timeouts and clear errors.

In the spirit of nav2_simple_commander's ``BasicNavigator``::

    from lfd_ambiguity.client import AmbiguityClient

    with AmbiguityClient() as client:
        client.wait_for_node()
        client.demonstrate('grip', {'type': 'ball', 'colour': 'green'})
        state = client.wait_for_ambiguity('grip', demonstrations=1)
        print(state.ambiguity)                       # '8' for the paper's H'
        choice = client.choose('grip', [{'type': 'ball', 'colour': 'red'},
                                        {'type': 'cube', 'colour': 'green'}])
        print(choice.chosen_candidate, choice.confidence)

A refusal is not an exception: the response comes back with ``success`` false and the node's
message, as the ros2 command line shows it. Only a node that does not answer in time raises
:class:`NodeNotAvailable`.

Spinning, decided when the client is made:

- its own node (``node=None``), or a node of yours that is in no executor: the client spins
  it while a verb waits, so it works from a plain script; do not spin that node elsewhere.
- a node of yours already added to an executor: that executor delivers the answers, so it
  must be spinning in another thread (e.g. ``MultiThreadedExecutor.spin`` in a thread); the
  client only waits. Do not call a waiting verb from a callback of that executor's own thread.
"""

import threading
import time
from typing import Any, Callable, Iterable, Mapping, Optional, Sequence, Union
import uuid

from lfd_ambiguity_msgs.msg import (Ambiguity, Demonstration, Feedback, Instance, Intent,
                                    ParameterValue)
from lfd_ambiguity_msgs.srv import (ChooseParameters, ExplainHypotheses, GiveFeedback, Reset,
                                    SuggestDemonstration)
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from .node.interfaces import (ambiguity_topic, CHANGE_STATE, CHOOSE_PARAMETERS, DEMONSTRATIONS,
                              EXPLAIN_HYPOTHESES, FEEDBACK, GET_STATE, GIVE_FEEDBACK,
                              intent_topic, Interface, RESET, SUGGEST_DEMONSTRATION)

#: Parameter values of one instance: a mapping, or (name, value) pairs in order.
Values = Union[Mapping[str, str], Sequence[tuple[str, str]]]
#: How long :meth:`AmbiguityClient.latest_ambiguity` waits for the latched state on first use.
FIRST_STATE_WAIT = 1.0
#: How long it spins on later uses, to take in updates already on their way.
BRIEF_SPIN = 0.02
#: What :meth:`AmbiguityClient.wait_for_node` waits for, besides the two topics' subscribers.
NODE_SERVICES = (CHOOSE_PARAMETERS, RESET, GIVE_FEEDBACK, EXPLAIN_HYPOTHESES,
                 SUGGEST_DEMONSTRATION)
_WAY_OUT = 'is it running, on the same ROS_DOMAIN_ID and namespace?'


class NodeNotAvailable(TimeoutError):
    """The ambiguity node did not answer in time; the message names what was missing."""


def parameter_values(values: Values) -> list[ParameterValue]:
    """Return ParameterValue messages of a mapping or of (name, value) pairs, in order."""
    pairs = values.items() if isinstance(values, Mapping) else values
    return [ParameterValue(name=name, value=value) for name, value in pairs]


def choose_request(primitive: str, candidates: Iterable[Values] = (), strategy: str = '',
                   compact: bool = False) -> ChooseParameters.Request:
    """Build a choose_parameters request: Instance[] or, with ``compact``, names and rows."""
    rows = [parameter_values(c) for c in candidates]
    if not compact:
        return ChooseParameters.Request(primitive=primitive, strategy=strategy,
                                        candidates=[Instance(parameters=r) for r in rows])
    names = [p.name for p in rows[0]] if rows else []
    for index, row in enumerate(rows):
        if [p.name for p in row] != names:
            raise ValueError(f'candidate {index} names {", ".join(p.name for p in row)}, '
                             f'candidate 0 {", ".join(names)}: the compact form needs the '
                             'same parameters in the same order (or send compact=False)')
    return ChooseParameters.Request(primitive=primitive, strategy=strategy,
                                    candidate_parameters=names,
                                    candidate_values=[p.value for r in rows for p in r])


class AmbiguityClient:
    """Talks to one ambiguity node: teaches it, asks it, and watches its ambiguity."""

    def __init__(self, node_name: str = 'lfd_ambiguity_client', namespace: str = '',
                 node: Optional[Node] = None) -> None:
        self._owns_context = node is None and not rclpy.ok()
        if self._owns_context:
            rclpy.init()
        self._owns_node = node is None
        #: The rclpy node the client's publishers, clients and subscriptions live on.
        self.node = Node(node_name, namespace=namespace) if node is None else node
        # A given node keeps its own namespace unless one is named here.
        self._prefix = namespace.rstrip('/') + '/' if node is not None and namespace else ''
        self._executor: Optional[SingleThreadedExecutor] = None
        if self._owns_node:
            self._spinner().add_node(self.node)
        self._entities: dict[str, Any] = {}
        #: The latest message of each followed latched topic, by topic name.
        self._latest: dict[str, Any] = {}
        # Tuples, replaced on change: the subscription callback iterates without copying.
        self._listeners: dict[str, tuple[Callable[[Any], None], ...]] = {}

    def __enter__(self) -> 'AmbiguityClient':
        """Use the client in a with block; it is destroyed at the end."""
        return self

    def __exit__(self, *exc_info: Any) -> None:
        """Destroy the client at the end of a with block."""
        self.destroy()

    # -- the verbs ---------------------------------------------------------------------------

    def wait_for_node(self, timeout: float = 10.0) -> None:
        """Wait until the node's services and topic subscriptions are there."""
        clients = [self.service(s) for s in NODE_SERVICES]
        publishers = [self.publisher(DEMONSTRATIONS), self.publisher(FEEDBACK)]

        def missing() -> list[str]:
            return ([c.service_name for c in clients if not c.service_is_ready()]
                    + [f'{p.topic_name} (no subscriber)' for p in publishers
                       if p.get_subscription_count() == 0])

        if not self.wait_until(lambda: not missing(), timeout):
            raise NodeNotAvailable(self._unavailable(', '.join(missing()), timeout))

    def demonstrate(self, primitive: str, values: Values,
                    id: Optional[str] = None) -> str:  # noqa: A002 (the message field)
        """Publish one demonstration on ``demonstrations``; return its id (fresh if not given)."""
        ident = id or str(uuid.uuid4())
        self.publisher(DEMONSTRATIONS).publish(Demonstration(
            stamp=self.node.get_clock().now().to_msg(), id=ident, primitive=primitive,
            parameters=parameter_values(values)))
        return ident

    def publish_feedback(self, primitive: str, values: Values, correct: bool,
                         id: Optional[str] = None) -> str:  # noqa: A002
        """Publish one verdict on the ``feedback`` topic; return its id (fresh if not given)."""
        ident = id or str(uuid.uuid4())
        self.publisher(FEEDBACK).publish(Feedback(
            stamp=self.node.get_clock().now().to_msg(), id=ident, primitive=primitive,
            parameters=parameter_values(values), correct=correct))
        return ident

    def give_feedback(self, primitive: str, values: Values, correct: bool,
                      id: str = '',  # noqa: A002
                      timeout: float = 10.0) -> GiveFeedback.Response:
        """Tell the node whether ``values`` are a correct execution, and get its new state."""
        return self.call(GIVE_FEEDBACK, GiveFeedback.Request(
            id=id, primitive=primitive, parameters=parameter_values(values), correct=correct),
            timeout)

    def reset(self, primitive: str, id: str = '',  # noqa: A002
              timeout: float = 10.0) -> Reset.Response:
        """Forget every demonstration and verdict of ``primitive``."""
        return self.call(RESET, Reset.Request(primitive=primitive, id=id), timeout)

    def choose(self, primitive: str, candidates: Iterable[Values] = (), strategy: str = '',
               compact: bool = False, timeout: float = 10.0) -> ChooseParameters.Response:
        """Ask which parameters to use, or which candidate; ``compact`` sends names and rows."""
        return self.call(CHOOSE_PARAMETERS,
                         choose_request(primitive, candidates, strategy, compact), timeout)

    def explain(self, primitive: str, top_n: int = 3, containing: Optional[Values] = None,
                timeout: float = 10.0) -> ExplainHypotheses.Response:
        """Ask for the ``top_n`` most probable hypotheses, optionally containing some values."""
        return self.call(EXPLAIN_HYPOTHESES, ExplainHypotheses.Request(
            primitive=primitive, top_n=top_n, containing=parameter_values(containing or ())),
            timeout)

    def suggest(self, primitive: str, candidates: Iterable[Values] = (), criterion: str = '',
                timeout: float = 10.0) -> SuggestDemonstration.Response:
        """Ask which demonstration would reduce the ambiguity most."""
        return self.call(SUGGEST_DEMONSTRATION, SuggestDemonstration.Request(
            primitive=primitive, criterion=criterion,
            candidates=[Instance(parameters=parameter_values(c)) for c in candidates]),
            timeout)

    def latest_ambiguity(self, primitive: str) -> Optional[Ambiguity]:
        """Return the latest ambiguity state of ``primitive`` seen, or None (spins briefly)."""
        topic = ambiguity_topic(primitive)
        if self._follow(topic):
            self.wait_until(lambda: topic.name in self._latest, FIRST_STATE_WAIT)
        self.wait_until(lambda: False, BRIEF_SPIN)
        return self._latest.get(topic.name)

    def wait_for_ambiguity(self, primitive: str,
                           condition: Optional[Callable[[Ambiguity], bool]] = None,
                           demonstrations: Optional[int] = None,
                           timeout: float = 10.0) -> Ambiguity:
        """Wait for a state counting ``demonstrations`` (at least) that meets ``condition``."""
        def wanted(msg: Ambiguity) -> bool:
            return ((demonstrations is None or msg.demonstrations >= demonstrations)
                    and (condition is None or condition(msg)))

        interface = ambiguity_topic(primitive)
        found = self._first(interface, wanted, timeout)
        if found is not None:
            return found
        last = self._latest.get(interface.name)
        topic = self.node.resolve_topic_name(self._name(interface))
        if last is None:
            raise NodeNotAvailable(f'no state on {topic} within {timeout:g} s: is the node '
                                   f'running with primitive {primitive!r}, on the same '
                                   'ROS_DOMAIN_ID and namespace?')
        wish = ' and '.join(
            ([f'{demonstrations} demonstrations'] if demonstrations is not None else [])
            + (['the condition'] if condition is not None else []))
        raise TimeoutError(f'no state of {primitive!r} with {wish} on {topic} within '
                           f'{timeout:g} s; last seen: demonstrations={last.demonstrations} '
                           f'ambiguity={last.ambiguity}')

    def wait_for_intent(self, primitive: str,
                        condition: Optional[Callable[[Intent], bool]] = None,
                        timeout: float = 10.0) -> Intent:
        """Wait for the latched intent/<primitive> message that meets ``condition``."""
        topic = intent_topic(primitive)
        found = self._first(topic, lambda msg: condition is None or condition(msg), timeout)
        if found is not None:
            return found
        name = self.node.resolve_topic_name(self._name(topic))
        raise NodeNotAvailable(f'no matching intent on {name} within {timeout:g} s; last '
                               f'seen: {self._latest.get(topic.name)}')

    def lifecycle_state(self, timeout: float = 10.0) -> str:
        """
        Return the managed node's state label (e.g. 'inactive'), as ros2 lifecycle get.

        A read-only query, so it is asked again once if the first answer does not come within
        half the timeout (a request sent while a just-started node joins its executor).
        """
        deadline = time.monotonic() + timeout
        try:
            return self.call(GET_STATE, GetState.Request(), timeout / 2).current_state.label
        except NodeNotAvailable:
            remaining = max(0.0, deadline - time.monotonic())
            return self.call(GET_STATE, GetState.Request(), remaining).current_state.label

    def set_lifecycle(self, transition: str, timeout: float = 10.0) -> bool:
        """Ask for a transition by label (configure, activate, ...), as ros2 lifecycle set."""
        request = ChangeState.Request(transition=Transition(label=transition))
        return self.call(CHANGE_STATE, request, timeout).success

    def on_ambiguity(self, primitive: str, callback: Callable[[Ambiguity], None]) -> None:
        """Call ``callback(msg)`` on every ambiguity update of ``primitive`` (while spinning)."""
        topic = ambiguity_topic(primitive)
        self._follow(topic)
        self._listeners[topic.name] += (callback,)

    def wait_until(self, condition: Callable[[], bool], timeout: float = 10.0) -> bool:
        """Let callbacks run until ``condition()`` holds; False when ``timeout`` passes first."""
        deadline = time.monotonic() + timeout
        while not condition():
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            self._spin_once(min(left, 0.05))
        return True

    def destroy(self) -> None:
        """Drop the client's entities (and its node and rclpy context, if it made them)."""
        if self._executor is not None:
            self._executor.shutdown(timeout_sec=1.0)
        if self._owns_node:
            self.node.destroy_node()
        else:
            for key, entity in self._entities.items():
                kind = key.split(':', 1)[0]
                {'pub': self.node.destroy_publisher, 'srv': self.node.destroy_client,
                 'sub': self.node.destroy_subscription}[kind](entity)
        self._entities.clear()
        if self._owns_context:
            rclpy.try_shutdown()

    # -- the entities, for what the verbs do not cover (prebuilt messages, raw requests) -----

    def publisher(self, interface: Interface) -> Any:
        """Return the client's publisher on one of the node's topics (made on first use)."""
        key = f'pub:{interface.name}'
        if key not in self._entities:
            self._entities[key] = self.node.create_publisher(
                interface.type_, self._name(interface), interface.qos)
        return self._entities[key]

    def service(self, interface: Interface) -> Any:
        """Return the client's rclpy client of one of the node's services (made on first use)."""
        key = f'srv:{interface.name}'
        if key not in self._entities:
            self._entities[key] = self.node.create_client(interface.type_,
                                                          self._name(interface))
        return self._entities[key]

    def call(self, interface: Interface, request: Any, timeout: float = 10.0) -> Any:
        """Call one service with a request as built; NodeNotAvailable when it does not answer."""
        client = self.service(interface)
        deadline = time.monotonic() + timeout
        if not self.wait_until(client.service_is_ready, timeout):
            raise NodeNotAvailable(self._unavailable(client.service_name, timeout))
        future = client.call_async(request)
        if self._spun_elsewhere():
            done = threading.Event()
            future.add_done_callback(lambda _: done.set())
            done.wait(max(0.0, deadline - time.monotonic()))
        else:
            self.wait_until(future.done, max(0.0, deadline - time.monotonic()))
        if not future.done():
            client.remove_pending_request(future)
            raise NodeNotAvailable(self._unavailable(client.service_name, timeout))
        return future.result()

    # -- inside ------------------------------------------------------------------------------

    def _name(self, interface: Interface) -> str:
        name = interface.name
        return name if name.startswith('/') else self._prefix + name

    def _unavailable(self, what: str, timeout: float) -> str:
        return f'no ambiguity node answers {what} within {timeout:g} s: {_WAY_OUT}'

    def _follow(self, topic: Interface) -> bool:
        """Subscribe to a latched topic unless done, keeping its latest message; True if new."""
        if topic.name in self._listeners:
            return False
        self._listeners[topic.name] = ()

        def receive(msg: Any) -> None:
            self._latest[topic.name] = msg
            for listener in self._listeners[topic.name]:
                listener(msg)

        self._entities[f'sub:{topic.name}'] = self.node.create_subscription(
            topic.type_, self._name(topic), receive, topic.qos)
        return True

    def _first(self, topic: Interface, wanted: Callable[[Any], bool],
               timeout: float) -> Optional[Any]:
        """Wait for the first wanted message of a followed topic, its latest one included."""
        self._follow(topic)
        matched: list[Any] = []

        def check(msg: Any) -> None:
            if not matched and wanted(msg):
                matched.append(msg)

        if topic.name in self._latest:
            check(self._latest[topic.name])
        self._listeners[topic.name] += (check,)
        try:
            self.wait_until(lambda: bool(matched), timeout)
        finally:
            self._listeners[topic.name] = tuple(
                f for f in self._listeners[topic.name] if f is not check)
        return matched[0] if matched else None

    def _spun_elsewhere(self) -> bool:
        """Tell whether a given node is in an executor of the caller's (which then spins it)."""
        executor = self.node.executor
        return (not self._owns_node and executor is not None
                and self.node in executor.get_nodes())

    def _spinner(self) -> SingleThreadedExecutor:
        if self._executor is None:
            self._executor = SingleThreadedExecutor(context=self.node.context)
        return self._executor

    def _spin_once(self, timeout: float) -> None:
        if self._owns_node:
            self._spinner().spin_once(timeout_sec=timeout)
        elif self._spun_elsewhere():
            time.sleep(min(timeout, 0.005))
        else:   # a node of the caller's in no executor: in ours only while we wait
            spinner = self._spinner()
            spinner.add_node(self.node)
            try:
                spinner.spin_once(timeout_sec=timeout)
            finally:
                spinner.remove_node(self.node)
