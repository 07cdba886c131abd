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
Perceived candidates as their distinct instances, and the ranking of a choice over them.

A robot perceives the same kind of object many times, so a request of n candidates holds few
distinct instances. Each distinct one is validated and scored once; only the final ranking
(candidate indices, best first) and the per-candidate columns are as long as the request.
"""

from dataclasses import dataclass
from functools import cached_property
from itertools import groupby
from numbers import Real
from operator import itemgetter
from typing import Any, Callable, Hashable, NamedTuple, Optional, Sequence, Union

from ..errors import LfdError
from ..limits import check_count, check_pairs, check_text, MAX_CANDIDATES, MAX_PAIRS
from ..spaces.value_sets import Instance, Primitive, VALIDATED_MEMO_SIZE

Pairs = Sequence[tuple[str, str]]
#: Most name lists (``candidate_parameters``) whose validated rows are kept.
KNOWN_NAME_LISTS = 64


@dataclass(frozen=True)
class Candidates:
    """The distinct instances of a candidate list and, per candidate, which one it is."""

    distinct: tuple[Instance, ...]
    #: Per candidate, in request order: its index into ``distinct``.
    which: tuple[int, ...]

    @classmethod
    def of(cls, instances: Union['Candidates', Sequence[Instance]]) -> 'Candidates':
        """Group already-validated instances by distinct instance (first appearance first)."""
        if isinstance(instances, Candidates):
            return instances
        slots: dict[Instance, int] = {}
        which = tuple([slots.setdefault(x, len(slots)) for x in instances])
        return cls(tuple(slots), which)

    def __len__(self) -> int:
        return len(self.which)

    def instance(self, index: int) -> Instance:
        """Return the instance of the candidate at ``index`` (request order)."""
        return self.distinct[self.which[index]]

    def instances(self) -> list[Instance]:
        """Return every candidate's instance, in request order."""
        return [self.distinct[j] for j in self.which]

    def spread(self, per_distinct: Sequence) -> tuple:
        """Return per candidate, in request order, the entry of its distinct instance."""
        if len(self.distinct) == 1:
            return (per_distinct[0],) * len(self.which)
        return self._spreader(per_distinct)

    @cached_property
    def _spreader(self) -> Callable[[Sequence], tuple]:
        """One itemgetter over ``which``, built once for every column of a ranking."""
        return lambda values: column(values, self.which)


class Ranking(NamedTuple):
    """Every candidate best first (``order``), and per candidate its score (request order)."""

    #: Candidate indices, best first: acceptable ones by exact confidence (ties by index),
    #: then the others the same way.
    order: tuple[int, ...] = ()
    #: Per candidate, in request order: confidence under the strategy, as a float.
    confidence: tuple[float, ...] = ()
    #: Per candidate, in request order: whether the strategy would execute it.
    acceptable: tuple[bool, ...] = ()

    def scores(self) -> list[tuple[int, float, bool]]:
        """Return (index, confidence, acceptable) of every candidate, best first."""
        return [(k, self.confidence[k], self.acceptable[k]) for k in self.order]


def rank(candidates: Candidates, confidences: Sequence[Real],
         acceptable: Sequence[bool]) -> Ranking:
    """
    Rank candidates from the exact confidence and acceptability of each DISTINCT instance.

    The distinct instances are ordered once by (acceptable, exact confidence); equal ones form
    one class. Candidates are then sorted stably by their class's place, so ties keep request
    order: the same ranking as sorting every candidate by (acceptable, confidence, index).
    Rounding to float keeps order (a < b gives float(a) <= float(b)), so the floats order the
    classes and exact values are compared only where floats are equal.
    """
    acceptable = list(acceptable)
    floats = [float(c) for c in confidences]
    keys = list(zip(acceptable, floats))
    # Stable, also reversed: equal keys keep their order.
    by_score = sorted(range(len(keys)), key=keys.__getitem__, reverse=True)
    place, class_of = -1, [0] * len(keys)
    for _, tied in groupby(by_score, keys.__getitem__):
        tied = list(tied)
        exact = [confidences[j] for j in tied]
        if exact.count(exact[0]) < len(exact):   # equal floats of unequal exact values
            tied.sort(key=confidences.__getitem__, reverse=True)
            exact = [confidences[j] for j in tied]
            for j, value, before in zip(tied, exact, [None] + exact):
                place += before is None or value != before
                class_of[j] = place
            continue
        place += 1
        for j in tied:
            class_of[j] = place
    count = len(candidates)
    if place <= 0:   # one class (or none): request order, every candidate scored alike
        if not keys:
            return Ranking()
        return Ranking(tuple(range(count)), (floats[0],) * count, (acceptable[0],) * count)
    spread = candidates.spread
    order = tuple(sorted(range(count), key=spread(class_of).__getitem__))
    return Ranking(order, spread(floats), spread(acceptable))


