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
Where ambiguity histories come from: (primitive, demonstrations, log2 ambiguity) points.

Every source is an iterable of :data:`Point`, so the plot does not care whether the points come
from a running system (:func:`live_points`), a CSV file (:func:`csv_points`) or a node's journal
replayed through the core (:func:`journal_points`).
"""

import csv
import math
import time
from typing import Iterable, Iterator, Optional

#: One state of one primitive: after ``demonstrations`` demonstrations, log2 of its ambiguity
#: (-inf when the space collapsed).
Point = tuple[str, int, float]
CSV_COLUMNS = ('primitive', 'demonstrations', 'log2_ambiguity')


class SourceError(ValueError):
    """A history that cannot be read; the message names the file, line and field."""


def csv_points(path: str) -> Iterator[Point]:
    """
    Read points from a CSV with a header naming at least ``CSV_COLUMNS``.

    Other columns (stamp, ambiguity, ...) are ignored, so a recorded topic dump works as is.
    """
    try:
        stream = open(path, newline='', encoding='utf-8')
    except OSError as error:
        raise SourceError(f'{path}: {error.strerror}') from None
    with stream:
        reader = csv.DictReader(stream)
        missing = [c for c in CSV_COLUMNS if c not in (reader.fieldnames or ())]
        if missing:
            raise SourceError(f'{path}: missing column(s) {", ".join(missing)} '
                              f'(header: {", ".join(reader.fieldnames or ()) or "none"})')
        for row in reader:
            where = f'{path}:{reader.line_num}'
            try:
                demonstrations = int(row['demonstrations'])
                log2 = float(row['log2_ambiguity'])
            except (TypeError, ValueError):
                raise SourceError(f'{where}: demonstrations must be an integer and '
                                  f'log2_ambiguity a number, got {row["demonstrations"]!r}, '
                                  f'{row["log2_ambiguity"]!r}') from None
            if demonstrations < 0 or math.isnan(log2) or log2 == math.inf:
                raise SourceError(f'{where}: impossible state ({demonstrations}, {log2})')
            if not row['primitive']:
                raise SourceError(f'{where}: empty primitive')
            yield row['primitive'], demonstrations, log2


def journal_points(journal_path: str, params_file: str) -> Iterator[Point]:
    """
    Replay a stopped node's journal through the core, one point per state-changing event.

    It takes the session's own replay path, so it reads a journal exactly as the node starts
    from it. The params file must be the node's: the journal refuses another configuration,
    as the node does (it records primitives the journal does not know yet, as the node would).
    """
    from pathlib import Path

    from ..core import (ConfigError, Journal, LfdError, load_params_file, primitives_config,
                        TeachingSession)
    if not Path(journal_path).is_file():
        raise SourceError(f'{journal_path}: no such journal')
    try:
        configs = primitives_config(load_params_file(params_file))
    except (ConfigError, OSError) as error:
        raise SourceError(f'{params_file}: {error}') from None
    session = TeachingSession(configs)
    try:
        with Journal(journal_path) as journal:
            for event in session.replay(journal):
                report = session.report(event.primitive)
                yield report.primitive, report.demonstrations, report.ambiguity.log2
    except LfdError as error:   # JournalError included: a mismatch, a lock, a corrupt file
        raise SourceError(str(error)) from None


def discover_primitives(client, timeout: float) -> list[str]:
    """Return the primitives whose ``ambiguity/<primitive>`` topics are seen within timeout."""
    prefix = client.node.resolve_topic_name('ambiguity') + '/'
    found: list[str] = []

    def look() -> bool:
        found[:] = sorted(name[len(prefix):]
                          for name, types in client.node.get_topic_names_and_types()
                          if name.startswith(prefix)
                          and 'lfd_ambiguity_msgs/msg/Ambiguity' in types)
        return bool(found)

    client.wait_until(look, timeout)
    return found


def live_points(primitives: Optional[Iterable[str]], duration: float,
                until: Optional[int] = None, discover_timeout: float = 10.0,
                report=print, ros_args: Optional[list[str]] = None) -> list[Point]:
    """
    Subscribe to a running node's latched ``ambiguity/<primitive>`` topics and collect points.

    Stops after ``duration`` seconds, once every primitive counts ``until`` demonstrations,
    or at Ctrl-C (KeyboardInterrupt only when nothing was seen yet).
    The topic keeps only the latest state, so states skipped during a burst are not seen.
    """
    import rclpy

    from ..client import AmbiguityClient
    owns_context = not rclpy.ok()
    if owns_context:
        rclpy.init(args=['lfd_plot', *(ros_args or [])])   # remappings, e.g. a namespace
    client = AmbiguityClient(f'lfd_plot_{time.monotonic_ns()}')
    points: list[Point] = []
    latest: dict[str, int] = {}
    try:
        names = list(primitives or discover_primitives(client, discover_timeout))
        if not names:
            raise SourceError('no ambiguity/<primitive> topic found; is the node running '
                              '(same ROS_DOMAIN_ID)?')
        report(f'watching {", ".join("ambiguity/" + n for n in names)}')

        def receive(msg) -> None:
            points.append((msg.primitive, msg.demonstrations, msg.log2_ambiguity))
            latest[msg.primitive] = msg.demonstrations

        for name in names:
            client.on_ambiguity(name, receive)
        try:
            client.wait_until(lambda: until is not None
                              and all(latest.get(n, -1) >= until for n in names), duration)
        except KeyboardInterrupt:   # Ctrl-C ends the watch early: keep what was seen
            if not points:
                raise
            report(f'interrupted after {len(points)} points')
        return points
    finally:
        client.destroy()
        if owns_context:
            rclpy.try_shutdown()
