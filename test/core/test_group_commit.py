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

"""Group commit: a burst of demonstrations in one transaction behaves as one-by-one apply."""

from hypothesis import given, HealthCheck, settings, strategies as st
from lfd_ambiguity.core import (DEMONSTRATION, Event, Journal, LfdError, primitives_config,
                                TeachingSession)

from test_journal import CONFIG, states, VALUES

_names = st.sampled_from(['grip', 'place', 'point', 'wave', ''])
_ids = st.sampled_from([f'e{k}' for k in range(10)] + [''])


@st.composite
def _demonstrations(draw) -> Event:
    primitive = draw(_names)
    known = VALUES.get(primitive, {'type': ['ball']})
    parameters = {name: draw(st.sampled_from(values + ['purple'])) for name, values in
                  known.items() if draw(st.integers(0, 12)) > 0}
    return Event(DEMONSTRATION, primitive, draw(_ids), {'parameters': parameters})


def _one_by_one(session: TeachingSession, events: list[Event]) -> list:
    outcomes = []
    for event in events:
        try:
            outcomes.append(session.apply(event).duplicate)
        except LfdError as error:
            outcomes.append(error.reason)
    return outcomes


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.lists(st.lists(_demonstrations(), max_size=12), max_size=4))
def test_bursts_equal_one_by_one_apply_and_replay_exactly(tmp_path_factory, bursts):
    path = tmp_path_factory.mktemp('burst') / 'journal.sqlite3'
    oracle = TeachingSession(primitives_config(CONFIG))
    with Journal(path) as journal:
        live = TeachingSession(primitives_config(CONFIG), journal)
        for burst in bursts:
            expected = _one_by_one(oracle, burst)
            results = live.apply_many(burst)
            got = [r.reason if isinstance(r, LfdError) else r.duplicate for r in results]
            assert got == expected
            for result in results:     # every state handed out is the one after the burst
                if not isinstance(result, LfdError):
                    assert result.report == live.report(result.event.primitive)
            assert states(live) == states(oracle)
        assert live.tally == oracle.tally and live.refused == oracle.refused
        assert journal.health().events == live.tally['demonstration.accepted']
        sequences = [r.sequence for r in results if not isinstance(r, LfdError)
                     and not r.duplicate] if bursts else []
        assert sequences == sorted(set(sequences))
        final = states(live)
    with Journal(path) as journal:
        assert states(TeachingSession(primitives_config(CONFIG), journal)) == final


def test_a_failed_burst_commit_refuses_all_of_it_and_changes_nothing(tmp_path):
    with Journal(tmp_path / 'journal.sqlite3') as journal:
        session = TeachingSession(primitives_config(CONFIG), journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1')
        before = states(session)
        pages = journal._db.execute('PRAGMA page_count').fetchone()[0]
        journal._db.execute(f'PRAGMA max_page_count={pages}')   # a full disk
        burst = [Event(DEMONSTRATION, 'place', f'fill-{k}-' + 'x' * 200,
                       {'parameters': {'where': 'box'}}) for k in range(60)]
        burst.append(Event(DEMONSTRATION, 'grip', 'd1',
                           {'parameters': {'type': 'ball', 'colour': 'red'}}))
        results = session.apply_many(burst)
        assert all(isinstance(r, LfdError) and r.reason == 'journal_write_failed'
                   for r in results[:-1])
        assert results[-1].duplicate    # the re-sent one is still recognised
        assert states(session) == before
        assert journal.health().events == 1 and journal.health().errors == 1
        journal._db.execute(f'PRAGMA max_page_count={pages * 100}')
        assert not any(isinstance(r, LfdError) for r in session.apply_many(burst[:-1]))
        assert session.report('place').demonstrations == 60


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.lists(_demonstrations(), max_size=10),
       st.lists(st.lists(_demonstrations(), max_size=8), max_size=3))
def test_ids_of_an_earlier_run_not_held_in_memory_are_recognised_at_the_commit(
        tmp_path_factory, earlier, bursts):
    from lfd_ambiguity.core import session as session_module
    path = tmp_path_factory.mktemp('ids') / 'journal.sqlite3'
    oracle = TeachingSession(primitives_config(CONFIG))
    expected_earlier = _one_by_one(oracle, earlier)
    with Journal(path) as journal:
        first = TeachingSession(primitives_config(CONFIG), journal)
        assert _one_by_one(first, earlier) == expected_earlier
    held, session_module.RECENT_IDS = session_module.RECENT_IDS, 1   # every id but one asked
    try:
        with Journal(path) as journal:
            live = TeachingSession(primitives_config(CONFIG), journal)
            before = dict(oracle.tally)
            for burst in bursts:
                expected = _one_by_one(oracle, burst)
                results = live.apply_many(burst)
                assert [r.reason if isinstance(r, LfdError) else r.duplicate
                        for r in results] == expected
            assert {k: live.tally[k] for k in oracle.tally} == {
                k: oracle.tally[k] - before.get(k, 0) for k in oracle.tally}
            assert states(live) == states(oracle)
            assert journal.health().status == 'ok'
    finally:
        session_module.RECENT_IDS = held


def test_a_new_id_is_not_looked_up_and_an_old_one_only_after_the_commit_refused_it(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    ball = {'type': 'ball', 'colour': 'red'}
    with Journal(path) as journal:
        TeachingSession(primitives_config(CONFIG), journal).apply(
            Event(DEMONSTRATION, 'grip', 'old', {'parameters': ball}))
    with Journal(path) as journal:
        session = TeachingSession(primitives_config(CONFIG), journal)
        session._seen.clear()   # as if 'old' had left the recent ids
        asked = []
        lookup = journal.digest
        journal.digest = lambda kind, ident: asked.append(ident) or lookup(kind, ident)
        session.apply_many([Event(DEMONSTRATION, 'grip', 'new', {'parameters': ball})])
        assert asked == []
        results = session.apply_many([
            Event(DEMONSTRATION, 'grip', f'n{k}', {'parameters': ball}) for k in range(2)] + [
            Event(DEMONSTRATION, 'grip', 'old', {'parameters': ball}),
            Event(DEMONSTRATION, 'grip', 'old', {'parameters': {'type': 'cube',
                                                                'colour': 'red'}})])
        assert [r.reason if isinstance(r, LfdError) else r.duplicate for r in results] == [
            False, False, True, 'id_conflict']
        assert sorted(asked) == ['n0', 'n1', 'old']
        assert [e.event.event_id for e in journal.entries()] == ['old', 'new', 'n0', 'n1']
        assert session.outcomes(DEMONSTRATION) == {
            'received': 5, 'accepted': 3, 'duplicate': 1, 'refused': 1}
        assert journal.health().status == 'ok' and journal.errors == 0
