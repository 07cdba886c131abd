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
The bad-input catalogue (README, "Bad input"): each kind refused, named, state unchanged.

In the core first (exact reason codes), then over DDS against a running node (a log line each,
counters on /diagnostics, node alive), then bad configurations at start (exit 2, no traceback).
"""

from collections import Counter
import copy
from pathlib import Path
import time

from bad_input_catalogue import (CHOOSE_REQUESTS, CONFIGURATIONS, DEMONSTRATIONS, FEEDBACK,
                                 GRIP, NUMERIC, RESET_REQUESTS, SEED, SIZED, SIZED_SEED,
                                 STRATEGY_REQUESTS)
from lfd_ambiguity.core import (ConfigError, Event, FEEDBACK as FEEDBACK_KIND, Journal, LfdError,
                                load_params_file, primitives_config, TeachingSession)
from lfd_ambiguity.core.limits import check_known, check_text
from lfd_ambiguity.node.interfaces import FEEDBACK_QOS
from lfd_ambiguity.node.message_handlers import REFUSAL_LOG_PERIOD
from lfd_ambiguity_msgs.msg import Demonstration, Feedback, Instance, ParameterValue
from lfd_ambiguity_msgs.srv import ChooseParameters
import pytest

from ros_peer import NodeProcess, write_params


def seeded() -> TeachingSession:
    session = TeachingSession(primitives_config(GRIP))
    session.demonstrate(SEED[1], SEED[2], SEED[0])
    return session


def refused_unchanged(session: TeachingSession, attempt, reason: str, fragment: str,
                      where: str = '') -> LfdError:
    """Run ``attempt``: refused for ``reason``, naming ``fragment``, the report unchanged."""
    before = session.report('grip')
    with pytest.raises(LfdError) as refused:
        attempt()
    assert refused.value.reason == reason, where
    assert fragment in str(refused.value), (where, str(refused.value))
    assert session.report('grip') == before, where
    return refused.value


def test_the_catalogue_has_at_least_twelve_kinds_of_bad_input():
    kinds = (len(DEMONSTRATIONS) + len(CHOOSE_REQUESTS) + len(RESET_REQUESTS)
             + len(STRATEGY_REQUESTS) + len(FEEDBACK))
    assert kinds >= 12 and len(CONFIGURATIONS) >= 12
    assert {n[2] for n in NUMERIC} == {'not_in_bins', 'not_a_finite_number'}


# -- in the core ---------------------------------------------------------------------------

@pytest.mark.parametrize('name, ident, primitive, pairs, reason, fragment', DEMONSTRATIONS,
                         ids=[d[0] for d in DEMONSTRATIONS])
def test_core_refuses_bad_demonstration(name, ident, primitive, pairs, reason, fragment):
    session = seeded()
    refused = refused_unchanged(session, lambda: session.demonstrate(primitive, pairs, ident),
                                reason, fragment)
    assert session.refused == Counter({reason: 1})
    assert len(str(refused)) < 600      # an oversized input is never echoed whole


@pytest.mark.parametrize('name, primitive, candidates, reason, fragment', CHOOSE_REQUESTS,
                         ids=[c[0] for c in CHOOSE_REQUESTS])
def test_core_refuses_bad_choose_request(name, primitive, candidates, reason, fragment):
    session = seeded()
    refused_unchanged(session, lambda: session.choose(primitive, candidates), reason, fragment)


def sized() -> TeachingSession:
    session = TeachingSession(primitives_config(SIZED))
    session.demonstrate(SIZED_SEED[1], SIZED_SEED[2], SIZED_SEED[0])
    return session


def _sized_ball(size: str) -> list[tuple[str, str]]:
    return [('type', 'ball'), ('colour', 'green'), ('size', size)]


@pytest.mark.parametrize('name, text, reason, fragment', NUMERIC, ids=[n[0] for n in NUMERIC])
def test_core_refuses_text_that_names_no_bin_wherever_it_comes(name, text, reason, fragment):
    session = sized()
    attempts = {
        'demonstration': lambda: session.demonstrate('grip', _sized_ball(text), 'n1'),
        'verdict': lambda: session.give_feedback('grip', _sized_ball(text), False, 'n2'),
        'candidate': lambda: session.choose('grip', [_sized_ball('m'), _sized_ball(text)]),
        'compact candidate': lambda: session.choose_rows(
            'grip', ['type', 'colour', 'size'], ['ball', 'green', text]),
    }
    for where, attempt in attempts.items():
        refused_unchanged(session, attempt, reason, fragment, where)
    assert session.refused[reason] == len(attempts)


@pytest.mark.parametrize('name, strategy, reason, fragment', STRATEGY_REQUESTS,
                         ids=[s[0] for s in STRATEGY_REQUESTS])
def test_core_refuses_bad_strategy(name, strategy, reason, fragment):
    session = seeded()
    with pytest.raises(LfdError) as refused:
        session.choose('grip', [], strategy)
    assert refused.value.reason == reason and fragment in str(refused.value)
    assert len(str(refused.value)) < 600


@pytest.mark.parametrize('name, ident, primitive, pairs, correct, reason, fragment', FEEDBACK,
                         ids=[f[0] for f in FEEDBACK])
def test_core_refuses_bad_feedback(name, ident, primitive, pairs, correct, reason, fragment):
    session = seeded()
    refused_unchanged(session, lambda: session.apply(Event(
        FEEDBACK_KIND, primitive, ident, {'parameters': pairs, 'correct': correct})),
        reason, fragment)
    assert session.tally['feedback.refused'] == 1


@pytest.mark.parametrize('name, primitive, ident, reason, fragment', RESET_REQUESTS,
                         ids=[r[0] for r in RESET_REQUESTS])
def test_core_refuses_bad_reset(name, primitive, ident, reason, fragment):
    session = seeded()
    refused_unchanged(session, lambda: session.reset(primitive, ident or None), reason,
                      fragment)


@pytest.mark.parametrize('text', ['nul\x00inside', 'lone \udc80 surrogate'])
def test_text_that_cannot_be_stored_is_refused(text):
    session = seeded()
    with pytest.raises(LfdError) as refused:
        session.demonstrate('grip', [('type', 'ball'), ('colour', 'red')], text)
    assert refused.value.reason == 'bad_text'
    assert session.report('grip').demonstrations == 1


@pytest.mark.parametrize('name, mapping, reason, fragment', CONFIGURATIONS,
                         ids=[c[0] for c in CONFIGURATIONS])
def test_core_refuses_bad_configuration(name, mapping, reason, fragment):
    with pytest.raises(ConfigError) as refused:
        primitives_config(mapping)
    assert refused.value.reason == reason and fragment in str(refused.value), refused.value


@pytest.mark.parametrize('text, reason, fragment', [
    ('- grip\n- place\n', 'not_a_mapping', 'top level is not a mapping'),
    ('ambiguity_node: {ros__parameters: {primitives: [grip}\n', 'malformed_yaml',
     'malformed YAML'),
    ('!!python/object/apply:os.system ["echo unsafe"]\n', 'malformed_yaml',
     'could not determine a constructor'),
    ('other_node:\n  ros__parameters: {primitives: [grip]}\n', 'missing_section',
     "no ros__parameters for node 'ambiguity_node'"),
    (b'\xff\xfe binary', 'malformed_yaml', 'malformed YAML'),
])
def test_params_file_loader_refuses_what_is_not_a_params_file(tmp_path, text, reason,
                                                              fragment):
    path = tmp_path / 'params.yaml'
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    with pytest.raises(ConfigError) as refused:
        load_params_file(str(path))
    assert refused.value.reason == reason and fragment in str(refused.value), refused.value


def test_a_named_choice_in_a_request_is_checked_generically():
    # The same check refuses an unknown primitive and, in requests that name one, a strategy.
    strategies = ('most_specific', 'most_supported')
    assert check_known('most_specific', strategies, 'strategy', 'unknown_strategy')
    for name, reason, fragment in (
            ('bayes', 'unknown_strategy',
             "unknown strategy 'bayes' (known: most_specific, most_supported)"),
            ('', 'empty_name', 'the strategy name is empty'),
            ('s' * 257, 'oversized_string', 'strategy name is 257 characters long')):
        with pytest.raises(LfdError) as refused:
            check_known(name, strategies, 'strategy', 'unknown_strategy')
        assert refused.value.reason == reason and fragment in str(refused.value)


def test_check_text_accepts_the_limit_exactly():
    assert check_text('v' * 256, 'value') == 'v' * 256


# -- over DDS, against a running node ------------------------------------------------------

def _pairs_msg(pairs) -> list[ParameterValue]:
    return [ParameterValue(name=n, value=v) for n, v in pairs]


def in_rounds(entries: list, reason_of) -> list[list]:
    """Split entries so that no round holds two of one refusal reason (one line a second each)."""
    rounds: list[list] = []
    seen: Counter = Counter()
    for entry in entries:
        index = seen[reason_of(entry)]
        seen[reason_of(entry)] += 1
        if index == len(rounds):
            rounds.append([])
        rounds[index].append(entry)
    return rounds


def logged_each(node: NodeProcess, peer, fragments: list[str]) -> None:
    """Wait until every fragment is in the log, then past the refusal log's period."""
    assert peer.spin_until(lambda: all(f in node.log() for f in fragments)), \
        f'{[f for f in fragments if f not in node.log()]} not in the log'
    time.sleep(REFUSAL_LOG_PERIOD + 0.1)


