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

"""The report after negatives within one compute budget: past it the posterior says why not."""

import time
from typing import Optional

from lfd_ambiguity.core import Journal, primitives_config, TeachingSession
from lfd_ambiguity.core.bayes import posterior as posterior_module
from lfd_ambiguity.core.feedback import budget
from lfd_ambiguity.core.feedback.budget import (compute_budget, optional, remaining,
                                                report_budget)
from lfd_ambiguity.core.feedback.hypothesis_search import best_first
import oracles
import pytest

CONFIG = {'primitives': ['grip'], 'grip': {
    'space': 'power_set', 'parameters': ['a', 'b'],
    'a': {'values': [f'a{k}' for k in range(18)]},
    'b': {'values': [f'b{k}' for k in range(18)]}}}


def _session(journal: Optional[Journal] = None, noise: float = 0.0) -> TeachingSession:
    config = {**CONFIG, 'grip': {**CONFIG['grip'], 'noise': noise}}
    return TeachingSession(primitives_config(config), journal)


def _matching(session: TeachingSession, count: int) -> None:
    for k in range(count):
        session.feedback('grip', [('a', f'a{k}'), ('b', f'b{(k + 1) % 18}')], False)


def _count_after(demonstrated: tuple[str, str], negatives: int) -> int:
    """Count H' over 18 x 18 values holding one demonstration, minus the matching (by hand)."""
    a, b = demonstrated
    left = [(f'a{k}', f'b{(k + 1) % 18}') for k in range(negatives)]
    # A hypothesis (A, B) holds a, b; negative (x, y) is out when x in A and y in B.
    forced_a = {y for x, y in left if x == a}    # B must avoid these
    forced_b = {x for x, y in left if y == b}    # A must avoid these
    joint = [(x, y) for x, y in left if x != a and y != b
             and x not in forced_b and y not in forced_a]
    free_a = 17 - len(forced_b) - len({x for x, _ in joint})
    free_b = 17 - len(forced_a) - len({y for _, y in joint})
    # Every joint negative pairs distinct values: each is in A, in B, or in neither (3 ways).
    return (3 ** len(joint)) * (1 << free_a) * (1 << free_b)


def test_past_the_budget_a_demonstration_is_accepted_with_its_exact_count_and_no_posterior(
        monkeypatch, tmp_path):
    with Journal(tmp_path / 'journal.sqlite3') as journal:
        session = _session(journal)
        _matching(session, 6)
        monkeypatch.setattr(budget, 'COMPUTE_BUDGET_SECONDS', 0.0)
        report = session.demonstrate('grip', [('a', 'a17'), ('b', 'b0')], 'd1')
        assert report.demonstrations == 1 and journal.health().events == 7
        assert report.ambiguity.value == _count_after(('a17', 'b0'), 6)
        posterior = report.posterior
        assert not posterior.available and posterior.most_probable == ''
        assert posterior.note == ('grip: weighing the posterior after 6 wrong verdicts would '
                                  'take more than the compute budget of 0 s (the ambiguity '
                                  'is exact)')
        intent = session.intent('grip')
        assert intent.hypothesis == '' and not intent.chosen and intent.note == posterior.note
    monkeypatch.setattr(budget, 'COMPUTE_BUDGET_SECONDS', 1.0)
    with Journal(tmp_path / 'journal.sqlite3') as journal:
        again = _session(journal)      # nothing accepted is lost: the replay rebuilds it
        report = again.report('grip')
        assert again.replayed == 7 and report.demonstrations == 1 and report.negatives == 6
        assert report.ambiguity.value == _count_after(('a17', 'b0'), 6)
        assert report.posterior.available


def test_within_the_budget_the_report_after_negatives_is_the_brute_force_posterior():
    small = {'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['a', 'b'],
        'a': {'values': ['a0', 'a1', 'a2', 'a3']}, 'b': {'values': ['b0', 'b1', 'b2']}}}
    session = TeachingSession(primitives_config(small))
    wrong = [('a1', 'b1'), ('a2', 'b0'), ('a3', 'b2')]
    for x in wrong:
        session.feedback('grip', list(zip('ab', x)), False)
    report = session.demonstrate('grip', [('a', 'a0'), ('b', 'b0')])
    learner = session.learner('grip')
    space = oracles.CartesianSpace(learner.primitive, tuple(
        oracles.CartSet(c.family) for c in learner.initial_space.cart_sets))
    truth = oracles.weights(space, [0.5, 0.5], 0.0, [('a0', 'b0')], (), wrong)
    assert report.ambiguity.value == len(truth)
    assert report.posterior.available
    assert report.posterior.entropy_bits == pytest.approx(oracles.entropy_bits(truth), abs=1e-9)
    best = max(truth.values())
    assert report.posterior.most_probable_probability == pytest.approx(
        best / sum(truth.values()), abs=1e-12)
    assert report.posterior.most_probable_members in {h for h, w in truth.items() if w == best}


def test_a_search_that_runs_out_before_its_first_hypothesis_is_unavailable_not_collapsed(
        monkeypatch):
    session = _session()
    _matching(session, 3)

    def one_pop(streams, negatives, limit):
        return best_first(streams, negatives, limit, budget=1)
    monkeypatch.setattr(posterior_module, 'best_first', one_pop)
    # The heaviest hypothesis (V, V) holds every negative: one pop finds nothing.
    report = session.demonstrate('grip', [('a', 'a17'), ('b', 'b17')])
    assert report.ambiguity.value > 0 and not report.posterior.available
    assert 'compute budget' in report.posterior.note
    assert 'collapsed' not in session.intent('grip').note


def test_a_reports_optional_part_gets_what_is_left_of_one_budget_from_the_reports_start():
    with report_budget():
        assert remaining() == float('inf')      # the count is never refused
        start = time.thread_time()
        while time.thread_time() - start < 0.05:
            pass
        with optional():
            assert budget.COMPUTE_BUDGET_SECONDS - 0.05 - 0.02 < remaining() <= (
                budget.COMPUTE_BUDGET_SECONDS - 0.05)
            with optional():    # nested: the same deadline, not a new one
                assert remaining() <= budget.COMPUTE_BUDGET_SECONDS - 0.05
    with compute_budget(0.5), optional():     # outside a report: the outer budget
        assert remaining() <= 0.5


def test_a_noisy_demonstration_after_a_matching_of_negatives_is_bounded_by_the_budget(
        monkeypatch):
    # The programme's own estimate (not the clock) refuses here: a budget of 0.02 s of groups.
    monkeypatch.setattr(budget, 'COMPUTE_BUDGET_SECONDS', 0.02)
    session = _session(noise=0.05)
    with budget.unbounded():
        _matching(session, 15)
    report = session.demonstrate('grip', [('a', 'a3'), ('b', 'b3')])
    assert report.demonstrations == 1 and not report.posterior.available
    assert report.ambiguity.value == _count_after(('a3', 'b3'), 15) == 3 ** 13 * 2 ** 6
    assert 'compute budget of 0.02 s' in report.posterior.note
