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
Snapshots: the learning state of every primitive as plain JSON, and back.

A snapshot taken after journal event #S plus the events after S rebuilds exactly the state a
replay of every event does, so a start-up costs the size of the state, not of the history.
A learner's state is what replay rebuilds: the values each cart set holds (or the instances
of the unrestricted space) in the order they came, the demonstrated instances with their
repeats in the order of their first demonstration, the confirmed and the wrong instances, and
the two verdict counters. Everything here is plain Python; the learner converts.
"""

from dataclasses import dataclass
from typing import Any, Mapping

#: Version of the snapshot layout below; a snapshot of another version is not used.
FORMAT = 1

Row = tuple[str, ...]


class SnapshotError(ValueError):
    """A snapshot that cannot be used: it does not fit the configuration or is malformed."""


@dataclass(frozen=True)
class LearnerState:
    """
    One primitive's learning state, as replay would rebuild it.

    ``space`` holds one row per parameter (a Cartesian space: the values demonstrated or
    confirmed, first first) or one row per instance (the unrestricted space: the distinct
    positive instances, first first). ``confirmed`` and ``negatives`` are sorted.
    """

    space: tuple[Row, ...] = ()
    demonstrated: tuple[tuple[Row, int], ...] = ()
    confirmed: tuple[Row, ...] = ()
    negatives: tuple[Row, ...] = ()
    positive_feedback: int = 0
    negative_feedback: int = 0

    @property
    def demonstrations(self) -> int:
        """Count the demonstrations with their repeats."""
        return sum(times for _, times in self.demonstrated)

    def to_json(self) -> dict[str, Any]:
        """Return the state as plain JSON values (lists, strings, integers)."""
        return {'space': [list(row) for row in self.space],
                'demonstrated': [[list(row), times] for row, times in self.demonstrated],
                'confirmed': [list(row) for row in self.confirmed],
                'negatives': [list(row) for row in self.negatives],
                'positive_feedback': self.positive_feedback,
                'negative_feedback': self.negative_feedback}

    @classmethod
    def from_json(cls, data: Any) -> 'LearnerState':
        """Read a state written by :meth:`to_json`; refuse (SnapshotError) any other shape."""
        if not isinstance(data, Mapping):
            raise SnapshotError('a primitive state is not a mapping')
        demonstrated = []
        for item in _list(data, 'demonstrated'):
            if not (isinstance(item, list) and len(item) == 2 and _count(item[1]) > 0):
                raise SnapshotError('a demonstrated entry is not [instance, count > 0]')
            demonstrated.append((_row(item[0]), item[1]))
        return cls(tuple(_row(row) for row in _list(data, 'space')), tuple(demonstrated),
                   tuple(_row(row) for row in _list(data, 'confirmed')),
                   tuple(_row(row) for row in _list(data, 'negatives')),
                   _count(data.get('positive_feedback')),
                   _count(data.get('negative_feedback')))


def encode(states: Mapping[str, LearnerState], fingerprints: Mapping[str, str],
           events: int) -> dict[str, Any]:
    """Return a session's snapshot: every primitive's state, its fingerprint, events covered."""
    return {'format': FORMAT, 'events': events,
            'primitives': {name: {'fingerprint': fingerprints[name], **state.to_json()}
                           for name, state in states.items()}}


def decode(data: Any, fingerprints: Mapping[str, str]) -> tuple[int, dict[str, LearnerState]]:
    """
    Return (events covered, state per primitive) of a snapshot taken under ``fingerprints``.

    A primitive of the snapshot that is not configured, or configured differently, refuses
    the whole snapshot; a configured primitive it does not hold starts fresh.
    """
    if not isinstance(data, Mapping) or data.get('format') != FORMAT:
        raise SnapshotError(f'not a snapshot of format {FORMAT}')
    primitives = data.get('primitives')
    if not isinstance(primitives, Mapping):
        raise SnapshotError('it lists no primitives')
    states = {}
    for name, state in primitives.items():
        if name not in fingerprints:
            raise SnapshotError(f'primitive {name!r} is not configured')
        if not isinstance(state, Mapping) or state.get('fingerprint') != fingerprints[name]:
            raise SnapshotError(f'primitive {name!r} was configured differently')
        states[name] = LearnerState.from_json(state)
    return _count(data.get('events')), states


def _list(data: Mapping[str, Any], key: str) -> list:
    value = data.get(key)
    if not isinstance(value, list):
        raise SnapshotError(f'{key!r} is not a list')
    return value


def _row(value: Any) -> Row:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise SnapshotError('a row is not a list of strings')
    return tuple(value)


def _count(value: Any) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or value < 0:
        raise SnapshotError(f'a count is not a natural number: {value!r}')
    return value
