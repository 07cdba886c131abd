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

"""A simulated behaviour-recognition node: publishes a scripted teacher's demonstrations."""

import sys
from typing import Optional
import uuid

import rclpy
from rclpy.node import Node

from ..client import AmbiguityClient
from ..core import ConfigError
from ..core.recordings.demonstration_script import load_script
from ..node.interfaces import DEMONSTRATIONS


class TeacherNode(Node):
    """Publishes every demonstration of ``script`` once a learner listens, then stops."""

    def __init__(self) -> None:
        super().__init__('teacher_node')
        self.script_path = self.declare_parameter('script', '').value
        self.period = float(self.declare_parameter('period', 0.2).value)
        self.wait_timeout = float(self.declare_parameter('wait_timeout', 30.0).value)
        # E.g. 2 when a recorder listens besides the learner: wait for both before teaching.
        self.min_subscribers = int(self.declare_parameter('min_subscribers', 1).value)
        self.script = load_script(self.script_path)
        self.session = self.declare_parameter('session', uuid.uuid4().hex[:8]).value
        self.client = AmbiguityClient(node=self)
        self.publisher = self.client.publisher(DEMONSTRATIONS)

    def run(self) -> bool:
        """Wait for a subscriber, publish the script, wait until it is acknowledged."""
        deadline = self.get_clock().now().nanoseconds + int(self.wait_timeout * 1e9)
        while self.publisher.get_subscription_count() < self.min_subscribers:
            if self.get_clock().now().nanoseconds > deadline:
                self.get_logger().error(
                    f'fewer than {self.min_subscribers} subscriber(s) on demonstrations; '
                    'giving up')
                return False
            rclpy.spin_once(self, timeout_sec=0.05)
        for index, demo in enumerate(self.script.demonstrations):
            ident = self.client.demonstrate(demo.primitive, demo.parameters,
                                            f'{self.session}-{index}')
            self.get_logger().info(
                f'demonstrated {ident}: {demo.primitive}('
                + ', '.join(f'{n}={v}' for n, v in demo.parameters) + ')')
            rclpy.spin_once(self, timeout_sec=self.period)
        return self.publisher.wait_for_all_acked(
            rclpy.duration.Duration(seconds=self.wait_timeout))


def main(args: Optional[list[str]] = None) -> int:
    """Publish the script and exit 0 when every demonstration was acknowledged."""
    rclpy.init(args=args)
    try:
        node = TeacherNode()
    except (ConfigError, OSError) as error:
        print(f'teacher_node: {error}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    try:
        return 0 if node.run() else 1
    except KeyboardInterrupt:   # Ctrl-C is how a user ends it: ros2 launch reports non-zero
        return 0
    finally:
        node.client.destroy()
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
