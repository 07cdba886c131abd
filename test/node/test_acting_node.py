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

"""Acting under ambiguity through the node over real DDS: strategies, feedback, posterior."""

from collections import Counter
import math
import os
from pathlib import Path
import random
import time

from acting_peer import ActingPeer
from lfd_ambiguity.core import load_params_file, primitives_config, TeachingSession
from lfd_ambiguity.core.feedback.budget import unbounded
import pytest
from ros_peer import NodeProcess, write_params

REPO = Path(__file__).resolve().parents[2]


def _start(tmp_path: Path, config: dict) -> NodeProcess:
    return NodeProcess(write_params(tmp_path / 'params.yaml', config), tmp_path / 'node.log')


@pytest.fixture
def node(ros, tmp_path: Path, grip_config: dict):
    """Start a fresh node on the paper's grip example (H')."""
    process = _start(tmp_path, grip_config)
    yield process
    assert process.stop() == 0, process.log()


@pytest.fixture
def peer(ros):
    """Create an acting test peer on the same domain."""
    created = ActingPeer()
    yield created
    created.destroy_node()


def _core(config: dict) -> TeachingSession:
    """Give the same configuration to an in-process core, as the oracle for the node."""
    return TeachingSession(primitives_config(config))


CANDIDATES = [{'type': 'cube', 'colour': 'red'}, {'type': 'ball', 'colour': 'blue'},
              {'type': 'ball', 'colour': 'green'}]


def test_each_strategy_ranks_candidates_over_dds(node, peer, grip_config):
    peer.wait_acting_ready()
    core = _core(grip_config)
    peer.demonstrate(type='ball', colour='green')
    core.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    peer.wait_demonstrations(1)
    pairs = [list(c.items()) for c in CANDIDATES]
    for strategy in ('support', 'most_specific', 'bayesian', ''):
        answer = peer.choose_with(strategy, CANDIDATES)
        expected = core.choose('grip', pairs, strategy)
        assert answer.success and answer.strategy == (strategy or 'support')
        assert answer.chosen_candidate == expected.chosen_candidate == 2
        assert list(answer.ranking) == list(expected.ranking.order)
        assert list(answer.candidate_acceptable) == list(expected.ranking.acceptable)
        assert list(answer.candidate_confidence) == pytest.approx(expected.ranking.confidence)
    # Support ranks the blue ball (half the hypotheses) above the red cube (a quarter);
    # Find-S accepts only the green ball; the posterior gives the blue ball well under a half.
    support = peer.choose_with('support', CANDIDATES)
    assert list(support.ranking) == [2, 1, 0]
    # The per-candidate columns are in request order: red cube, blue ball, green ball.
    assert list(support.candidate_confidence) == [0.25, 0.5, 1.0]
    assert list(support.candidate_acceptable) == [True, True, True]
    specific = peer.choose_with('most_specific', CANDIDATES)
    assert list(specific.ranking) == [2, 1, 0]
    assert list(specific.candidate_acceptable) == [False, False, True]
    bayes = peer.choose_with('bayesian')
    assert bayes.success and bayes.chosen_candidate == -1
    assert [p.value for p in bayes.assignment] == ['ball', 'green']


def test_no_acceptable_candidate_is_an_answer_and_unknown_strategy_a_refusal(node, peer):
    peer.wait_acting_ready()
    peer.demonstrate(type='ball', colour='green')
    peer.wait_demonstrations(1)
    answer = peer.choose_with('most_specific', [{'type': 'cube', 'colour': 'red'}])
    assert answer.success and answer.chosen_candidate == -1 and not answer.assignment
    assert 'none of the 1 candidates is acceptable' in answer.message
    assert (list(answer.ranking), list(answer.candidate_acceptable)) == ([0], [False])
    answer = peer.choose_with('greedy', CANDIDATES)
    assert not answer.success and "unknown strategy 'greedy'" in answer.message


def test_feedback_topic_and_service_remove_hypotheses_exactly(node, peer, grip_config):
    peer.wait_acting_ready()
    peer.demonstrate(type='ball', colour='green')
    peer.wait_demonstrations(1)
    # "Not the red cube": joint negative, removes ({cube, ball}, {.., red, ..}): 8 -> 6.
    peer.publish_feedback(False, type='cube', colour='red')
    assert peer.spin_until(lambda: peer.latest['grip'].negative_feedback == 1)
    state = peer.latest['grip']
    assert (state.ambiguity, state.negatives, state.demonstrations) == ('6', 1, 1)
    # Refused over the service with the reason, and nothing changes.
    refused = peer.give_feedback(False, type='ball', colour='green')
    assert not refused.success and 'was demonstrated or confirmed' in refused.message
    assert refused.state.ambiguity == '6'
    right = peer.give_feedback(True, type='ball', colour='red')
    assert right.success and right.state.positive_feedback == 1
    core = _core(grip_config)
    core.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    core.feedback('grip', [('type', 'cube'), ('colour', 'red')], False)
    expected = core.feedback('grip', [('type', 'ball'), ('colour', 'red')], True)
    assert right.state.ambiguity == str(expected.ambiguity.value) == '2'
    assert peer.spin_until(lambda: peer.latest['grip'].positive_feedback == 1)
    assert peer.latest['grip'].ambiguity == '2'
    peer.publish_feedback(False, type='ball', colour='purple')
    assert peer.spin_until(lambda: "value 'purple' is not in the value set" in node.log())
    assert "refused feedback 'verdict-2'" in node.log()


