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

"""One primitive's learning state: its hypothesis space and what has been demonstrated."""

from collections import Counter
from dataclasses import dataclass, field
import math
from typing import Mapping, Optional, Sequence

from .acting.explanations import hypothesis_phrase, ParameterSet, phrase
from .acting.intents import factorised_best_instance, Intent, most_probable_intent, no_intent
from .bayes.posterior import Observations, Posterior, PosteriorUnavailable
from .bayes.posterior_factors import PosteriorFactors, PosteriorSummary
from .bayes.preference import Preference
from .errors import DemonstrationError, LfdError
from .feedback.budget import compute_budget, report_budget
from .feedback.feedback_space import with_negatives
from .last_value import equal, LastValue, same
from .persistence.snapshots import LearnerState, SnapshotError
from .spaces.ambiguity import Ambiguity
from .spaces.cart_sets import CartSet
from .spaces.hypothesis_spaces import CartesianSpace, HypothesisSpace
from .spaces.value_sets import Instance, Primitive


@dataclass(frozen=True)
class CartSetReport:
    """The state of one parameter's cart set, ready to publish."""

    parameter: str
    family: str
    size: Ambiguity
    demonstrated_values: tuple[str, ...]


@dataclass(frozen=True)
class PosteriorReport:
    """The posterior beside the paper's count: its entropy and most probable intention."""

    available: bool
    entropy_bits: float = math.nan
    effective_hypotheses: float = math.nan
    most_probable: str = ''
    most_probable_probability: float = math.nan
    note: str = ''
    #: The most probable hypothesis's members (one per parameter, or the set of instances).
    most_probable_members: Optional[tuple[frozenset, ...]] = None


@dataclass(frozen=True)
class SpaceReport:
    """What the node publishes about one primitive after each accepted demonstration."""

    primitive: str
    space_kind: str
    demonstrations: int
    ambiguity: Ambiguity
    cart_sets: tuple[CartSetReport, ...]
    positive_feedback: int = 0
    negative_feedback: int = 0
    negatives: int = 0
    posterior: PosteriorReport = PosteriorReport(False, note='not computed')

    @property
    def collapsed(self) -> bool:
        """Tell whether the demonstrations left no hypothesis."""
        return self.ambiguity.collapsed


def _same_published(kept: PosteriorSummary, summary: PosteriorSummary) -> bool:
    """Tell whether a report of ``summary`` publishes the kept one's fields (== each)."""
    # (None of these floats is ever -0.0 or nan, so == is equality of what is published;
    # the phrase is made of the members by the learner's _phrase: == members, the same phrase.)
    return (kept.entropy_bits == summary.entropy_bits
            and kept.most_probable_probability == summary.most_probable_probability
            and kept.effective_hypotheses == summary.effective_hypotheses
            and kept.most_probable == summary.most_probable)


