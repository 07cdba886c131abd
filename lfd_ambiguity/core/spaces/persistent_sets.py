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
An immutable set that grows in O(1): the demonstrated values and instances of a space.

Hypothesis spaces are immutable (each demonstration gives a new H_{j+1}), so the set of what
was demonstrated must be too; copying a frozenset on every new value would make each update
O(|D|). Versions here share one append-only log: a version is "the first n items of the log".
Extending the newest version appends in place; extending an older one (a branch, e.g. a
look-ahead from a past state) copies its prefix once.
"""

from collections.abc import Hashable, Iterable, Iterator, Set
from itertools import islice
import threading
from typing import Generic, Optional, TypeVar

T = TypeVar('T', bound=Hashable)

_new = object.__new__

#: Guards every log's append (held for a few instructions; one lock is plenty).
_APPEND = threading.Lock()


class _Log(Generic[T]):
    """Items in insertion order and their positions, shared by every version."""

    __slots__ = ('items', 'positions')

    def __init__(self, items: list[T]) -> None:
        self.items = items
        self.positions = {item: k for k, item in enumerate(items)}


class PersistentSet(Set, Generic[T]):
    """An immutable set; ``add`` returns a new version in O(1) amortised."""

    __slots__ = ('_log', '_length', '_frozen')

    def __init__(self, items: Iterable[T] = ()) -> None:
        unique = list(dict.fromkeys(items))
        self._log: _Log[T] = _Log(unique)
        self._length = len(unique)
        self._frozen: Optional[frozenset[T]] = None

    @classmethod
    def _from_iterable(cls, items: Iterable[T]) -> 'PersistentSet[T]':
        return cls(items)

    def __contains__(self, item: object) -> bool:
        position = self._log.positions.get(item)  # type: ignore[call-overload]
        return position is not None and position < self._length

    def __len__(self) -> int:
        return self._length

    def __iter__(self) -> Iterator[T]:
        """Iterate in insertion order (the order of first demonstration)."""
        return islice(self._log.items, self._length)

    def __hash__(self) -> int:
        return hash(self.frozen())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, PersistentSet) and other._log is self._log:
            return other._length == self._length
        return Set.__eq__(self, other)

    def __repr__(self) -> str:
        return f'PersistentSet({list(self)!r})'

    def add(self, item: T) -> 'PersistentSet[T]':
        """Return this set with ``item`` added (itself if present); this version is unchanged."""
        log, length = self._log, self._length
        position = log.positions.get(item)
        if position is not None and position < length:
            return self
        with _APPEND:
            if len(log.items) == length:         # the newest version: extend the log
                log.items.append(item)
                log.positions[item] = length
            elif log.items[length] != item:      # else another version took this very step
                log = _Log(log.items[:length] + [item])   # a branch: copy the prefix once
        version = _new(type(self))
        version._log, version._length, version._frozen = log, length + 1, None
        return version

    def frozen(self) -> frozenset[T]:
        """Return the items as a frozenset (built once per version, on demand)."""
        if self._frozen is None:
            self._frozen = frozenset(self)
        return self._frozen