def column(values: Any, keys: Sequence) -> tuple:
    """Return ``tuple(values[k] for k in keys)``, in one C call (operator.itemgetter)."""
    if len(keys) > 1:
        return itemgetter(*keys)(values)
    return (values[keys[0]],) if keys else ()


class KnownRows:
    """
    Rows of the compact form already validated, with their instances, per primitive and names.

    Whether a row is valid, and its instance, depend only on the primitive's configuration,
    the names and the row: a robot perceiving the same objects again is not checked again.
    Only valid rows are kept; bounded (cleared when full).
    """

    def __init__(self) -> None:
        self._by_names: dict[tuple, tuple[Primitive, dict[tuple, Instance]]] = {}

    def of(self, primitive: Primitive, names: Sequence[str]) -> Optional[dict[tuple, Instance]]:
        """Return the known rows of ``primitive`` under ``names`` (None if names don't hash)."""
        try:
            key = (primitive.name, tuple(names))
            entry = self._by_names.get(key)
        except TypeError:
            return None
        if entry is None or entry[0] is not primitive:
            if len(self._by_names) >= KNOWN_NAME_LISTS:
                self._by_names.clear()
            entry = self._by_names[key] = (primitive, {})
        return entry[1]


def validated(primitive: Primitive, rows: Sequence[Hashable],
              pairs_of: Callable[[Hashable], Pairs], names: Sequence[str] = (),
              known: Optional[dict[Hashable, Instance]] = None) -> Candidates:
    """
    Validate candidates given as rows, each distinct row once; refusals name the candidate.

    ``pairs_of(row)`` gives a row's (name, value) pairs. With ``names`` (every row has these
    parameter names, in this order: the compact form) the names are checked once. A refusal
    names the index of the first bad candidate, as a check of every candidate in order would.
    ``known`` (see :class:`KnownRows`) holds rows validated before, and takes the new ones.
    """
    check_count(rows, MAX_CANDIDATES, 'candidates', 'too_many_candidates')
    try:
        first = dict.fromkeys(rows)   # the distinct rows, in order of first appearance
    except TypeError:   # unhashable pieces (lists): every row on its own
        return validated(primitive, range(len(rows)), lambda k: pairs_of(rows[k]))
    known = {} if known is None else known
    check: Optional[Callable[[Sequence[str]], None]] = None   # at the first row not known
    slots: dict[Instance, int] = {}
    for row in first:
        instance = known.get(row)
        if instance is None:
            items = pairs_of(row)
            try:
                if not names:
                    check_pairs(items, primitive.name)
                else:
                    check = check or _values_checker(names, primitive.name)
                    check(row)
                instance = primitive.instance(items)
            except LfdError as error:
                raise type(error)(f'candidate {rows.index(row)}: {error}',
                                  error.reason) from None
            if len(known) >= VALIDATED_MEMO_SIZE:
                known.clear()
            known[row] = instance
        first[row] = slots.setdefault(instance, len(slots))
    return Candidates(tuple(slots), column(first, rows))


def _values_checker(names: Sequence[str], what: str) -> Callable[[Sequence[str]], None]:
    """Check the shared names once; return the check of a row's values (as check_pairs)."""
    try:
        if len(names) > MAX_PAIRS:
            raise LfdError('', 'too_many_parameters')
        for index, name in enumerate(names):
            check_text(name, f'{what}: name of parameter entry {index}')
    except LfdError:   # a bad name: every row fails; let check_pairs word it, in its order
        return lambda row: check_pairs(tuple(zip(names, row)), what)
    labels = [f'{what}: value of parameter {name!r}' for name in names]

    def check(row: Sequence[str]) -> None:
        for value, label in zip(row, labels):
            check_text(value, label)
    return check
