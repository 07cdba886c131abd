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
The measuring side of the benchmark: one rclpy node talking to both targets over DDS.

Each target lives in its own namespace (``/bare``, ``/ours``) with the same relative names, so
the client publishes identical prebuilt demonstrations to each and times, with the same code:
one demonstration until its ambiguity arrives, a burst until the count stops, a service call.
"""

from dataclasses import dataclass
import time
from typing import Any, Callable, Optional, Sequence

from lfd_ambiguity.client import AmbiguityClient, choose_request, parameter_values
from lfd_ambiguity.node.interfaces import CHOOSE_PARAMETERS, DEMONSTRATIONS
from lfd_ambiguity.node.spinning import make_executor
from lfd_ambiguity_msgs.msg import Ambiguity as AmbiguityMsg, Demonstration
from lfd_ambiguity_msgs.srv import ChooseParameters
from rclpy.node import Node
from std_srvs.srv import Trigger

Pairs = list[tuple[str, str]]


@dataclass
class TargetLink:
    """What the client holds for one target: its topics, its service and what it last saw."""

    name: str
    publisher: Any
    client: Any
    requests: dict[str, Any]       # service case -> prebuilt request
    count: int = -1                # demonstrations in the latest ambiguity seen
    seen_ns: int = 0               # perf_counter_ns() when it arrived


def demonstration(primitive: str, ident: str, pairs: Pairs) -> Demonstration:
    """Build one demonstration message."""
    return Demonstration(id=ident, primitive=primitive, parameters=parameter_values(pairs))


def candidates_request(primitive: str, cycle: list[Pairs], count: int,
                       compact: bool = False) -> ChooseParameters.Request:
    """Return a ChooseParameters request with ``count`` candidates, cycling through ``cycle``."""
    return choose_request(primitive, [cycle[k % len(cycle)] for k in range(count)],
                          compact=compact)


class BenchClient:
    """
    Publishes to and times both targets; spins its own executor only while it waits.

    One node, one AmbiguityClient per target namespace on it; the timed path publishes
    prebuilt messages through the clients' publishers and sends prebuilt requests.
    """

    def __init__(self, primitive: str, executor_kind: str, candidates: int,
                 cycle: list[Pairs], ours_is_relay: bool = False,
                 targets: Sequence[str] = ('bare', 'ours')) -> None:
        self.node = Node('bench_client')
        self.primitive = primitive
        self.executor_kind = executor_kind
        self.spinner = make_executor(executor_kind, self.node.context)
        self.spinner.add_node(self.node)   # our executor spins it: the clients only publish
        self.links: dict[str, TargetLink] = {}
        self.clients: dict[str, AmbiguityClient] = {}
        relay = {'trigger': Trigger.Request()}
        node = {'nested': candidates_request(primitive, cycle, candidates),
                'compact': candidates_request(primitive, cycle, candidates, True)}
        for name in targets:   # the relay, our node and any baseline of our node
            is_relay = name == 'bare' or ours_is_relay
            client = AmbiguityClient(node=self.node, namespace=f'/{name}')
            service = (self.node.create_client(Trigger, f'/{name}/trigger') if is_relay
                       else client.service(CHOOSE_PARAMETERS))
            link = TargetLink(name, client.publisher(DEMONSTRATIONS), service,
                              relay if is_relay else node)
            client.on_ambiguity(primitive, self._receiver(link))
            self.links[name], self.clients[name] = link, client

    def _receiver(self, link: TargetLink) -> Callable[[AmbiguityMsg], None]:
        def receive(msg: AmbiguityMsg) -> None:
            link.seen_ns = time.perf_counter_ns()
            link.count = msg.demonstrations
        return receive

    def spin_until(self, condition: Callable[[], bool], timeout: float) -> bool:
        """Spin until ``condition()`` holds; False when ``timeout`` seconds pass first."""
        deadline = time.monotonic() + timeout
        while not condition():
            if time.monotonic() > deadline:
                return False
            self.spinner.spin_once(timeout_sec=0.2)
        return True

    def ready(self, timeout: float) -> bool:
        """Wait until both targets' latched state, subscriptions and services are there."""
        return self.spin_until(lambda: all(
            link.count >= 0 and link.publisher.get_subscription_count() > 0
            and link.client.service_is_ready() for link in self.links.values()), timeout)

    def one_latency(self, name: str, msg: Demonstration, timeout: float) -> Optional[float]:
        """Publish one demonstration; return seconds until its ambiguity arrived, or None."""
        link = self.links[name]
        expected = link.count + 1
        start = time.perf_counter_ns()
        link.publisher.publish(msg)
        if not self.spin_until(lambda: link.count >= expected, timeout):
            return None
        return (link.seen_ns - start) * 1e-9

    def burst(self, name: str, messages: list[Demonstration],
              idle_timeout: float) -> tuple[int, float]:
        """Publish ``messages`` back to back; return (delivered, seconds until the last one)."""
        link = self.links[name]
        base = link.count
        target = base + len(messages)
        start = time.perf_counter_ns()
        for msg in messages:
            link.publisher.publish(msg)
        last_count, last_change = link.count, time.monotonic()
        while link.count < target:
            self.spinner.spin_once(timeout_sec=0.2)
            if link.count != last_count:
                last_count, last_change = link.count, time.monotonic()
            elif time.monotonic() - last_change > idle_timeout:
                break
        return link.count - base, (link.seen_ns - start) * 1e-9

    def one_call(self, name: str, case: str, timeout: float) -> Optional[float]:
        """Call the target's service once; return the round trip in seconds, or None."""
        link = self.links[name]
        start = time.perf_counter_ns()
        future = link.client.call_async(link.requests[case])
        if not self.spin_until(future.done, timeout):
            link.client.remove_pending_request(future)
            return None
        elapsed = (time.perf_counter_ns() - start) * 1e-9
        result = future.result()
        if not result.success:
            raise RuntimeError(f'{name}: service answered success=false: {result.message}')
        return elapsed

    def close(self) -> None:
        """Drop the executor, the clients and the node."""
        self.spinner.remove_node(self.node)
        self.spinner.shutdown(timeout_sec=1.0)
        for client in self.clients.values():
            client.destroy()
        self.node.destroy_node()
