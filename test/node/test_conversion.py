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


"""The node's kept latched messages equal messages built afresh, state after state."""

from builtin_interfaces.msg import Time
from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import LfdError, primitives_config, TeachingSession
from lfd_ambiguity.node.conversion import ambiguity_msg, AmbiguityMessages
from rclpy.serialization import serialize_message

CONFIG = {
    'primitives': ['grip', 'place'],
    'grip': {'space': 'power_set', 'parameters': ['type', 'colour'],
             'type': {'values': ['cube', 'ball']},
             'colour': {'values': ['red', 'green', 'blue'], 'cart_set': 'value_or_wildcard'}},
    'place': {'space': 'unrestricted', 'parameters': ['where'],
              'where': {'values': ['table', 'shelf', 'box']}},
}
VALUES = {'grip': {'type': ['cube', 'ball'], 'colour': ['red', 'green', 'blue']},
          'place': {'where': ['table', 'shelf', 'box']}}


def steps():
    """Demonstrations, verdicts and resets of either primitive, with a max_digits each."""
    def of(primitive):
        instance = st.fixed_dictionaries({name: st.sampled_from(values) for name, values
                                          in VALUES[primitive].items()})
        return st.tuples(st.just(primitive),
                         st.sampled_from(['demonstrate', 'right', 'wrong', 'reset']),
                         instance, st.sampled_from([40000, 40000, 1]))
    return st.lists(st.one_of(of('grip'), of('place')), min_size=1, max_size=25)


@settings(max_examples=150, deadline=None)
@given(steps())
def test_kept_messages_equal_fresh_ones_after_every_change(history):
    session = TeachingSession(primitives_config(CONFIG))
    messages = AmbiguityMessages()
    for k, (primitive, action, instance, digits) in enumerate(history):
        try:
            if action == 'demonstrate':
                session.demonstrate(primitive, instance, f'd{k}')
            elif action == 'reset':
                session.reset(primitive, f'r{k}')
            else:
                session.feedback(primitive, instance, action == 'right', f'f{k}')
        except LfdError:
            pass   # a refused verdict changes nothing; the message must still match
        stamp = Time(sec=k, nanosec=7)
        report = session.report(primitive)
        kept = messages.message(report, stamp, digits)
        # Byte for byte as sent (an unavailable posterior's NaN fields never compare equal).
        assert serialize_message(kept) == serialize_message(ambiguity_msg(report, stamp, digits))
        assert kept.demonstrations == report.demonstrations and kept.stamp == stamp


def test_the_kept_message_is_reused_until_the_cart_sets_change():
    session = TeachingSession(primitives_config(CONFIG))
    messages = AmbiguityMessages()
    first = messages.message(session.demonstrate('grip', {'type': 'ball', 'colour': 'red'},
                                                 'a'), Time())
    again = messages.message(session.demonstrate('grip', {'type': 'ball', 'colour': 'red'},
                                                 'b'), Time())
    assert again is first and again.demonstrations == 2
    changed = messages.message(session.demonstrate('grip', {'type': 'cube', 'colour': 'red'},
                                                   'c'), Time())
    assert changed is not first and changed.cart_sets[0].demonstrated_values == ['cube', 'ball']
    # A verdict leaves the cart sets (the positives) alone: the kept message is updated.
    wrong = messages.message(session.feedback('grip', {'type': 'cube', 'colour': 'blue'}, False,
                                              'f'), Time())
    assert wrong is changed and (wrong.negatives, wrong.negative_feedback) == (1, 1)
    assert wrong.ambiguity == str(session.report('grip').ambiguity)
