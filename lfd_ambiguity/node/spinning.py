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
between events: :data:`STOP` records the signal and never raises, so no state change is cut
in half and a second signal cannot interrupt the shutdown; rclpy's own handler, which calls
ours, shuts the context down and wakes the executor. A replay asks :data:`STOP` before each
event, so a long start-up stops at once too.
"""

import functools
import signal
from types import FrameType
from typing import Any, Callable, Optional

import rclpy
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

#: Executor kinds a node can run on (the ``executor`` parameter).
EXECUTOR_KINDS = ('single_threaded', 'events')
#: Seconds per EventsExecutor slice; anything finite avoids the defect above.
EVENTS_SLICE = 1.0


class StopRequest:
    """The first SIGINT or SIGTERM received, as a request to stop; call it to ask."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.signal = 0

    def __call__(self) -> bool:
        """Tell whether a stop was asked for (a replay polls this before each event)."""
        return self.signal != 0

    def install(self) -> None:
        """Take SIGINT and SIGTERM; before rclpy.init, whose handlers then call this one."""
        for number in self.SIGNALS:
            signal.signal(number, self._received)

    def ignore(self) -> None:
        """
        Ignore both from now on: the process is leaving.

        Python's finalisation resets a signal with a Python handler to its default action,
        which would let a second Ctrl-C kill the exiting process (exit -2) instead of exit 0.
        """
        for number in self.SIGNALS:
            signal.signal(number, signal.SIG_IGN)

    def _received(self, number: int, frame: Optional[FrameType]) -> None:
        self.signal = self.signal or number


#: The stop request of this process (installed by the executables' ``run``).
STOP = StopRequest()


def stoppable(run: Callable[..., int]) -> Callable[..., int]:
    """Wrap an executable's ``run``: take SIGINT and SIGTERM as :data:`STOP` while it runs."""
    @functools.wraps(run)
    def stopping(*args: Any, **kwargs: Any) -> int:
        STOP.install()   # before rclpy.init: its handlers call ours
        try:
            return run(*args, **kwargs)
        finally:
            STOP.ignore()
    return stopping


def make_executor(kind: str, context: Optional[rclpy.Context] = None) -> Executor:
    """Return a new executor of ``kind`` (one of EXECUTOR_KINDS)."""
    if kind == 'single_threaded':
        return SingleThreadedExecutor(context=context)
    if kind == 'events':
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    raise ValueError(f'unknown executor {kind!r} (expected one of {", ".join(EXECUTOR_KINDS)})')


def spin(node: Node, kind: str) -> None:
    """Run ``node`` on a new executor of ``kind`` until the context shuts down."""
    executor = make_executor(kind, node.context)
    executor.add_node(node)
    try:
        if kind == 'events':
            while node.context.ok() and not STOP():
                executor.spin_once(timeout_sec=EVENTS_SLICE)
        else:
            while node.context.ok() and not STOP():
                executor.spin_once()
    except ExternalShutdownException:
        pass
    finally:
        executor.remove_node(node)
        executor.shutdown(timeout_sec=1.0)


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
