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

"""Snapshots: a snapshot at any point plus the events after it is the whole replay."""

from contextlib import closing
import io
import json
import sqlite3

from hypothesis import given, HealthCheck, settings, strategies as st
from lfd_ambiguity.core import (DEMONSTRATION, Event, FEEDBACK, Journal, LfdError,
                                primitives_config, RESET, TeachingSession)
from lfd_ambiguity.core.persistence.snapshots import LearnerState, SnapshotError
from lfd_ambiguity.tools import journal as journal_tool
import pytest
import yaml

CONFIG = {
    'primitives': ['grip', 'place', 'point', 'size'],
    'grip': {'space': 'power_set', 'parameters': ['type', 'colour'], 'noise': 0.1,
             'type': {'values': ['cube', 'ball']},
             'colour': {'values': ['red', 'green', 'blue'], 'cart_set': 'value_or_wildcard'}},
    'place': {'space': 'unrestricted', 'parameters': ['where', 'side'],
              'where': {'values': ['table', 'shelf', 'box']},
              'side': {'values': ['left', 'right']}},
    'point': {'space': 'singletons', 'parameters': ['at'],
              'at': {'values': ['a', 'b', 'c'], 'cart_set': 'explicit',
                     'members': ['a', 'a,b', 'a,b,c']}},
    'size': {'space': 'interval', 'parameters': ['size', 'colour'],
             'size': {'values': ['s', 'm', 'l', 'xl'], 'bins': [0.03, 0.06, 0.10]},
             'colour': {'values': ['red', 'green', 'blue'], 'cart_set': 'power_set'}},
}
VALUES = {'grip': {'type': ['cube', 'ball'], 'colour': ['red', 'green', 'blue']},
          'place': {'where': ['table', 'shelf', 'box'], 'side': ['left', 'right']},
          'point': {'at': ['a', 'b', 'c']},
          'size': {'size': ['s', 'm', 'l', 'xl', '0.02', '0.07'],
                   'colour': ['red', 'green', 'blue']}}


def configs():
    return primitives_config(CONFIG)


def states(session: TeachingSession) -> dict:
    """Everything a primitive shows and holds: its report and its learning state."""
    return {name: (session.report(name), session.learners[name].state())
            for name in session.primitives}


def outcome(session: TeachingSession, event: Event):
    """Apply an event; return whether it was a duplicate, or the reason it was refused."""
    try:
        return session.apply(event).duplicate
    except LfdError as error:
        return error.reason


def fast(journal: Journal) -> Journal:
    """Commit without fsync: these tests look at content, not at durability."""
    journal._db.execute('PRAGMA synchronous=OFF')
    return journal


_ids = st.sampled_from([f'e{k}' for k in range(40)])


@st.composite
def _events(draw) -> Event:
    """Any kind of event: demonstrations, right and wrong verdicts, resets, bad values."""
    primitive = draw(st.sampled_from(sorted(VALUES)))
    kind = draw(st.sampled_from([DEMONSTRATION] * 5 + [FEEDBACK] * 3 + [RESET]))
    if kind == RESET:
        return Event(RESET, primitive, draw(_ids))
    parameters = {name: draw(st.sampled_from(values + (['purple'] if name == 'colour' else [])))
                  for name, values in VALUES[primitive].items()}
    payload = {'parameters': parameters}
    if kind == FEEDBACK:
        payload['correct'] = draw(st.booleans())
    return Event(kind, primitive, draw(_ids), payload)


@settings(max_examples=80, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.lists(_events(), max_size=40), st.data())
def test_a_snapshot_at_any_point_and_the_tail_equal_the_whole_replay(
        tmp_path_factory, events, data):
    cut = data.draw(st.integers(0, len(events)), label='snapshot after event')
    every = data.draw(st.sampled_from([0, 1, 3, 7]), label='snapshot_every')
    path = tmp_path_factory.mktemp('snapshots') / 'journal.sqlite3'
    memory = TeachingSession(configs())          # the oracle: the same stream, no journal
    with fast(Journal(path)) as journal:
        live = TeachingSession(configs(), journal, snapshot_every=every)
        for index, event in enumerate(events):
            if index == cut:
                live.snapshot()
            assert outcome(live, event) == outcome(memory, event)
        expected = states(memory)
        assert states(live) == expected
        journaled = journal.health().events
    with fast(Journal(path)) as journal:
        restored = TeachingSession(configs(), journal, snapshot_every=every)
        assert states(restored) == expected
        assert restored.replayed == journaled and not restored.snapshot_note
        assert restored.tail == journaled - (restored.replayed - restored.tail)
        whole = TeachingSession(configs())
        for _ in whole.replay(journal):
            pass
        assert states(whole) == expected and whole.replayed == journaled
        # Every id of the stream is known as before: duplicates, conflicts and refusals alike.
        for event in events:
            assert outcome(restored, event) == outcome(memory, event)
        assert states(restored) == states(memory)


