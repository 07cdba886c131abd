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
Fuzzing (Hypothesis): message handlers, the config loader and the params-file reader.

No exception but a refusal escapes, and a refusal changes nothing: not the state, not the
journal, only the refusal counters. The DDS variant drives a running node with generated
messages and compares it with an in-process session fed the same messages.
"""

from collections import Counter
import copy
from pathlib import Path
import tempfile

from bad_input_catalogue import GRIP
from hypothesis import event, given, HealthCheck, settings, strategies as st
from lfd_ambiguity.core import (ConfigError, Journal, load_params_file, primitives_config,
                                TeachingSession)
from lfd_ambiguity.core.recordings.demonstration_script import parse_script
from lfd_ambiguity.node.message_handlers import on_choose, on_demonstration, on_reset
from lfd_ambiguity_msgs.msg import Demonstration, Instance, ParameterValue
from lfd_ambiguity_msgs.srv import ChooseParameters, Reset
import pytest
import rclpy

from ros_peer import NodeProcess, Peer, write_params

WORDS = ['grip', 'type', 'colour', 'cube', 'ball', 'red', 'green', 'blue', '', 'place', '?']
FUZZ = settings(max_examples=150, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def texts(dds: bool = False) -> st.SearchStrategy[str]:
    """Known words mostly, else any text (DDS strings carry no NUL and no lone surrogate)."""
    alphabet = st.characters(blacklist_categories=('Cs',), blacklist_characters='\x00') \
        if dds else st.characters()
    # Long strings come from a length, not from random characters: cheap to generate.
    return st.one_of(st.sampled_from(WORDS), st.sampled_from(WORDS),
                     st.text(alphabet, max_size=12),
                     st.tuples(st.sampled_from('xé?'), st.integers(250, 270)).map(
                         lambda t: t[0] * t[1]))


def parameter_lists(dds: bool = False) -> st.SearchStrategy[list]:
    entry = st.builds(ParameterValue, name=texts(dds), value=texts(dds))
    return st.one_of(st.lists(entry, max_size=4), st.tuples(entry, st.integers(63, 66)).map(
        lambda t: [t[0]] * t[1]))


def valid_parameters() -> st.SearchStrategy[list]:
    """Generate a well-formed grip instance, in either order (accepted unless its id clashes)."""
    return st.tuples(st.sampled_from(GRIP['grip']['type']['values']),
                     st.sampled_from(GRIP['grip']['colour']['values']), st.booleans()).map(
        lambda t: [ParameterValue(name='type', value=t[0]),
                   ParameterValue(name='colour', value=t[1])][::1 if t[2] else -1])


def demonstrations(dds: bool = False) -> st.SearchStrategy[Demonstration]:
    ids = st.sampled_from(['d1', 'd2', 'd3', 'd4', 'd5', 'd6', ''])
    return st.builds(Demonstration,
                     id=st.one_of(ids, ids, ids, texts(dds)),
                     primitive=st.one_of(st.just('grip'), st.just('grip'), texts(dds)),
                     parameters=st.one_of(valid_parameters(), valid_parameters(),
                                          parameter_lists(dds)))


def streams(dds: bool = False, max_size: int = 10) -> st.SearchStrategy[list]:
    """Generate demonstrations followed by re-sent copies of some of them."""
    return st.lists(demonstrations(dds), max_size=max_size).flatmap(
        lambda sent: st.lists(st.sampled_from(sent), max_size=4).map(lambda again: sent + again)
        if sent else st.just(sent))


def snapshot(session: TeachingSession) -> dict:
    return {name: session.report(name) for name in session.primitives}


@FUZZ
@given(streams())
def test_demonstration_handler_refuses_cleanly_and_replays(messages):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / 'journal.sqlite3'
        with Journal(path) as journal:
            session = TeachingSession(primitives_config(GRIP), journal)
            for msg in messages:
                before, events = snapshot(session), journal.health().events
                refused_before = sum(session.refused.values())
                outcome = on_demonstration(session, msg)       # nothing may escape
                if outcome.report is None:
                    assert snapshot(session) == before and journal.health().events == events
                    refused = sum(session.refused.values()) - refused_before
                    assert refused == (1 if outcome.level == 'warning' else 0), outcome
                else:
                    assert journal.health().events == events + 1
                    assert outcome.report.demonstrations == before['grip'].demonstrations + 1
            final = snapshot(session)
            tally = session.tally
            event(f'accepted {min(tally["demonstration.accepted"], 3)}+, duplicates '
                  f'{min(tally["demonstration.duplicate"], 1)}+')
            assert tally['demonstration.received'] == len(messages) == sum(
                tally[f'demonstration.{o}'] for o in ('accepted', 'duplicate', 'refused'))
        with Journal(path) as journal:
            assert snapshot(TeachingSession(primitives_config(GRIP), journal)) == final


@FUZZ
@given(st.one_of(st.just('grip'), texts()),
       st.lists(st.builds(Instance, parameters=parameter_lists()), max_size=4))
def test_choose_handler_never_raises_and_never_changes_state(primitive, candidates):
    session = TeachingSession(primitives_config(GRIP))
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')], 'seed')
    before = snapshot(session)
    response = ChooseParameters.Response()
    on_choose(session, ChooseParameters.Request(primitive=primitive, candidates=candidates),
              response)
    assert snapshot(session) == before and response.message
    if response.success:
        assert -1 <= response.chosen_candidate < len(candidates)
        assert len(response.assignment) in (0, 2)
    else:
        assert session.refused.total() == 1


@FUZZ
@given(st.one_of(st.just('grip'), texts()), st.one_of(st.just(''), texts()))
def test_reset_handler_never_raises(primitive, ident):
    session = TeachingSession(primitives_config(GRIP))
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')], 'seed')
    before = snapshot(session)
    response = Reset.Response()
    on_reset(session, Reset.Request(primitive=primitive, id=ident), response)
    assert response.message
    if response.success:
        assert response.demonstrations_cleared == 1 and snapshot(session)['grip'] \
            .demonstrations == 0
    else:
        assert snapshot(session) == before


# -- the config loader -----------------------------------------------------------------------

KEYS = st.one_of(st.sampled_from(['primitives', 'grip', 'space', 'parameters', 'type', 'colour',
                                  'values', 'cart_set', 'members', 'explicit', 'power_set']),
                 st.text(max_size=8))
SCALARS = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), texts(),
                    st.sampled_from(['unrestricted', 'power_set', 'value_or_wildcard',
                                     'singletons', 'explicit', 'a,b', '?']))
DOCUMENTS = st.recursive(SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(KEYS, inner, max_size=5)), max_leaves=25)


def _load(mapping) -> None:
    try:
        configs = primitives_config(mapping)
    except ConfigError as error:
        assert str(error) and error.reason
        return
    for config in configs.values():          # what loads must be usable
        TeachingSession({config.primitive.name: config}).report(config.primitive.name)


@FUZZ
@given(DOCUMENTS)
def test_config_loader_refuses_any_document_cleanly(document):
    _load(document)


@FUZZ
@given(st.lists(st.sampled_from([('grip',), ('grip', 'space'), ('grip', 'parameters'),
                                 ('grip', 'type'), ('grip', 'type', 'values'),
                                 ('grip', 'colour', 'cart_set'), ('grip', 'colour', 'members'),
                                 ('primitives',)]), min_size=1, max_size=3),
       st.lists(DOCUMENTS, min_size=3, max_size=3))
def test_config_loader_refuses_any_mutation_of_a_valid_config(paths, replacements):
    config = copy.deepcopy(GRIP)
    for path, value in zip(paths, replacements):
        target = config
        for key in path[:-1]:
            target = target.setdefault(key, {}) if isinstance(target, dict) else {}
        if isinstance(target, dict):
            target[path[-1]] = value
    _load(config)


@FUZZ
@given(st.one_of(st.binary(max_size=200), st.text(max_size=200).map(str.encode),
                 DOCUMENTS.map(lambda d: __import__('yaml').safe_dump(
                     {'ambiguity_node': {'ros__parameters': d}}).encode())))
def test_params_file_reader_refuses_any_file_cleanly(content):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / 'params.yaml'
        path.write_bytes(content)
        try:
            _load(load_params_file(str(path)))
        except ConfigError as error:
            assert str(path) in str(error)


@FUZZ
@given(DOCUMENTS)
def test_demonstration_script_parser_refuses_cleanly(document):
    try:
        parse_script(document)
    except ConfigError as error:
        assert str(error)


# -- a smaller fuzz over DDS -------------------------------------------------------------------

@pytest.fixture(scope='module')
def live(tmp_path_factory):
    """Start a node, a peer and an in-process oracle that is fed the same messages."""
    folder = tmp_path_factory.mktemp('dds_fuzz')
    rclpy.init()
    node = NodeProcess(write_params(folder / 'params.yaml', GRIP), folder / 'node.log',
                       ['-p', 'diagnostics_period:=0.3'])
    peer = Peer()
    peer.wait_ready()
    oracle = TeachingSession(primitives_config(GRIP))
    yield node, peer, oracle
    peer.destroy_node()
    code = node.stop()
    rclpy.try_shutdown()
    assert code == 0, node.log()


@settings(max_examples=5, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(streams(dds=True, max_size=60))
def test_node_over_dds_matches_the_oracle_on_generated_messages(live, messages):
    node, peer, oracle = live
    for msg in messages:
        peer.publisher.publish(msg)
        on_demonstration(oracle, msg)
    received = oracle.tally['demonstration.received']
    peer.wait_diagnostics(lambda d: int(d.get('ambiguity_node: learning', {}).get(
        'demonstration.received', 0)) == received, timeout=60)
    for outcome in ('accepted', 'duplicate', 'refused'):
        assert peer.counter(f'demonstration.{outcome}') == \
            oracle.tally[f'demonstration.{outcome}'], outcome
    assert Counter({k[len('refused.'):]: peer.counter(k) for k in
                    peer.diagnostics['ambiguity_node: learning'] if k.startswith('refused.')}) \
        == oracle.refused
    expected = oracle.report('grip')
    state = peer.wait_demonstrations(expected.demonstrations)
    assert (state.demonstrations, state.ambiguity) == \
        (expected.demonstrations, str(expected.ambiguity))
    assert node.process.poll() is None
