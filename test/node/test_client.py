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

"""The shipped client: every verb against a real node process over DDS, and its errors."""

import ast
import re
import subprocess
import sys
import textwrap
import threading

from lfd_ambiguity import client as client_module
from lfd_ambiguity.client import AmbiguityClient, choose_request, NodeNotAvailable
from lfd_ambiguity.node.interfaces import DEMONSTRATIONS
from lfd_ambiguity.tools.launching import ros_environment
import pytest
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node

GREEN_BALL = {'type': 'ball', 'colour': 'green'}
CANDIDATES = [{'type': 'cube', 'colour': 'red'}, {'type': 'ball', 'colour': 'green'}]
WAY_OUT = re.escape('is it running, on the same ROS_DOMAIN_ID and namespace?')


@pytest.fixture
def taught(node, client: AmbiguityClient) -> AmbiguityClient:
    """Give a client whose node has learnt one green ball (H' goes from 21 to 8)."""
    client.wait_for_node(20.0)
    client.demonstrate('grip', GREEN_BALL, 'green-ball')
    assert client.wait_for_ambiguity('grip', demonstrations=1).ambiguity == '8'
    return client


def test_the_docstring_example_runs_and_prints_the_papers_numbers(node, capsys):
    block = client_module.__doc__.split('::\n\n', 1)[1].split('\n\nA refusal')[0]
    example = textwrap.dedent(block)
    assert len(example.splitlines()) == 10
    ast.parse(example)
    example = example.replace('client.wait_for_node()', 'client.wait_for_node(20.0)')
    exec(compile(example, 'client example', 'exec'), {})
    printed = capsys.readouterr().out.split('\n')
    assert printed[0] == '8'
    assert printed[1] == '0 0.5'   # red ball and green cube: each in half the hypotheses


def test_wait_for_node_returns_once_every_service_and_subscription_is_there(node, client):
    client.wait_for_node(20.0)
    assert client.publisher(DEMONSTRATIONS).get_subscription_count() == 1


def test_demonstrate_returns_the_id_given_or_a_fresh_one(taught):
    fresh = taught.demonstrate('grip', [('type', 'ball'), ('colour', 'red')])
    assert fresh != taught.demonstrate('grip', [('type', 'ball'), ('colour', 'red')])
    assert len(fresh) == 36
    state = taught.wait_for_ambiguity('grip', demonstrations=3)
    assert state.ambiguity == '4'
    # The same id again is a duplicate: counted once, the state does not move.
    assert taught.demonstrate('grip', GREEN_BALL, 'green-ball') == 'green-ball'
    assert taught.reset('grip', 'after-duplicate').demonstrations_cleared == 3


def test_latest_and_waited_ambiguity_are_the_latched_state(taught):
    latest = taught.latest_ambiguity('grip')
    assert (latest.primitive, latest.demonstrations, latest.ambiguity) == ('grip', 1, '8')
    state = taught.wait_for_ambiguity('grip', lambda msg: msg.ambiguity == '8')
    assert state.demonstrations == 1


def test_choose_gives_the_same_answer_in_both_candidate_forms(taught):
    nested = taught.choose('grip', CANDIDATES)
    compact = taught.choose('grip', CANDIDATES, compact=True)
    assert nested.success and compact.success
    assert nested.chosen_candidate == compact.chosen_candidate == 1
    assert nested.confidence == compact.confidence == 1.0
    assert list(nested.ranking) == list(compact.ranking)
    assert taught.choose('grip', CANDIDATES, strategy='map').strategy == 'map'
    plain = taught.choose('grip')
    assert plain.success and plain.chosen_candidate == -1
    assert [p.name for p in plain.assignment] == ['type', 'colour']


def test_choose_request_forms(ros):
    nested = choose_request('grip', CANDIDATES, 'support')
    assert [[(p.name, p.value) for p in c.parameters] for c in nested.candidates] == [
        list(c.items()) for c in CANDIDATES]
    assert nested.strategy == 'support' and not nested.candidate_values
    compact = choose_request('grip', CANDIDATES, compact=True)
    assert list(compact.candidate_parameters) == ['type', 'colour']
    assert list(compact.candidate_values) == ['cube', 'red', 'ball', 'green']
    assert not compact.candidates
    with pytest.raises(ValueError, match='the compact form needs the same parameters'):
        choose_request('grip', [{'type': 'cube'}, {'colour': 'red'}], compact=True)


def test_explain_and_suggest_answer(taught):
    explained = taught.explain('grip', top_n=2)
    assert explained.success and explained.ambiguity == '8' and len(explained.hypotheses) == 2
    # Holding a green cube besides the green ball: any type, every colour set with green.
    narrow = taught.explain('grip', 10, {'type': 'cube', 'colour': 'green'})
    assert narrow.success and len(narrow.hypotheses) == 4
    assert all((h.parameter_sets[0].name, sorted(h.parameter_sets[0].values))
               == ('type', ['ball', 'cube']) for h in narrow.hypotheses)
    suggested = taught.suggest('grip', [GREEN_BALL, {'type': 'ball', 'colour': 'red'}])
    assert suggested.success and suggested.criterion == 'ambiguity' and suggested.best == 1
    assert taught.suggest('grip', criterion='entropy').criterion == 'entropy'


