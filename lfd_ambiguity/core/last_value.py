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

"""A one-slot memo: the value made from the last key, given again while the key is unchanged."""

import operator
from typing import Any, Callable, Generic, Optional, TypeVar

V = TypeVar('V')

#: The key test for immutable keys handed out again when unchanged: the very same object.
same = operator.is_


def equal(kept: Any, key: Any) -> bool:
    """Tell whether ``key`` equals ``kept``: identity first (as containers compare), then ==."""
    return kept is key or kept == key


_NOTHING = object()


class LastValue(Generic[V]):
    """
    The value made from the last key, kept while a new key passes the memo's test.

    The test (``same``, ``equal`` or a test of the memo's own) is fixed when the memo is made
    and takes the kept key and the new one; nothing passes before the first :meth:`keep`.
    """

    __slots__ = ('key', 'value', '_test')

    def __init__(self, test: Callable[[Any, Any], bool]) -> None:
        self.key: Any = _NOTHING
        self.value: Optional[V] = None
        self._test = test

    def holds(self, key: Any) -> bool:
        """Tell whether the kept value was made from ``key`` (by the memo's test)."""
        kept, test = self.key, self._test
        if test is same:        # the usual tests inline: no call on every demonstration
            return kept is key
        if test is equal:
            return kept is key or (kept is not _NOTHING and kept == key)
        return kept is not _NOTHING and test(kept, key)

    def keep(self, key: Any, value: V) -> V:
        """Keep ``value`` as the one made from ``key``; return it."""
        self.key = key
        self.value = value
        return value
