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
The baseline of the benchmark: a bare rclpy relay with our node's names, types, QoS and executor.

It subscribes to ``demonstrations`` and, for each one, publishes on the latched
``ambiguity/<primitive>`` a message as large as our node's at the same point, counting in
``demonstrations`` (it starts as our node's first message and lists each value the first time
a demonstration shows it, as our cart sets do), and our node's steady-state Intent on the
latched ``intent/<primitive>``; ``trigger`` is a bare std_srvs Trigger service. It learns
nothing: the difference to our node is what learning, validation and conversion cost.
With ``entities_like_ours`` it also holds idle twins of our node's other interfaces (what
rclpy's single-threaded executor scans on every wake-up), to tell that cost apart.

``python -m benchmarks.bare_relay sink``: :class:`BareSink`, the floor of a refusal flood
(bench_peer.py): it takes the demonstrations and drops them, on our node's Fast DDS profile.
"""

import sys
from typing import Optional

from lfd_ambiguity.core import DEMONSTRATION, Event, primitives_config, TeachingSession
from lfd_ambiguity.node.ambiguity_node import MAX_BURST
from lfd_ambiguity.node.conversion import ambiguity_msg, intent_msg
from lfd_ambiguity.node.interfaces import (ambiguity_topic, CHOOSE_PARAMETERS, DEMONSTRATIONS,
                                           DIAGNOSTICS, FEEDBACK, intent_topic, SERVICES)
from lfd_ambiguity.node.memory import use_node_profiles
from lfd_ambiguity.node.spinning import EXECUTOR_KINDS, spin_until_shutdown
from lfd_ambiguity_msgs.msg import Ambiguity as AmbiguityMsg, Demonstration, Intent
import rclpy
from rclpy.node import Node
from std_srvs.srv import Trigger

from .large_config import read_params

#: The relay's intent is our node's after this many steps of the steady cycle at most (the
#: whole cycle of a small configuration; the large one's intent keeps its size from the start).
INTENT_STEPS = 100


def relay_messages(params_file: str) -> tuple[AmbiguityMsg, Intent]:
    """
    Return our node's first ambiguity message and its intent in steady state (first primitive).

    The intent is the one after the steady cycle (at most ``INTENT_STEPS`` of its steps, taken
    as one burst so a large configuration starts in seconds).
    """
    configs = primitives_config(read_params(params_file))
    name, config = next(iter(configs.items()))
    session = TeachingSession(configs)
    first = ambiguity_msg(session.report(name), rclpy.clock.Clock().now().to_msg())
    cycle = steady_cycle(config.primitive.value_sets)[:INTENT_STEPS]
    session.apply_many([Event(DEMONSTRATION, name, f'relay-{k}', {'parameters': step})
                        for k, step in enumerate(cycle)])
    return first, intent_msg(session.intent(name), Intent)


def steady_cycle(value_sets) -> list[list[tuple[str, str]]]:
    """Demonstrations that show every value of every parameter at least once, in order."""
    longest = max(len(v.values) for v in value_sets)
    return [[(v.parameter, v.values[k % len(v.values)]) for v in value_sets]
            for k in range(longest)]


class BareRelay(Node):
    """Demonstration in, a same-size latched message out; a Trigger service beside it."""

    def __init__(self, **kwargs) -> None:
        super().__init__('bare_relay', **kwargs)
        self.executor_kind = self.declare_parameter('executor', 'single_threaded').value
        self.message, self.intent = relay_messages(self.declare_parameter('config', '').value)
        #: Per parameter: the values listed so far and the list the message carries.
        self.listed = {c.parameter: (set(c.demonstrated_values), c.demonstrated_values)
                       for c in self.message.cart_sets}
        latched = ambiguity_topic(self.message.primitive)
        self.publisher = self.create_publisher(latched.type_, latched.name, latched.qos)
        intent = intent_topic(self.message.primitive)
        self.intent_publisher = self.create_publisher(intent.type_, intent.name, intent.qos)
        self.create_subscription(DEMONSTRATIONS.type_, DEMONSTRATIONS.name,
                                 self._on_demonstration, DEMONSTRATIONS.qos)
        self.create_service(Trigger, 'trigger', self._on_trigger)
        self.publisher.publish(self.message)
        self.intent_publisher.publish(self.intent)
        if self.declare_parameter('entities_like_ours', False).value:
            self._idle_twins()

    def _idle_twins(self) -> None:
        """Add what our node has beyond this relay, doing nothing: entities, not work."""
        self.create_publisher(DIAGNOSTICS.type_, DIAGNOSTICS.name, DIAGNOSTICS.qos)
        self.create_subscription(FEEDBACK.type_, FEEDBACK.name, lambda msg: None, FEEDBACK.qos)
        for service in SERVICES:
            if service is not CHOOSE_PARAMETERS:   # the Trigger service stands for it
                self.create_service(service.type_, service.name,
                                    lambda request, response: response)
        self.create_timer(1.0, lambda: None)   # our /diagnostics timer's default period
        self.create_timer(1.0, lambda: None)   # our QoS events timer (EventGate)

    def _on_demonstration(self, msg: Demonstration) -> None:
        for pair in msg.parameters:   # grow as our cart sets' demonstrated values do
            listed = self.listed.get(pair.name)
            if listed is not None and pair.value not in listed[0]:
                listed[0].add(pair.value)
                listed[1].append(pair.value)
        self.message.demonstrations += 1
        self.publisher.publish(self.message)
        self.intent_publisher.publish(self.intent)

    def _on_trigger(self, request: Trigger.Request,
                    response: Trigger.Response) -> Trigger.Response:
        response.success = True
        return response


class BareSink(Node):
    """
    Takes demonstrations and drops them, up to a burst per callback; a Trigger beside them.

    Our node's topic, type, QoS and Fast DDS profile, its burst (MAX_BURST) and executor:
    what is left of a refusal flood's cost without validation, counts and logs. Trigger's
    answer says how many it took so far (``message``), which a flood benchmark waits on.
    """

    def __init__(self, **kwargs) -> None:
        super().__init__('bare_sink', **kwargs)
        self.executor_kind = self.declare_parameter('executor', 'single_threaded').value
        self.burst = self.declare_parameter('burst', MAX_BURST).value
        self.taken = 0
        self.subscription = self.create_subscription(
            DEMONSTRATIONS.type_, DEMONSTRATIONS.name, self._on_demonstration,
            DEMONSTRATIONS.qos)
        self.create_service(Trigger, 'trigger', self._on_trigger)

    def _on_demonstration(self, msg: Demonstration) -> None:
        handle, taken = self.subscription.handle, 1
        while taken < self.burst:
            with handle:
                if handle.take_message(self.subscription.msg_type, False) is None:
                    break
            taken += 1
        self.taken += taken

    def _on_trigger(self, request: Trigger.Request,
                    response: Trigger.Response) -> Trigger.Response:
        response.success = True
        response.message = str(self.taken)
        return response


def main(args: Optional[list[str]] = None) -> int:
    """Run the relay (or, with the argument ``sink``, the sink) until interrupted."""
    args = sys.argv if args is None else args
    words = args[1:args.index('--ros-args')] if '--ros-args' in args else args[1:]
    sink = 'sink' in words
    if sink:
        use_node_profiles()   # before rclpy.init, as our node's run does
    rclpy.init(args=args)
    node = BareSink() if sink else BareRelay()
    if node.executor_kind not in EXECUTOR_KINDS:
        print(f'bare_relay: unknown executor {node.executor_kind!r}', file=sys.stderr)
        return 2
    return spin_until_shutdown(node, node.executor_kind)


if __name__ == '__main__':
    sys.exit(main())
