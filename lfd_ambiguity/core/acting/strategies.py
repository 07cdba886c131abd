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
Strategies for choose-parameters, selectable per request.

- ``support``: the candidate contained in the largest share of the remaining hypotheses
  (closed form for Cartesian spaces; exact after negatives too).
- ``most_specific``: Occam's razor / Find-S: accept only instances inside the most specific
  remaining hypothesis, i.e. execute only what was demonstrated.
- ``bayesian``: the highest posterior probability that the intention contains the instance
  (size principle, priors, noise; see :mod:`posterior`).

Every strategy ranks all candidates with their confidence; no acceptable candidate is an
answer (``chosen_candidate`` -1), not an error.
"""

from numbers import Real
from typing import Callable, Sequence, Union

from .candidates import Candidates, rank, Ranking
from .choosers import Choice, choose, instances_assignment, ParameterChoice, with_hypothesis
from .exact_posterior import exact_scores, probability_score
from .intents import factorised_best_instance
from ..bayes.posterior import Posterior, PosteriorUnavailable
from ..bayes.ties import near_ties, refused_past_budget
from ..feedback.budget import compute_budget
from ..limits import check_choice
from ..spaces.hypothesis_spaces import HypothesisSpace
from ..spaces.value_sets import Instance, Primitive

STRATEGIES = ('support', 'most_specific', 'bayesian')
DEFAULT_STRATEGY = 'support'


def _assignment(primitive: Primitive, accepted: Sequence[frozenset],
                instance: Instance) -> tuple[ParameterChoice, ...]:
    return tuple(ParameterChoice.of(v, m, value)
                 for v, m, value in zip(primitive.value_sets, accepted, instance))


def _none(name: str, count: int, why: str, ranking: Ranking, strategy: str) -> Choice:
    return Choice(True, f'none of the {count} candidates is acceptable for {name!r}: {why}',
                  (), -1, 0.0, ranking, strategy)


def choose_with(strategy: str, space: HypothesisSpace, positives: frozenset[Instance],
                posterior: Callable[[], Posterior],
                candidates: Union[Candidates, Sequence[Instance]] = ()) -> Choice:
    """
    Choose with a named strategy; ``posterior`` is called only by the Bayesian one.

    Every strategy scores each distinct candidate instance once (see :mod:`candidates`); the
    whole choice runs under one compute budget (beyond it: too_complex).
    """
    check_choice(strategy, STRATEGIES, 'strategy', 'unknown_strategy')
    with compute_budget():
        return _choose_with(strategy, space, positives, posterior, candidates)


def _choose_with(strategy: str, space: HypothesisSpace, positives: frozenset[Instance],
                 posterior: Callable[[], Posterior],
                 candidates: Union[Candidates, Sequence[Instance]]) -> Choice:
    candidates = Candidates.of(candidates)
    if strategy == 'support':
        return choose(space, candidates)   # a Choice's strategy is 'support' by default
    if strategy == 'most_specific':
        return _most_specific(space, positives, candidates)
    return _bayesian(space.primitive, posterior, candidates)


def _most_specific(space: HypothesisSpace, positives: frozenset[Instance],
                   candidates: Candidates) -> Choice:
    primitive, strategy = space.primitive, 'most_specific'
    name = primitive.name
    if space.ambiguity().collapsed:
        return Choice(False, f'the hypothesis space of {name!r} has collapsed (ambiguity 0): '
                             'the demonstrations and feedback contradict every hypothesis',
                      strategy=strategy)
    if not positives:
        count = len(candidates.distinct)
        ranking = rank(candidates, [0] * count, [False] * count)
        return Choice(True, f'nothing demonstrated for {name!r} yet: Find-S executes only what '
                            'was demonstrated, so no instance is acceptable', (), -1, 0.0,
                      ranking, strategy)
    anchor = min(positives, key=primitive.order_key)
    if space.kind == 'cartesian':
        accepted = list(space.most_specific(anchor))

        def acceptable(x: Instance) -> bool:
            return all(v in m for v, m in zip(x, accepted))

        def assigned(x: Instance) -> tuple:
            return _assignment(primitive, accepted, x), ()
    else:   # Ĥ: the most specific hypothesis is the set of positives itself

        def acceptable(x: Instance) -> bool:
            return x in positives

        def assigned(x: Instance) -> tuple:
            return instances_assignment(primitive, positives, x)
    if not candidates:
        assignment, listed = assigned(anchor)
        return with_hypothesis(Choice(
            True, f'the most specific remaining hypothesis of {name!r} (Find-S)', assignment,
            -1, float(space.support(anchor)), Ranking(), strategy), primitive, listed)
    distinct = candidates.distinct
    ranking = rank(candidates, [space.support(x) for x in distinct],
                   [acceptable(x) for x in distinct])
    best = ranking.order[0]
    if not ranking.acceptable[best]:
        return _none(name, len(candidates), 'none lies in the most specific hypothesis (only '
                     'what was demonstrated is executed)', ranking, strategy)
    assignment, listed = assigned(candidates.instance(best))
    return with_hypothesis(Choice(True, f'candidate {best} of {len(candidates)} lies in the '
                                        'most specific hypothesis, with the highest support',
                                  assignment, best, ranking.confidence[best], ranking,
                                  strategy), primitive, listed)


def _map_assignment(posterior: Posterior, instance: Instance) -> tuple:
    """Accept the values of the most probable hypothesis containing the instance (and Ĥ's)."""
    primitive = posterior.primitive
    found = posterior.top(1, instance).hypotheses
    if not posterior.cartesian:
        return instances_assignment(primitive, found[0][1][0] if found else (), instance)
    members = found[0][1] if found else tuple(frozenset((v,)) for v in instance)
    return _assignment(primitive, members, instance), ()


def exact_ties(posterior: Posterior, instances: Sequence[Instance],
               probabilities: Sequence[float]) -> list[Real]:
    """
    Replace near-tied float probabilities by exactly ordered scores, so ties rank by index.

    Each group of floats within TIE_TOLERANCE is weighed again (:func:`exact_scores`); when that
    would exceed the compute budget the request is refused (too_complex), never ranked by float.
    """
    scores: list[Real] = list(probabilities)
    for group in near_ties(probabilities):
        members = sorted(group)
        with refused_past_budget(f'{posterior.primitive.name}: {len(members)} candidates'):
            exact = exact_scores(posterior, [instances[k] for k in members],
                                 [probabilities[k] for k in members])
        for k, score in zip(members, exact):
            scores[k] = score
    return scores


def _bayesian(primitive: Primitive, posterior_of: Callable[[], Posterior],
              candidates: Candidates) -> Choice:
    strategy, name = 'bayesian', primitive.name
    try:
        posterior = posterior_of()
        posterior.normaliser
    except PosteriorUnavailable as error:
        return Choice(False, str(error), strategy=strategy)
    if not candidates:
        if posterior.factors is not None and not posterior.observations.negatives:
            # Factorised: per parameter the most probable value, near-ties compared exactly.
            instance = factorised_best_instance(posterior.factors)
            probability = posterior.predictive(instance)
        else:
            instance, probability = posterior.best_instance()
        assignment, listed = _map_assignment(posterior, instance)
        return with_hypothesis(Choice(True, f'the instance of {name!r} most probably in the '
                                            'intention (posterior predictive)', assignment,
                                      -1, probability, Ranking(), strategy), primitive, listed)
    # From the log: a probability whose float underflows to 0 still ranks (and is acceptable).
    probabilities = exact_ties(posterior, candidates.distinct, [
        probability_score(posterior.log_predictive(x)) for x in candidates.distinct])
    ranking = rank(candidates, probabilities, [p > 0 for p in probabilities])
    best = ranking.order[0]
    confidence = ranking.confidence[best]
    if not ranking.acceptable[best]:
        return _none(name, len(candidates), 'no hypothesis with posterior weight contains one',
                     ranking, strategy)
    assignment, listed = _map_assignment(posterior, candidates.instance(best))
    return with_hypothesis(Choice(True, f'candidate {best} of {len(candidates)} has the '
                                        'highest posterior probability of being intended '
                                        f'({confidence:.4g})', assignment, best, confidence,
                                  ranking, strategy), primitive, listed)
