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
Best next demonstration: the instance whose showing would teach the robot the most.

Showing x answers one question: does the intention contain x? With probability p it does (the
teacher demonstrates it: the hypotheses containing x stay), otherwise the teacher would call it
wrong (those without x stay). Two criteria, both exact:

- ``ambiguity``: p = support(x) = |H_x| / |H| and the expected ambiguity after the answer is
  (|H_x|^2 + |H_not x|^2) / |H|, an exact fraction; the best x minimises it.
- ``entropy``: p = posterior probability that the intention contains x; the expected posterior
  entropy after the answer is p H(x in h) + (1 - p) H(x not in h), and the best x maximises the
  information gain H - that (the mutual information of the answer; x is treated as a membership
  answer, so the size principle does not count it as a demonstration). The answer is a function
  of the intention, so that gain is the answer's own entropy, H2(p) = H2(q) with q = min(p,
  1 - p), increasing in q: candidates rank by q, a ratio of posterior masses, compared exactly
  where the floats nearly tie (:mod:`exact_posterior`), equal gains to the lower index.

Without candidates, one instance per class of interchangeable instances is tried (values no
demonstration or feedback mentions are symmetric), which is exact for the named families; an
interval family offers every value of its order (no two are interchangeable there).
"""

from dataclasses import dataclass, replace
from fractions import Fraction
from itertools import product
import math
from numbers import Real
from typing import Optional, Sequence

from .exact_posterior import class_scores, ExactPosterior, probability_score
from ..bayes.posterior import Observations, Posterior, PosteriorUnavailable
from ..bayes.ties import near_ties, refused_past_budget
from ..errors import LfdError
from ..feedback.budget import check_deadline, compute_budget
from ..feedback.feedback_space import with_negatives
from ..limits import check_choice
from ..spaces.ambiguity import Ambiguity
from ..spaces.hypothesis_spaces import CartesianSpace
from ..spaces.value_sets import Instance

CRITERIA = ('ambiguity', 'entropy')
DEFAULT_CRITERION = 'ambiguity'
#: Interchangeable-instance classes tried when no candidates are given.
MAX_REPRESENTATIVES = 512


@dataclass(frozen=True)
class Suggestion:
    """What showing one candidate instance would do, in expectation."""

    index: int
    instance: Instance
    support: Fraction
    ambiguity_if_shown: Ambiguity
    ambiguity_if_wrong: Ambiguity
    #: Exact (|H_x|^2 + |H_not x|^2) / |H|; None when |H| is too large to hold exactly.
    expected_ambiguity: Optional[Fraction]
    expected_log2_ambiguity: float
    probability: float = math.nan
    expected_entropy_bits: float = math.nan
    information_gain_bits: float = math.nan


@dataclass(frozen=True)
class Suggestions:
    """Every candidate, best first under ``criterion``."""

    criterion: str
    ranked: tuple[Suggestion, ...]
    message: str


def representatives(learner) -> list[Instance]:
    """One instance per class of instances no demonstration or feedback tells apart."""
    primitive = learner.primitive
    mentioned = learner.positives | learner.negatives
    if not isinstance(learner.space, CartesianSpace):
        order = {x: k for k, x in enumerate(product(*(v.values for v in primitive.value_sets)))}
        anonymous = next((x for x in order if x not in mentioned), None)
        chosen = sorted(mentioned, key=order.__getitem__) + ([anonymous] if anonymous else [])
        return sorted(chosen, key=order.__getitem__)
    choices = []
    for k, cart_set in enumerate(learner.space.cart_sets):
        # Nothing is certain here: marked values and one unmarked one, in value-set order.
        choices.append(cart_set.family.representative_values(frozenset(),
                                                             {x[k] for x in mentioned}))
    if math.prod(len(c) for c in choices) > MAX_REPRESENTATIVES:
        raise LfdError(f'{primitive.name}: too many distinct instances to try; give the '
                       'candidates the teacher could show', 'too_complex')
    return list(product(*choices))


def _log2(a: Ambiguity) -> float:
    return a.log2 if a.value != 0 else -math.inf


def suggest(learner, candidates: Sequence[Instance], criterion: str = DEFAULT_CRITERION
            ) -> Suggestions:
    """Rank ``candidates`` (or every class of instances) by the expected effect of showing each."""
    check_choice(criterion, CRITERIA, 'criterion', 'unknown_criterion')
    with compute_budget():   # the whole ranking, beyond it: too_complex
        return _suggest(learner, candidates, criterion)


def _suggest(learner, candidates: Sequence[Instance], criterion: str) -> Suggestions:
    given = bool(candidates)
    candidates = list(candidates) if given else representatives(learner)
    space = learner.hypotheses
    total = space.ambiguity()
    posterior = None
    note = ''
    if criterion == 'entropy':
        try:
            posterior = learner.posterior()
            entropy = posterior.entropy_bits()
        except PosteriorUnavailable as error:
            raise LfdError(f'{error}; use the ambiguity criterion', error.reason) from None
    suggestions = []
    answered: list[tuple[Optional[Posterior], Real]] = []   # per candidate: if wrong; q
    for index, x in enumerate(candidates):
        check_deadline('ranking the suggestions')
        shown = space.successor(x).ambiguity()
        wrong = Ambiguity.of(0) if x in learner.positives else with_negatives(
            learner.space, learner.negatives | {x}).ambiguity()
        support = space.support(x)
        if total.value is not None and shown.value is not None and wrong.value is not None \
                and total.value:
            expected = Fraction(shown.value ** 2 + wrong.value ** 2, total.value)
            # log2 of numerator and denominator: the fraction itself may exceed a float.
            log2_expected = (math.log2(expected.numerator) - math.log2(expected.denominator)
                             if expected else -math.inf)
        else:
            expected = None
            mix = float(support) ** 2 + (1 - float(support)) ** 2
            log2_expected = _log2(total) + math.log2(mix) if total.value != 0 else -math.inf
        extra = {}
        if posterior is not None:
            log_p = posterior.log_predictive(x)   # one posterior mass, not two
            p = math.exp(log_p)   # = posterior.predictive(x)
            yes = _answered(learner, confirmed=x) if p > 0 else None
            # Even when p rounds to 1, the mass without x may be positive: weigh it directly.
            no = _answered(learner, negative=x)
            h_yes = yes.entropy_bits() if yes is not None else 0.0
            h_no = no.entropy_bits() if no is not None and p < 1 else 0.0
            expected_h = p * h_yes + (1 - p) * h_no
            # q = min(p, 1 - p) from logs: a rare answer's float may underflow, not its rank.
            log_no = -math.inf if no is None else (
                no.normaliser.log_total - posterior.normaliser.log_total)
            answered.append((no, probability_score(min(log_p, log_no))))
            extra = {'probability': p, 'expected_entropy_bits': expected_h,
                     'information_gain_bits': entropy - expected_h}
        suggestions.append(Suggestion(index, x, support, shown, wrong, expected,
                                      log2_expected, **extra))
    if criterion == 'ambiguity':
        if all(s.expected_ambiguity is not None for s in suggestions):
            ranked = sorted(suggestions, key=lambda s: (s.expected_ambiguity, s.index))
        else:   # |H| too large to hold: expected = |H| (s^2 + (1 - s)^2), s the exact support
            ranked = sorted(suggestions, key=lambda s: (
                s.support ** 2 + (1 - s.support) ** 2, s.index))
        note = 'least expected ambiguity after the answer'
    else:
        ranked = _by_information_gain(posterior, candidates, answered, suggestions)
        note = 'largest expected information gain about the intention'
    what = 'candidate' if given else 'class representative'
    message = (f'{what} {ranked[0].index} of {len(ranked)}: {note}' if ranked
               else 'no candidate to rank')
    return Suggestions(criterion, tuple(ranked), message)


def _answered(learner, confirmed: Optional[Instance] = None,
              negative: Optional[Instance] = None) -> Optional[Posterior]:
    """Return the posterior after one more membership answer (None when nothing has weight)."""
    observations = Observations(
        dict(learner.demonstrated),
        learner.confirmed | ({confirmed} if confirmed is not None else set()),
        learner.negatives | ({negative} if negative is not None else set()))
    try:
        answer = learner.posterior(observations)
        answer.normaliser
        return answer
    except PosteriorUnavailable:
        return None


def _answer_entropy(q: Real) -> float:
    """Return H2(q) in bits, the entropy of an answer whose rarer side has probability q."""
    q = float(q)   # log1p: for q below a rounding step 1 - q is 1, yet adds q / ln 2
    return 0.0 if q <= 0 else -(q * math.log2(q) + (1 - q) * math.log1p(-q) / math.log(2))


def _by_information_gain(posterior: Posterior, candidates: Sequence[Instance],
                         answered: Sequence[tuple[Optional[Posterior], Real]],
                         suggestions: Sequence[Suggestion]) -> list[Suggestion]:
    """
    Rank by the exact information gain, H2(q): by q, near-ties weighed exactly, ties by index.

    The published gain is H2 of each q (equal q, equal gains), kept non-increasing down the
    ranking: H2's floats can invert two q a rounding step apart, which the exact order does not.
    """
    scores: list[Real] = [q for _, q in answered]
    for group in near_ties(scores):
        for k, score in zip(group, _exact_rarer_answers(
                posterior, [candidates[k] for k in group], [answered[k][0] for k in group],
                [scores[k] for k in group])):
            scores[k] = score
    ranked = sorted(suggestions, key=lambda s: (-scores[s.index], s.index))
    published, last = [], math.inf
    for s in ranked:
        last = min(last, _answer_entropy(scores[s.index]))
        published.append(replace(s, information_gain_bits=last))
    return published


def _exact_rarer_answers(posterior: Posterior, instances: Sequence[Instance],
                         if_wrong: Sequence[Optional[Posterior]], floats: Sequence[Real]
                         ) -> list[Real]:
    """Return q = min(p, 1 - p) of near-tied instances, ordered exactly (equal ones equal)."""
    def bounded_q(bounded: ExactPosterior, k: int) -> Real:
        no = if_wrong[k]
        without = ExactPosterior(no, bounded=True).normaliser() if no is not None else 0
        return min(bounded.mass(instances[k]), without)

    def exact_q(exact: ExactPosterior, k: int) -> Fraction:
        with_it = exact.mass(instances[k])
        return min(with_it, exact.normaliser() - with_it)
    with refused_past_budget(f'{posterior.primitive.name}: {len(instances)} candidates',
                             alike='teach equally much to within rounding',
                             way_out='give only one of them, or use the ambiguity criterion'):
        return class_scores(posterior, instances, floats, bounded_q, exact_q)