def test_node_refuses_each_bad_input_and_keeps_learning(ros, peer, tmp_path):
    node = NodeProcess(write_params(tmp_path / 'params.yaml', GRIP), tmp_path / 'node.log',
                       ['-p', 'diagnostics_period:=0.5'])
    try:
        peer.wait_ready()
        verdicts = peer.create_publisher(Feedback, 'feedback', FEEDBACK_QOS)
        assert peer.spin_until(lambda: verdicts.get_subscription_count() > 0)
        ident, primitive, pairs = SEED
        peer.publisher.publish(Demonstration(id=ident, primitive=primitive,
                                             parameters=_pairs_msg(pairs)))
        peer.wait_demonstrations(1)
        # Refusals of one reason are logged once a second: each round holds one of each.
        for batch in in_rounds(DEMONSTRATIONS, lambda d: d[4]):
            for _, ident, primitive, pairs, _, _ in batch:
                peer.publisher.publish(Demonstration(id=ident, primitive=primitive,
                                                     parameters=_pairs_msg(pairs)))
            logged_each(node, peer, [d[5] for d in batch])
        for batch in in_rounds(FEEDBACK, lambda f: f[5]):
            for _, ident, primitive, pairs, correct, _, _ in batch:
                verdicts.publish(Feedback(id=ident, primitive=primitive, correct=correct,
                                          parameters=_pairs_msg(pairs)))
            logged_each(node, peer, [f[6] for f in batch])
        peer.demonstrate(ident='after', type='cube', colour='red')
        state = peer.wait_demonstrations(2)
        oracle = seeded()
        oracle.demonstrate('grip', [('type', 'cube'), ('colour', 'red')], 'after')
        expected = oracle.report('grip')
        assert (state.demonstrations, state.ambiguity) == (2, str(expected.ambiguity))
        assert [(c.parameter, c.size) for c in state.cart_sets] == [
            (c.parameter, str(c.size)) for c in expected.cart_sets]

        for name, candidates in ((c[1], c[2]) for c in CHOOSE_REQUESTS):
            future = peer.choose_client.call_async(ChooseParameters.Request(
                primitive=name, candidates=[Instance(parameters=_pairs_msg(c))
                                            for c in candidates]))
            assert peer.spin_until(future.done), 'choose_parameters did not answer'
            answer, entry = future.result(), [c for c in CHOOSE_REQUESTS if c[1] == name
                                              and c[2] == candidates][0]
            assert not answer.success and entry[4] in answer.message, answer.message
        time.sleep(REFUSAL_LOG_PERIOD + 0.1)   # an oversized strategy is oversized_string too
        for _, strategy, _, fragment in STRATEGY_REQUESTS:
            future = peer.choose_client.call_async(
                ChooseParameters.Request(primitive='grip', strategy=strategy))
            assert peer.spin_until(future.done), 'choose_parameters did not answer'
            assert not future.result().success and fragment in future.result().message
        for _, primitive, ident, _, fragment in RESET_REQUESTS:
            answer = peer.reset(primitive, ident)
            assert not answer.success and fragment in answer.message, answer.message
            assert answer.demonstrations_cleared == 0

        log = node.log()
        for name, _, _, _, _, fragment in DEMONSTRATIONS:
            assert fragment in log, f'{name}: {fragment!r} not in the log'
        assert log.count('refused demonstration') == len(DEMONSTRATIONS)
        for name, *_, fragment in FEEDBACK:
            assert fragment in log, f'{name}: {fragment!r} not in the log'
        assert log.count('refused feedback') == len(FEEDBACK)
        assert log.count('refused choose_parameters request') == \
            len(CHOOSE_REQUESTS) + len(STRATEGY_REQUESTS)
        assert log.count('refused reset request') == len(RESET_REQUESTS)
        assert 'i' * 200 not in log and 'p' * 300 not in log   # oversized input is cut
        assert 'more like' not in log   # one of a reason a second: none was held back

        expected_reasons = Counter(d[4] for d in DEMONSTRATIONS + [
            (None, None, None, None, c[3]) for c in CHOOSE_REQUESTS] + [
            (None, None, None, None, r[3]) for r in RESET_REQUESTS] + [
            (None, None, None, None, s[2]) for s in STRATEGY_REQUESTS] + [
            (None, None, None, None, f[5]) for f in FEEDBACK])
        peer.wait_diagnostics(lambda d: int(d.get('ambiguity_node: learning', {}).get(
            'reset.refused', 0)) == len(RESET_REQUESTS))
        assert peer.counter('demonstration.received') == len(DEMONSTRATIONS) + 2
        assert peer.counter('demonstration.accepted') == 2
        assert peer.counter('demonstration.refused') == len(DEMONSTRATIONS)
        assert peer.counter('choose.refused') == len(CHOOSE_REQUESTS) + len(STRATEGY_REQUESTS)
        assert peer.counter('feedback.refused') == len(FEEDBACK)
        for reason, count in expected_reasons.items():
            assert peer.counter(f'refused.{reason}') == count, reason
        assert peer.choose().success            # alive, and still answering
        assert node.process.poll() is None
    finally:
        assert node.stop() == 0, node.log()


