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

"""The per-parameter posterior report (fast path) against the general Posterior path."""

from collections import Counter
from itertools import product
import math
from pathlib import Path

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import (CartesianSpace, CartSet, DemonstrationError, ExplicitFamily,
                                IntentionLearner, load_params_file, PowerSetFamily, Primitive,
                                primitives_config, ValueSet)
from lfd_ambiguity.core.acting.explanations import explain
from lfd_ambiguity.core.bayes.posterior import Observations, Posterior, PosteriorUnavailable
from lfd_ambiguity.core.bayes.posterior_factors import PosteriorFactors
from lfd_ambiguity.core.bayes.power_set_sums import noisy_power_set, SMALL_FREE
from lfd_ambiguity.core.bayes.preference import Preference
from oracles import drawn_cartesian_space
import pytest

CONFIG = Path(__file__).resolve().parents[2] / 'config'


def _close(a: float, b: float) -> bool:
    """Tell whether two reported floats agree to float rounding (nan and inf included)."""
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == b or math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)


def assert_same_report(fast, general):
    """Check two posterior reports: same availability, note, phrase and numbers."""
    assert (fast.available, fast.note, fast.most_probable) == (
        general.available, general.note, general.most_probable)
    for name in ('entropy_bits', 'effective_hypotheses', 'most_probable_probability'):
        assert _close(getattr(fast, name), getattr(general, name)), (
            name, getattr(fast, name), getattr(general, name))


@st.composite
def cartesian_cases(draw):
    """Draw a Cartesian primitive (mixed families, sometimes a big power set) and a bias."""
    k = draw(st.integers(1, 4))
    # Now and then a power set with more than 64 free values (the general path's NumPy grid).
    sizes = [draw(st.integers(66, 80)) if draw(st.integers(0, 9)) == 0 else draw(
        st.integers(1, 5)) for _ in range(k)]
    value_sets = tuple(ValueSet(f'p{i}', tuple(f'v{i}_{j}' for j in range(n)))
                       for i, n in enumerate(sizes))
    primitive = Primitive('grip', value_sets)
    space = drawn_cartesian_space(draw, primitive, max_members=6, power_set_above=5)
    relevant = {p: draw(st.sampled_from([0.1, 0.5, 0.9])) for p in primitive.parameters
                if draw(st.booleans())}
    noise = draw(st.sampled_from([0.0, 0.0, 0.05, 0.3]))
    noun = draw(st.sampled_from(['', *primitive.parameters]))
    return primitive, space, Preference(noise, relevant, noun)


@st.composite
def event_sequences(draw, primitive: Primitive, steps: int = 14):
    """Draw demonstrations from a small pool (so they repeat), some verdicts, some resets."""
    values = [v.values for v in primitive.value_sets]
    pool = draw(st.lists(st.tuples(*(st.sampled_from(v) for v in values)), min_size=1,
                         max_size=4))
    kinds = st.sampled_from(['demo'] * 6 + ['right', 'wrong', 'reset'])
    return [(draw(kinds), draw(st.sampled_from(pool))) for _ in range(draw(st.integers(0, steps)))]


def _apply(learner: IntentionLearner, kind: str, instance: tuple) -> bool:
    """Apply one event; False when the learner refuses it (nothing changed)."""
    pairs = list(zip(learner.primitive.parameters, instance))
    try:
        if kind == 'demo':
            learner.demonstrate(pairs)
        elif kind == 'reset':
            learner.reset()
        else:
            learner.feedback(pairs, kind == 'right')
    except DemonstrationError:
        return False
    return True


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_learner_report_is_the_general_path_after_every_event(data):
    primitive, space, preference = data.draw(cartesian_cases())
    fast = IntentionLearner(primitive, space, preference=preference)
    general = IntentionLearner(primitive, space, preference=preference,
                               factored_posterior=False)
    assert_same_report(fast.report().posterior, general.report().posterior)
    for kind, instance in data.draw(event_sequences(primitive)):
        assert _apply(fast, kind, instance) == _apply(general, kind, instance)
        assert_same_report(fast.report().posterior, general.report().posterior)


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_factors_give_the_normaliser_entropy_and_top_hypothesis(data):
    primitive, space, preference = data.draw(cartesian_cases())
    factors = PosteriorFactors(primitive, space, preference)
    demonstrated: Counter = Counter()
    confirmed: set = set()
    for kind, instance in data.draw(event_sequences(primitive, 10)):
        if kind == 'right':
            factors.confirm(instance)
            confirmed.add(instance)
        else:
            factors.demonstrate(instance)
            demonstrated[instance] += 1
    posterior = Posterior(primitive, space, preference,
                          Observations(dict(demonstrated), frozenset(confirmed)))
    try:
        log_z = posterior.normaliser.log_total
    except PosteriorUnavailable as error:
        with pytest.raises(PosteriorUnavailable) as refused:
            factors.summary()
        assert str(refused.value) == str(error)
        return
    summary = factors.summary()
    assert _close(summary.log_evidence, log_z)
    assert _close(summary.entropy_bits, posterior.entropy_bits())
    assert _close(summary.effective_hypotheses, posterior.effective_hypotheses())
    top = explain(posterior, 1).hypotheses
    assert top, 'a posterior with weight has a most probable hypothesis'
    assert summary.most_probable == top[0].phrase
    assert _close(summary.most_probable_probability, top[0].probability)


