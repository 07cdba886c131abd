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

from dataclasses import replace
import json

from builtin_interfaces.msg import Time
from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import LfdError, primitives_config, TeachingSession
from lfd_ambiguity.core.acting.intents import Intent
from lfd_ambiguity.node.conversion import (ambiguity_msg, AmbiguityMessages, cart_set_state,
                                           intent_msg, IntentMessages)
from lfd_ambiguity_msgs.msg import CartSetState, Intent as IntentMsg
import pytest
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
    messages, intents = AmbiguityMessages(), IntentMessages()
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
        intent = session.intent(primitive)
        # Field by field (repr: a NaN equals itself; the wire form holds undefined padding).
        assert repr(intents.message(intent, IntentMsg)) == repr(intent_msg(intent, IntentMsg))


def _grip_config(colour_cart_set: str) -> dict:
    """Return CONFIG with the grip colour's cart-set family ``colour_cart_set``."""
    grip = {**CONFIG['grip'], 'colour': {**CONFIG['grip']['colour'],
                                         'cart_set': colour_cart_set}}
    return {**CONFIG, 'grip': grip}


def _fresh_replay(config: dict, events):
    """Return a session that took ``events`` afresh: nothing kept from an earlier state."""
    session = TeachingSession(primitives_config(config))
    for kind, k, instance in events:
        if kind == 'demonstrate':
            session.demonstrate('grip', instance, f'd{k}')
        else:
            session.feedback('grip', instance, False, f'f{k}')
    return session


@pytest.mark.parametrize('colour_cart_set', ['power_set', 'value_or_wildcard'])
def test_the_steady_cycle_publishes_what_a_fresh_session_would_after_every_demonstration(
        colour_cart_set):
    # Repeats reuse the kept posterior report, intent and message fields: every byte as a
    # session that computed the same state from nothing, before and after a wrong verdict.
    config = _grip_config(colour_cart_set)
    session = TeachingSession(primitives_config(config))
    messages, intents = AmbiguityMessages(), IntentMessages()
    cycle = [{'type': t, 'colour': c} for t, c in
             (('cube', 'red'), ('ball', 'green'), ('cube', 'blue'))]
    events = []
    for k in range(24):
        if k == 12:   # a verdict: the negatives (and what depends on them) change
            events.append(('wrong', k, {'type': 'ball', 'colour': 'blue'}))
            session.feedback('grip', events[-1][2], False, f'f{k}')
        events.append(('demonstrate', k, cycle[k % 3] if k < 12 else cycle[k % 2]))
        report = session.demonstrate('grip', events[-1][2], f'd{k}')
        stamp = Time(sec=k)
        fresh = _fresh_replay(config, events)
        fresh_report = fresh.report('grip')
        assert report == fresh_report and report.demonstrations == k + 1
        assert serialize_message(messages.message(report, stamp)) == serialize_message(
            ambiguity_msg(fresh_report, stamp))
        assert session.intent('grip') == fresh.intent('grip')
        assert repr(intents.message(session.intent('grip'), IntentMsg)) == repr(
            intent_msg(fresh.intent('grip'), IntentMsg))


@pytest.mark.parametrize('digits', [40000, 1])
def test_a_cart_set_state_is_what_the_message_constructor_builds(digits):
    session = TeachingSession(primitives_config(CONFIG))
    session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'a')
    report = session.demonstrate('grip', {'type': 'cube', 'colour': 'red'}, 'b')
    for cart_set in report.cart_sets:
        got = cart_set_state(cart_set, digits)
        want = CartSetState(parameter=cart_set.parameter, family=cart_set.family,
                            size=cart_set.size.decimal(digits) or '',
                            log2_size=cart_set.size.log2,
                            demonstrated_values=list(cart_set.demonstrated_values))
        assert got == want and serialize_message(got) == serialize_message(want)
        assert got._check_fields == want._check_fields and repr(got) == repr(want)
        assert got.demonstrated_values is not cart_set.demonstrated_values   # its own list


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


def test_only_the_cart_set_a_demonstration_changed_is_rebuilt():
    session = TeachingSession(primitives_config(CONFIG))
    messages = AmbiguityMessages()
    first = messages.message(session.demonstrate('grip', {'type': 'ball', 'colour': 'red'},
                                                 'a'), Time())
    type_state, colour_state = first.cart_sets
    again = messages.message(session.demonstrate('grip', {'type': 'ball', 'colour': 'blue'},
                                                 'b'), Time())
    assert again is not first
    assert again.cart_sets[0] is type_state and again.cart_sets[1] is not colour_state
    assert again.cart_sets[1].demonstrated_values == ['red', 'blue']
    assert again.cart_sets[0].demonstrated_values == ['ball']


def test_an_unchanged_intent_gives_the_kept_message_and_a_changed_one_a_new_message():
    session = TeachingSession(primitives_config(CONFIG))
    intents = IntentMessages()
    session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'a')
    intent = session.intent('grip')
    first = intents.message(intent, IntentMsg)
    assert intents.message(intent, IntentMsg) is first
    assert intents.message(replace(intent), IntentMsg) is first   # equal, another object
    session.demonstrate('grip', {'type': 'cube', 'colour': 'green'}, 'c')
    changed = intents.message(session.intent('grip'), IntentMsg)
    assert changed is not first
    assert changed.data == intent_msg(session.intent('grip'), IntentMsg).data


def test_a_new_confidence_over_the_same_acceptable_values_reuses_the_whole_data_text():
    values = tuple(f'v{k}' for k in range(1000))
    first = Intent('grip', 'grip anything', {'type': values, 'colour': ('red',)},
                   {'type': 'v0', 'colour': 'red'}, 0.25)
    intents = IntentMessages()
    before = intents.message(first, IntentMsg)
    after = intents.message(replace(first, confidence=0.5), IntentMsg)
    assert after is not before and after.confidence == 0.5
    assert after.data is before.data   # no copy of the lists
    assert after == intent_msg(replace(first, confidence=0.5), IntentMsg)
    moved = intents.message(replace(first, chosen={'type': 'v1', 'colour': 'red'}), IntentMsg)
    assert moved.data == intent_msg(replace(first, chosen={'type': 'v1', 'colour': 'red'}),
                                    IntentMsg).data


TEXT = st.text(max_size=6)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.builds(Intent, st.sampled_from(['grip', 'place']), TEXT,
                          st.dictionaries(TEXT, st.lists(TEXT, max_size=4).map(tuple),
                                          max_size=3),
                          st.dictionaries(TEXT, TEXT, max_size=3),
                          st.floats(0, 1), TEXT), min_size=1, max_size=6))
def test_intent_data_from_kept_lists_is_the_json_of_the_intent_with_sorted_keys(history):
    intents = IntentMessages()
    for intent in history:
        msg = intents.message(intent, IntentMsg)
        assert msg.data == json.dumps({'hypothesis': intent.hypothesis,
                                       'chosen': dict(intent.chosen),
                                       'acceptable': {k: list(v) for k, v
                                                      in intent.acceptable.items()},
                                       'note': intent.note}, sort_keys=True)
        assert msg == intent_msg(intent, IntentMsg)