def test_posterior_is_published_beside_the_count(node, peer, grip_config):
    initial = peer.wait_acting_ready()
    core = _core(grip_config)
    assert initial.posterior_available
    assert initial.posterior_entropy_bits == pytest.approx(
        core.report('grip').posterior.entropy_bits)
    for count in range(1, 4):
        peer.demonstrate(type='ball', colour='green')
        report = core.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
        state = peer.wait_demonstrations(count)
        assert state.ambiguity == '8'       # the count cannot move
        assert state.posterior_entropy_bits == pytest.approx(report.posterior.entropy_bits)
        assert state.effective_hypotheses == pytest.approx(
            2 ** state.posterior_entropy_bits)
    assert state.most_probable == 'grip a green ball'
    assert state.most_probable_probability == pytest.approx(
        report.posterior.most_probable_probability)
    assert state.effective_hypotheses < 8


def test_explanations_over_dds(node, peer, grip_config):
    peer.wait_acting_ready()
    core = _core(grip_config)
    for colour in ('green', 'red'):
        peer.demonstrate(type='ball', colour=colour)
        core.demonstrate('grip', [('type', 'ball'), ('colour', colour)])
    peer.wait_demonstrations(2)
    answer = peer.explain(4)
    expected = core.explain('grip', 4).hypotheses
    assert answer.success and answer.ambiguity == '4' and not answer.truncated
    assert [h.phrase for h in answer.hypotheses] == [h.phrase for h in expected]
    assert [h.probability for h in answer.hypotheses] == pytest.approx(
        [h.probability for h in expected])
    assert sum(h.probability for h in answer.hypotheses) == pytest.approx(1.0)
    phrases = {h.phrase for h in answer.hypotheses}
    assert {'grip a red or green ball', 'grip a ball of any colour'} <= phrases
    first = answer.hypotheses[0]
    assert [(s.name, list(s.values)) for s in first.parameter_sets][0] == ('type', ['ball'])
    # Only one remaining hypothesis holds a blue cube as well as the two demonstrated balls.
    narrow = peer.explain(10, type='cube', colour='blue')
    assert narrow.success
    assert [h.phrase for h in narrow.hypotheses] == ['grip an object of any type and colour']
    assert not peer.explain(0).success


def test_suggest_demonstration_over_dds(node, peer, grip_config):
    peer.wait_acting_ready()
    peer.demonstrate(type='ball', colour='green')
    peer.wait_demonstrations(1)
    candidates = [{'type': 'ball', 'colour': 'green'}, {'type': 'ball', 'colour': 'red'},
                  {'type': 'cube', 'colour': 'red'}]
    answer = peer.suggest(candidates)
    # ball/red splits the 8 hypotheses 4/4 (expected 4); cube/red 2/6 (expected 5);
    # the demonstrated ball/green teaches nothing (expected 8).
    assert answer.success and answer.criterion == 'ambiguity' and answer.best == 1
    assert [(s.index, s.expected_ambiguity) for s in answer.suggestions] == [
        (1, '4'), (2, '5'), (0, '8')]
    assert (answer.suggestions[0].ambiguity_if_shown,
            answer.suggestions[0].ambiguity_if_wrong) == ('4', '4')
    by_entropy = peer.suggest(candidates, 'entropy')
    core = _core(grip_config)
    core.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    expected = core.suggest('grip', [list(c.items()) for c in candidates], 'entropy')
    assert by_entropy.best == expected.ranked[0].index
    assert [s.information_gain_bits for s in by_entropy.suggestions] == pytest.approx(
        [s.information_gain_bits for s in expected.ranked])
    assert not math.isnan(by_entropy.suggestions[0].probability)
    everything = peer.suggest()
    assert everything.success and everything.suggestions
    assert not peer.suggest(candidates, 'loudest').success


