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

"""The speed-ups keep results exact: reused spaces and reports, memoised shares, compact rows."""

from fractions import Fraction

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import (CartesianSpace, CartSet, choose, DemonstrationError,
                                IntentionLearner, PowerSetFamily, Primitive, primitives_config,
                                TeachingSession, ValueOrWildcardFamily, ValueSet)
from lfd_ambiguity.core.spaces.hypothesis_spaces import SUPPORT_MEMO_SIZE
import pytest

TYPES = ValueSet('type', ('cube', 'ball', 'cone'))
COLOURS = ValueSet('colour', ('red', 'green', 'blue', 'black'))
GRIP = Primitive('grip', (TYPES, COLOURS))
INSTANCES = [(t, c) for t in TYPES.values for c in COLOURS.values]


def fresh_space() -> CartesianSpace:
    return CartesianSpace(GRIP, (CartSet(PowerSetFamily(TYPES)),
                                 CartSet(ValueOrWildcardFamily(COLOURS))))


def reference_choice(space: CartesianSpace, candidates: list) -> tuple[int, Fraction]:
    """Oracle: the first candidate with the highest share, each share counted by enumeration."""
    hypotheses = [(a, b) for a in space.cart_sets[0].members()
                  for b in space.cart_sets[1].members()]
    shares = [Fraction(sum(1 for a, b in hypotheses if t in a and c in b), len(hypotheses))
              for t, c in candidates]
    best = max(range(len(candidates)), key=lambda k: (shares[k], -k))
    return best, shares[best]


@settings(max_examples=150, deadline=None)
@given(demos=st.lists(st.sampled_from(INSTANCES), max_size=4),
       candidates=st.lists(st.sampled_from(INSTANCES), min_size=1, max_size=30))
def test_choice_among_repeated_candidates_matches_the_oracle(demos, candidates):
    space = fresh_space()
    for demo in demos:
        space = space.successor(demo)
    best, share = reference_choice(space, candidates)
    for _ in range(2):   # the second time the shares come from the space's memo
        answer = choose(space, candidates)
        if share == 0:
            assert answer.chosen_candidate == -1 and answer.confidence == 0.0
        else:
            assert answer.chosen_candidate == best
            assert answer.confidence == float(share)


def test_a_demonstration_that_changes_nothing_keeps_the_same_space():
    space = fresh_space().successor(('ball', 'red'))
    assert space.successor(('ball', 'red')) is space
    changed = space.successor(('ball', 'green'))
    assert changed is not space and changed.ambiguity().value == 4 * 1   # ball in 4; '?'


def test_repeated_demonstration_keeps_the_space_and_counts_every_demonstration():
    learner = IntentionLearner(GRIP, fresh_space())
    learner.demonstrate({'type': 'ball', 'colour': 'red'})
    first, space = learner.report(), learner.space
    learner.demonstrate({'type': 'ball', 'colour': 'red'})
    second = learner.report()
    assert second.demonstrations == 2 and first.demonstrations == 1
    # H_{j+1} = H_j, the same object; the report is rebuilt because the posterior (a strong
    # sample more under the size principle) changes even when the count does not.
    assert learner.space is space
    assert second.ambiguity == first.ambiguity and second.cart_sets == first.cart_sets
    learner.demonstrate({'type': 'cube', 'colour': 'red'})
    third = learner.report()
    assert third.ambiguity is not first.ambiguity
    assert third.ambiguity.value == 2 * 2   # {cube, ball}, {cube, ball, cone}; {red}, '?'
    learner.reset()
    assert learner.report().demonstrations == 0
    assert learner.report().ambiguity.value == 7 * 5


def test_support_memo_is_bounded():
    many = ValueSet('colour', tuple(f'c{k}' for k in range(SUPPORT_MEMO_SIZE + 10)))
    space = CartesianSpace(Primitive('paint', (many,)), (CartSet(PowerSetFamily(many)),))
    for value in many.values:
        assert space.support((value,)) == Fraction(1, 2) + Fraction(1, 2 * (2 ** len(many) - 1))
    assert len(space._supports) <= SUPPORT_MEMO_SIZE


def test_session_validates_repeated_candidates_once_and_names_the_bad_one(grip_config):
    session = TeachingSession(primitives_config(grip_config))
    row = [('type', 'ball'), ('colour', 'red')]
    answer = session.choose('grip', [row, row, [('type', 'ball'), ('colour', 'blue')], row])
    assert answer.success and answer.chosen_candidate == 0
    with pytest.raises(Exception) as refused:
        session.choose('grip', [row, [('type', 'ball'), ('colour', 'pink')], row])
    assert str(refused.value).startswith('candidate 1:') and refused.value.reason == \
        'unknown_value'
    assert session.refused['unknown_value'] == 1


def test_validation_memo_returns_the_same_instance_and_still_refuses():
    pairs = [('colour', 'red'), ('type', 'ball')]
    first = GRIP.instance(pairs)
    assert first == ('ball', 'red') and GRIP.instance(list(pairs)) is first
    assert GRIP.instance({'type': 'ball', 'colour': 'red'}) == first
    for _ in range(2):   # a refusal is never remembered as valid
        with pytest.raises(DemonstrationError, match="value 'pink' is not in the value set"):
            GRIP.instance([('type', 'ball'), ('colour', 'pink')])
    with pytest.raises(DemonstrationError, match="parameter 'type' is given twice"):
        GRIP.instance([('type', 'ball'), ('type', 'ball'), ('colour', 'red')])


def test_compact_rows_choose_like_pairs_and_count_refusals(grip_config):
    session = TeachingSession(primitives_config(grip_config))
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    rows = session.choose_rows('grip', ['colour', 'type'],
                               ['red', 'cube', 'green', 'ball', 'green', 'ball'])
    pairs = session.choose('grip', [[('colour', 'red'), ('type', 'cube')],
                                    [('colour', 'green'), ('type', 'ball')]])
    assert (rows.chosen_candidate, rows.confidence) == (pairs.chosen_candidate,
                                                        pairs.confidence) == (1, 1.0)
    with pytest.raises(DemonstrationError, match='3 values do not fill rows of the 2 names'):
        session.choose_rows('grip', ['type', 'colour'], ['ball', 'red', 'cube'])
    assert session.refused['ragged_candidates'] == 1
