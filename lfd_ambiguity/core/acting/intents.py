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

from ..bayes.posterior_factors import PosteriorFactors
from ..spaces.value_sets import Instance, Primitive

_EMPTY: frozenset = frozenset()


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
        weights = factor.weights()
        top_value, top_mass = None, -math.inf
        for value in factor.family.representative_values(_EMPTY, set(factor.counts)):
            mass = weights.measure(frozenset((value,)), _EMPTY).log_total
            if top_value is None or mass > top_mass:
                top_value, top_mass = value, mass
        best.append(top_value)
    return tuple(best)
