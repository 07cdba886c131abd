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

"""Ranking each distinct candidate once equals scoring and sorting every candidate alone."""

from fractions import Fraction
from pathlib import Path

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import LfdError, load_params_file, primitives_config, TeachingSession
from lfd_ambiguity.core.acting import candidates, choosers
from lfd_ambiguity.core.acting.candidates import Candidates, rank
from lfd_ambiguity.core.acting.exact_posterior import ExactPosterior
from lfd_ambiguity.core.acting.strategies import choose_with, STRATEGIES
from lfd_ambiguity.core.limits import check_pairs
import oracles
import pytest
from test_strategies import learners

GRIP = Path(__file__).resolve().parents[2] / 'config' / 'grip.yaml'


def _alone(learner, strategy, candidates):
    return choose_with(strategy, learner.hypotheses, learner.positives, learner.posterior,
                       candidates)


def reference(learner, strategy: str, candidates: list):
    """
    Rank per candidate: each one scored on its own, then all sorted by the documented key.

    Key: acceptable first, then exact confidence (highest first), then index. Return
    (order, confidence per candidate, acceptable per candidate).
    """
    exact, acceptable = [], []
    for x in candidates:
        if strategy == 'bayesian':   # in fractions: equal probabilities tie exactly
            exact.append(ExactPosterior(learner.posterior()).predictive(x))
        elif strategy == 'most_specific' and not learner.positives:
            exact.append(0)   # Find-S accepts nothing before a demonstration: all score 0
        else:
            exact.append(learner.hypotheses.support(x))
        # A choice among this one candidate alone: it is chosen iff the strategy accepts it.
        acceptable.append(_alone(learner, strategy, [x]).chosen_candidate == 0)
    order = sorted(range(len(candidates)), key=lambda k: (not acceptable[k], -exact[k], k))
    return order, exact, acceptable


@settings(max_examples=150, deadline=None)
@given(learners(), st.data())
def test_distinct_ranking_equals_the_per_candidate_reference(case, data):
    learner, *_ = case
    # A few distinct instances, repeated in random order: what a robot perceives.
    pool = data.draw(st.lists(st.sampled_from(_all_instances(learner)), min_size=1,
                              max_size=4, unique=True))
    candidates = data.draw(st.lists(st.sampled_from(pool), min_size=1, max_size=40))
    for strategy in STRATEGIES:
        choice = _alone(learner, strategy, candidates)
        first = _alone(learner, strategy, candidates[:1])
        if not choice.success:   # collapsed, or no posterior: refused whatever the candidates
            assert not first.success and choice.message == first.message
            continue
        order, exact, acceptable = reference(learner, strategy, candidates)
        n = len(candidates)
        assert list(choice.ranking.order) == order, strategy
        if strategy == 'bayesian':   # published as floats: equal where the fractions are
            assert list(choice.ranking.confidence) == pytest.approx(
                [float(c) for c in exact], rel=1e-12, abs=1e-300)
            assert all(choice.ranking.confidence[j] == choice.ranking.confidence[k]
                       for j in range(n) for k in range(n) if exact[j] == exact[k])
        else:
            assert list(choice.ranking.confidence) == [float(c) for c in exact]
        assert list(choice.ranking.acceptable) == acceptable
        best = order[0]
        if not acceptable[best]:
            assert (choice.chosen_candidate, choice.confidence, choice.assignment) == (-1, 0.0, ())
            assert choice.message.startswith((f'none of the {n} candidates',
                                              'nothing demonstrated'))
            continue
        assert choice.chosen_candidate == best
        assert choice.confidence == choice.ranking.confidence[best] == pytest.approx(
            float(exact[best]), rel=1e-12)
        if strategy != 'bayesian':
            assert choice.confidence == float(exact[best])
        assert choice.message.startswith(f'candidate {best} of {n} ')
        assert choice.assignment == _alone(learner, strategy, [candidates[best]]).assignment


def _all_instances(learner) -> list:
    rows = [()]
    for v in learner.primitive.value_sets:
        rows = [r + (value,) for r in rows for value in v.values]
    return rows


TYPES = ['cube', 'ball', 'pyramid']            # pyramid is not in the value set
COLOURS = ['red', 'green', 'blue', 'purple', 'x' * 300]   # neither purple nor 300 x's


