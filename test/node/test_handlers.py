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
One handler style: every callback is a pure handler returning an Outcome, on one entity table.

The handlers run here without DDS; the node is built in this process only to compare the
entities it holds with its table.
"""

from builtin_interfaces.msg import Time
from lfd_ambiguity.core import Journal, primitives_config, TeachingSession
from lfd_ambiguity.node import message_handlers as handlers
from lfd_ambiguity.node.ambiguity_node import AmbiguityNode, PUBLISHER, SERVICE, SUBSCRIPTION
from lfd_ambiguity.tools.launching import PACKAGE_ROOT
from lfd_ambiguity_msgs.msg import Feedback, Instance, ParameterValue
from lfd_ambiguity_msgs.srv import (ChooseParameters, ExplainHypotheses, GiveFeedback, Reset,
                                    SuggestDemonstration)


def values(**named: str) -> list[ParameterValue]:
    return [ParameterValue(name=k, value=v) for k, v in named.items()]


def taught(grip_config: dict, journal=None) -> TeachingSession:
    session = TeachingSession(primitives_config(grip_config), journal)
    session.demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'd1')
    session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd2')
    return session


def test_explain_is_a_pure_handler_that_fills_or_refuses(grip_config):
    session = taught(grip_config)
    response = ExplainHypotheses.Response()
    outcome = handlers.on_explain(session, ExplainHypotheses.Request(primitive='grip', top_n=2),
                                  response)
    assert response.success and len(response.hypotheses) == 2 and outcome.report is None
    assert outcome.level == 'debug' and response.message in outcome.text
    assert response.ambiguity == str(session.report('grip').ambiguity)
    assert {p.name for h in response.hypotheses for i in h.instances
            for p in i.parameters} <= {'type', 'colour'}
    refused = ExplainHypotheses.Response()
    outcome = handlers.on_explain(session, ExplainHypotheses.Request(primitive='grip', top_n=0),
                                  refused)
    assert not refused.success and 'top_n' in refused.message
    assert (outcome.level, outcome.text) == ('warning', 'refused explain_hypotheses request: '
                                                        + refused.message)
    assert session.refused['bad_top_n'] == 1


def test_suggest_is_a_pure_handler_that_fills_or_refuses(grip_config):
    session = taught(grip_config)
    response = SuggestDemonstration.Response()
    request = SuggestDemonstration.Request(primitive='grip', candidates=[
        Instance(parameters=values(type='cube', colour='red')),
        Instance(parameters=values(type='ball', colour='blue'))])
    outcome = handlers.on_suggest(session, request, response)
    assert response.success and response.best in (0, 1) and len(response.suggestions) == 2
    assert outcome.level == 'debug' and outcome.report is None
    refused = SuggestDemonstration.Response()
    outcome = handlers.on_suggest(session, SuggestDemonstration.Request(primitive='wave'),
                                  refused)
    assert not refused.success and refused.best == -1 and outcome.level == 'warning'
    assert outcome.text == f'refused suggest_demonstration request: {refused.message}'
    assert session.refused['unknown_primitive'] == 1


def test_mixed_candidate_forms_are_refused_and_counted_by_the_session(grip_config):
    session = taught(grip_config)
    response = ChooseParameters.Response()
    request = ChooseParameters.Request(
        primitive='grip', candidates=[Instance(parameters=values(type='ball', colour='red'))],
        candidate_parameters=['type', 'colour'], candidate_values=['ball', 'red'])
    outcome = handlers.on_choose(session, request, response)
    assert not response.success and 'not both' in response.message
    assert response.chosen_candidate == -1 and outcome.level == 'warning'
    assert session.tally['choose.received'] == session.tally['choose.refused'] == 1
    assert session.refused['mixed_candidates'] == 1


def test_a_reset_answers_what_it_cleared_from_the_session(tmp_path, grip_config):
    with Journal(tmp_path / 'journal.sqlite3') as journal:
        session = taught(grip_config, journal)
        response = Reset.Response()
        outcome = handlers.on_reset(session, Reset.Request(primitive='grip', id='r1'), response)
        assert response.success and response.demonstrations_cleared == 2
        assert outcome.report.demonstrations == 0 and 'forgot 2 demonstration(s)' in outcome.text
        again = Reset.Response()
        handlers.on_reset(session, Reset.Request(primitive='grip', id='r1'), again)
        assert again.duplicate and again.demonstrations_cleared == 0
        assert journal.health().events == 3


def test_verdicts_without_an_id_are_anonymous_on_the_service_and_refused_on_the_topic(
        grip_config):
    session = taught(grip_config)
    request = GiveFeedback.Request(primitive='grip', parameters=values(type='cube', colour='red'),
                                   correct=False)
    for _ in range(2):    # each is its own event, never a duplicate of the other
        response = GiveFeedback.Response()
        outcome = handlers.on_give_feedback(session, request, response, Time(sec=3))
        assert response.success and outcome.report is not None and response.state.stamp.sec == 3
    assert session.tally['feedback.accepted'] == 2
    outcome = handlers.on_feedback(session, Feedback(
        primitive='grip', parameters=values(type='cube', colour='red'), correct=False))
    assert outcome.level == 'warning' and outcome.report is None
    assert session.refused['empty_id'] == 1


def _names(entities, attribute: str) -> set[str]:
    return {getattr(e, attribute) for e in entities}


def test_every_entity_of_the_node_comes_from_its_table(ros, tmp_path):
    node = AmbiguityNode(cli_args=[
        '--ros-args', '--params-file', str(PACKAGE_ROOT / 'config' / 'grip.yaml'),
        '-p', f'journal_path:={tmp_path / "journal.sqlite3"}'])
    try:
        table = node.entities(1.0)
        wanted = {role: {e.interface.name for e in table if e.role == role}
                  for role in (PUBLISHER, SUBSCRIPTION, SERVICE)}
        topics = {role: {node.resolve_topic_name(name) for name in wanted[role]}
                  for role in (PUBLISHER, SUBSCRIPTION)}
        # rclpy's own: the parameter events topic and the node's parameter services.
        rclpy_own = {'/parameter_events'} | {
            name for name in _names(node.services, 'srv_name')
            if name.startswith('ambiguity_node/')}
        assert _names(node.publishers, 'topic_name') - rclpy_own == topics[PUBLISHER]
        assert _names(node.subscriptions, 'topic_name') == topics[SUBSCRIPTION]
        assert _names(node.services, 'srv_name') - rclpy_own == wanted[SERVICE]
        assert topics[PUBLISHER] == {'/ambiguity/grip', '/intent/grip', '/diagnostics'}
        assert len(wanted[SERVICE]) == 5 and len(list(node.timers)) == 2
        assert all(e.period == 1.0 for e in table if e.interface is None)
        assert [e.key for e in table if e.interface is None] == ['diagnostics', 'qos_events']
        # 0: no /diagnostics timer; the QoS events are still looked at once a second.
        assert [e.key for e in node.entities(0.0) if e.interface is None] == ['qos_events']
    finally:
        node.destroy_node()
