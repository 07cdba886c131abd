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

"""Ĥ's assignment: the most specific hypothesis as what it is, a set of instances (issue 12)."""

from itertools import product

from hypothesis import assume, given, settings
from lfd_ambiguity.core import primitives_config, TeachingSession, UnrestrictedSpace
from lfd_ambiguity.core.acting.strategies import STRATEGIES
import oracles
from test_strategies import _choose, learners


def _grip(space: str = 'unrestricted') -> TeachingSession:
    return TeachingSession(primitives_config({'primitives': ['grip'], 'grip': {
        'space': space, 'parameters': ['type', 'colour'], 'type': {'values': ['cube', 'ball']},
        'colour': {'values': ['red', 'green', 'blue']}}}))


def _box(choice) -> set:
    return set(product(*(p.acceptable_values for p in choice.assignment)))


def test_choosing_cube_green_after_cube_red_and_ball_green_names_no_ball_red():
    session = _grip()
    session.demonstrate('grip', [('type', 'cube'), ('colour', 'red')])
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    choice = session.choose('grip', [[('type', 'cube'), ('colour', 'green')]])
    assert choice.chosen_candidate == 0
    assert choice.hypothesis == (('cube', 'red'), ('cube', 'green'), ('ball', 'green'))
    assert ('ball', 'red') not in _box(choice)
    assert [(p.name, p.acceptable_values, p.value) for p in choice.assignment] == [
        ('type', ('cube',), 'cube'), ('colour', ('green',), 'green')]
    assert choice.message.endswith("; the chosen hypothesis of 'grip' is the 3 instances "
                                   '(cube, red), (cube, green), (ball, green)')


def test_a_cartesian_choice_names_no_instances():
    session = _grip('power_set')
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    choice = session.choose('grip', [[('type', 'ball'), ('colour', 'red')]])
    assert choice.hypothesis == () and 'chosen hypothesis' not in choice.message
    assert _box(choice) == {('ball', 'green'), ('ball', 'red')}


@settings(max_examples=200, deadline=None)
@given(learners())
def test_every_combination_of_acceptable_values_lies_in_the_chosen_hypothesis(case):
    learner, space, truth, weights, candidates, positives, _ = case
    assume(truth)
    for strategy in STRATEGIES:
        for given_candidates in (candidates, []):
            choice = _choose(learner, strategy, given_candidates)
            if not choice.success or not choice.assignment:
                continue
            chosen = tuple(p.value for p in choice.assignment)
            box = _box(choice)
            assert chosen in box
            if not isinstance(space, UnrestrictedSpace):
                assert choice.hypothesis == ()
                continue
            hypothesis = set(choice.hypothesis)
            assert box <= hypothesis and chosen in hypothesis
            assert frozenset(hypothesis) in {h[0] for h in oracles.hypotheses(
                space, positives, learner.negatives)} or strategy == 'bayesian'
            if strategy != 'bayesian':   # the most specific: the positives plus the choice
                assert hypothesis == set(positives) | {chosen}
            else:   # the most probable hypothesis holding the choice
                holding = [h for h in weights if chosen in h[0]]
                heaviest = max(weights[h] for h in holding)
                assert any(h[0] == frozenset(hypothesis) and weights[h] >= heaviest * (1 - 1e-9)
                           for h in holding)