def test_two_primitives_each_publish_their_own_latched_state(ros, tmp_path):
    config = load_params_file(str(REPO / 'config' / 'two_primitives.yaml'))
    process = _start(tmp_path, config)
    peer = ActingPeer(primitives=('grip', 'place'))
    try:
        peer.wait_acting_ready('grip')
        assert peer.spin_until(lambda: 'place' in peer.latest)
        assert (peer.latest['grip'].ambiguity, peer.latest['place'].ambiguity) == ('21', '12')
        assert peer.latest['place'].space_kind == 'cartesian'
        peer.demonstrate(primitive='place', location='shelf', orientation='upright')
        place = peer.wait_demonstrations(1, 'place')
        assert place.ambiguity == '4' and peer.latest['grip'].demonstrations == 0
        peer.publish_feedback(False, primitive='place', location='table',
                              orientation='upright')
        assert peer.spin_until(lambda: peer.latest['place'].negative_feedback == 1)
        core = TeachingSession(primitives_config(config))
        core.demonstrate('place', [('location', 'shelf'), ('orientation', 'upright')])
        expected = core.feedback('place', [('location', 'table'), ('orientation', 'upright')],
                                 False)
        assert peer.latest['place'].ambiguity == str(expected.ambiguity.value) == '2'
        late = ActingPeer(primitives=('grip', 'place'))
        try:
            assert late.spin_until(lambda: {'grip', 'place'} <= set(late.latest))
            assert late.latest['place'].negatives == 1 and late.latest['grip'].ambiguity == '21'
        finally:
            late.destroy_node()
        explained = peer.explain(2, primitive='place')
        assert explained.success and explained.hypotheses[0].phrase.startswith('place with')
    finally:
        peer.destroy_node()
        assert process.stop() == 0, process.log()


def test_default_strategy_parameter_and_bad_preference_settings(ros, tmp_path, grip_config):
    grip_config['choose_strategy'] = 'bayesian'
    process = _start(tmp_path, grip_config)
    peer = ActingPeer()
    try:
        peer.wait_acting_ready()
        answer = peer.choose_with('', CANDIDATES)
        assert answer.success and answer.strategy == 'bayesian'
    finally:
        peer.destroy_node()
        assert process.stop() == 0, process.log()
    for key, value, fragment in [('choose_strategy', 'greedy',
                                  "choose_strategy: 'greedy' is not one of support, "
                                  'most_specific, bayesian'),
                                 ('noise', 1.5, 'grip.noise must lie in [0, 1)')]:
        bad = dict(grip_config)
        bad['choose_strategy'] = 'support'
        if key == 'noise':
            bad['grip'] = dict(grip_config['grip'], noise=value)
        else:
            bad[key] = value
        failed = NodeProcess(write_params(tmp_path / f'{key}.yaml', bad), tmp_path / f'{key}.log')
        code = failed.process.wait(timeout=60)
        failed.stop()
        assert code == 2, failed.log()
        assert fragment in failed.log() and 'Traceback' not in failed.log()


def _cpu_seconds(process: NodeProcess) -> float:
    """Return the node process's CPU time so far (user + system), from /proc."""
    fields = Path(f'/proc/{process.process.pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def test_a_flood_of_random_wrong_verdicts_cannot_freeze_the_node(ros, tmp_path, peer):
    names = ('p', 'q', 'r')
    config = {'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': list(names),
        **{p: {'values': [f'{p}{k}' for k in range(6)]} for p in names}}}
    process = _start(tmp_path, config)
    try:
        peer.wait_acting_ready()
        rng = random.Random(150)
        outcomes: Counter = Counter()
        applied, state = [], None
        worst = (0.0, 0.0)   # (CPU, wall) seconds of the costliest verdict
        for _ in range(150):
            named = {p: f'{p}{rng.randrange(6)}' for p in names}
            cpu, wall = _cpu_seconds(process), time.monotonic()
            answer = peer.give_feedback(False, **named)
            worst = max(worst, (_cpu_seconds(process) - cpu, time.monotonic() - wall))
            # Each verdict is applied exactly, or refused as beyond the compute budget.
            assert answer.success or 'compute budget' in answer.message, answer.message
            outcomes['applied' if answer.success else 'too_complex'] += 1
            if answer.success:
                applied.append(list(named.items()))
                state = answer.state
        print(f'150 random wrong verdicts: {dict(outcomes)}; worst verdict '
              f'{worst[0]:.3f} s CPU, {worst[1]:.3f} s wall')
        core = _core(config)
        with unbounded():   # the same verdicts in process: the node's count is exact
            for pairs in applied:
                core.feedback('grip', pairs, False)
        assert state is not None and state.ambiguity == str(core.report('grip').ambiguity.value)
        candidates = [{'p': 'p0', 'q': 'q0', 'r': 'r0'}, {'p': 'p5', 'q': 'q5', 'r': 'r5'}]
        for strategy in ('support', 'most_specific', 'bayesian'):
            answer = peer.choose_with(strategy, candidates)
            assert answer.success or 'compute budget' in answer.message, answer.message
        for strategy in ('support', 'bayesian'):   # without candidates: an answer, never a hang
            answer = peer.choose_with(strategy)
            assert answer.success or 'compute budget' in answer.message or (
                'give candidates' in answer.message), answer.message
    finally:
        assert process.stop() == 0, process.log()