def test_feedback_over_the_service_and_the_topic(taught):
    answer = taught.give_feedback('grip', {'type': 'ball', 'colour': 'red'}, True)
    assert answer.success and answer.state.positive_feedback == 1
    assert answer.state.ambiguity == '4'
    ident = taught.publish_feedback('grip', {'type': 'cube', 'colour': 'red'}, False)
    assert len(ident) == 36
    state = taught.wait_for_ambiguity('grip', lambda msg: msg.negative_feedback == 1)
    assert state.positive_feedback == 1


def test_a_refusal_comes_back_as_success_false_with_the_reason(taught):
    refused = taught.choose('nonexistent', CANDIDATES)
    assert not refused.success and 'nonexistent' in refused.message
    assert not taught.reset('nonexistent').success
    wrong = taught.give_feedback('grip', GREEN_BALL, False)
    assert not wrong.success and 'was demonstrated or confirmed' in wrong.message
    assert not taught.explain('grip', top_n=0).success
    assert not taught.suggest('grip', criterion='loudest').success


def test_reset_forgets_the_demonstrations(taught):
    answer = taught.reset('grip', 'reset-1')
    assert answer.success and answer.demonstrations_cleared == 1
    assert taught.wait_for_ambiguity('grip', lambda m: m.demonstrations == 0).ambiguity == '21'


def test_a_state_that_never_comes_times_out_naming_what_was_last_seen(taught):
    with pytest.raises(TimeoutError, match=r"no state of 'grip' with 5 demonstrations on "
                       r'/ambiguity/grip within 0.5 s; last seen: demonstrations=1 '
                       r'ambiguity=8') as raised:
        taught.wait_for_ambiguity('grip', demonstrations=5, timeout=0.5)
    assert not isinstance(raised.value, NodeNotAvailable)


def test_without_a_node_every_wait_says_what_is_missing_and_the_way_out(client):
    with pytest.raises(NodeNotAvailable, match='no ambiguity node answers /choose_parameters, '
                       '/reset, .*/demonstrations \\(no subscriber\\).* within 0.3 s: '
                       + WAY_OUT) as raised:
        client.wait_for_node(0.3)
    assert isinstance(raised.value, TimeoutError)
    with pytest.raises(NodeNotAvailable, match='no ambiguity node answers /choose_parameters '
                       'within 0.2 s: ' + WAY_OUT):
        client.choose('grip', CANDIDATES, timeout=0.2)
    with pytest.raises(NodeNotAvailable, match='no ambiguity node answers /reset within'):
        client.reset('grip', timeout=0.2)
    with pytest.raises(NodeNotAvailable, match='no state on /ambiguity/grip within 0.2 s: is '
                       "the node running with primitive 'grip'"):
        client.wait_for_ambiguity('grip', timeout=0.2)
    assert client.latest_ambiguity('grip') is None


def test_a_client_in_a_namespace_talks_to_the_node_of_that_namespace(node, client):
    client.wait_for_node(20.0)   # the node is up, in the root namespace
    with AmbiguityClient('test_client_robot1', namespace='/robot1') as elsewhere:
        assert elsewhere.node.get_namespace() == '/robot1'
        with pytest.raises(NodeNotAvailable, match='/robot1/choose_parameters within 0.2 s'):
            elsewhere.choose('grip', timeout=0.2)


def test_a_given_node_spun_by_an_executor_in_another_thread(node, ros):
    own = Node('test_client_threaded')
    executor = MultiThreadedExecutor()
    executor.add_node(own)
    spinning = threading.Thread(target=executor.spin, daemon=True)
    spinning.start()
    try:
        client = AmbiguityClient(node=own)
        client.wait_for_node(20.0)
        client.demonstrate('grip', GREEN_BALL)
        assert client.wait_for_ambiguity('grip', demonstrations=1).ambiguity == '8'
        assert client.choose('grip', CANDIDATES).chosen_candidate == 1
        client.destroy()
    finally:
        executor.shutdown()
        spinning.join(5.0)
        own.destroy_node()


def test_a_given_node_in_no_executor_is_spun_by_the_client_and_keeps_its_namespace(node, ros):
    own = Node('test_client_plain', namespace='/elsewhere')
    try:
        client = AmbiguityClient(node=own, namespace='/')
        client.wait_for_node(20.0)
        assert client.latest_ambiguity('grip').ambiguity == '21'
        client.destroy()
        lost = AmbiguityClient(node=own)
        with pytest.raises(NodeNotAvailable, match='/elsewhere/choose_parameters'):
            lost.choose('grip', timeout=0.2)
        lost.destroy()
    finally:
        own.destroy_node()


def test_the_client_initialises_and_shuts_down_rclpy_when_nobody_else_did():
    script = ('import rclpy\n'
              'from lfd_ambiguity.client import AmbiguityClient\n'
              'with AmbiguityClient() as client:\n'
              '    assert rclpy.ok() and client.node.get_name() == "lfd_ambiguity_client"\n'
              'assert not rclpy.ok()\n'
              'rclpy.init()\n'
              'AmbiguityClient().destroy()\n'
              'assert rclpy.ok()\n'
              'print("ok")\n')
    done = subprocess.run([sys.executable, '-c', script], env=ros_environment(),
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and done.stdout == 'ok\n', done.stderr
