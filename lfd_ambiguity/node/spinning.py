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
Spin a node on the executor kind a parameter names; shared by our node and the bench relay.

rclpy 7.1's experimental EventsExecutor never runs a callback when it blocks without a timeout
(``spin()``, ``spin_once()``, ``spin_until_future_complete(f)``): the process sits at 100 % CPU
and ignores Ctrl-C. Its queue then waits on a condition variable until
``steady_clock::time_point::max()``; the wheels' old libstdc++ converts that deadline to
system_clock, which overflows, so the wait fails at once, over and over, and the events the
DDS threads enqueue are never run: a timeout works only while now plus it stays below 2^63 ns
(docs/benchmarks.md has the measured bound). So we only spin it in finite slices.

SIGINT and SIGTERM (what a terminal, systemd and docker send) are a request to stop, answered
between events (:mod:`.stopping`): the spin ends at the next one.
"""

from typing import Optional

import rclpy
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from .stopping import STOP

#: Executor kinds a node can run on (the ``executor`` parameter).
EXECUTOR_KINDS = ('single_threaded', 'events')
#: Seconds per EventsExecutor slice; anything finite avoids the defect above.
EVENTS_SLICE = 1.0


class QuietSingleThreadedExecutor(SingleThreadedExecutor):
    """
    rclpy's single-threaded executor, but one a signal cut short while it was made goes quietly.

    Made on a context a signal just shut down, rclpy's fails before it sets ``_sigint_gc``,
    which its ``__del__`` reads: a traceback on stderr ("Exception ignored in ...") as the node
    exits 0. The default here is what ``__del__`` expects of an executor with nothing to free.
    """

    _sigint_gc = None


def make_executor(kind: str, context: Optional[rclpy.Context] = None) -> Executor:
    """Return a new executor of ``kind`` (one of EXECUTOR_KINDS)."""
    if kind == 'single_threaded':
        return QuietSingleThreadedExecutor(context=context)
    if kind == 'events':
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    raise ValueError(f'unknown executor {kind!r} (expected one of {", ".join(EXECUTOR_KINDS)})')


def spin(node: Node, kind: str) -> None:
    """Run ``node`` on a new executor of ``kind`` until the context shuts down."""
    executor = make_executor(kind, node.context)
    executor.add_node(node)
    try:
        if kind == 'events':   # its 1 s slices see STOP (it takes no guard conditions)
            while node.context.ok() and not STOP():
                executor.spin_once(timeout_sec=EVENTS_SLICE)
        else:
            _spin_until_stopped(node, executor)
    except ExternalShutdownException:
        pass
    finally:
        executor.remove_node(node)
        executor.shutdown(timeout_sec=1.0)


def _spin_until_stopped(node: Node, executor: Executor) -> None:
    """
    Spin without a timeout until STOP or shutdown, woken by a guard that STOP triggers.

    rclpy's signal handler wakes the wait before it shuts the context down: a wait begun in
    between would otherwise sleep for good, the node never leaving.
    """
    stop_guard = node.create_guard_condition(lambda: None)
    wake = stop_guard.trigger
    STOP.wakers.append(wake)
    try:
        if STOP():   # a signal before the guard was there
            wake()
        while node.context.ok() and not STOP():
            executor.spin_once()
    finally:
        STOP.wakers.remove(wake)
        node.destroy_guard_condition(stop_guard)


def release(context: rclpy.Context) -> None:
    """
    Close the ROS log and delete the context's DDS participant now, before the process leaves.

    A signal shuts the context down from rclpy's C handler, which leaves the log to be closed
    by Python's finalisation; :func:`.stopping.leave` skips that.
    """
    with context._lock:   # as Context.shutdown closes it
        context._logging_fini()
    context.destroy()


def spin_until_shutdown(node: Node, kind: str) -> int:
    """Spin ``node`` until Ctrl-C or shutdown, then destroy it and shut rclpy down; return 0."""
    try:
        spin(node, kind)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # rclpy refuses to make or run an executor on a context a signal just shut down.
        if node.context.ok() and not STOP():
            raise
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
