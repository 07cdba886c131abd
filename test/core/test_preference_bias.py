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

"""The paper's open problem solved by preference bias; explanations; config of priors."""

import math

from lfd_ambiguity.core import ConfigError, LfdError, primitives_config, TeachingSession
from lfd_ambiguity.core.acting.explanations import ParameterSet, phrase
import pytest

COLOURS = ['green'] + [f'colour{k}' for k in range(99)]


def hundred_colours(space: str = 'value_or_wildcard', **extra) -> TeachingSession:
    config = {'primitives': ['grip'], 'grip': {
        'space': space, 'parameters': ['type', 'colour'], **extra,
        'type': {'values': ['cube', 'ball']}, 'colour': {'values': COLOURS}}}
    return TeachingSession(primitives_config(config))


def test_green_balls_are_learned_as_green_ball_under_h_double_prime():
    session = hundred_colours()
    trajectory = []
    for _ in range(6):
        report = session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
        trajectory.append(report.posterior.most_probable_probability)
    # The paper's count cannot move: (ball or ?) x (green or ?) stays 4 for ever ...
    assert report.ambiguity.value == 4
    # ... but the size principle does: after one demonstration the four are equally likely,
    # after six "grip a green ball" has most of the mass.
    assert trajectory[0] == pytest.approx(0.25)
    assert all(b > a for a, b in zip(trajectory, trajectory[1:]))
    assert report.posterior.most_probable == 'grip a green ball'
    assert report.posterior.most_probable_probability > 0.95
    top = session.explain('grip', 4).hypotheses
    assert [h.phrase for h in top][:2] == ['grip a green ball', 'grip a green object']
    assert sum(h.probability for h in top) == pytest.approx(1.0)
    # The 99 other colours are ruled out by preference, not by the count.
    answer = session.choose('grip', [[('type', 'ball'), ('colour', 'colour7')],
                                     [('type', 'ball'), ('colour', 'green')]], 'bayesian')
    assert answer.chosen_candidate == 1 and answer.ranking.confidence[0] < 0.01


def test_varied_values_are_learned_as_irrelevant():
    session = hundred_colours(noise=0.05)
    for colour in COLOURS[:6]:
        report = session.demonstrate('grip', [('type', 'ball'), ('colour', colour)])
    assert report.posterior.most_probable == 'grip a ball of any colour'
    assert report.posterior.most_probable_probability > 0.95
    sets = session.explain('grip', 1).hypotheses[0].parameter_sets
    assert [(s.name, s.wildcard) for s in sets] == [('type', False), ('colour', True)]


def test_noise_keeps_one_odd_demonstration_from_collapsing_everything():
    strict, tolerant = hundred_colours('singletons'), hundred_colours('singletons', noise=0.05)
    for session in (strict, tolerant):
        for _ in range(5):
            session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
        report = session.demonstrate('grip', [('type', 'ball'), ('colour', 'colour3')])
        assert report.collapsed     # the paper's count: H''' has no hypothesis left
    assert not strict.report('grip').posterior.available
    assert 'noise rate' in strict.report('grip').posterior.note
    assert not strict.choose('grip', strategy='bayesian').success
    posterior = tolerant.report('grip').posterior
    assert posterior.available and posterior.most_probable == 'grip a green ball'
    assert posterior.most_probable_probability > 0.99
    answer = tolerant.choose('grip', strategy='bayesian')
    assert answer.success and [p.value for p in answer.assignment] == ['ball', 'green']


def test_prior_relevance_moves_the_first_guess():
    config = {'primitives': ['grip'], 'grip': {
        'space': 'value_or_wildcard', 'parameters': ['type', 'colour'],
        'type': {'values': ['cube', 'ball'], 'prior_relevant': 0.99},
        'colour': {'values': COLOURS, 'prior_relevant': 0.01}}}
    session = TeachingSession(primitives_config(config))
    report = session.demonstrate('grip', [('type', 'ball'), ('colour', 'green')])
    assert report.posterior.most_probable == 'grip a ball of any colour'