def test_start_up_restores_the_latest_snapshot_and_replays_only_the_events_after_it(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with fast(Journal(path)) as journal:
        session = TeachingSession(configs(), journal, snapshot_every=10)
        for k in range(25):
            session.demonstrate('grip', {'type': ('cube', 'ball')[k % 2], 'colour': 'red'},
                                f'd{k}')
        expected = states(session)
    with fast(Journal(path)) as journal:
        again = TeachingSession(configs(), journal, snapshot_every=10)
        assert (again.restored_from, again.replayed, again.tail) == (20, 25, 5)
        assert states(again) == expected
        again.close()                            # a clean stop writes the last snapshot
    with fast(Journal(path)) as journal:
        third = TeachingSession(configs(), journal)
        assert (third.restored_from, third.replayed, third.tail) == (25, 25, 0)
        assert states(third) == expected
        assert third.apply(Event(DEMONSTRATION, 'grip', 'd3', {'parameters': {
            'type': 'ball', 'colour': 'red'}})).duplicate
        with pytest.raises(LfdError) as conflict:
            third.demonstrate('grip', {'type': 'cube', 'colour': 'red'}, 'd3')
        assert conflict.value.reason == 'id_conflict'


def test_with_a_journal_the_session_keeps_only_recent_ids_in_memory(tmp_path, monkeypatch):
    monkeypatch.setattr('lfd_ambiguity.core.session.RECENT_IDS', 8)
    path = tmp_path / 'journal.sqlite3'
    with fast(Journal(path)) as journal:
        session = TeachingSession(configs(), journal)
        for k in range(30):
            session.demonstrate('place', {'where': 'box', 'side': 'left'}, f'p{k}')
        assert len(session._seen) == 8
        assert session.apply(Event(DEMONSTRATION, 'place', 'p0', {'parameters': {
            'where': 'box', 'side': 'left'}})).duplicate   # asked of the journal
    with fast(Journal(path)) as journal:
        again = TeachingSession(configs(), journal)
        assert len(again._seen) <= 8
        assert all(again.apply(Event(DEMONSTRATION, 'place', f'p{k}', {'parameters': {
            'where': 'box', 'side': 'left'}})).duplicate for k in range(30))
        assert again.report('place').demonstrations == 30


def test_a_snapshot_that_does_not_fit_is_set_aside_and_every_event_replayed(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with fast(Journal(path)) as journal:
        session = TeachingSession(configs(), journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1')
        session.feedback('grip', {'type': 'cube', 'colour': 'green'}, False, 'f1')
        expected = states(session)
        state = session.snapshot_state()
        state['primitives']['grip']['negatives'] = [['ball', 'red']]   # contradicts d1
        journal.write_snapshot(2, state)
    with fast(Journal(path)) as journal:
        again = TeachingSession(configs(), journal)
        assert states(again) == expected and again.restored_from == 0 and again.tail == 2
        assert 'snapshot at event #2 is unusable' in again.snapshot_note
        assert 'both positive and wrong' in again.snapshot_note
    with fast(Journal(path)) as journal:   # the full replay wrote a good snapshot
        third = TeachingSession(configs(), journal)
        assert third.restored_from == 2 and not third.snapshot_note
        assert states(third) == expected


@pytest.mark.parametrize('change, message', [
    (lambda s: s.update(format=99), 'format'),
    (lambda s: s['primitives'].update(wave=s['primitives']['grip']), "'wave' is not configured"),
    (lambda s: s['primitives']['grip'].update(fingerprint='0'), 'configured differently'),
    (lambda s: s['primitives']['grip'].update(space=[['ball'], ['purple']],
                                              demonstrated=[[['ball', 'purple'], 1]]),
     'not an instance'),
    (lambda s: s['primitives']['grip'].update(space=[['ball'], []]), 'cart sets'),
    (lambda s: s['primitives']['place'].update(space=[]), 'positive instances'),
    (lambda s: s['primitives']['grip'].update(demonstrated=[[['ball', 'red'], 0]]), 'count'),
    (lambda s: s['primitives']['grip'].update(positive_feedback=-1), 'natural number'),
    (lambda s: s['primitives']['grip'].update(confirmed='ball'), 'not a list'),
], ids=['format', 'unknown primitive', 'fingerprint', 'foreign value', 'cart sets',
        'unrestricted space', 'zero count', 'negative counter', 'not a list'])
def test_a_malformed_snapshot_is_refused_and_leaves_every_primitive_fresh(change, message):
    session = TeachingSession(configs())
    session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1')
    session.demonstrate('place', {'where': 'box', 'side': 'left'}, 'p1')
    state = json.loads(json.dumps(session.snapshot_state()))
    change(state)
    fresh = TeachingSession(configs())
    before = states(fresh)
    with pytest.raises(SnapshotError, match=message):
        fresh.restore(2, state)
    assert states(fresh) == before


def test_a_learner_state_round_trips_through_json():
    state = LearnerState(space=(('ball',), ('red', 'green')),
                         demonstrated=((('ball', 'red'), 2),), confirmed=(('ball', 'green'),),
                         negatives=(('cube', 'blue'),), positive_feedback=1,
                         negative_feedback=3)
    assert LearnerState.from_json(json.loads(json.dumps(state.to_json()))) == state
    assert state.demonstrations == 2


def test_a_clean_stop_writes_one_snapshot_of_the_applied_state(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with fast(Journal(path)) as journal:
        session = TeachingSession(configs(), journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1')
        expected = states(session)
        session.close()
    with closing(sqlite3.connect(path)) as db:
        assert db.execute('SELECT count(*) FROM snapshots').fetchone()[0] == 1
    with fast(Journal(path)) as journal:
        assert states(TeachingSession(configs(), journal)) == expected


def test_an_event_cut_between_its_commit_and_its_apply_is_never_snapshotted(
        tmp_path, monkeypatch):
    path = tmp_path / 'journal.sqlite3'
    with fast(Journal(path)) as journal:
        session = TeachingSession(configs(), journal)
        session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1')

        def interrupted(*args, **kwargs):
            raise KeyboardInterrupt   # as an old-style Ctrl-C could, after the commit

        monkeypatch.setattr(session.learners['grip'], 'demonstrate', interrupted)
        with pytest.raises(KeyboardInterrupt):
            session.demonstrate('grip', {'type': 'cube', 'colour': 'red'}, 'd2')
        assert session.snapshot() is None   # the state lacks a journaled event
        session.close()
    with fast(Journal(path)) as journal:
        assert journal.latest_snapshot() is None
        again = TeachingSession(configs(), journal)
        assert again.report('grip').demonstrations == 2 and again.tail == 2


# -- lfd_journal compact -------------------------------------------------------------------

def _stream() -> list[Event]:
    """Every kind of event on every primitive, with repeats, refusals and a reset."""
    events = []
    for k in range(60):
        events.append(Event(DEMONSTRATION, 'grip', f'g{k}', {'parameters': {
            'type': ('cube', 'ball')[k % 2], 'colour': ('red', 'green')[k % 2]}}))
        events.append(Event(DEMONSTRATION, 'size', f's{k}', {'parameters': {
            'size': ('0.02', 'm', '0.07')[k % 3], 'colour': 'blue'}}))
        events.append(Event(DEMONSTRATION, 'place', f'p{k}', {'parameters': {
            'where': ('box', 'shelf')[k % 2], 'side': 'left'}}))
    wrong = {'parameters': {'type': 'cube', 'colour': 'blue'}, 'correct': False}
    right = {'parameters': {'where': 'table', 'side': 'left'}, 'correct': True}
    events += [Event(FEEDBACK, 'grip', 'v1', wrong), Event(FEEDBACK, 'place', 'v2', right),
               Event(DEMONSTRATION, 'point', 'a1', {'parameters': {'at': 'b'}}),
               Event(RESET, 'point', 'r1'),
               Event(DEMONSTRATION, 'point', 'a2', {'parameters': {'at': 'a'}}),
               Event(DEMONSTRATION, 'grip', 'g0', {'parameters': {'type': 'cube',
                                                                  'colour': 'red'}})]
    return events


def _compact(*arguments: str) -> tuple[int, str]:
    out = io.StringIO()
    return journal_tool.main(['compact', *arguments], out), out.getvalue()


def test_lfd_journal_compact_folds_the_history_into_a_snapshot_that_knows_every_id(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    memory = TeachingSession(configs())
    with fast(Journal(path)) as journal:
        live = TeachingSession(configs(), journal)
        for event in _stream():
            assert outcome(live, event) == outcome(memory, event)
        expected, last = states(live), journal.health().last_sequence
    code, printed = _compact(str(path))
    assert code == 0, printed
    assert f'the snapshot at event #{last} holds the state of its {last} events' in printed
    with fast(Journal(path)) as journal:
        again = TeachingSession(configs(), journal)
        assert (again.restored_from, again.replayed, again.tail) == (last, last, 0)
        assert states(again) == expected
        for event in _stream():      # every old id still known: duplicates and conflicts
            assert outcome(again, event) == outcome(memory, event)
        assert states(again) == expected
    params = tmp_path / 'params.yaml'
    params.write_text(yaml.safe_dump({'/**': {'ros__parameters': CONFIG}}))
    assert _compact(str(path), '--params-file', str(params))[0] == 0   # twice: harmless
    with fast(Journal(path)) as journal:
        assert states(TeachingSession(configs(), journal)) == expected


def test_lfd_journal_compact_refuses_what_it_cannot_compact(tmp_path):
    code, _ = _compact(str(tmp_path / 'missing.sqlite3'))
    assert code == 2 and not (tmp_path / 'missing.sqlite3').exists()
    path = tmp_path / 'journal.sqlite3'
    with fast(Journal(path)) as journal:
        TeachingSession(configs(), journal).demonstrate('point', {'at': 'a'}, 'a1')
    other = dict(CONFIG, point={'space': 'power_set', 'parameters': ['at'],
                                'at': {'values': ['a', 'b']}})
    params = tmp_path / 'params.yaml'
    params.write_text(yaml.safe_dump({'/**': {'ros__parameters': other}}))
    assert _compact(str(path), '--params-file', str(params))[0] == 2
    with Journal(path) as journal:
        assert journal.latest_snapshot() is None   # nothing written
