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

"""Numbers straight from perception over DDS: each names its bin, or is refused, unchanged."""

from collections import Counter
from pathlib import Path
import time

from bad_input_catalogue import NUMERIC, SIZED, SIZED_SEED
from lfd_ambiguity.core import Journal, primitives_config, TeachingSession
from lfd_ambiguity.node.message_handlers import REFUSAL_LOG_PERIOD
from lfd_ambiguity_msgs.msg import Ambiguity
import pytest

from ros_peer import NodeProcess, Peer, write_params


@pytest.fixture
def sized(ros, tmp_path: Path):
    """Start a node on a grip with a numeric size (a power set), seeded with 0.047 (m)."""
    node = NodeProcess(write_params(tmp_path / 'sized.yaml', SIZED), tmp_path / 'node.log',
                       ['-p', 'diagnostics_period:=0.5'])
    peer = Peer()
    try:
        peer.wait_ready()
        ident, primitive, pairs = SIZED_SEED
        peer.client.demonstrate(primitive, pairs, ident)
        peer.wait_demonstrations(1)
        yield node, peer
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()


def ball(size: str, colour: str = 'green') -> dict[str, str]:
    return {'type': 'ball', 'colour': colour, 'size': size}


def oracle() -> TeachingSession:
    """Teach the core the same seed, with the size named: what the node must show."""
    session = TeachingSession(primitives_config(SIZED))
    session.demonstrate('grip', [('type', 'ball'), ('colour', 'green'), ('size', 'm')], 'seed')
    return session


def cart_sets(state: Ambiguity) -> list[tuple[str, str, list[str]]]:
    return [(c.parameter, c.size, list(c.demonstrated_values)) for c in state.cart_sets]


def expected(session: TeachingSession) -> list[tuple[str, str, list[str]]]:
    return [(c.parameter, str(c.size), list(c.demonstrated_values))
            for c in session.report('grip').cart_sets]


def test_numeric_demonstrations_verdicts_and_candidates_are_read_as_their_bins(sized):
    node, peer = sized
    truth = oracle()
    state = peer.latest['grip']
    assert state.ambiguity == str(truth.report('grip').ambiguity) == '64'   # 2 * 4 * 8
    assert cart_sets(state) == expected(truth)
    assert cart_sets(state)[2] == ('size', '8', ['m'])

    peer.client.demonstrate('grip', ball(' 0.0600 ', 'red'), 'd2')   # an edge: l
    truth.demonstrate('grip', ball('l', 'red'), 'd2')
    state = peer.wait_demonstrations(2)
    assert (state.ambiguity, cart_sets(state)) == (
        str(truth.report('grip').ambiguity), expected(truth))
    assert cart_sets(state)[2] == ('size', '4', ['m', 'l'])

    answer = peer.client.give_feedback('grip', ball('0.2', 'blue'), False, 'f1')   # xl
    truth.give_feedback('grip', ball('xl', 'blue'), False, 'f1')
    assert answer.success, answer.message
    assert (answer.state.ambiguity, answer.state.negatives) == (
        str(truth.report('grip').ambiguity), 1)
    peer.client.publish_feedback('grip', ball('1e-3', 'blue'), False, 'f2')   # s, on the topic
    truth.give_feedback('grip', ball('s', 'blue'), False, 'f2')
    assert peer.spin_until(lambda: peer.latest['grip'].negatives == 2), node.log()
    assert peer.latest['grip'].ambiguity == str(truth.report('grip').ambiguity)

    candidates = [ball('0.2'), ball('0.05'), ball('xl', 'blue')]
    choice = peer.client.choose('grip', candidates)
    assert choice.success and choice.chosen_candidate == 1, choice.message
    size = choice.assignment[2]
    assert (size.name, size.value, size.numeric_range) == ('size', 'm', '[0.03, 0.06)')
    assert [p.numeric_range for p in choice.assignment[:2]] == ['', '']
    assert choice.message.endswith('; size m is [0.03, 0.06)'), choice.message
    compact = peer.client.choose('grip', candidates, compact=True)
    assert (compact.chosen_candidate, list(compact.assignment)) == (1, list(choice.assignment))
    core = truth.choose('grip', [ball('xl'), ball('m'), ball('xl', 'blue')])
    assert list(choice.candidate_confidence) == list(core.ranking.confidence)
    unasked = peer.client.choose('grip')
    assert unasked.success and unasked.assignment[2].numeric_range != ''

    suggested = peer.client.suggest('grip', [ball('0.2'), ball('0.01', 'red')])
    core = truth.suggest('grip', [ball('xl'), ball('s', 'red')])
    assert suggested.success and [s.index for s in suggested.suggestions] == [
        s.index for s in core.ranked]
    assert [{p.name: p.value for p in s.instance.parameters}['size']
            for s in suggested.suggestions] == [s.instance[2] for s in core.ranked]
    explained = peer.client.explain('grip', 2, ball('0.05'))
    assert explained.success and explained.hypotheses, explained.message

    assert node.stop() == 0, node.log()
    with Journal(node.journal) as journal:   # the journal holds the bins' names
        assert [dict(e.event.payload['parameters'])['size'] for e in journal.entries()] == [
            'm', 'l', 'xl', 's']


