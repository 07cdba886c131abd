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
The node's learning state for every primitive, behind one facade with no ROS in it.

The ROS adapter translates messages into these calls and their results back into messages;
everything that decides (validation, learning, choosing, counting refusals) happens here.
"""

from collections import Counter
from typing import Mapping, Sequence

from .choosers import Choice, choose
from .config import PrimitiveConfig
from .errors import DemonstrationError, LfdError
from .learner import IntentionLearner, SpaceReport

Pairs = Sequence[tuple[str, str]]


class TeachingSession:
    """All primitives a node learns; refusals raise LfdError and change nothing."""

    def __init__(self, configs: Mapping[str, PrimitiveConfig]) -> None:
        self.learners: dict[str, IntentionLearner] = {
            name: config.learner() for name, config in configs.items()}
        self.accepted = 0
        self.refused: Counter[str] = Counter()

    @property
    def primitives(self) -> tuple[str, ...]:
        """Names of the configured primitives, in configuration order."""
        return tuple(self.learners)

    def learner(self, primitive: str) -> IntentionLearner:
        """Return the learner of ``primitive``; refuse an unknown name."""
        learner = self.learners.get(primitive)
        if learner is None:
            raise LfdError(f'unknown primitive {primitive!r} '
                           f'(known: {", ".join(self.learners)})', 'unknown_primitive')
        return learner

    def refuse(self, error: LfdError) -> LfdError:
        """Count a refusal by its reason and hand the error back for logging."""
        self.refused[error.reason] += 1
        return error

    def demonstrate(self, primitive: str, pairs: Pairs) -> SpaceReport:
        """Apply one demonstration; return the primitive's new state."""
        try:
            learner = self.learner(primitive)
            learner.demonstrate(pairs)
        except LfdError as error:
            raise self.refuse(error)
        self.accepted += 1
        return learner.report()

    def choose(self, primitive: str, candidates: Sequence[Pairs] = ()) -> Choice:
        """Answer choose-parameters; candidates are validated, each named by its index."""
        try:
            learner = self.learner(primitive)
            instances = []
            # Perceived objects repeat: validate each distinct candidate once, found by
            # object first (a caller may pass one object for equal candidates), then by value.
            by_object: dict[int, tuple[str, ...]] = {}
            by_value: dict[tuple, tuple[str, ...]] = {}
            for index, candidate in enumerate(candidates):
                instance = by_object.get(id(candidate))
                if instance is None:
                    key = tuple(candidate if isinstance(candidate, (list, tuple))
                                else dict(candidate).items())
                    instance = by_value.get(key)
                    if instance is None:
                        try:
                            instance = by_value[key] = learner.primitive.instance(candidate)
                        except LfdError as error:
                            raise LfdError(f'candidate {index}: {error}',
                                           error.reason) from None
                    by_object[id(candidate)] = instance
                instances.append(instance)
        except LfdError as error:
            raise self.refuse(error)
        return choose(learner.space, instances)

    def choose_rows(self, primitive: str, names: Sequence[str],
                    values: Sequence[str]) -> Choice:
        """
        Answer choose-parameters for candidates given as rows of values (the compact form).

        ``values`` holds one value per name in ``names`` for each candidate, row after row.
        Equal rows become one shared pairs list, so each distinct instance is validated once.
        """
        width = len(names)
        if width == 0 or len(values) % width:
            raise self.refuse(DemonstrationError(
                f'compact candidates: {len(values)} values do not fill rows of the '
                f'{width} names in candidate_parameters', 'ragged_candidates'))
        names = list(names)
        shared: dict[tuple[str, ...], list[tuple[str, str]]] = {}
        candidates = []
        flat = iter(values)
        for row in zip(*([flat] * width)):   # consecutive groups of ``width`` values
            named = shared.get(row)
            if named is None:
                named = shared[row] = list(zip(names, row))
            candidates.append(named)
        return self.choose(primitive, candidates)

    def report(self, primitive: str) -> SpaceReport:
        """Return the current state of one primitive."""
        return self.learner(primitive).report()
