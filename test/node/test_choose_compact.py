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

"""choose_parameters with the compact candidate form, over DDS: same answers, clear refusals."""

from pathlib import Path

from lfd_ambiguity.core import primitives_config, TeachingSession
from lfd_ambiguity.node.message_handlers import on_choose
from lfd_ambiguity_msgs.msg import Instance
from lfd_ambiguity_msgs.srv import ChooseParameters
import pytest

from ros_peer import NodeProcess, Peer, values, write_params


@pytest.fixture
def taught(ros, tmp_path: Path, grip_config: dict):
    """Start a node, teach it a green ball, and yield a peer talking to it."""
    node = NodeProcess(write_params(tmp_path / 'params.yaml', grip_config),
                       tmp_path / 'node.log')
    peer = Peer()
    try:
        peer.wait_ready()
        peer.demonstrate(type='ball', colour='green')
        peer.wait_demonstrations(1)
        yield peer
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()


def ask(peer: Peer, request: ChooseParameters.Request) -> ChooseParameters.Response:
    future = peer.choose_client.call_async(request)
    assert peer.spin_until(future.done, 10.0), 'choose_parameters did not answer'
    return future.result()


def test_compact_rows_get_the_same_answer_as_instances(taught):
    rows = [('cube', 'red'), ('ball', 'blue'), ('ball', 'green'), ('ball', 'blue')] * 25
    nested = ask(taught, ChooseParameters.Request(primitive='grip', candidates=[
        Instance(parameters=values(type=t, colour=c)) for t, c in rows]))
    # Columns in another order than the primitive's parameters: names say which is which.
    compact = ask(taught, ChooseParameters.Request(
        primitive='grip', candidate_parameters=['colour', 'type'],
        candidate_values=[v for t, c in rows for v in (c, t)]))
    assert nested.success and compact.success
    assert compact.chosen_candidate == nested.chosen_candidate == 2
    assert compact.confidence == nested.confidence == 1.0
    assert (list(compact.ranking), list(compact.candidate_confidence),
            list(compact.candidate_acceptable)) == (list(nested.ranking),
                                                    list(nested.candidate_confidence),
                                                    list(nested.candidate_acceptable))
    assert [(p.name, p.value) for p in compact.assignment] == \
        [(p.name, p.value) for p in nested.assignment] == [('type', 'ball'), ('colour', 'green')]


def test_ranking_arrays_over_dds_match_a_per_candidate_sort(taught, grip_config):
    # After a green ball in H': a green ball is in every remaining hypothesis, a blue ball in
    # half, a red cube in a quarter; Find-S accepts only the green ball.
    share = {('cube', 'red'): 0.25, ('ball', 'blue'): 0.5, ('ball', 'green'): 1.0}
    rows = [('cube', 'red'), ('ball', 'blue'), ('ball', 'green'), ('ball', 'blue')] * 25
    core = TeachingSession(primitives_config(grip_config))
    core.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    for strategy in ('support', 'most_specific', 'bayesian'):
        answer = ask(taught, ChooseParameters.Request(
            primitive='grip', strategy=strategy, candidate_parameters=['type', 'colour'],
            candidate_values=[v for row in rows for v in row]))
        assert answer.success and answer.strategy == strategy, answer.message
        assert len(answer.ranking) == len(answer.candidate_confidence) == \
            len(answer.candidate_acceptable) == len(rows)
        confidence, acceptable = list(answer.candidate_confidence), answer.candidate_acceptable
        if strategy != 'bayesian':
            assert confidence == [share[row] for row in rows]
        assert list(acceptable) == [strategy != 'most_specific' or row == ('ball', 'green')
                                    for row in rows]
        # Every candidate alone, sorted: acceptable first, then confidence, then index.
        assert list(answer.ranking) == sorted(
            range(len(rows)), key=lambda k: (not acceptable[k], -confidence[k], k))
        assert answer.chosen_candidate == answer.ranking[0] == 2
        expected = core.choose_rows('grip', ['type', 'colour'],
                                    [v for row in rows for v in row], strategy)
        assert list(answer.ranking) == list(expected.ranking.order)
        assert confidence == pytest.approx(expected.ranking.confidence)
        assert list(acceptable) == list(expected.ranking.acceptable)


@pytest.mark.parametrize('fields, fragment', [
    ({'candidate_parameters': ['type', 'colour'], 'candidate_values': ['ball', 'red', 'cube']},
     '3 values do not fill rows of the 2 names'),
    ({'candidate_parameters': [], 'candidate_values': ['ball']}, 'do not fill rows of the 0'),
    ({'candidate_parameters': ['type', 'weight'], 'candidate_values': ['ball', 'x']},
     "candidate 0: grip: unknown parameter 'weight'"),
    ({'candidate_parameters': ['type', 'colour'], 'candidate_values': ['ball', 'red'],
      'candidates': True}, 'not both'),
])
def test_malformed_compact_candidates_are_refused(taught, fields, fragment):
    request = ChooseParameters.Request(primitive='grip')
    for name, value in fields.items():
        if name == 'candidates':
            request.candidates = [Instance(parameters=values(type='ball', colour='red'))]
        else:
            setattr(request, name, value)
    answer = ask(taught, request)
    assert not answer.success and fragment in answer.message, answer.message
    assert answer.chosen_candidate == -1
    assert taught.choose().success   # the node keeps answering


def test_a_kept_choice_fills_equal_responses_each_with_its_own_arrays(grip_config):
    def taught() -> TeachingSession:
        session = TeachingSession(primitives_config(grip_config))
        session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
        return session
    session = taught()
    request = ChooseParameters.Request(
        primitive='grip', candidate_parameters=['type', 'colour'],
        candidate_values=['cube', 'red', 'ball', 'blue', 'ball', 'green'] * 5)
    first, again = ChooseParameters.Response(), ChooseParameters.Response()
    on_choose(session, request, first)
    assert (first.chosen_candidate, list(first.ranking[:3])) == (2, [2, 5, 8])
    first.ranking[0], first.candidate_confidence[0] = 99, -1.0   # a caller's own copies
    first.candidate_acceptable[0] = None
    first.assignment[0].acceptable_values.append('pyramid')
    on_choose(session, request, again)
    afresh = ChooseParameters.Response()
    on_choose(taught(), request, afresh)
    assert again == afresh
    assert (again.ranking[0], again.candidate_confidence[0]) == (2, 0.25)
    assert again.candidate_acceptable[0] is True and again.assignment[0].acceptable_values == \
        ['ball']
