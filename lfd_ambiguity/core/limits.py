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
Size bounds on everything that arrives from outside, checked before any other work.

A message field is unbounded in ROS; without these a single demonstration could carry
megabytes of names that every error message and log line would then repeat.
"""

import re
from typing import Sequence

from .errors import LfdError

#: Longest primitive name, parameter name, value or event id accepted, in characters.
MAX_TEXT = 256
#: Most parameter entries in one demonstration or candidate instance.
MAX_PAIRS = 64
#: Most candidates in one choose-parameters request.
MAX_CANDIDATES = 1024
#: Most hypotheses one explanation lists.
MAX_TOP_N = 1000
#: Candidate instances a best-instance search (count or posterior) may score before it gives up.
BEST_INSTANCE_BUDGET = 4096
#: Free instances past which a support of 2^(free-1) / (2^free - 1) is given as exactly 1/2:
#: it exceeds 1/2 by less than 2^-4096, below what any float confidence can show.
EXACT_HALF_BEYOND = 4096


#: Characters no id, name or value may hold: C0 and C1 controls (NUL, escapes, line breaks),
#: the Unicode line and paragraph separators, lone surrogates and U+FFFD, the character rclpy
#: puts where a peer sent bytes that are not UTF-8.
_NOT_TEXT = re.compile('[\x00-\x1f\x7f-\x9f\u2028\u2029\ud800-\udfff\ufffd]')


def check_text(text: str, what: str) -> str:
    """Refuse a string longer than MAX_TEXT or that is not valid text; return it otherwise."""
    if not isinstance(text, str):
        raise LfdError(f'{what} must be a string, got {type(text).__name__}', 'bad_type')
    if len(text) > MAX_TEXT:
        raise LfdError(f'{what} is {len(text)} characters long (limit {MAX_TEXT})',
                       'oversized_string')
    found = _NOT_TEXT.search(text)
    if found is not None:
        raise LfdError(f'{what} is not valid text: {_named(found.group())} at character '
                       f'{found.start()} of {text!r}', 'bad_text')
    return text


def _named(char: str) -> str:
    """Name a character check_text refuses, so the sender knows what to fix."""
    if char == '\ufffd':
        return 'U+FFFD (what bytes that are not UTF-8 become: send UTF-8)'
    if '\ud800' <= char <= '\udfff':
        return f'a lone surrogate U+{ord(char):04X}'
    kind = 'line separator' if char in '\u2028\u2029' else 'control character'
    return f'the {kind} U+{ord(char):04X}'


def check_pairs(pairs: Sequence[tuple[str, str]], what: str) -> None:
    """Refuse too many parameter entries, or a name or value longer than MAX_TEXT."""
    if len(pairs) > MAX_PAIRS:
        raise LfdError(f'{what} has {len(pairs)} parameter entries (limit {MAX_PAIRS})',
                       'too_many_parameters')
    for index, (name, value) in enumerate(pairs):
        try:   # labels are built only to refuse: this runs for every new demonstration
            check_text(name, '')
            check_text(value, '')
            continue
        except LfdError:
            pass   # the same checks again below, to word the refusal (with no chained error)
        check_text(name, f'{what}: name of parameter entry {index}')
        check_text(value, f'{what}: value of parameter {name!r}')


def check_count(items: Sequence[object], limit: int, what: str, reason: str) -> None:
    """Refuse a list longer than ``limit``."""
    if len(items) > limit:
        raise LfdError(f'{what}: {len(items)} given (limit {limit})', reason)


def check_choice(choice: str, allowed: Sequence[str], what: str, reason: str) -> str:
    """
    Return ``choice`` if it is one of ``allowed``; refuse it by name otherwise.

    >>> check_choice('entropy', ('ambiguity', 'entropy'), 'criterion', 'unknown_criterion')
    'entropy'
    """
    if choice not in allowed:
        raise LfdError(f'unknown {what} {choice!r} (expected one of {", ".join(allowed)})',
                       reason)
    return choice


def check_known(name: str, known: Sequence[str], what: str, reason: str) -> str:
    """Refuse a named choice (a primitive, a strategy) that is oversized, empty or unknown."""
    check_text(name, f'{what} name')
    if not name:
        raise LfdError(f'the {what} name is empty', 'empty_name')
    if name not in known:
        raise LfdError(f'unknown {what} {name!r} (known: {", ".join(known)})', reason)
    return name
