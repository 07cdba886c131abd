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

"""Numeric parameters: a number as text names its bin at the edges, refusals change nothing."""

import copy
from math import nextafter

from bad_input_catalogue import SIZE_BINS, SIZED
from lfd_ambiguity.core import (ConfigError, DEMONSTRATION, DemonstrationError, Event, Journal,
                                LfdError, primitives_config, TeachingSession)
from lfd_ambiguity.core.spaces.value_sets import ValueSet
import pytest

SIZE = ValueSet('size', ('s', 'm', 'l', 'xl'), (0.03, 0.06, 0.10))
BINS = SIZE_BINS


def unbinned() -> dict:
    config = copy.deepcopy(SIZED)
    del config['grip']['size']['bins']
    return config


def ball(size: str, colour: str = 'green') -> list[tuple[str, str]]:
    return [('type', 'ball'), ('colour', colour), ('size', size)]


def value_of(text: str) -> str:
    """Return the value a primitive with SIZE reads for ``text`` (or raise its refusal)."""
    grip = primitives_config(SIZED)['grip'].primitive
    return grip.instance(ball(text))[2]


@pytest.mark.parametrize('text, value', [
    (repr(nextafter(0.03, 0.0)), 's'),       # just below the first edge
    ('0.03', 'm'),                           # an edge belongs to the bin above it
    ('0.047', 'm'),
    (repr(nextafter(0.06, 0.0)), 'm'),
    ('0.06', 'l'),
    ('0.0999', 'l'),
    ('0.1', 'xl'), ('0.10', 'xl'), ('1e3', 'xl'), ('5.', 'xl'),
    ('-5', 's'), ('-0', 's'), ('0', 's'), ('1e-3', 's'), ('3E-2', 'm'),
    ('.05', 'm'), ('+0.07', 'l'),
    (' 0.05 ', 'm'), ('\t0.05\n', 'm'),      # surrounding whitespace is allowed
])
def test_a_number_as_text_names_the_bin_it_falls_in(text, value):
    assert value_of(text) == value


def test_a_bin_name_is_taken_as_the_bin_itself():
    assert [value_of(v) for v in ('s', 'm', 'l', 'xl')] == ['s', 'm', 'l', 'xl']


def test_a_bin_name_always_wins_over_reading_it_as_a_number():
    # '2' names a value; read as a number it would fall in the bin of '1' (below 5).
    counts = ValueSet('count', ('1', '2'), (5.0,))
    assert counts.refusal('2') is None and counts.refusal('3') is None
    config = {'primitives': ['pick'],
              'pick': {'parameters': ['count'], 'count': {'values': ['1', '2'], 'bins': [5]}}}
    pick = primitives_config(config)['pick'].primitive
    assert [pick.instance([('count', t)]) for t in ('2', '1', '3', '7')] == [
        ('2',), ('1',), ('1',), ('2',)]


@pytest.mark.parametrize('text, reason, fragment', [
    ('wide', 'not_in_bins', "value 'wide' of 'size' is neither a bin name nor a number"),
    ('', 'not_in_bins', "value '' of 'size' is neither a bin name nor a number"),
    ('M', 'not_in_bins', 'neither a bin name nor a number'),          # names are exact
    ('1_000', 'not_in_bins', 'neither a bin name nor a number'),      # no digit separators
    ('0x10', 'not_in_bins', 'neither a bin name nor a number'),       # no hexadecimal
    ('0,05', 'not_in_bins', 'neither a bin name nor a number'),       # no decimal comma
    ('0.05 m', 'not_in_bins', 'neither a bin name nor a number'),     # no units
    ('nan', 'not_a_finite_number', "value 'nan' of 'size' is not a finite number"),
    ('NaN', 'not_a_finite_number', 'is not a finite number'),
    ('inf', 'not_a_finite_number', 'is not a finite number'),
    ('-inf', 'not_a_finite_number', 'is not a finite number'),
    ('+Infinity', 'not_a_finite_number', 'is not a finite number'),
    ('1e999', 'not_a_finite_number', "value '1e999' of 'size' is too large to be a finite"),
])
def test_text_that_names_no_bin_is_refused_naming_the_parameter_and_the_bins(
        text, reason, fragment):
    with pytest.raises(DemonstrationError) as refused:
        value_of(text)
    assert refused.value.reason == reason
    assert fragment in str(refused.value) and f'(bins {BINS})' in str(refused.value)
    assert str(refused.value).startswith('grip: ')


