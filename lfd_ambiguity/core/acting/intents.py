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
The most probable intention of one primitive, as an HRI stack consumes it (intent/<primitive>).

The hypothesis and its probability come from the learner's report; the value to use per
parameter is the instance most probably in the intention where the hypothesis accepts it, else
the hypothesis's first acceptable value. Without negatives a Cartesian posterior factorises
over the parameters, and so does the probability that the intention contains an instance: the
most probable instance takes, per parameter, the value most probably in its cart set.
"""

from dataclasses import dataclass, field
import math
from typing import Mapping, Sequence

from .exact_posterior import exact_order_keys, ExactWeights, first_of_each, mirror_class
from ..bayes.posterior_factors import PosteriorFactors
from ..bayes.ties import near_best, refused_past_budget, TIE_TOLERANCE
from ..feedback.budget import compute_budget
from ..spaces.value_sets import Instance, Primitive

_EMPTY: frozenset = frozenset()
#: CPU seconds an intent may spend weighing near-tied values exactly (else too_complex).
TIE_BUDGET_SECONDS = 0.2


@dataclass(frozen=True)
class Intent:
    """The most probable hypothesis, what it accepts, the values to use, and its probability."""

    primitive: str
    #: The hypothesis read aloud ('' when there is none, then ``note`` says why).
    hypothesis: str = ''
    #: Parameter -> the values the hypothesis accepts, in value-set order.
    acceptable: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    #: Parameter -> the value to use.
    chosen: Mapping[str, str] = field(default_factory=dict)
    #: The hypothesis's posterior probability (0 without one).
    confidence: float = 0.0
    note: str = ''


def no_intent(primitive: str, note: str) -> Intent:
    """Return the intent of a primitive without a most probable hypothesis, saying why."""
    return Intent(primitive, note=note)


def most_probable_intent(primitive: Primitive, members: Sequence[frozenset], cartesian: bool,
                         hypothesis: str, confidence: float, best: Instance) -> Intent:
    """
    Return the intent of the hypothesis with ``members`` and the most probable ``best``.

    ``members`` holds one member per parameter (Cartesian) or the set of instances; each
    parameter takes ``best``'s value where the hypothesis accepts it, else its first value.
    """
    value_sets = primitive.value_sets
    if cartesian:
        accepted = list(members)
    else:   # a set of instances: the values its instances take
        accepted = [{x[k] for x in members[0]} for k in range(len(value_sets))]
    acceptable = {v.parameter: v.ordered(a) for v, a in zip(value_sets, accepted)}
    chosen = {v.parameter: value if value in a else acceptable[v.parameter][0]
              for v, a, value in zip(value_sets, accepted, best)}
    return Intent(primitive.name, hypothesis, acceptable, chosen, confidence)


def factorised_best_instance(factors: PosteriorFactors) -> Instance:
    """
    Return the instance most probably in the intention of a posterior without negatives.

    p(x in h) is the product over parameters of p(x_k in h_k), so each parameter takes its
    most probable value among one per class that weighs alike (ties: the first, certain ones
    first), as :meth:`Posterior.best_instance` ranks the whole product. A certain value (one
    every member holds) is the most probable at once.
    """
    best = []
    for factor in factors.factors:
        if factor.hard:   # in every member with weight: probability 1, and certain ones first
            best.append(min(factor.hard, key=factor.family.value_set.position))
            continue
        if factor.family.symmetric:     # no sum at all: see ParameterFactor.most_shown
            best.append(factor.most_shown())
            continue
        weights = factor.weights()
        values = weights.likely_values(factor.family.representative_values(
            _EMPTY, set(factor.counts)), TIE_TOLERANCE)
        masses = weights.log_masses(values)
        best.append(values[_first_best(factor, weights, values, masses)])
    return tuple(best)


def _first_best(factor, weights, values: Sequence, masses: Sequence[float]) -> int:
    """
    Return the index of the heaviest value, the first of equals: near-ties compared exactly.

    The log masses are floats; values that may tie the top (:func:`near_best`) are weighed again
    (:func:`exact_order_keys`: bounded floats, fractions where those overlap), so an exact tie
    goes to the first, as documented. Past TIE_BUDGET_SECONDS: too_complex, never the floats.
    Only an ordered family gets here (a symmetric one needs no sum: ParameterFactor.most_shown);
    it weighs one value per mirror pair when the evidence allows (:func:`mirror_class`), and
    first by the members telling two values apart (``IntervalWeights.heaviest_of``).
    """
    near = near_best(masses, 'log')
    if len(near) == 1 or max(masses) == -math.inf:
        return near[0]
    mirrored = mirror_class(factor.family, factor.counts)
    if mirrored is not None:   # the first of each mirror pair stands for both
        near = list(first_of_each([mirrored(values[k]) for k in near], near).values())
        if len(near) == 1:
            return near[0]
    settled = weights.heaviest_of([values[k] for k in near])   # bounded sums may settle it
    if settled is not None:
        return near[settled]
    relevant = factor.relevant
    bounded, exact = ExactWeights(weights, relevant, bounded=True), ExactWeights(weights, relevant)

    def single(k: int) -> frozenset:
        return frozenset((values[near[k]],))
    refusal = refused_past_budget(f'{len(near)} values of {weights.evidence.universe}',
                                  budget=f'{TIE_BUDGET_SECONDS:g} s',
                                  way_out='give candidates, or demonstrations that tell them '
                                          'apart')
    with refusal, compute_budget(TIE_BUDGET_SECONDS):
        keys = exact_order_keys(len(near), lambda k: bounded.measure(single(k), _EMPTY),
                                lambda k: exact.measure(single(k), _EMPTY))
    heaviest = max(keys)
    return near[keys.index(heaviest)]
