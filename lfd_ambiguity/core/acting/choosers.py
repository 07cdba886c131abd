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
Choosing parameters to execute from a space that is still ambiguous.

Confidence of an instance = the share of the remaining hypotheses that contain it (exact as a
fraction, reported as a float). Without candidates the chosen instance is the one with the
highest share (for Cartesian spaces the share factorises, so the per-parameter best values are
the global best); the chosen hypothesis is the most specific remaining hypothesis containing it.

Each parameter's ``acceptable_values`` are such that every combination of them lies in the
chosen hypothesis. A Cartesian hypothesis is that product. A hypothesis of the unrestricted
space Ĥ is a set of instances (the most specific: the demonstrated ones plus the choice), not a
product: its per-parameter values would make a box holding instances outside it, so each
parameter accepts only its chosen value and the hypothesis itself is given as its instances
(``Choice.hypothesis``, and named in the message).
"""

from dataclasses import dataclass
from typing import Iterable, Optional, Sequence, Union

from .candidates import Candidates, rank, Ranking
from ..spaces.hypothesis_spaces import HypothesisSpace
from ..spaces.value_sets import Instance, Primitive, ValueSet


@dataclass(frozen=True)
class ParameterChoice:
    """For one parameter: the values the chosen hypothesis accepts, and the one to use."""

    name: str
    acceptable_values: tuple[str, ...]
    value: str
    #: For a parameter with bins, the numbers ``value`` stands for ('[0.03, 0.06)'); else ''.
    numeric_range: str = ''

    @classmethod
    def of(cls, value_set: ValueSet, accepted: Iterable[str], value: str) -> 'ParameterChoice':
        """Return the choice of ``value`` among ``accepted``, with its bin's numeric range."""
        return cls(value_set.parameter, value_set.ordered(accepted), value,
                   value_set.numeric_range(value))


@dataclass(frozen=True)
class Choice:
    """The answer to "which parameters should I use now?"."""

    success: bool
    message: str
    assignment: tuple[ParameterChoice, ...] = ()
    chosen_candidate: int = -1
    confidence: float = 0.0
    #: Every candidate best first, with each candidate's confidence and acceptability.
    ranking: Ranking = Ranking()
    strategy: str = 'support'
    #: The unrestricted space only: the chosen hypothesis's instances, in value-set order.
    hypothesis: tuple[Instance, ...] = ()


#: Instances of an Ĥ hypothesis named in a choice's message.
MAX_NAMED_INSTANCES = 10


def instances_assignment(primitive: Primitive, instances: Iterable[Instance],
                         instance: Instance) -> tuple[tuple[ParameterChoice, ...],
                                                      tuple[Instance, ...]]:
    """Return the assignment of ``instance`` in an Ĥ hypothesis (a set of instances), and it."""
    listed = tuple(sorted(set(instances) | {instance}, key=primitive.order_key))
    return tuple(ParameterChoice.of(v, (value,), value)
                 for v, value in zip(primitive.value_sets, instance)), listed


def named_hypothesis(primitive: Primitive, listed: Sequence[Instance]) -> str:
    """Return '; the chosen hypothesis is the N instances (a, b), ...' for a message."""
    if not listed:
        return ''
    shown = ', '.join('(' + ', '.join(x) + ')' for x in listed[:MAX_NAMED_INSTANCES])
    more = len(listed) - MAX_NAMED_INSTANCES
    plural = 'instance' if len(listed) == 1 else f'{len(listed)} instances'
    return (f'; the chosen hypothesis of {primitive.name!r} is the {plural} {shown}'
            + (f' and {more} more' if more > 0 else ''))


def with_hypothesis(choice: Choice, primitive: Primitive,
                    listed: Optional[Sequence[Instance]]) -> Choice:
    """Name an Ĥ hypothesis in a choice (its message and ``hypothesis``); else keep it."""
    if not listed:
        return choice
    return Choice(choice.success, choice.message + named_hypothesis(primitive, listed),
                  choice.assignment, choice.chosen_candidate, choice.confidence,
                  choice.ranking, choice.strategy, tuple(listed))