def test_a_number_for_a_parameter_without_bins_is_an_unknown_value_as_before():
    grip = primitives_config(unbinned())['grip'].primitive
    with pytest.raises(DemonstrationError) as refused:
        grip.instance(ball('0.047'))
    assert refused.value.reason == 'unknown_value'
    assert "value '0.047' is not in the value set of 'size' (s, m, l, xl)" in str(refused.value)


def test_each_bin_has_its_numeric_range_and_an_unbinned_value_none():
    assert [SIZE.numeric_range(v) for v in SIZE.values] == [
        '(-inf, 0.03)', '[0.03, 0.06)', '[0.06, 0.1)', '[0.1, inf)']
    assert ValueSet('colour', ('red', 'green')).numeric_range('red') == ''
    assert SIZE.bins_text() == BINS


@pytest.mark.parametrize('bins, reason, fragment', [
    ([0.03, 0.06], 'bad_bins', 'grip.size.bins: 2 edges for 4 values (need one fewer'),
    ([0.03, 0.06, 0.10, 0.2], 'bad_bins', 'grip.size.bins: 4 edges for 4 values'),
    ([0.06, 0.03, 0.10], 'bad_bins', 'grip.size.bins: edges must be strictly ascending, but '
     'edge 1 (0.03) is not above edge 0 (0.06)'),
    ([0.03, 0.03, 0.10], 'bad_bins', 'strictly ascending'),
    ([0.03, float('nan'), 0.10], 'bad_bins', 'grip.size.bins: edge 1 (nan) is not a finite'),
    ([0.03, 0.06, float('inf')], 'bad_bins', 'edge 2 (inf) is not a finite number'),
    (['a', 'b', 'c'], 'bad_type', "grip.size.bins must be a list of numbers, got ['a', 'b'"),
    ([True, 2, 3], 'bad_type', 'grip.size.bins must be a list of numbers'),
    (0.05, 'bad_type', 'grip.size.bins must be a list of numbers, got 0.05'),
    ([], 'bad_bins', 'grip.size.bins is empty; leave it out for no bins'),
])
def test_unusable_bins_are_refused_naming_the_setting(bins, reason, fragment):
    config = copy.deepcopy(SIZED)
    config['grip']['size']['bins'] = bins
    with pytest.raises(ConfigError) as refused:
        primitives_config(config)
    assert refused.value.reason == reason and fragment in str(refused.value), refused.value


def test_integer_edges_are_numbers_too():
    config = copy.deepcopy(SIZED)
    config['grip']['size']['bins'] = [1, 2, 5]
    grip = primitives_config(config)['grip'].primitive
    assert grip.value_sets[2].bins == (1.0, 2.0, 5.0)
    assert grip.instance(ball('2'))[2] == 'l'


def test_bins_of_a_parameter_that_is_not_listed_are_refused():
    config = copy.deepcopy(SIZED)
    config['grip']['width'] = {'bins': [0.1]}
    with pytest.raises(ConfigError) as refused:
        primitives_config(config)
    assert refused.value.reason == 'unlisted_bins'
    assert str(refused.value) == ("grip.width.bins: 'width' is not in grip.parameters (type, "
                                  'colour, size); add it there or drop its bins')


def test_numeric_demonstration_verdict_and_explanation_learn_as_their_bins():
    numeric, named = TeachingSession(primitives_config(SIZED)), \
        TeachingSession(primitives_config(SIZED))
    numeric.demonstrate('grip', ball('0.047'), 'd1')
    named.demonstrate('grip', ball('m'), 'd1')
    numeric.give_feedback('grip', ball('0.2', 'red'), False, 'f1')
    named.give_feedback('grip', ball('xl', 'red'), False, 'f1')
    numeric.give_feedback('grip', ball(' 0.03 '), True, 'f2')
    named.give_feedback('grip', ball('m'), True, 'f2')
    assert numeric.report('grip') == named.report('grip')
    assert numeric.report('grip').ambiguity.value == named.report('grip').ambiguity.value
    assert [c.demonstrated_values for c in numeric.report('grip').cart_sets][2] == ('m',)
    assert numeric.explain('grip', 3, ball('0.05')) == named.explain('grip', 3, ball('m'))


