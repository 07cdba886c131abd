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

"""Parameter entries are checked by check_text's own rules, refusals worded as it words them."""

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import LfdError
from lfd_ambiguity.core.limits import check_pairs, check_text, MAX_PAIRS, MAX_TEXT
import pytest


def _outcome(check, *args):
    try:
        check(*args)
    except LfdError as error:
        return type(error), str(error), error.reason
    return None


def _each_in_order(pairs, what: str) -> None:
    """Check every name, then its value, with the labels a refusal names them by."""
    for index, (name, value) in enumerate(pairs):
        check_text(name, f'{what}: name of parameter entry {index}')
        check_text(value, f'{what}: value of parameter {name!r}')


texts = st.one_of(
    st.text(st.characters(codec='utf-8'), max_size=8),
    st.text(st.sampled_from('ab\x00\x1f\x7f\x9f\u2028\ufffd\ud800'), max_size=6),
    st.sampled_from(['v' * MAX_TEXT, 'v' * (MAX_TEXT + 1), '\x00' * (MAX_TEXT + 1)]),
    st.sampled_from([None, 7, b'bytes', 2.5]))


@settings(max_examples=1000, deadline=None)
@given(st.lists(st.tuples(texts, texts), max_size=4))
def test_check_pairs_refuses_what_check_text_refuses_first_and_words_it_alike(pairs):
    assert _outcome(check_pairs, pairs, 'grip') == _outcome(_each_in_order, pairs, 'grip')


def test_each_rule_of_check_text_is_worded_whole():
    for text, message, reason in (
            (5, "grip: value of parameter 'x' must be a string, got int", 'bad_type'),
            ('v' * 300, "grip: value of parameter 'x' is 300 characters long (limit 256)",
             'oversized_string'),
            ('a\x0bb', "grip: value of parameter 'x' is not valid text: the control character "
                       "U+000B at character 1 of 'a\\x0bb'", 'bad_text')):
        assert _outcome(check_pairs, [('x', text)], 'grip') == (LfdError, message, reason)
    with pytest.raises(LfdError) as refused:
        check_pairs([('x', 'a')] * (MAX_PAIRS + 1), 'grip')
    assert (str(refused.value), refused.value.reason) == (
        'grip has 65 parameter entries (limit 64)', 'too_many_parameters')


def test_a_refused_entry_chains_no_earlier_error_that_would_keep_the_payload_alive():
    # A chained error's traceback holds the frame with every pair: a node that keeps refusals
    # would keep each flood message's megabytes (the RSS bound of test_peer_bounds).
    with pytest.raises(LfdError) as refused:
        check_pairs([('x', 'v' * (MAX_TEXT + 1))], 'grip')
    assert refused.value.__context__ is None and refused.value.__cause__ is None