@settings(max_examples=200, deadline=None)
@given(rows=st.lists(st.tuples(st.sampled_from(TYPES), st.sampled_from(COLOURS)),
                     max_size=30),
       swapped=st.booleans(), strategy=st.sampled_from(STRATEGIES),
       demonstrated=st.lists(st.tuples(st.sampled_from(TYPES[:2]),
                                       st.sampled_from(COLOURS[:3])), max_size=3))
def test_session_validates_distinct_rows_like_each_candidate_in_order(
        rows, swapped, strategy, demonstrated):
    session = TeachingSession(primitives_config(load_params_file(str(GRIP))))
    for t, c in demonstrated:
        session.demonstrate('grip', [('type', t), ('colour', c)])
    names = ['colour', 'type'] if swapped else ['type', 'colour']
    pairs = [[(n, {'type': t, 'colour': c}[n]) for n in names] for t, c in rows]
    expected_error = None
    for k, candidate in enumerate(pairs):   # the reference: every candidate, in order
        try:
            check_pairs(candidate, 'grip')
            session.learners['grip'].primitive.instance(candidate)
        except LfdError as error:
            expected_error = (f'candidate {k}: {error}', error.reason)
            break
    answers = []
    flat = [v for p in pairs for _, v in p]
    # The rows twice: the second time each valid row is known (validated before).
    for ask in (lambda: session.choose('grip', pairs, strategy),
                lambda: session.choose_rows('grip', names, flat, strategy),
                lambda: session.choose_rows('grip', names, flat, strategy)):
        refused = session.refused.total()
        try:
            answers.append(ask())
        except LfdError as error:
            assert (str(error), error.reason) == expected_error
            assert session.refused.total() == refused + 1
            continue
        assert expected_error is None
    if expected_error is None:
        by_pairs, by_rows, by_known_rows = answers
        assert by_pairs == by_rows == by_known_rows
        learner = session.learners['grip']
        instances = [learner.primitive.instance(p) for p in pairs]
        assert by_rows == _alone(learner, strategy, instances)
        if rows and by_rows.success:
            assert list(by_rows.ranking.order) == reference(learner, strategy, instances)[0]


def test_column_names_are_checked_once_and_still_worded_as_for_one_candidate():
    session = TeachingSession(primitives_config(load_params_file(str(GRIP))))
    with pytest.raises(LfdError) as refused:
        session.choose_rows('grip', ['type', 'c' * 300], ['ball', 'red'] * 3)
    assert str(refused.value).startswith('candidate 0: grip: name of parameter entry 1 is 300')
    with pytest.raises(LfdError) as refused:
        session.choose_rows('grip', ['type'] * 65, ['ball'] * 65)
    assert str(refused.value) == 'candidate 0: grip has 65 parameter entries (limit 64)'
    with pytest.raises(LfdError) as refused:
        session.choose_rows('grip', ['type', 'colour'], ['ball', 'red', 'ball', 'x' * 300])
    assert str(refused.value).startswith("candidate 1: grip: value of parameter 'colour' is 300")


def test_confidences_equal_as_floats_are_ranked_by_their_exact_values():
    third = Fraction(1, 3)
    above = third + Fraction(1, 10 ** 30)   # the same float, a larger fraction
    assert float(third) == float(above)
    ranking = rank(Candidates.of([('x',), ('y',), ('z',), ('x',)]), [third, above, third],
                   [True, True, True])
    assert ranking.order == (1, 0, 2, 3)
    assert ranking.confidence == (float(third),) * 4
    assert ranking.acceptable == (True,) * 4


@settings(max_examples=300, deadline=None)
@given(which=st.lists(st.integers(0, 3), min_size=1, max_size=30),
       scores=st.lists(st.tuples(st.booleans(), st.integers(0, 2), st.booleans()),
                       min_size=4, max_size=4))
def test_rank_equals_sorting_every_candidate_by_its_exact_key(which, scores):
    # Near-ties: every confidence rounds to the same float unless it is a float already.
    third = Fraction(1, 3)
    confidences = [float(third + k) if as_float else third + Fraction(k, 10 ** 30)
                   for _, k, as_float in scores]
    acceptable = [a for a, _, _ in scores]
    candidates = Candidates(tuple((f'i{j}',) for j in range(4)), tuple(which))
    ranking = rank(candidates, confidences, acceptable)
    expected = sorted(range(len(which)), key=lambda k: (
        not acceptable[which[k]], -confidences[which[k]], k))
    assert list(ranking.order) == expected
    assert ranking.confidence == tuple(float(confidences[j]) for j in which)
    assert ranking.acceptable == tuple(acceptable[j] for j in which)