def test_each_refused_number_is_named_and_changes_nothing(sized):
    node, peer = sized
    before = peer.latest['grip']
    state = (before.demonstrations, before.ambiguity, cart_sets(before), before.negatives)
    for index, (name, text, reason, fragment) in enumerate(NUMERIC):
        peer.client.demonstrate('grip', ball(text), f'bad-d{index}')
        peer.client.publish_feedback('grip', ball(text), False, f'bad-t{index}')
        answer = peer.client.give_feedback('grip', ball(text), True, f'bad-f{index}')
        assert not answer.success and fragment in answer.message, (name, answer.message)
        assert (answer.state.demonstrations, answer.state.ambiguity) == state[:2], name
        for compact in (False, True):
            choice = peer.client.choose('grip', [ball('m'), ball(text)], compact=compact)
            assert not choice.success, name
            assert f'candidate 1: {fragment}' in choice.message, (name, choice.message)
        suggested = peer.client.suggest('grip', [ball(text)])
        assert not suggested.success and fragment in suggested.message, name
        # One line per kind and reason a second: the compact choose is held back, then said
        # as '1 more like the last one'; the next entry waits for that line and a period.
        assert peer.spin_until(lambda: node.log().count(fragment) >= 5 and node.log().count(
            'more like the last one') > index), node.log()
        time.sleep(REFUSAL_LOG_PERIOD + 0.1)
    peer.client.demonstrate('grip', ball('0.07'), 'after')   # l: learning goes on
    truth = oracle()
    truth.demonstrate('grip', ball('l'), 'after')
    after = peer.wait_demonstrations(2)
    assert (after.ambiguity, cart_sets(after), after.negatives) == (
        str(truth.report('grip').ambiguity), expected(truth), 0)

    reasons = Counter(reason for _, _, reason, _ in NUMERIC)
    log = node.log()
    for name, _, _, fragment in NUMERIC:
        assert log.count(fragment) >= 2, f'{name}: {fragment!r} not logged twice\n{log}'
    peer.wait_diagnostics(lambda d: int(d.get('ambiguity_node: learning', {}).get(
        'demonstration.accepted', 0)) == 2)
    assert peer.counter('demonstration.refused') == len(NUMERIC)
    assert peer.counter('feedback.refused') == 2 * len(NUMERIC)
    for reason, count in reasons.items():
        # Per kind: a demonstration, two verdicts, two choices and a suggestion.
        assert peer.counter(f'refused.{reason}') == 6 * count, reason
    assert node.process.poll() is None
