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

"""A demonstration whose pairs or instance came before: the same checks, the same event."""

from lfd_ambiguity.core import DEMONSTRATION, Event, LfdError, primitives_config, TeachingSession
import pytest

CONFIG = {'primitives': ['grip'],
          'grip': {'space': 'power_set', 'parameters': ['type', 'colour'],
                   'type': {'values': ['cube', 'ball']},
                   'colour': {'values': ['red', 'green', 'blue']}}}


def demonstration(ident: str, parameters) -> Event:
    return Event(DEMONSTRATION, 'grip', ident, {'parameters': parameters})


def test_pairs_that_passed_before_give_the_event_a_first_admission_gives():
    session = TeachingSession(primitives_config(CONFIG))
    pairs = [('type', 'ball'), ('colour', 'red')]
    first = session.apply(demonstration('a', list(pairs))).event
    again = session.apply(demonstration('b', list(pairs))).event
    as_lists = session.apply(demonstration('c', [list(p) for p in pairs])).event
    fresh = TeachingSession(primitives_config(CONFIG)).apply(demonstration('b', pairs)).event
    assert again == fresh and again.digest() == fresh.digest()
    assert again.payload_json == fresh.payload_json == first.payload_json
    assert as_lists.payload == first.payload == {'parameters': {'type': 'ball', 'colour': 'red'}}


@pytest.mark.parametrize('bad, reason', [
    ([('type', 'ball'), ('colour', 'red\x00')], 'bad_text'),
    ([('type', 'ball'), ('colour', 'r' * 5000)], 'oversized_string'),
    ([('type', 'ball'), ('colour', 'purple')], 'unknown_value'),
    ([('type', 'ball'), ('colour', 'red', 'x')], 'bad_payload'),
    ([('type', 'ball'), ('colour', 3)], 'bad_payload'),
])
def test_pairs_like_ones_that_passed_are_still_refused_for_what_is_wrong(bad, reason):
    taught = TeachingSession(primitives_config(CONFIG))
    taught.apply(demonstration('good', [('type', 'ball'), ('colour', 'red')]))
    refusals = []
    for session in (taught, TeachingSession(primitives_config(CONFIG))):
        with pytest.raises(LfdError) as refused:
            session.apply(demonstration('bad', bad))
        refusals.append((refused.value.reason, str(refused.value)))
    assert refusals[0] == refusals[1]
    assert refusals[0][0] == reason
    assert taught.report('grip').demonstrations == 1


def test_an_instance_marked_wrong_is_refused_even_though_its_pairs_passed_before():
    session = TeachingSession(primitives_config(CONFIG))
    session.apply(demonstration('a', [('type', 'ball'), ('colour', 'red')]))
    session.feedback('grip', [('type', 'cube'), ('colour', 'blue')], False, 'f')
    session.apply(demonstration('probe', [('type', 'ball'), ('colour', 'red')]))
    with pytest.raises(LfdError) as refused:
        session.apply(demonstration('b', [('type', 'cube'), ('colour', 'blue')]))
    assert refused.value.reason == 'contradicts_feedback'


def test_a_flood_of_refused_values_keeps_nothing_in_the_memo():
    session = TeachingSession(primitives_config(CONFIG))
    for k in range(50):
        with pytest.raises(LfdError):
            session.apply(demonstration(f'bad-{k}', [('type', 'ball'), ('colour', f'c{k}')]))
    session.apply(demonstration('good', [('type', 'ball'), ('colour', 'red')]))
    assert len(session._checked) == 1 and len(session._templates) == 1