def test_rows_validated_before_answer_alike_and_bad_rows_are_refused_every_time(monkeypatch):
    session = TeachingSession(primitives_config(load_params_file(str(GRIP))))
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    first = session.choose_rows('grip', ['type', 'colour'], ['cube', 'red', 'ball', 'green'])
    assert first.chosen_candidate == 1
    assert session.choose_rows('grip', ['type', 'colour'], ['cube', 'red', 'ball', 'green']) \
        == first
    # The same values under other names are other rows: validated as such.
    assert session.choose_rows('grip', ['colour', 'type'], ['red', 'cube', 'green', 'ball']) \
        == first
    with pytest.raises(LfdError) as refused:
        session.choose_rows('grip', ['colour', 'type'], ['cube', 'red'])
    assert refused.value.reason == 'unknown_value'
    for _ in range(2):   # a refused row is never kept as known
        with pytest.raises(LfdError) as refused:
            session.choose_rows('grip', ['type', 'colour'], ['ball', 'green', 'ball', 'purple'])
        assert str(refused.value).startswith('candidate 1: grip: ')
    # Bounded: past the limit the known rows start again, answers unchanged.
    monkeypatch.setattr(candidates, 'VALIDATED_MEMO_SIZE', 1)
    monkeypatch.setattr(candidates, 'KNOWN_NAME_LISTS', 1)
    for names, row in ((['type', 'colour'], ['cube', 'red', 'ball', 'green']),
                       (['colour', 'type'], ['red', 'cube', 'green', 'ball'])):
        for _ in range(2):
            assert session.choose_rows('grip', names, row) == first
    known = candidates.KnownRows()
    primitive = session.learners['grip'].primitive
    assert known.of(primitive, [['unhashable']]) is None
    rows = known.of(primitive, ('type', 'colour'))
    rows[('ball', 'green')] = ('ball', 'green')
    assert known.of(primitive, ('type', 'colour')) is rows
    assert known.of(primitive, ('colour', 'type')) == {}
    assert known.of(primitive, ('type', 'colour')) == {}   # one list kept: the other's gone


def test_a_state_keeps_its_assignments_and_the_next_state_finds_its_own(monkeypatch):
    session = TeachingSession(primitives_config(load_params_file(str(GRIP))))
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])

    def accepted(choice):
        return [(p.name, p.acceptable_values) for p in choice.assignment]
    row = (['type', 'colour'], ['ball', 'green'])
    before = [('type', ('ball',)), ('colour', ('green',))]
    assert accepted(session.choose_rows('grip', *row)) == before
    assert accepted(session.choose_rows('grip', *row)) == before
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'red')])   # a new state
    after = [('type', ('ball',)), ('colour', ('red', 'green'))]
    assert accepted(session.choose_rows('grip', *row)) == after
    fresh = TeachingSession(primitives_config(load_params_file(str(GRIP))))
    for colour in ('green', 'red'):
        fresh.demonstrate('grip', [('type', 'ball'), ('colour', colour)])
    assert fresh.choose_rows('grip', *row) == session.choose_rows('grip', *row)
    assert fresh.choose('grip') == session.choose('grip')   # without candidates too
    monkeypatch.setattr(choosers, 'MAX_KEPT_ASSIGNMENTS', 0)   # nothing kept: the same
    assert accepted(TeachingSession(fresh.configs).choose_rows('grip', *row)) == before
    assert accepted(session.choose_rows('grip', *row)) == after


ROWS = st.lists(st.tuples(st.sampled_from(TYPES[:2]), st.sampled_from(COLOURS[:3])),
                min_size=1, max_size=6)


@settings(max_examples=120, deadline=None)
@given(space=st.sampled_from(['power_set', 'unrestricted']),
       steps=st.lists(st.one_of(st.tuples(st.sampled_from(['right', 'wrong']),
                                          st.sampled_from(TYPES[:2]),
                                          st.sampled_from(COLOURS[:3])),
                                st.tuples(st.just('choose'), ROWS, st.booleans())),
                      max_size=14))
