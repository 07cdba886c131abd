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


"""The bench relay's idle twins give its executor as many entities to scan as our node has."""

from benchmarks.bare_relay import BareRelay
from benchmarks.ros_client import demonstration
from lfd_ambiguity.node.ambiguity_node import AmbiguityNode
from lfd_ambiguity.tools.launching import PACKAGE_ROOT
from rclpy.parameter import Parameter

CONFIG = str(PACKAGE_ROOT / 'config' / 'grip.yaml')


def entities(node) -> dict:
    return {'subscriptions': len(list(node.subscriptions)), 'services': len(list(node.services)),
            'timers': len(list(node.timers)), 'clients': len(list(node.clients)),
            'publishers': len(list(node.publishers))}


def test_twins_match_our_node_entity_for_entity(ros, tmp_path):
    ours = AmbiguityNode(cli_args=['--ros-args', '--params-file', CONFIG,
                                   '-p', f'journal_path:={tmp_path / "j.sqlite3"}'])
    plain = BareRelay(parameter_overrides=[Parameter('config', value=CONFIG)])
    twins = BareRelay(parameter_overrides=[Parameter('config', value=CONFIG),
                                           Parameter('entities_like_ours', value=True)])
    try:
        assert entities(twins) == entities(ours)
        assert entities(plain)['services'] < entities(ours)['services']
        ours_names = {s.srv_name.rsplit('/', 1)[-1] for s in ours.services}
        twin_names = {s.srv_name.rsplit('/', 1)[-1] for s in twins.services}
        # The same services but choose_parameters, which the Trigger stands for.
        assert ours_names - twin_names == {'choose_parameters'}
        assert twin_names - ours_names == {'trigger'}
        # Publishers topic for topic: the ambiguity and intent of each primitive, diagnostics.
        assert {p.topic_name for p in twins.publishers} == {p.topic_name for p in ours.publishers}
    finally:
        for node in (ours, plain, twins):
            node.destroy_node()


def test_the_relay_lists_each_value_once_when_first_shown_as_our_cart_sets_do(ros):
    relay = BareRelay(parameter_overrides=[Parameter('config', value=CONFIG)])
    try:
        assert [c.demonstrated_values for c in relay.message.cart_sets] == [[], []]
        for k, pairs in enumerate([[('type', 'ball'), ('colour', 'red')],
                                   [('type', 'ball'), ('colour', 'blue')],
                                   [('type', 'cube'), ('colour', 'red')]]):
            relay._on_demonstration(demonstration('grip', f'd{k}', pairs))
        assert [c.demonstrated_values for c in relay.message.cart_sets] == \
            [['ball', 'cube'], ['red', 'blue']]
        assert relay.message.demonstrations == 3
    finally:
        relay.destroy_node()
