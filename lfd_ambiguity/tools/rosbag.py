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
Read and write rosbag2 files of our topics with the rosbags library (no ROS install, no rclpy).

Our message types are registered in a rosbags typestore from the .msg files of
lfd_ambiguity_msgs (the source tree's msg_defs/msg, else the installed share/ folder), so a bag
recorded off the demonstration topic by ``ros2 bag record`` or ``lfd_record`` replays here.
"""

from functools import lru_cache
from pathlib import Path
from typing import Any, Iterator, Optional

from rosbags.rosbag2 import Reader, ReaderError
from rosbags.typesys import get_types_from_msg, get_typestore, Stores
from rosbags.typesys.store import Typestore

from .launching import PACKAGE_ROOT, shipped
from ..core.errors import ConfigError
from ..core.recordings.replay import RecordedDemonstration

MSG_PACKAGE = 'lfd_ambiguity_msgs'
DEMONSTRATION_TYPE = f'{MSG_PACKAGE}/msg/Demonstration'
AMBIGUITY_TYPE = f'{MSG_PACKAGE}/msg/Ambiguity'
_SOURCE_MSGS = 'msg_defs/msg'


def msg_directory() -> Path:
    """Find the .msg files of lfd_ambiguity_msgs: source tree first, then ROS prefixes."""
    try:
        return shipped(_SOURCE_MSGS, MSG_PACKAGE, 'msg')
    except FileNotFoundError:
        raise ConfigError(f'cannot find the .msg files of {MSG_PACKAGE} (looked in '
                          f'{PACKAGE_ROOT / _SOURCE_MSGS} and AMENT_PREFIX_PATH)',
                          'missing_msg_definitions') from None


@lru_cache(maxsize=1)
def typestore() -> Typestore:
    """Return a ROS 2 Jazzy typestore with our message types registered."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types: dict[str, Any] = {}
    for path in sorted(msg_directory().glob('*.msg')):
        types.update(get_types_from_msg(path.read_text(encoding='utf-8'),
                                        f'{MSG_PACKAGE}/msg/{path.stem}'))
    store.register(types)
    return store


def absolute(topic: str) -> str:
    """Return a topic name as it is stored in a bag (absolute)."""
    return topic if topic.startswith('/') else '/' + topic


def read_messages(bag: str, topic: str,
                  msgtype: Optional[str] = None) -> Iterator[tuple[int, Any]]:
    """Yield (receive time in ns, message) of one topic, in bag order."""
    path = Path(bag)
    if path.is_file():
        path = path.parent
    try:
        with Reader(path) as reader:
            connections = [c for c in reader.connections if c.topic == absolute(topic)]
            if not connections:
                found = ', '.join(sorted({c.topic for c in reader.connections})) or 'none'
                raise ConfigError(f'{bag}: no topic {absolute(topic)} (topics: {found})',
                                  'missing_topic')
            for connection in connections:
                if msgtype and connection.msgtype != msgtype:
                    raise ConfigError(f'{bag}: {absolute(topic)} has type '
                                      f'{connection.msgtype}, expected {msgtype}', 'wrong_type')
            store = typestore()
            for connection, stamp, raw in reader.messages(connections=connections):
                yield stamp, store.deserialize_cdr(raw, connection.msgtype)
    except (ReaderError, FileNotFoundError) as error:
        raise ConfigError(f'{bag}: not a readable rosbag2: {error}', 'bad_bag') from None


def from_bag(bag: str, topic: str = 'demonstrations') -> list[RecordedDemonstration]:
    """Return the demonstrations recorded on ``topic``, in the order they were received."""
    return [RecordedDemonstration(msg.primitive,
                                  tuple((p.name, p.value) for p in msg.parameters),
                                  msg.id, stamp)
            for stamp, msg in read_messages(bag, topic, DEMONSTRATION_TYPE)]


def is_bag(path: str) -> bool:
    """Tell whether ``path`` is a rosbag2 (a folder with metadata.yaml, or a file in one)."""
    candidate = Path(path)
    folder = candidate if candidate.is_dir() else candidate.parent
    return (folder / 'metadata.yaml').is_file() and (
        candidate.is_dir() or candidate.suffix in ('.db3', '.mcap'))