def test_kept_support_choices_equal_the_oracle_and_a_choice_made_afresh(space, steps):
    session = TeachingSession(primitives_config({'primitives': ['grip'], 'grip': {
        'space': space, 'parameters': ['type', 'colour'], 'type': {'values': TYPES[:2]},
        'colour': {'values': COLOURS[:3]}}}))
    positives, negatives = [], []
    for step in steps:
        if step[0] != 'choose':
            kind, t, c = step
            try:
                session.feedback('grip', [('type', t), ('colour', c)], kind == 'right')
            except LfdError:
                continue
            (positives if kind == 'right' else negatives).append((t, c))
            continue
        _, rows, twice = step
        learner = session.learners['grip']
        received = session.tally['choose.received']
        answers = [session.choose_rows('grip', ['type', 'colour'], [v for r in rows for v in r])
                   for _ in range(1 + twice)]
        assert session.tally['choose.received'] == received + 1 + twice
        afresh = choosers.choose(learner.hypotheses, [tuple(r) for r in rows])
        assert answers == [afresh] * (1 + twice)
        truth = oracles.hypotheses(learner.initial_space, positives, negatives)
        if not truth:
            assert not afresh.success
            continue
        exact = [Fraction(sum(oracles.contains(learner.initial_space, h, r) for h in truth),
                          len(truth)) for r in rows]
        assert list(afresh.ranking.confidence) == [float(x) for x in exact]
        assert list(afresh.ranking.order) == sorted(
            range(len(rows)), key=lambda k: (exact[k] == 0, -exact[k], k))
    for kept in (choosers.kept_support_choices(session.learners['grip'].hypotheses),):
        assert len(kept) <= choosers.MAX_KEPT_CHOICES


def test_support_choices_are_kept_per_state_bounded_and_never_for_refusals(monkeypatch):
    session = TeachingSession(primitives_config(load_params_file(str(GRIP))))
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    space = session.learners['grip'].hypotheses
    request = (['type', 'colour'], ['cube', 'red', 'ball', 'green'])
    first = session.choose_rows('grip', *request)
    assert session.choose_rows('grip', *request) is first   # kept, not counted again
    assert session.choose_rows('grip', *request, 'support') is first
    assert session.choose_rows('grip', *request, 'most_specific') is not \
        session.choose_rows('grip', *request, 'most_specific')   # support only
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])   # nothing new
    assert session.learners['grip'].hypotheses is space
    assert session.choose_rows('grip', *request) is first   # the same state: the same answer
    session.demonstrate('grip', [('type', 'cube'), ('colour', 'green')])
    after = session.choose_rows('grip', *request)
    assert after != first and after.ranking.confidence == (0.5, 1.0)   # red not shown yet
    refused = session.refused.total()
    for _ in range(2):
        with pytest.raises(LfdError):
            session.choose_rows('grip', ['type', 'colour'], ['cube', 'purple'])
        with pytest.raises(LfdError):
            session.choose_rows('grip', *request, 'greedy')
    assert session.refused.total() == refused + 4
    kept = choosers.kept_support_choices(session.learners['grip'].hypotheses)
    for k in range(3 * choosers.MAX_KEPT_CHOICES):
        session.choose_rows('grip', ['type', 'colour'], ['cube', 'red'] * (k + 1))
        assert len(kept) <= choosers.MAX_KEPT_CHOICES
    kept.clear()
    session.choose_rows('grip', ['type', 'colour'], ['cube', 'red'] * 513)   # 1026 values
    assert not kept   # too large to keep
    with pytest.raises(LfdError) as unhashable:   # names that do not hash: refused as before
        session.choose_rows('grip', (['type'], 'colour'), ['cube', 'red'])
    assert unhashable.value.reason == 'bad_type'
    assert not kept


def test_rows_holding_the_key_separator_are_never_kept_and_always_refused():
    # The kept choices are found by the rows joined with NUL: a request whose values hold it
    # could join like another one, so it is answered without them (validation refuses it).
    session = TeachingSession(primitives_config(load_params_file(str(GRIP))))
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    kept = choosers.kept_support_choices(session.learners['grip'].hypotheses)
    valid = session.choose_rows('grip', ['type', 'colour'], ['cube', 'red', 'ball', 'green'])
    assert list(kept.values()) == [valid]
    # The same joined text and length as each other: neither may stand for the other.
    for values in (['cube', 'red\x00', '', 'green'], ['cube', 'red', '\x00', 'green']):
        for _ in range(2):
            with pytest.raises(LfdError) as refused:
                session.choose_rows('grip', ['type', 'colour'], values)
            assert refused.value.reason == 'bad_text'
    assert list(kept.values()) == [valid]
    assert session.choose_rows('grip', ['type', 'colour'],
                               ['cube', 'red', 'ball', 'green']) is valid