def _steady_cycle(primitive: Primitive) -> list[list[tuple[str, str]]]:
    longest = max(len(v) for v in primitive.value_sets)
    return [[(v.parameter, v.values[k % len(v)]) for v in primitive.value_sets]
            for k in range(longest)]


@pytest.mark.parametrize('name', ['grip', 'section3', 'mixed_cart_sets', 'two_primitives'])
def test_configured_streams_match_the_general_path(name):
    for config in primitives_config(load_params_file(str(CONFIG / f'{name}.yaml'))).values():
        fast = config.learner()
        general = IntentionLearner(config.primitive, config.initial_space,
                                   preference=config.preference, factored_posterior=False)
        cycle = _steady_cycle(config.primitive)
        for step in range(4 * len(cycle) + 3):
            pairs = cycle[step % len(cycle)]
            fast.demonstrate(pairs)
            general.demonstrate(pairs)
            assert_same_report(fast.report().posterior, general.report().posterior)
            # Without noise only a collapsed space (no consistent hypothesis) has no posterior.
            report = fast.report()
            assert report.posterior.available == (
                config.preference.noise > 0 or not report.collapsed)


def _power_set_primitive(size: int, noise: float, explicit: bool = False):
    values = tuple(f'v{j}' for j in range(size))
    value_sets = (ValueSet('type', ('cube', 'ball')), ValueSet('colour', values))
    primitive = Primitive('grip', value_sets)
    first = ExplicitFamily(value_sets[0], [['cube'], ['ball']]) if explicit else (
        PowerSetFamily(value_sets[0]))
    space = CartesianSpace(primitive, (CartSet(first), CartSet(PowerSetFamily(value_sets[1]))))
    return primitive, space, Preference(noise, noun_parameter='type')


@pytest.mark.parametrize('explicit', [False, True])
def test_refusals_are_the_general_paths(explicit):
    # A value set past the posterior's limit.
    primitive, space, preference = _power_set_primitive(20_001, 0.0)
    fast = IntentionLearner(primitive, space, preference=preference)
    general = IntentionLearner(primitive, space, preference=preference,
                               factored_posterior=False)
    assert not fast.report().posterior.available
    assert_same_report(fast.report().posterior, general.report().posterior)
    # 200 noisy demonstrations over 20 000 values pass the grid limit; with explicit cubes and
    # balls both confirmed, the first parameter has no weight left and is what is reported.
    primitive, space, preference = _power_set_primitive(20_000, 0.1, explicit)
    learners = [IntentionLearner(primitive, space, preference=preference, factored_posterior=f)
                for f in (True, False)]
    for learner in learners:
        learner.feedback([('type', 'cube'), ('colour', 'v0')], True)
        learner.feedback([('type', 'ball'), ('colour', 'v0')], True)
        for j in range(200):
            learner.demonstrate([('type', 'cube'), ('colour', f'v{1 + j % 3}')])
    fast, general = (learner.report().posterior for learner in learners)
    assert not fast.available
    assert ('no hypothesis is consistent' in fast.note) == explicit
    assert_same_report(fast, general)


def test_big_noise_free_power_set_uses_the_same_sums():
    # More than 64 free values: the general path sums a NumPy grid, the factors a size row.
    primitive, space, preference = _power_set_primitive(500, 0.0)
    fast = IntentionLearner(primitive, space, preference=preference)
    general = IntentionLearner(primitive, space, preference=preference,
                               factored_posterior=False)
    for instance in product(('cube', 'ball'), ('v3', 'v1', 'v3', 'v7')):
        fast.demonstrate(list(zip(('type', 'colour'), instance)))
        general.demonstrate(list(zip(('type', 'colour'), instance)))
        assert_same_report(fast.report().posterior, general.report().posterior)
    assert fast.report().posterior.most_probable == 'grip a v1, v3 or v7 object'


@pytest.mark.parametrize('shown', [3, 12])
def test_noisy_power_set_in_python_and_on_the_grid(shown):
    # 3 demonstrated colours: exact subset counts in plain Python; 12: too many, the NumPy grid.
    primitive, space, preference = _power_set_primitive(30, 0.1)
    fast = IntentionLearner(primitive, space, preference=preference)
    general = IntentionLearner(primitive, space, preference=preference,
                               factored_posterior=False)
    for step in range(3 * shown):
        pairs = [('type', ('cube', 'ball')[step % 2]), ('colour', f'v{step % shown}')]
        fast.demonstrate(pairs)
        general.demonstrate(pairs)
        assert_same_report(fast.report().posterior, general.report().posterior)
    colour = fast._factors.factors[1]
    free = primitive.value_sets[1].ordered(colour.counts)
    in_python = noisy_power_set(30, 0.5, 0.1, colour.counts, frozenset(), free, lambda: ())
    assert (in_python is None) == (shown > SMALL_FREE)