# -- bad configuration at start: exit 2 with a message, never a traceback ------------------

def _grip_with(change) -> dict:
    config = copy.deepcopy(GRIP)
    change(config)
    return config


START_FAILURES = [
    ('unknown space kind', lambda c: c['grip'].update(space='fancy'),
     "grip.space: unknown hypothesis space 'fancy'"),
    ('duplicated value', lambda c: c['grip']['colour'].update(values=['red', 'red']),
     "value set of parameter 'colour' lists 'red' twice"),
    ('empty value set (ROS drops [])', lambda c: c['grip']['colour'].update(values=[]),
     'grip.colour.values is not set (ROS drops an empty list'),
    ('explicit cart set outside its value set', lambda c: c['grip']['colour'].update(
        cart_set='explicit', members=['red', 'red,pink']), "'pink' not in"),
    ('clashing wildcard token', lambda c: c['grip']['colour'].update(
        values=['red', '?'], cart_set='value_or_wildcard'), 'clashes with the wildcard token'),
    ('wrong parameter type', lambda c: c['grip']['type'].update(values=3),
     "grip.type.values: Trying to set parameter 'grip.type.values' to '3' of type 'INTEGER'"),
    ('bins not one fewer than the values', lambda c: c['grip']['colour'].update(
        bins=[0.5]), 'configuration error: grip.colour.bins: 1 edge for 3 values'),
    ('bins not strictly ascending', lambda c: c['grip']['colour'].update(bins=[2.0, 1.0]),
     'configuration error: grip.colour.bins: edges must be strictly ascending'),
    ('bins not numbers', lambda c: c['grip']['colour'].update(bins=['low', 'high']),
     "configuration error: grip.colour.bins must be a list of numbers, got ['low', 'high']"),
    ('integer bins not one fewer than the values', lambda c: c['grip']['colour'].update(
        bins=[1, 2, 3]), 'configuration error: grip.colour.bins: 3 edges for 3 values'),
    ('bins on a parameter that is not listed', lambda c: c['grip'].update(
        size={'bins': [0.5]}), "configuration error: grip.size.bins: 'size' is not in "
     'grip.parameters (type, colour); add it there or drop its bins'),
    ('bins under a primitive setting', lambda c: c['grip'].update(space={'bins': [0.5]}),
     "configuration error: grip.space.bins: 'space' is not in grip.parameters (type, colour)"),
]


