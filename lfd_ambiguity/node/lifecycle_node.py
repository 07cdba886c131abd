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
The managed (lifecycle) node: the same learning, driven by ``ros2 lifecycle set``.

Unconfigured at start. configure reads the configuration, opens and replays the journal and
creates every entity; activate publishes the latched states and takes the demonstrations the
subscriptions held meanwhile; deactivate stops taking and answering (services answer success
false with the reason); cleanup destroys the entities and closes the journal; shutdown exits 0.
A configuration or journal error fails configure with its reason logged; the node stays up,
unconfigured, so the way out (e.g. freeing the journal) can be followed by configure again.
"""

import sys
from typing import Any, Optional

from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.publisher import Publisher

from .ambiguity_node import AmbiguityParts, run
from .interfaces import Interface
from ..core import ConfigError, JournalError
from ..core.session import ReplayInterrupted

#: Seconds between the shutdown transition's answer and the process leaving its spin.
EXIT_DELAY = 0.2


class AmbiguityLifecycleNode(AmbiguityParts, LifecycleNode):
    """The ambiguity node as a managed node: one lifecycle transition per step of its parts."""

    def __init__(self, **kwargs: Any) -> None:
        LifecycleNode.__init__(self, 'ambiguity_node', **kwargs)
        self._prepare()
        self._exit_timer = None

    def _create_publisher(self, interface: Interface) -> Publisher:
        return self.create_lifecycle_publisher(interface.type_, interface.name, interface.qos)

    def _destroy_publisher(self, publisher: Publisher) -> None:
        self.destroy_lifecycle_publisher(publisher)

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Read the configuration and replay the journal; on an error log it and stay put."""
        try:
            self.configure()
        except (ConfigError, JournalError) as error:
            what = 'journal error' if isinstance(error, JournalError) else 'configuration error'
            self.get_logger().error(f'configure failed: {what}: {error}')
            return TransitionCallbackReturn.FAILURE
        except ReplayInterrupted:   # SIGINT or SIGTERM: the spin ends next, exit 0
            self.get_logger().info('configure stopped: the node is stopping')
            return TransitionCallbackReturn.FAILURE
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Enable the publishers, then publish, take and answer."""
        result = super().on_activate(state)
        self.activate()
        self.get_logger().info('active: taking demonstrations on '
                               + ', '.join(self._topics) + ' and answering requests')
        return result

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Stop taking and answering; what arrives waits in the subscriptions' queues."""
        self.deactivate()
        self.get_logger().info('inactive: demonstrations wait in their queues until activate')
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Destroy the entities and close the journal, releasing its lock."""
        self.cleanup()
        self.get_logger().info('cleaned up: journal closed')
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Close what is open, then leave the spin shortly after answering (exit 0)."""
        self.cleanup()
        self._exit_timer = self.create_timer(EXIT_DELAY, self._exit)
        return TransitionCallbackReturn.SUCCESS

    def _exit(self) -> None:
        self.destroy_timer(self._exit_timer)
        self.context.try_shutdown()


def main(args: Optional[list[str]] = None) -> int:
    """Run the managed node, unconfigured, until shutdown or Ctrl-C; a bad executor exits 2."""
    return run(AmbiguityLifecycleNode, 'ambiguity_lifecycle_node', args)


if __name__ == '__main__':
    sys.exit(main())
