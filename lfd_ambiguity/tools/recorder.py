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
Record topics into a rosbag2 (what ``ros2 bag record`` does, for machines without ros2cli).

Each topic is subscribed raw (the serialized CDR bytes are written as received, never
re-encoded) with a QoS that matches its publishers: RELIABLE and KEEP_ALL, TRANSIENT_LOCAL
when every publisher seen at start offers it (the latched ambiguity topics) or when asked with
--transient-local (publishers may not be discovered yet), else VOLATILE (the demonstration
topic, exactly the node's QoS). Runs until Ctrl-C, then closes the bag.
"""

import argparse
import importlib
import sys
import time
from typing import Any, Optional

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.utilities import remove_ros_args
from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                QosReliability, QosTime)
from rosbags.rosbag2 import StoragePlugin, Writer, WriterError

from .rosbag import typestore


def _message_class(msgtype: str) -> Any:
    package, kind, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)


def _bag_qos(qos: QoSProfile) -> Qos:
    """Describe a subscription's QoS as the offered profile stored in the bag's metadata."""
    durability = (QosDurability.TRANSIENT_LOCAL
                  if qos.durability == DurabilityPolicy.TRANSIENT_LOCAL
                  else QosDurability.VOLATILE)
    zero = QosTime(0, 0)
    return Qos(QosHistory.KEEP_ALL, 0, QosReliability.RELIABLE, durability, zero, zero,
               QosLiveliness.AUTOMATIC, zero, False)


class Recorder(Node):
    """Subscribes to each topic once its type is known and writes every message."""

    def __init__(self, writer: Writer, topics: list[str], discovery_timeout: float,
                 latched: tuple[str, ...] = ()) -> None:
        super().__init__('lfd_recorder')
        self.writer = writer
        self.counts: dict[str, int] = {}
        latched_topics = {self.resolve_topic_name(t.partition(':')[0]) for t in latched}
        for requested in list(topics) + [t for t in latched if t not in topics]:
            name, _, msgtype = requested.partition(':')
            topic = self.resolve_topic_name(name)
            if topic in self.counts:
                continue
            msgtype = msgtype or self._discover_type(topic, discovery_timeout)
            qos = self._qos(topic, topic in latched_topics)
            connection = writer.add_connection(topic, msgtype, typestore=typestore(),
                                               offered_qos_profiles=[_bag_qos(qos)])
            self.counts[topic] = 0
            self.create_subscription(_message_class(msgtype), topic,
                                     self._writer_for(topic, connection), qos, raw=True)
            durability = ('transient_local' if qos.durability == DurabilityPolicy.TRANSIENT_LOCAL
                          else 'volatile')
            print(f'recording {topic} ({msgtype}, {durability})', flush=True)

    def _discover_type(self, topic: str, timeout: float) -> str:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            types = dict(self.get_topic_names_and_types()).get(topic)
            if types:
                return types[0]
            rclpy.spin_once(self, timeout_sec=0.1)
        raise TimeoutError(f'topic {topic} did not appear within {timeout:g} s; give its type '
                           f'as {topic}:package/msg/Type')

    def _qos(self, topic: str, latched: bool) -> QoSProfile:
        publishers = self.get_publishers_info_by_topic(topic)
        latched = latched or bool(publishers) and all(
            p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publishers)
        return QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                          durability=(DurabilityPolicy.TRANSIENT_LOCAL if latched
                                      else DurabilityPolicy.VOLATILE))

    def _writer_for(self, topic: str, connection: Any):
        def write(data: bytes) -> None:
            self.writer.write(connection, self.get_clock().now().nanoseconds, data)
            self.counts[topic] += 1
            print(f'{topic} {self.counts[topic]}', flush=True)
        return write


def main(args: Optional[list[str]] = None) -> int:
    """Record until Ctrl-C; exit 2 with a message when a topic or the output is unusable."""
    argv = sys.argv if args is None else args
    parser = argparse.ArgumentParser(prog='lfd_record', description=__doc__.split('\n\n')[0])
    parser.add_argument('output', help='rosbag2 folder to create (must not exist)')
    parser.add_argument('--topic', action='append', dest='topics',
                        help='topic to record, NAME or NAME:package/msg/Type (repeatable; '
                             'default: demonstrations)')
    parser.add_argument('--transient-local', action='append', default=[], metavar='TOPIC',
                        help='record TOPIC as latched (TRANSIENT_LOCAL, e.g. ambiguity/grip) '
                             'whatever publishers are seen when recording starts (repeatable)')
    parser.add_argument('--storage', choices=('sqlite3', 'mcap'), default='sqlite3')
    parser.add_argument('--discovery-timeout', type=float, default=30.0,
                        help='seconds to wait for a topic whose type is not given')
    options = parser.parse_args(remove_ros_args(argv)[1:])
    try:
        writer = Writer(options.output, version=Writer.VERSION_LATEST,
                        storage_plugin=StoragePlugin[options.storage.upper()])
    except WriterError as error:
        print(f'lfd_record: {error}', file=sys.stderr)
        return 2
    rclpy.init(args=argv)
    node = None
    try:
        writer.open()
        node = Recorder(writer, options.topics or ['demonstrations'], options.discovery_timeout,
                        tuple(options.transient_local))
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (TimeoutError, OSError, ValueError, WriterError) as error:
        print(f'lfd_record: {error}', file=sys.stderr)
        return 2
    finally:
        if writer.storage:
            writer.close()
        if node is not None:
            print('wrote ' + ', '.join(f'{n} messages on {t}' for t, n in node.counts.items())
                  + f' to {options.output}', flush=True)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