def test_a_re_sent_numeric_demonstration_in_the_same_bin_is_the_same_demonstration():
    session = TeachingSession(primitives_config(SIZED))
    session.demonstrate('grip', ball('0.047'), 'd1')
    assert session.apply(Event(DEMONSTRATION, 'grip', 'd1',
                               {'parameters': ball('0.05')})).duplicate
    assert session.report('grip').demonstrations == 1
    with pytest.raises(LfdError) as refused:
        session.demonstrate('grip', ball('0.07'), 'd1')
    assert refused.value.reason == 'id_conflict'


@pytest.mark.parametrize('strategy', ['support', 'most_specific', 'bayesian'])
def test_numeric_candidates_are_chosen_as_their_bins_with_the_numeric_range(strategy):
    session = TeachingSession(primitives_config(SIZED))
    session.demonstrate('grip', ball('0.047'), 'd1')
    choice = session.choose('grip', [ball('0.2'), ball('0.05'), ball('xl')], strategy)
    assert choice.chosen_candidate == 1, choice
    size = choice.assignment[2]
    assert (size.name, size.value, size.numeric_range) == ('size', 'm', '[0.03, 0.06)')
    assert [p.numeric_range for p in choice.assignment[:2]] == ['', '']
    compact = session.choose_rows('grip', ['type', 'colour', 'size'],
                                  ['ball', 'green', '0.2', 'ball', 'green', '0.05'], strategy)
    assert compact.chosen_candidate == 1 and compact.assignment == choice.assignment
    without = session.choose('grip', strategy=strategy)
    assert without.assignment[2].numeric_range == SIZE.numeric_range(without.assignment[2].value)


def test_numeric_suggestion_candidates_are_ranked_as_their_bins():
    numeric, named = TeachingSession(primitives_config(SIZED)), \
        TeachingSession(primitives_config(SIZED))
    numeric.demonstrate('grip', ball('0.047'), 'd1')
    named.demonstrate('grip', ball('m'), 'd1')
    assert numeric.suggest('grip', [ball('0.2'), ball('0.07', 'red')]) == \
        named.suggest('grip', [ball('xl'), ball('l', 'red')])


@pytest.mark.parametrize('text, reason', [
    ('wide', 'not_in_bins'), ('nan', 'not_a_finite_number'), ('-inf', 'not_a_finite_number')])
def test_a_refused_number_changes_nothing_anywhere(text, reason):
    session = TeachingSession(primitives_config(SIZED))
    session.demonstrate('grip', ball('0.047'), 'd1')
    before = session.report('grip')
    for attempt in (lambda: session.demonstrate('grip', ball(text), 'd2'),
                    lambda: session.give_feedback('grip', ball(text), False, 'f1'),
                    lambda: session.choose('grip', [ball('m'), ball(text)]),
                    lambda: session.suggest('grip', [ball(text)]),
                    lambda: session.explain('grip', 3, ball(text))):
        with pytest.raises(LfdError) as refused:
            attempt()
        assert refused.value.reason == reason
        assert session.report('grip') == before
    assert session.refused[reason] == 5


def test_the_journal_holds_bin_names_and_replays_without_bins(tmp_path):
    path = tmp_path / 'journal.sqlite3'
    with Journal(path) as journal:
        session = TeachingSession(primitives_config(SIZED), journal)
        session.demonstrate('grip', ball('0.047'), 'd1')
        session.give_feedback('grip', ball('0.2', 'red'), False, 'f1')
        expected = session.report('grip')
    with Journal(path) as journal:
        assert [dict(e.event.payload['parameters'])['size'] for e in journal.entries()] == [
            'm', 'xl']
    with Journal(path) as journal:   # the bins are not part of what replay depends on
        replayed = TeachingSession(primitives_config(unbinned()), journal)
        assert replayed.replayed == 2
        assert replayed.report('grip').ambiguity == expected.ambiguity