def test_bad_configurations_stop_the_node_with_a_clear_message(ros, tmp_path):
    cases = []
    for index, (name, change, fragment) in enumerate(START_FAILURES):
        params = write_params(tmp_path / f'bad{index}.yaml', _grip_with(change))
        cases.append((name, params, fragment))
    raw = {'malformed YAML params file': ('ambiguity_node:\n  ros__parameters:\n'
                                          '    primitives: [grip\n', "Couldn't parse params"),
           'non-mapping YAML params file': ('- grip\n- place\n', "Couldn't parse params"),
           'params file not keyed by node': ('just a string\n', 'primitives is not set')}
    for index, (name, (text, fragment)) in enumerate(raw.items()):
        path = tmp_path / f'raw{index}.yaml'
        path.write_text(text)
        cases.append((name, path, fragment))
    _expect_start_failures(cases, tmp_path)


def _expect_start_failures(cases, tmp_path: Path, journals=None) -> None:
    """Start every case at once (they fail fast), then check each exit and message."""
    processes = [NodeProcess(params, tmp_path / f'fail{index}.log',
                             journal=journals[index] if journals else None)
                 for index, (_, params, _) in enumerate(cases)]
    try:
        for (name, _, fragment), process in zip(cases, processes):
            code = process.process.wait(timeout=60)
            log = process.log()
            assert code == 2, f'{name}: exit {code}\n{log}'
            assert fragment in log and 'Traceback' not in log, f'{name}:\n{log}'
            assert log.startswith('ambiguity_node: ') or '\nambiguity_node: ' in log, log
    finally:
        for process in processes:
            process.stop()


