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
Explain what the robot believes: the N most probable intentions, each as a readable phrase.

Hypotheses come best first from the posterior (:meth:`Posterior.top`, a lazy best-first search
over per-parameter members), so a space of 2^100 hypotheses is never listed. A phrase reads
like the paper's: "grip a ball of any colour", "grip a green or blue cube", "grip a green
object"; the noun is the primitive's ``noun_parameter`` (``type`` by default). A parameter of an
interval family reads as a range: "grip a ball of size m to l", "of size at most l", "of size
at least m", "of size m".
"""

from dataclasses import dataclass
from math import prod
from typing import Optional, Sequence

from .exact_posterior import exact_hypothesis_order
from ..bayes.posterior import Posterior
from ..bayes.ties import may_tie
from ..feedback.budget import ComplexityError, compute_budget
from ..feedback.hypothesis_search import Found
from ..spaces.value_sets import Instance, Primitive

#: Instances listed per hypothesis of the unrestricted space.
MAX_LISTED_INSTANCES = 50
#: Hypotheses beyond the cut fetched in case their floats tie the last one kept.
MAX_TIED_BEYOND = 8


@dataclass(frozen=True)
class ParameterSet:
    """The values one parameter of a hypothesis accepts; ``wildcard`` when that is all of V."""

    name: str
    values: tuple[str, ...]
    wildcard: bool
    #: The values are a range of the listed order (an interval family): read "m to l".
    ordered: bool = False


@dataclass(frozen=True)
class Explanation:
    """One hypothesis with its posterior probability and a phrase."""

    phrase: str
    probability: float
    size: int
    parameter_sets: tuple[ParameterSet, ...] = ()
    instances: tuple[Instance, ...] = ()


@dataclass(frozen=True)
class Explanations:
    """The top hypotheses, best first; truncated when the search budget ran out."""

    primitive: str
    hypotheses: tuple[Explanation, ...]
    truncated: bool


def _join(words: Sequence[str]) -> str:
    words = list(words)
    return words[0] if len(words) == 1 else ', '.join(words[:-1]) + ' or ' + words[-1]


def _and(words: Sequence[str]) -> str:
    words = list(words)
    return words[0] if len(words) == 1 else ', '.join(words[:-1]) + ' and ' + words[-1]


def _article(word: str) -> str:
    return 'an' if word[:1].lower() in 'aeiou' else 'a'


def _range(primitive: Primitive, s: ParameterSet) -> str:
    """Read a range of an ordered value set: "m to l", "at most l", "at least m" or "m"."""
    values = next(v.values for v in primitive.value_sets if v.parameter == s.name)
    if len(s.values) == 1:
        return s.values[0]
    if s.values[0] == values[0]:
        return f'at most {s.values[-1]}'
    if s.values[-1] == values[-1]:
        return f'at least {s.values[0]}'
    return f'{s.values[0]} to {s.values[-1]}'


def _words(primitive: Primitive, s: ParameterSet) -> str:
    """Read the values of one parameter set: a range when ordered, else "green or blue"."""
    return _range(primitive, s) if s.ordered else _join(s.values)


def phrase(primitive: Primitive, sets: Sequence[ParameterSet], noun: str = '') -> str:
    """Read a Cartesian hypothesis aloud, e.g. "grip a green or blue cube"."""
    noun_set = next((s for s in sets if s.name == noun), None)
    others = [s for s in sets if s is not noun_set]
    specific = [s for s in others if not s.wildcard and not s.ordered]
    ranges = [s for s in others if not s.wildcard and s.ordered]
    wildcards = [s.name for s in others if s.wildcard]
    if noun_set is None:
        named = [s for s in others if not s.wildcard]
        if not named:
            return f'{primitive.name} with any {_and(wildcards)}'
        text = ' and '.join(f'{s.name} {_words(primitive, s)}' for s in named)
        return f'{primitive.name} with {text}' + (
            f', any {_and(wildcards)}' if wildcards else '')
    if noun_set.wildcard and not specific and not ranges:
        wildcards = [noun_set.name] + wildcards
    head = 'object' if noun_set.wildcard else _join(noun_set.values)
    words = ([_join(specific[0].values)] if specific else []) + [head]
    text = ' '.join(words)
    text = f'{_article(text)} {text}'
    if len(specific) > 1:
        text += ' with ' + ' and '.join(f'{s.name} {_join(s.values)}' for s in specific[1:])
    if wildcards:
        text += f' of any {_and(wildcards)}'
    if ranges:
        text += (' and' if wildcards else '') + ' of ' + ' and '.join(
            f'{s.name} {_range(primitive, s)}' for s in ranges)
    return f'{primitive.name} {text}'


def _sets(primitive: Primitive, members: Sequence[frozenset], families: Sequence = ()
          ) -> tuple[ParameterSet, ...]:
    ordered = [f.ordered for f in families] or [False] * len(members)
    return tuple(ParameterSet(v.parameter, v.ordered(m), len(v) > 1 and len(m) == len(v), o)
                 for v, m, o in zip(primitive.value_sets, members, ordered))


def cartesian_phrase(primitive: Primitive, members: Sequence[frozenset], noun: str,
                     families: Sequence = ()) -> str:
    """Read the Cartesian hypothesis with these members (one per parameter, their families)."""
    return phrase(primitive, _sets(primitive, members, families), noun)


def _unrestricted_phrase(primitive: Primitive, instances: Sequence[Instance],
                         noun: str) -> str:
    if len(instances) == primitive.instance_space_size:
        return f'{primitive.name} anything (every instance)'
    parts = [phrase(primitive, _sets(primitive, [frozenset((x,)) for x in instance]), noun)
             .split(' ', 1)[1] for instance in instances[:4]]
    more = len(instances) - len(parts)
    listed = _join(parts) if not more else ', '.join(parts) + f' or {more} more'
    return f'{primitive.name} {listed}'


def hypothesis_phrase(primitive: Primitive, members: Sequence[frozenset], cartesian: bool,
                      noun: str, families: Sequence = ()) -> str:
    """Read a hypothesis aloud: one member per parameter, or (unrestricted) a set of instances."""
    if cartesian:
        return cartesian_phrase(primitive, members, noun, families)
    return _unrestricted_phrase(primitive, sorted(members[0], key=primitive.order_key), noun)


def explain(posterior: Posterior, limit: int,
            containing: Optional[Instance] = None) -> Explanations:
    """Return the ``limit`` most probable hypotheses, those containing ``containing`` if given."""
    with compute_budget():   # the search stops (truncated) when the budget runs out
        return _explain(posterior, limit, containing)


def _top_past_ties(posterior: Posterior, limit: int, containing: Optional[Instance]) -> Found:
    """
    Return the ``limit`` best hypotheses and up to MAX_TIED_BEYOND more, for the exact order.

    One of those beyond the cut may weigh exactly more than the last one kept while its float
    ties it; fetched with them, the exact order can lift it above the cut. (Each member a
    stream yields can cost a pass over the value set, so only a few are fetched.)
    """
    found = posterior.top(limit + MAX_TIED_BEYOND, containing)
    scores = [score for score, _ in found.hypotheses]
    if len(scores) > limit:   # keep beyond the cut only what ties the last one kept
        edge = posterior.probability(scores[limit - 1])
        kept = limit + sum(1 for score in scores[limit:]
                           if may_tie(posterior.probability(score), edge))
        found = Found(found.hypotheses[:kept], found.truncated)
    return found


def _explain(posterior: Posterior, limit: int, containing: Optional[Instance]) -> Explanations:
    primitive = posterior.primitive
    noun = posterior.preference.noun_parameter
    found = _top_past_ties(posterior, limit, containing)
    families = [p.family for p in posterior.parameters] if posterior.cartesian else []
    result = []
    hypotheses = [members for _, members in found.hypotheses]
    probabilities = [posterior.probability(score) for score, _ in found.hypotheses]
    # Found beyond the cut, the search was complete for the ones kept.
    truncated = found.truncated and len(hypotheses) < limit
    try:
        ordered = exact_hypothesis_order(posterior, hypotheses, probabilities)[:limit]
    except ComplexityError:   # the budget ran out: the search's order, and say it is cut
        ordered, truncated = list(zip(hypotheses, probabilities))[:limit], True
    for members, probability in ordered:
        if posterior.cartesian:
            sets = _sets(primitive, members, families)
            result.append(Explanation(phrase(primitive, sets, noun), probability,
                                      prod(len(m) for m in members), sets))
        else:
            instances = tuple(sorted(members[0], key=primitive.order_key))
            result.append(Explanation(_unrestricted_phrase(primitive, instances, noun),
                                      probability, len(instances), (),
                                      instances[:MAX_LISTED_INSTANCES]))
    return Explanations(primitive.name, tuple(result), truncated)