#: Most assignments kept per state (per hypothesis space, see ``_assignment``).
MAX_KEPT_ASSIGNMENTS = 256
#: Most support choices kept per state (see ``kept_support_choices``), and the largest
#: request kept, in values: what is held stays small whatever a peer sends.
MAX_KEPT_CHOICES = 8
MAX_KEPT_VALUES = 1024


def kept_support_choices(space: HypothesisSpace) -> dict[tuple, Choice]:
    """
    Return the support choices kept on a space, by request (see MAX_KEPT_CHOICES).

    A support choice depends only on the space and the candidates, and a space never changes
    (a new state is a new space): asked again about the same scene in the same state, the
    answer is the one given before, exactly, without validating and counting again.
    """
    return space.memo('_kept_support_choices')


def _assignment(space: HypothesisSpace, instance: Instance
                ) -> tuple[tuple[ParameterChoice, ...], tuple[Instance, ...]]:
    """
    Return the assignment in the most specific hypothesis holding ``instance`` (and Ĥ's).

    A space is one state and never changes (a new state is a new space), so what it gives an
    instance is kept on it: a robot asks about the same objects until the state changes.
    """
    kept = space.memo('_kept_assignments')
    found = kept.get(instance)
    if found is None:
        found = _assignment_of(space, instance)
        if len(kept) < MAX_KEPT_ASSIGNMENTS:
            kept[instance] = found
    return found


def _assignment_of(space: HypothesisSpace, instance: Instance
                   ) -> tuple[tuple[ParameterChoice, ...], tuple[Instance, ...]]:
    if space.kind == 'unrestricted':   # D plus the choice (negatives never hold D)
        return instances_assignment(space.primitive, _demonstrated(space), instance)
    hypothesis = space.most_specific(instance)
    assert hypothesis is not None, 'an instance with positive support has a hypothesis'
    return tuple(ParameterChoice.of(v, member, value)
                 for v, member, value in zip(space.primitive.value_sets, hypothesis,
                                             instance)), ()


def _demonstrated(space: HypothesisSpace) -> Iterable[Instance]:
    """Return the instances every remaining hypothesis of Ĥ holds (negatives or not)."""
    base = getattr(space, 'base', space)
    return base.demonstrated.frozen()


def choose(space: HypothesisSpace,
           candidates: Union[Candidates, Sequence[Instance], None] = None) -> Choice:
    """Choose what to execute; ``candidates`` are already-validated perceived instances."""
    name = space.primitive.name
    if space.ambiguity().collapsed:
        return Choice(False, f'the hypothesis space of {name!r} has collapsed (ambiguity 0): '
                             'the demonstrations contradict every hypothesis; reset to relearn')
    if not candidates:
        instance = space.best_instance()
        assignment, listed = _assignment(space, instance)
        return with_hypothesis(Choice(True, f'most supported instance of {name!r}', assignment,
                                      -1, float(space.support(instance))),
                               space.primitive, listed)
    # Perceived objects repeat: each distinct candidate is counted once.
    candidates = Candidates.of(candidates)
    shares = [space.support(x) for x in candidates.distinct]
    ranking = rank(candidates, shares, [s > 0 for s in shares])
    best = ranking.order[0]   # the highest share, the first such candidate on a tie
    if not ranking.acceptable[best]:
        return Choice(True, f'none of the {len(candidates)} candidates is contained in any '
                            f'remaining hypothesis of {name!r}', (), -1, 0.0, ranking)
    assignment, listed = _assignment(space, candidates.instance(best))
    return with_hypothesis(Choice(True, f'candidate {best} of {len(candidates)} has the '
                                        'highest support', assignment, best,
                                  ranking.confidence[best], ranking), space.primitive, listed)
