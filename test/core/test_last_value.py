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

"""The one-slot memo and the learner's reports it keeps while nothing published changes."""

from lfd_ambiguity.core import primitives_config, TeachingSession
from lfd_ambiguity.core.last_value import equal, LastValue, same


def test_a_memo_by_identity_holds_its_value_for_the_very_key_only():
    key = frozenset({'red', 'green'})
    memo = LastValue(same)
    assert memo.keep(key, 'made') == 'made'
    assert memo.holds(key) and memo.value == 'made'
    assert not memo.holds(frozenset(sorted(key)))   # equal, another object


def test_a_memo_by_equality_holds_its_value_for_an_equal_key_and_not_another():
    memo = LastValue(equal)
    memo.keep(frozenset({'red', 'green'}), 'made')
    assert memo.holds(frozenset({'green', 'red'}))
    assert not memo.holds(frozenset({'red'}))
    memo.keep(frozenset({'red'}), 'again')
    assert memo.value == 'again' and not memo.holds(frozenset({'red', 'green'}))


def test_nothing_is_held_before_the_first_keep_and_the_test_is_not_asked():
    asked = []
    memo = LastValue(lambda kept, key: asked.append(key) or True)
    assert not memo.holds(None) and not memo.holds(('anything',))
    assert asked == []
    memo.keep(None, 'made')
    assert memo.holds(('anything',)) and asked == [('anything',)]


def test_a_repeated_wrong_verdict_gives_the_same_cart_sets_posterior_and_intent(grip_config):
    # Only the count of verdicts changes: every part the learner keeps comes back as it was.
    session = TeachingSession(primitives_config(grip_config))
    session.demonstrate('grip', {'type': 'ball', 'colour': 'green'})
    session.feedback('grip', {'type': 'cube', 'colour': 'red'}, False)
    before, intent = session.report('grip'), session.intent('grip')
    session.feedback('grip', {'type': 'cube', 'colour': 'red'}, False)
    after = session.report('grip')
    assert after is not before and after.negative_feedback == before.negative_feedback + 1
    assert after.cart_sets is before.cart_sets and after.posterior is before.posterior
    assert after.posterior.available and session.intent('grip') is intent
