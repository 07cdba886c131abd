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

from .choosers import Choice
from .config import PrimitiveConfig
from .errors import ConfigError, LfdError
from .explanations import explain, Explanations
from .learner import IntentionLearner, SpaceReport
from .strategies import check_strategy, choose_with, DEFAULT_STRATEGY
from .suggestions import DEFAULT_CRITERION, suggest, Suggestions
from .value_sets import Instance

Pairs = Sequence[tuple[str, str]]
#: Most hypotheses one explanation lists.
MAX_TOP_N = 1000


class TeachingSession:
    """All primitives a node learns; refusals raise LfdError and change nothing."""

    def __init__(self, configs: Mapping[str, PrimitiveConfig],
                 choose_strategy: str = DEFAULT_STRATEGY) -> None:
        self.learners: dict[str, IntentionLearner] = {
            name: config.learner() for name, config in configs.items()}
        self.accepted = 0
        self.refused: Counter[str] = Counter()
        try:
            self.choose_strategy = check_strategy(choose_strategy)
        except LfdError as error:
            raise ConfigError(f'choose_strategy: {error}', error.reason) from None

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

    def feedback(self, primitive: str, pairs: Pairs, correct: bool) -> SpaceReport:
        """Apply the teacher's verdict on an attempt (right or wrong); return the new state."""
        try:
            learner = self.learner(primitive)
            learner.feedback(pairs, correct)
        except LfdError as error:
            raise self.refuse(error)
        self.accepted += 1
        return learner.report()

    def _instances(self, learner: IntentionLearner, candidates: Sequence[Pairs]
                   ) -> list[Instance]:
        instances = []
        for index, candidate in enumerate(candidates):
            try:
                instances.append(learner.primitive.instance(candidate))
            except LfdError as error:
                raise LfdError(f'candidate {index}: {error}', error.reason) from None
        return instances

    def choose(self, primitive: str, candidates: Sequence[Pairs] = (),
               strategy: str = '') -> Choice:
        """Answer choose-parameters; candidates are validated, each named by its index."""
        try:
            learner = self.learner(primitive)
            instances = self._instances(learner, candidates)
            chosen = check_strategy(strategy or self.choose_strategy)
            return choose_with(chosen, learner.hypotheses, learner.positives,
                               learner.posterior, instances)
        except LfdError as error:
            raise self.refuse(error)

    def explain(self, primitive: str, top_n: int, containing: Pairs = ()) -> Explanations:
        """Return the ``top_n`` most probable hypotheses of a primitive with phrases."""
        try:
            learner = self.learner(primitive)
            if not 1 <= top_n <= MAX_TOP_N:
                raise LfdError(f'top_n must be between 1 and {MAX_TOP_N}, got {top_n}',
                               'bad_top_n')
            instance = learner.primitive.instance(containing) if containing else None
            return explain(learner.posterior(), top_n, instance)
        except LfdError as error:
            raise self.refuse(error)

    def suggest(self, primitive: str, candidates: Sequence[Pairs] = (),
                criterion: str = '') -> Suggestions:
        """Rank what the teacher could show next by its expected effect (exact)."""
        try:
            learner = self.learner(primitive)
            instances = self._instances(learner, candidates)
            return suggest(learner, instances, criterion or DEFAULT_CRITERION)
        except LfdError as error:
            raise self.refuse(error)

    def report(self, primitive: str) -> SpaceReport:
        """Return the current state of one primitive."""
        return self.learner(primitive).report()