def test_unusable_journals_stop_the_node_with_a_way_out(ros, tmp_path):
    params = write_params(tmp_path / 'grip.yaml', GRIP)
    mismatched = tmp_path / 'mismatch.sqlite3'
    with Journal(mismatched) as journal:
        TeachingSession(primitives_config(GRIP), journal).demonstrate(
            'grip', [('type', 'ball'), ('colour', 'red')], 'd1')
    changed = write_params(tmp_path / 'changed.yaml', _grip_with(
        lambda c: c['grip']['colour'].update(values=['red', 'blue'])))
    corrupt = tmp_path / 'corrupt.sqlite3'
    corrupt.write_bytes(b'definitely not SQLite ' * 200)
    blocked = tmp_path / 'a-file'
    blocked.write_text('')
    holder = NodeProcess(params, tmp_path / 'holder.log', journal=tmp_path / 'held.sqlite3')
    try:
        deadline = time.monotonic() + 60
        while 'learning grip' not in holder.log() and time.monotonic() < deadline:
            time.sleep(0.1)
        assert 'learning grip' in holder.log(), holder.log()
        cases = [
            ('journal of another configuration', changed,
             f'journal error: journal {mismatched} was written under a different '
             'configuration: grip.colour.values: journal has ["red","blue","green"], '
             'configuration has ["red","blue"]'),
            ('corrupt journal', params, f'mv {corrupt} {corrupt}.old'),
            ('journal in use by a running node', params, 'is in use by another process'),
            ('journal path that cannot be created', params, 'cannot create it'),
        ]
        journals = [mismatched, corrupt, tmp_path / 'held.sqlite3', blocked / 'journal.sqlite3']
        _expect_start_failures(cases, tmp_path, journals)
        assert holder.process.poll() is None
    finally:
        assert holder.stop() == 0, holder.log()