@dataclass
class IntentionLearner:
    """Positive examples in, a shrinking hypothesis space out (paper, Section 2.2)."""

    primitive: Primitive
    initial_space: HypothesisSpace
    space: HypothesisSpace = field(init=False)
    demonstrations: int = 0
    preference: Preference = field(default_factory=Preference)
    #: Teacher demonstrations with repeats (strong samples, for the posterior).
    demonstrated: Counter = field(init=False)
    #: Robot attempts the teacher called right (positives) and wrong (negatives).
    confirmed: frozenset[Instance] = field(init=False)
    negatives: frozenset[Instance] = field(init=False)
    positive_feedback: int = field(init=False)
    negative_feedback: int = field(init=False)

    def __post_init__(self) -> None:
        self.reset()

    def check_demonstration(self, pairs: Sequence[tuple[str, str]] | Mapping[str, str]
                            ) -> Instance:
        """Validate a demonstration without applying it; return its instance or refuse."""
        return self.check_demonstrated(self.primitive.instance(pairs))

    def check_demonstrated(self, instance: Instance) -> Instance:
        """Refuse a demonstration of a valid ``instance`` that feedback marked wrong."""
        if instance in self.negatives:
            raise DemonstrationError(
                f'{self.primitive.name}: {self._show(instance)} was marked wrong by feedback; '
                'a demonstration of it contradicts that (reset to relearn)',
                'contradicts_feedback')
        return instance

    def demonstrate(self, pairs: Sequence[tuple[str, str]] | Mapping[str, str],
                    checked: Optional[Instance] = None) -> Instance:
        """
        Validate a demonstration and apply it; on refusal nothing changes.

        ``checked``: the instance :meth:`check_demonstration` returned for ``pairs`` with
        nothing applied since, so it is not validated twice.
        """
        instance = self.check_demonstration(pairs) if checked is None else checked
        self.space = self.space.successor(instance)
        self.demonstrated[instance] += 1     # in place: posteriors hold copies
        self.demonstrations += 1
        if self._factors is not None:
            self._factors.demonstrate(instance)
        self._changed()
        return instance

    def check_feedback(self, pairs: Sequence[tuple[str, str]] | Mapping[str, str],
                       correct: bool) -> Instance:
        """
        Validate a verdict without applying it; return its instance or refuse.

        Refused: a bad instance, a verdict contradicting an earlier one (contradicts_feedback,
        contradicts_demonstration), or negatives too interlocked to count (too_complex).
        """
        instance = self.primitive.instance(pairs)
        shown = self._show(instance)
        if correct and instance in self.negatives:
            raise DemonstrationError(
                f'{self.primitive.name}: {shown} was marked wrong before; marking it right '
                'contradicts that (reset to relearn)', 'contradicts_feedback')
        if not correct and instance not in self.negatives:
            if instance in self.demonstrated or instance in self.confirmed:
                raise DemonstrationError(
                    f'{self.primitive.name}: {shown} was demonstrated or confirmed; it cannot '
                    'also be wrong (reset to relearn)', 'contradicts_demonstration')
            negatives = self.negatives | {instance}
            if self._pending is None or self._pending[0] != negatives:
                # Count now: a ComplexityError refuses the verdict before anything changes.
                with compute_budget():   # one budget for the count and the posterior
                    counted = with_negatives(self.space, negatives)
                    counted.ambiguity()
                    self._pending = (negatives, self._checked_posterior(
                        self._observations(negatives=negatives)), counted)
        return instance

    def feedback(self, pairs: Sequence[tuple[str, str]] | Mapping[str, str],
                 correct: bool) -> Instance:
        """
        Apply the teacher's verdict on an attempt; on refusal nothing changes.

        Right: a positive example (Algorithm 1, like a demonstration; for the posterior a
        membership constraint, not a strong sample). Wrong: every hypothesis containing the
        instance goes; repeating a wrong verdict changes only the count of verdicts.
        """
        instance = self.check_feedback(pairs, correct)
        if correct:
            self.space = self.space.successor(instance)
            self.confirmed = self.confirmed | {instance}
            self.positive_feedback += 1
            if self._factors is not None:
                self._factors.confirm(instance)
            self._changed()
            return instance
        pending = self._pending
        negatives = self.negatives | {instance}
        if negatives == self.negatives:   # a repeat: only the count of verdicts changes
            pending = (negatives, self._posterior, self._hypotheses)
        self.negatives = negatives
        self.negative_feedback += 1
        self._changed()
        if pending is not None and pending[0] == negatives:
            # Computed by the check (or before a repeat): reuse, never count again.
            self._posterior, self._hypotheses = pending[1], pending[2]
        return instance

    def reset(self) -> None:
        """Forget every demonstration and every feedback of this primitive."""
        self.space = self.initial_space
        self.demonstrations = 0
        self.demonstrated = Counter()
        self.confirmed = frozenset()
        self.negatives = frozenset()
        self.positive_feedback = 0
        self.negative_feedback = 0
        #: Per parameter: the report of its last cart set (a cart set never changes).
        self._cart_reports: list[LastValue[CartSetReport]] = [
            LastValue(same) for _ in self.primitive.value_sets]
        #: The last Cartesian space reported and its cart-set reports (a space never changes).
        self._space_cart_sets: LastValue[tuple[CartSetReport, ...]] = LastValue(same)
        # A Cartesian posterior's factors, kept up to date: the report without negatives.
        self._factors = PosteriorFactors(self.primitive, self.initial_space, self.preference) \
            if isinstance(self.initial_space, CartesianSpace) else None
        #: The most probable hypothesis's phrase, by its members (equal ones come anew).
        self._phrase: LastValue[str] = LastValue(equal)
        #: Per parameter: its member of the most probable hypothesis, read as explanations do.
        self._member_sets: list[LastValue[ParameterSet]] = [
            LastValue(equal) for _ in self.primitive.value_sets]
        #: The last posterior report, by the summary it was made of (see _same_published).
        self._kept_posterior: LastValue[PosteriorReport] = LastValue(_same_published)
        #: The last intent of the kept posterior report, by its best instance (made anew with
        #: each new report: the same report and an equal best instance, the same intent).
        self._kept_intent: LastValue[Intent] = LastValue(equal)
        self._changed()

    @property
    def hypotheses(self) -> HypothesisSpace:
        """Return the space after positives minus the hypotheses holding a negative."""
        if self._hypotheses is None:
            self._hypotheses = with_negatives(self.space, self.negatives)
        return self._hypotheses

    @property
    def positives(self) -> frozenset[Instance]:
        """Every instance known to be in the intention (demonstrated or confirmed)."""
        return frozenset(self.demonstrated) | self.confirmed

    def posterior(self, observations: Optional[Observations] = None) -> Posterior:
        """Return the posterior of the current state (or of ``observations``); may refuse."""
        if observations is not None:
            return Posterior(self.primitive, self.initial_space, self.preference, observations)
        if self._posterior is None:
            self._posterior = Posterior(self.primitive, self.initial_space, self.preference,
                                        self._observations(), self._factors)
        return self._posterior

    def _checked_posterior(self, observations: Observations) -> Optional[Posterior]:
        """Build and evaluate a posterior; None when unavailable, ComplexityError propagates."""
        try:
            posterior = self.posterior(observations)
            posterior.entropy_bits()
        except PosteriorUnavailable:
            return None
        return posterior

    def _observations(self, negatives: Optional[frozenset[Instance]] = None) -> Observations:
        return Observations(dict(self.demonstrated), self.confirmed,
                            self.negatives if negatives is None else negatives)

    def _changed(self) -> None:
        self._pending: Optional[tuple] = None
        self._hypotheses: Optional[HypothesisSpace] = None
        self._posterior: Optional[Posterior] = None
        self._report: Optional[SpaceReport] = None
        self._intent: Optional[Intent] = None

    def _show(self, instance: Instance) -> str:
        return '(' + ', '.join(f'{k}={v}' for k, v in self.primitive.named(instance).items()) + ')'

    def _posterior_report(self) -> PosteriorReport:
        try:
            summary = self._factors.summary() if self._factors is not None and (
                not self.negatives) else self.posterior().summary()
        except PosteriorUnavailable as error:
            return PosteriorReport(False, note=str(error))
        # A repeated demonstration mostly leaves the report as it was: the same one again.
        kept = self._kept_posterior
        if kept.holds(summary):
            return kept.value
        report = PosteriorReport(
            True, summary.entropy_bits, summary.effective_hypotheses,
            self._most_probable_phrase(summary), summary.most_probable_probability,
            most_probable_members=summary.most_probable)
        self._kept_intent = LastValue(equal)   # a new report: no intent of it yet
        return kept.keep(summary, report)

    def _most_probable_phrase(self, summary: PosteriorSummary) -> str:
        """Read the most probable hypothesis aloud ('' if none); an unchanged one is reused."""
        members = summary.most_probable
        if members is None:
            return ''
        kept = self._phrase
        if kept.holds(members):      # an unchanged hypothesis (V compares by identity)
            return kept.value
        if not isinstance(self.initial_space, CartesianSpace):
            text = hypothesis_phrase(self.primitive, members, False,
                                     self.preference.noun_parameter)
        else:
            text = phrase(self.primitive, tuple(
                self._parameter_set(k, m) for k, m in enumerate(members)),
                self.preference.noun_parameter)
        return kept.keep(members, text)

    def _parameter_set(self, k: int, member: frozenset) -> ParameterSet:
        """Read one parameter's member as explanations do, reusing an unchanged member's."""
        kept = self._member_sets[k]
        # An equal member (a stream builds it anew) is compared in C, not sorted again.
        if kept.holds(member):
            return kept.value
        value_set = self.primitive.value_sets[k]
        whole = len(member) == len(value_set)      # V: already in order, never sorted
        return kept.keep(member, ParameterSet(
            value_set.parameter, value_set.values if whole else value_set.ordered(member),
            whole and len(value_set) > 1, self.initial_space.cart_sets[k].family.ordered))

    def _cart_set_report(self, k: int, cart_set: CartSet) -> CartSetReport:
        """Report one cart set; a cart set is immutable, so an unchanged one reuses its report."""
        kept = self._cart_reports[k]
        return kept.value if kept.holds(cart_set) else kept.keep(cart_set, CartSetReport(
            cart_set.parameter, cart_set.family.name, cart_set.size_ambiguity(),
            cart_set.demonstrated_values()))

    def report(self) -> SpaceReport:
        """Summarise the current space: exact ambiguity, cart sets, feedback and posterior."""
        if self._report is not None:
            return self._report
        with report_budget():   # accepted: never refused; the posterior within one budget
            return self._new_report()

    def _new_report(self) -> SpaceReport:
        cart_sets: tuple[CartSetReport, ...] = ()
        if isinstance(self.space, CartesianSpace):
            kept = self._space_cart_sets
            cart_sets = kept.value if kept.holds(self.space) else kept.keep(self.space, tuple(
                self._cart_set_report(k, c) for k, c in enumerate(self.space.cart_sets)))
        self._report = SpaceReport(
            self.primitive.name, self.space.kind, self.demonstrations,
            self.hypotheses.ambiguity(), cart_sets, self.positive_feedback,
            self.negative_feedback, len(self.negatives), self._posterior_report())
        return self._report

    def intent(self) -> Intent:
        """Return the most probable intention and the values to use (kept until a change)."""
        if self._intent is None:
            self._intent = self._most_probable_intent()
        return self._intent

    def _most_probable_intent(self) -> Intent:
        name = self.primitive.name
        posterior = self.report().posterior
        if not posterior.available:
            return no_intent(name, posterior.note)
        members = posterior.most_probable_members
        if members is None:
            return no_intent(name, 'no hypothesis is left (the space collapsed)')
        try:
            best = factorised_best_instance(self._factors) if (
                self._factors is not None and not self.negatives) else (
                self.posterior().best_instance()[0])
        except LfdError as error:
            return no_intent(name, str(error))
        kept = self._kept_intent   # the memo of this report: ``posterior`` is the kept one
        if kept.holds(best):
            return kept.value
        return kept.keep(best, most_probable_intent(
            self.primitive, members, isinstance(self.initial_space, CartesianSpace),
            posterior.most_probable, posterior.most_probable_probability, best))

    # -- snapshots: the state as plain data, and back without replaying events -----------

    def state(self) -> LearnerState:
        """Return what replay would rebuild, in the order it came (see persistence.snapshots)."""
        if isinstance(self.space, CartesianSpace):
            space = tuple(tuple(c.demonstrated) for c in self.space.cart_sets)
        else:
            space = tuple(self.space.demonstrated)
        return LearnerState(space, tuple(self.demonstrated.items()), tuple(sorted(self.confirmed)),
                            tuple(sorted(self.negatives)), self.positive_feedback,
                            self.negative_feedback)

    def restore(self, state: LearnerState) -> None:
        """
        Become the learner ``state`` describes, in O(size of the state), not of its history.

        The space takes one successor per distinct value (or instance) in the order it came,
        the factors their counts at once. A state that does not fit this primitive (a value
        outside its value set, a space its positives do not explain, a contradiction) raises
        SnapshotError and leaves the learner as it was.
        """
        demonstrated = Counter(dict(state.demonstrated))
        confirmed, negatives = frozenset(state.confirmed), frozenset(state.negatives)
        positives = demonstrated.keys() | confirmed
        for instance in positives | negatives:
            self._check_restored(instance)
        if negatives & positives or len(demonstrated) != len(state.demonstrated):
            raise SnapshotError(f'{self.primitive.name}: an instance is both positive and '
                                'wrong, or demonstrated twice')
        space = self.initial_space
        if isinstance(space, CartesianSpace):
            rows = state.space
            if len(rows) != len(space.cart_sets) or any(
                    set(row) != {p[k] for p in positives} for k, row in enumerate(rows)):
                raise SnapshotError(f'{self.primitive.name}: the cart sets do not hold '
                                    'exactly the positive values')
            for j in range(max(map(len, rows), default=0)):
                space = space.successor(tuple(row[min(j, len(row) - 1)] for row in rows))
        else:
            if len(state.space) != len(positives) or set(state.space) != positives:
                raise SnapshotError(f'{self.primitive.name}: the space does not hold exactly '
                                    'the positive instances')
            for instance in state.space:
                space = space.successor(instance)
        self.reset()
        self.space = space
        self.demonstrated = demonstrated
        self.demonstrations = state.demonstrations
        self.confirmed, self.negatives = confirmed, negatives
        self.positive_feedback = state.positive_feedback
        self.negative_feedback = state.negative_feedback
        if self._factors is not None:
            for instance, times in demonstrated.items():
                self._factors.demonstrate(instance, times)
            for instance in state.confirmed:
                self._factors.confirm(instance)
        self._changed()

    def _check_restored(self, instance: Instance) -> None:
        value_sets = self.primitive.value_sets
        if len(instance) != len(value_sets) or not all(
                value in value_set for value, value_set in zip(instance, value_sets)):
            raise SnapshotError(f'{self.primitive.name}: {instance!r} is not an instance of it')
