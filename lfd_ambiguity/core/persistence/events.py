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
State-changing events: the only things that change what a session has learned.

Every event is journaled before it is applied, and replaying the journaled events in order
rebuilds the state exactly. ``payload`` holds plain JSON values only.
"""

from dataclasses import dataclass, field
import hashlib
import json
from typing import Any, Mapping, Optional, TYPE_CHECKING

if TYPE_CHECKING:   # the learner (numpy) stays out of the journal's imports
    from ..learner import SpaceReport

#: A positive example: payload ``{'parameters': {name: value, ...}}`` in parameter order.
DEMONSTRATION = 'demonstration'
#: The teacher's verdict on an attempt: ``{'parameters': {...}, 'correct': bool}``.
FEEDBACK = 'feedback'
#: Forget one primitive's learning: empty payload.
RESET = 'reset'


@dataclass(frozen=True)
class Event:
    """One state change of one primitive, as journaled; ``event_id`` names it for idempotence."""

    kind: str
    primitive: str
    event_id: str
    payload: Mapping[str, Any] = field(default_factory=dict)

    @property
    def payload_json(self) -> str:
        """Canonical JSON of the payload, as journaled: built once per event (never mutated)."""
        kept = self.__dict__   # not a field: equality and hashing ignore it
        text = kept.get('_payload_json')
        if text is None:
            text = kept['_payload_json'] = canonical_json(self.payload)
        return text

    def content(self) -> str:
        """Canonical JSON of what the event says: two deliveries with equal content are one."""
        # What canonical_json([kind, primitive, payload]) writes, the payload's part reused.
        return f'[{_ENCODER.encode(self.kind)},{_ENCODER.encode(self.primitive)},' \
               f'{self.payload_json}]'

    def digest(self) -> bytes:
        """Short hash of the content, kept per id to recognise a re-sent event."""
        kept = self.__dict__.get('_digest')
        if kept is None:
            kept = self.__dict__['_digest'] = hashlib.blake2b(
                self.content().encode('utf-8'), digest_size=16).digest()
        return kept

    def with_id(self, event_id: str) -> 'Event':
        """
        Return the same content under another id: its JSON and digest reused, not rebuilt.

        The content (kind, primitive, payload) does not hold the id, so both are equal.
        """
        other = object.__new__(Event)   # the fields and the kept JSON and digest, copied
        fields = other.__dict__
        fields.update(self.__dict__)
        fields['event_id'] = event_id
        return other


@dataclass(frozen=True)
class Applied:
    """
    The outcome of an accepted event: everything a response needs, so no adapter asks a learner.

    The primitive's new state, whether the event was a duplicate, where it was journaled, and
    how many demonstrations it forgot (a reset).
    """

    event: Event
    report: 'SpaceReport'
    duplicate: bool = False
    sequence: Optional[int] = None
    demonstrations_cleared: int = 0


#: json.dumps(value, sort_keys=True, separators=(',', ':')), built once, not per call.
_ENCODER = json.JSONEncoder(sort_keys=True, separators=(',', ':'))


def canonical_json(value: Any) -> str:
    """Serialise deterministically (sorted keys, no spaces), as journal and fingerprints do."""
    return _ENCODER.encode(value)