def test_entropy_and_effective_hypotheses_are_published_with_the_count():
    session = hundred_colours('power_set')
    report = session.report('grip')
    assert report.posterior.available
    assert report.posterior.effective_hypotheses == pytest.approx(
        2 ** report.posterior.entropy_bits)
    assert report.posterior.entropy_bits < report.ambiguity.log2
    unrestricted = hundred_colours('unrestricted').report('grip')     # 200 instances
    assert unrestricted.posterior.available
    assert 100 < unrestricted.posterior.entropy_bits < unrestricted.ambiguity.log2 == 200
    config = {'primitives': ['grip'], 'grip': {
        'space': 'unrestricted', 'parameters': ['type', 'colour'],
        'type': {'values': [f't{k}' for k in range(20)]}, 'colour': {'values': COLOURS}}}
    huge = TeachingSession(primitives_config(config)).report('grip').posterior
    assert huge.entropy_bits > 1024 and math.isinf(huge.effective_hypotheses)


@pytest.mark.parametrize('sets, expected', [
    ([('type', ('ball',), False), ('colour', ('red', 'green', 'blue'), True)],
     'grip a ball of any colour'),
    ([('type', ('cube',), False), ('colour', ('green', 'blue'), False)],
     'grip a green or blue cube'),
    ([('type', ('cube', 'ball'), True), ('colour', ('green',), False)], 'grip a green object'),
    ([('type', ('cube', 'ball'), True), ('colour', ('red', 'green', 'blue'), True)],
     'grip an object of any type and colour'),
    ([('type', ('ball',), False), ('colour', ('red',), False), ('size', ('s', 'm'), False),
      ('x', ('a',), True)], 'grip a red ball with size s or m of any x'),
])
def test_phrases_read_like_the_paper(sets, expected):
    from lfd_ambiguity.core import Primitive, ValueSet
    primitive = Primitive('grip', tuple(ValueSet(n, ('a', 'b')) for n, _, _ in sets))
    assert phrase(primitive, [ParameterSet(*s) for s in sets], 'type') == expected


def test_explanations_never_enumerate_the_power_set():
    session = hundred_colours('power_set')
    for colour in ('green', 'colour1'):
        session.demonstrate('grip', [('type', 'ball'), ('colour', colour)])
    top = session.explain('grip', 5)
    assert len(top.hypotheses) == 5 and not top.truncated
    probabilities = [h.probability for h in top.hypotheses]
    assert probabilities == sorted(probabilities, reverse=True)
    assert session.report('grip').ambiguity.value == 2 * 2 ** 98


@pytest.mark.parametrize('mutate, reason', [
    (lambda c: c['grip'].update(noise=1.0), 'out_of_range'),
    (lambda c: c['grip'].update(noise='high'), 'bad_type'),
    (lambda c: c['grip']['colour'].update(prior_relevant=0.0), 'out_of_range'),
    (lambda c: c['grip'].update(noun_parameter='shape'), 'unknown_parameter'),
])
def test_bad_preference_settings_are_refused(grip_config, mutate, reason):
    mutate(grip_config)
    with pytest.raises(ConfigError) as raised:
        primitives_config(grip_config)
    assert raised.value.reason == reason


def test_unknown_strategy_is_refused_by_name(grip_config):
    session = TeachingSession(primitives_config(grip_config))
    with pytest.raises(LfdError) as raised:
        session.choose('grip', strategy='greedy')
    assert raised.value.reason == 'unknown_strategy' and "'greedy'" in str(raised.value)
    with pytest.raises(ConfigError):
        TeachingSession(primitives_config(grip_config), choose_strategy='greedy')
    assert session.refused['unknown_strategy'] == 1


def test_feedback_too_interlocked_to_count_is_refused_without_change():
    values = {p: {'values': [f'{p}{k}' for k in range(24)]} for p in ('a', 'b', 'c')}
    config = {'primitives': ['grip'], 'grip': {'space': 'power_set',
                                               'parameters': ['a', 'b', 'c'], **values}}
    session = TeachingSession(primitives_config(config))
    refused = None
    for k in range(24):
        before = session.report('grip')
        try:
            session.feedback('grip', [('a', f'a{k}'), ('b', f'b{k}'), ('c', f'c{k}')], False)
        except LfdError as error:
            refused = error
            break
    assert refused is not None and refused.reason == 'too_complex'
    assert session.report('grip') == before and before.negatives == k
