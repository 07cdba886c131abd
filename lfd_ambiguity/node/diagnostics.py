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
The node's health on /diagnostics (diagnostic_msgs/DiagnosticArray, as ros/diagnostics does).

Two statuses: ``<node>: learning`` counts every input of this run by outcome (received,
accepted, duplicate, refused, and refusals by reason), so a burst can be accounted for, and
the demonstrations of each recognised-behaviour topic (``demonstrations.<topic>.<outcome>``);
``<node>: journal`` tells where learning is kept and whether it is being kept.
"""

from datetime import datetime, timezone
from typing import Iterable, Mapping, Optional

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from std_msgs.msg import Header

from ..core import TeachingSession

#: Ambiguities with more digits than this are shown as a power of two.
_SHOWN_DIGITS = 64


def _values(pairs: Iterable[tuple[str, object]]) -> list[KeyValue]:
    return [KeyValue(key=key, value=str(value)) for key, value in pairs]


#: Per-topic counters of demonstrations, by topic then outcome.
TopicCounts = Mapping[str, Mapping[str, int]]


def learning_status(session: TeachingSession, node_name: str,
                    topics: Optional[TopicCounts] = None) -> DiagnosticStatus:
    """Count inputs by kind and outcome, refusals by reason, per topic, and each state."""
    counts = session.counts()
    pairs: list[tuple[str, object]] = list(counts)
    pairs += [(f'demonstrations.{topic}.{outcome}', n)
              for topic, outcomes in (topics or {}).items() for outcome, n in outcomes.items()]
    for name in session.primitives:
        report = session.report(name)
        digits = report.ambiguity.decimal(_SHOWN_DIGITS)
        pairs += [(f'{name}.demonstrations', report.demonstrations),
                  (f'{name}.ambiguity', digits if digits is not None
                   else f'2^{report.ambiguity.log2:.6f}')]
    count = dict(counts)
    refused = sum(n for key, n in counts if key.startswith('refused.'))
    return DiagnosticStatus(
        level=DiagnosticStatus.OK, name=f'{node_name}: learning', hardware_id='',
        message=f'{count.get("demonstration.accepted", 0)} demonstrations accepted, '
                f'{count.get("demonstration.duplicate", 0)} duplicates, '
                f'{refused} requests refused',
        values=_values(pairs))


def _iso(stamp: float | None) -> str:
    if stamp is None:
        return ''
    return datetime.fromtimestamp(stamp, timezone.utc).isoformat(timespec='milliseconds')


def journal_status(session: TeachingSession, node_name: str) -> DiagnosticStatus:
    """Report the journal's path, size, last commit and errors; WARN when there is none."""
    name = f'{node_name}: journal'
    health = session.journal_health()
    if health is None:
        return DiagnosticStatus(level=DiagnosticStatus.WARN, name=name, hardware_id='',
                                message='journal disabled (journal_path is empty): learning '
                                        'is lost when the node stops',
                                values=_values([('path', ''), ('replayed', 0)]))
    # ERROR while commits fail, the journal is lost, or was just restored; OK again once a
    # commit succeeds (the error count stays).
    level = DiagnosticStatus.OK if health.status == 'ok' else DiagnosticStatus.ERROR
    message = f'{health.events} events journaled'
    if health.status != 'ok':
        message = f'{health.errors} journal error(s), last: {health.last_error}'
    elif health.errors:
        message += f'; {health.errors} earlier error(s), last: {health.last_error}'

    return DiagnosticStatus(level=level, name=name, hardware_id='', message=message,
                            values=_values([
                                ('path', health.path), ('events', health.events),
                                ('last_sequence', health.last_sequence),
                                ('last_commit', _iso(health.last_commit)),
                                ('errors', health.errors), ('last_error', health.last_error),
                                ('status', health.status),
                                ('synchronous', health.synchronous),
                                ('journal_sync', health.sync),
                                ('replayed', session.replayed),
                                ('configuration_fingerprint', health.fingerprint)]))


def diagnostic_array(session: TeachingSession, node_name: str, stamp: Time,
                     topics: Optional[TopicCounts] = None) -> DiagnosticArray:
    """Build the array the node publishes periodically (checking the journal is in place)."""
    if session.journal is not None:
        session.journal.watch()   # one stat: a journal removed while idle is restored now
    return DiagnosticArray(header=Header(stamp=stamp), status=[
        learning_status(session, node_name, topics), journal_status(session, node_name)])
