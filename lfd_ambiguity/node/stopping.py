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
SIGINT and SIGTERM as a request to stop; plain Python, so it can be taken before rclpy loads.

:data:`STOP` records the first signal and never raises, so no state change is cut in half
and a second signal cannot interrupt the shutdown. Installed before rclpy.init, it is called
by rclpy's own handler, which shuts the context down and wakes the executor; a replay asks it
before each event.
"""

import functools
import os
import signal
import sys
from types import FrameType
from typing import Any, Callable, NoReturn, Optional


class StopRequest:
    """The first SIGINT or SIGTERM received, as a request to stop; call it to ask."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.signal = 0
        #: While nothing has started yet (imports): a signal ends the process at once, exit 0.
        self.leave_at_once = False
        #: Called on the first signal: wakes a spin whose own wake-up from rclpy came too early.
        self.wakers: list[Callable[[], None]] = []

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
        first = not self.signal
        self.signal = self.signal or number
        if self.leave_at_once:   # nothing opened, nothing to close: an exception raised
            os._exit(0)          # here could land in the middle of the import machinery
        if first:
            for wake in list(self.wakers):
                wake()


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


def leave(code: int) -> NoReturn:
    """
    End the process with ``code`` now: the node has closed its journal and DDS participant.

    What Python's finalisation would still do (tear down every module, run Fast DDS's static
    destructors, one of which sleeps) only delays the exit a supervisor waits for.
    """
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):   # closed, or its reader went away
            pass
    os._exit(code)
