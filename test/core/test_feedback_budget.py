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

"""No needless refusals after negatives, and none beyond the compute budget (issues 11, 12)."""

from fractions import Fraction
from itertools import product
from math import comb
import random

from lfd_ambiguity.core import LfdError, primitives_config, TeachingSession
from lfd_ambiguity.core.feedback import budget, negatives as negatives_module
from lfd_ambiguity.core.feedback.budget import compute_budget, unbounded
from lfd_ambiguity.core.feedback.negatives import (ComplexityError, constrained_total,
                                                   ParameterTerms)
from lfd_ambiguity.core.feedback.semirings import CountSemiring
import oracles
import pytest


def _power_sets(sizes: dict[str, int]) -> TeachingSession:
    return TeachingSession(primitives_config({'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': list(sizes),
        **{p: {'values': [f'{p}{k}' for k in range(n)]} for p, n in sizes.items()}}}))


def test_choose_without_candidates_answers_on_a_tiny_space_after_two_negatives():
    session = _power_sets({'p': 2, 'q': 3, 'r': 2, 's': 3})
    wrong = [('p1', 'q0', 'r1', 's2'), ('p1', 'q2', 'r1', 's1')]
    for x in wrong:
        session.feedback('grip', list(zip('pqrs', x)), False)
    learner = session.learner('grip')
    assert session.report('grip').ambiguity.value == 329
    space = oracles.CartesianSpace(learner.primitive, tuple(
        oracles.CartSet(c.family) for c in learner.space.cart_sets))
    truth = oracles.hypotheses(space, (), wrong)
    shares = {x: Fraction(sum(oracles.contains(space, h, x) for h in truth), len(truth))
              for x in oracles.all_instances(space)}
    top = max(shares.values())
    assert top == Fraction(57, 329)
    support = session.choose('grip', strategy='support')
    chosen = tuple(p.value for p in support.assignment)
    assert support.success and shares[chosen] == top and support.confidence == float(top)
    assert chosen == next(x for x in oracles.all_instances(space) if shares[x] == top)
    weights = oracles.weights(space, [0.5] * 4, 0.0, (), (), wrong)
    bayesian = session.choose('grip', strategy='bayesian')
    assert bayesian.success and bayesian.confidence == pytest.approx(max(
        oracles.predictive(space, weights, x) for x in oracles.all_instances(space)), abs=1e-9)


def _matching_count(n: int, m: int) -> int:
    """Count H' over two n-value sets minus m negatives pairing distinct values (closed form)."""
    return sum(comb(m, s) * ((1 << (n - m)) - (s == 0)) * ((1 << (n - s)) - 1)
               for s in range(m + 1))


def test_a_matching_of_sixteen_negatives_over_18_by_18_values_is_counted(monkeypatch):
    # The programme, not the clock, decides here: a budget no machine load can exhaust.
    monkeypatch.setattr(budget, 'COMPUTE_BUDGET_SECONDS', 600.0)
    session = _power_sets({'a': 18, 'b': 18})
    for k in range(16):
        session.feedback('grip', [('a', f'a{k}'), ('b', f'b{(k + 1) % 18}')], False)
        assert session.report('grip').ambiguity.value == _matching_count(18, k + 1)


def _pairs(count: int) -> list[ParameterTerms[int]]:
    return [ParameterTerms(frozenset(), lambda r, x: 1 << (18 - len(r) - len(x)),
                           lambda r, x: 1 << (18 - len(r) - len(x)), frozenset())
            for _ in range(count)]


def test_the_matching_costs_a_few_groups_per_state_not_one_call_per_group():
    calls = []

    def measure(r, x):
        calls.append((r, x))
        return (1 << (18 - len(r) - len(x))) - (not r)
    terms = [ParameterTerms(frozenset(), measure, measure, frozenset()) for _ in range(2)]
    matching = [(k, k + 100) for k in range(16)]   # values 0..15 and 100..115
    total = constrained_total(terms, matching, CountSemiring(), budget=3 * (1 << 16))
    assert total == _matching_count(18, 16)
    # Interchangeable values are measured once per how many are in or out.
    assert len(calls) < 1000


def test_a_hopeless_count_is_refused_before_any_work():
    calls = []

    def measure(r, x):
        calls.append(1)
        return 1 << (30 - len(r) - len(x))
    terms = [ParameterTerms(frozenset(), measure, lambda r, x: 1 << (30 - len(r) - len(x)))
             for _ in range(3)]
    with pytest.raises(ComplexityError) as raised:
        constrained_total(terms, [(j, j, j) for j in range(25)], CountSemiring())
    assert raised.value.reason == 'too_complex' and 'compute budget' in str(raised.value)
    assert not calls   # the estimate refused it: 2^25 groups never started


def test_a_spent_budget_refuses_inside_the_programme():
    terms = _pairs(2)
    with compute_budget(0.0):
        with pytest.raises(ComplexityError):
            constrained_total(terms, [(k, k + 100) for k in range(12)], CountSemiring())


def test_unbounded_counts_what_a_budget_would_refuse():
    terms = _pairs(2)
    matching = [(k, k + 100) for k in range(12)]
    with compute_budget(0.0), unbounded():
        assert constrained_total(terms, matching, CountSemiring()) == sum(
            comb(12, s) * (1 << 6) * (1 << (18 - s)) for s in range(13))


def test_random_wrong_verdicts_are_answered_or_refused_and_choose_still_answers(monkeypatch):
    # Shorter budget, same rule: every verdict is accepted exactly or refused too_complex.
    monkeypatch.setattr(budget, 'COMPUTE_BUDGET_SECONDS', 0.2)
    session = _power_sets({'p': 8, 'q': 8, 'r': 8})
    rng = random.Random(11)
    reasons = set()
    for _ in range(60):
        pairs = [(p, f'{p}{rng.randrange(8)}') for p in 'pqr']
        before = session.report('grip')
        try:
            session.feedback('grip', pairs, False)
        except LfdError as error:
            reasons.add(error.reason)
            assert session.report('grip') == before   # a refusal changes nothing
    assert reasons <= {'too_complex'}
    learner = session.learner('grip')
    candidates = [list(zip('pqr', x)) for x in product(*(('p0', 'p1'), ('q0',), ('r0', 'r7')))]
    for strategy in ('support', 'most_specific', 'bayesian'):
        try:
            choice = session.choose('grip', candidates, strategy)
        except LfdError as error:
            assert error.reason == 'too_complex'
            continue
        assert choice.success
        exact = [learner.hypotheses.support(tuple(v for _, v in c)) for c in candidates]
        if strategy == 'support':
            assert list(choice.ranking.confidence) == [float(s) for s in exact]
    for strategy in ('support', 'bayesian'):
        try:
            assert session.choose('grip', strategy=strategy).success
        except LfdError as error:
            assert error.reason == 'too_complex'


def test_one_budget_constant_is_documented_in_seconds():
    assert budget.COMPUTE_BUDGET_SECONDS == 1.0
    assert negatives_module.GROUPS_PER_SECOND > 0
