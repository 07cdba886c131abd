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

"""The posterior report (factors, or the exact programme with negatives) against exact sums."""

from collections import Counter
from itertools import product
import math
from pathlib import Path
import struct

from hypothesis import given, settings, strategies as st
from lfd_ambiguity.core import (CartesianSpace, CartSet, DemonstrationError, ExplicitFamily,
                                IntentionLearner, load_params_file, PowerSetFamily, Primitive,
                                primitives_config, ValueSet)
from lfd_ambiguity.core.acting.explanations import cartesian_phrase, explain
from lfd_ambiguity.core.bayes.member_weights import (MAX_GRID_CELLS, no_weight, pool,
                                                     PosteriorUnavailable, value_set_too_large)
from lfd_ambiguity.core.bayes.posterior import Observations, Posterior
from lfd_ambiguity.core.bayes.posterior_factors import PosteriorFactors
from lfd_ambiguity.core.bayes.power_set_sums import noisy_power_set, SMALL_FREE
from lfd_ambiguity.core.bayes.preference import Preference
import oracles
from oracles import drawn_cartesian_space
import pytest

CONFIG = Path(__file__).resolve().parents[2] / 'config'
#: Agreement asked of a float against the exact sums (float rounding of log-space sums).
TOLERANCE = 1e-9


def _close(a: float, b: float) -> bool:
    """Tell whether a reported float agrees with the exact value (nan and inf included)."""
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == b or math.isclose(a, b, rel_tol=TOLERANCE, abs_tol=TOLERANCE)


class Taught:
    """What a learner accepted: the oracle's view of its demonstrations and feedback."""

    def __init__(self, primitive: Primitive, space: CartesianSpace,
                 preference: Preference) -> None:
        self.primitive, self.space, self.preference = primitive, space, preference
        self.relevant = [preference.relevance(p) for p in primitive.parameters]
        self.reset()

    def reset(self) -> None:
        """Forget everything, as the learner does on a reset."""
        self.demonstrations: list[tuple] = []
        self.confirmed: set = set()
        self.negatives: set = set()

    def refuses(self, kind: str, instance: tuple) -> bool:
        """Tell whether the learner must refuse this event (it contradicts earlier ones)."""
        if kind in ('demo', 'right'):
            return instance in self.negatives
        if kind == 'wrong':
            return instance not in self.negatives and (
                instance in self.demonstrations or instance in self.confirmed)
        return False

    def apply(self, kind: str, instance: tuple) -> None:
        """Record an accepted event."""
        if kind == 'demo':
            self.demonstrations.append(instance)
        elif kind == 'right':
            self.confirmed.add(instance)
        elif kind == 'wrong':
            self.negatives.add(instance)
        else:
            self.reset()

    def truth(self) -> oracles.Truth:
        """Return the exact posterior of what was accepted."""
        return oracles.exact_posterior(self.space, self.relevant, self.preference.noise,
                                       self.demonstrations, self.confirmed, self.negatives)

    def weight(self, members) -> float:
        """Return the exact weight of one hypothesis (0 if it breaks the feedback)."""
        if any(not all(v in m for v, m in zip(x, members)) for x in self.confirmed) or any(
                all(v in m for v, m in zip(n, members)) for n in self.negatives):
            return 0
        return oracles.hypothesis_weight(self.space, self.relevant, self.preference.noise,
                                         self.demonstrations, members)


def assert_exact_summary(summary, taught: Taught, truth: oracles.Truth) -> None:
    """Check a posterior summary: evidence, entropy, and a most probable hypothesis."""
    assert _close(summary.log_evidence, math.log(truth.evidence))
    assert _close(summary.entropy_bits, truth.entropy_bits), (summary.entropy_bits, truth)
    assert _close(summary.effective_hypotheses, 2.0 ** truth.entropy_bits)
    assert summary.most_probable is not None, 'a posterior with weight has a most probable one'
    weight = taught.weight(summary.most_probable)
    assert weight >= truth.heaviest * (1 - TOLERANCE), (summary.most_probable, truth)
    assert _close(summary.most_probable_probability, truth.probability(weight))


def assert_exact_report(learner: IntentionLearner, taught: Taught) -> None:
    """Check the learner's posterior report against the exact sums of what it accepted."""
    report = learner.report().posterior
    truth = taught.truth()
    if not truth.evidence:
        assert (report.available, report.note) == (False, str(no_weight(learner.primitive.name)))
        assert (report.most_probable, math.isnan(report.entropy_bits)) == ('', True)
        return
    assert (report.available, report.note) == (True, '')
    summary = learner.posterior().summary()    # the members behind the reported phrase
    assert_exact_summary(summary, taught, truth)
    assert report.most_probable == cartesian_phrase(
        learner.primitive, summary.most_probable, learner.preference.noun_parameter,
        [c.family for c in learner.initial_space.cart_sets])
    for name in ('entropy_bits', 'effective_hypotheses', 'most_probable_probability'):
        assert getattr(report, name) == getattr(summary, name), name
    # Among equally probable hypotheses the report names the one an explanation lists first.
    first = explain(learner.posterior(), 1).hypotheses[0]
    assert first.phrase == report.most_probable
    assert _close(first.probability, report.most_probable_probability)


@st.composite
def cartesian_cases(draw):
    """Draw a Cartesian primitive (mixed families, sometimes a big power set) and a bias."""
    k = draw(st.integers(1, 4))
    # Now and then a power set with more than 64 free values (the NumPy grid's side).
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
def test_learner_report_is_the_exact_posterior_after_every_event(data):
    primitive, space, preference = data.draw(cartesian_cases())
    learner = IntentionLearner(primitive, space, preference=preference)
    taught = Taught(primitive, space, preference)
    assert_exact_report(learner, taught)
    for kind, instance in data.draw(event_sequences(primitive)):
        refused = taught.refuses(kind, instance)
        assert _apply(learner, kind, instance) == (not refused)
        if not refused:
            taught.apply(kind, instance)
        assert_exact_report(learner, taught)


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_factors_give_the_normaliser_entropy_and_top_hypothesis(data):
    primitive, space, preference = data.draw(cartesian_cases())
    factors = PosteriorFactors(primitive, space, preference)
    taught = Taught(primitive, space, preference)
    for kind, instance in data.draw(event_sequences(primitive, 10)):
        if kind == 'right':
            factors.confirm(instance)
            taught.apply('right', instance)
        else:
            factors.demonstrate(instance)
            taught.apply('demo', instance)
    truth = taught.truth()
    if not truth.evidence:
        with pytest.raises(PosteriorUnavailable) as refused:
            factors.summary()
        assert str(refused.value) == str(no_weight(primitive.name))
        return
    summary = factors.summary()
    assert_exact_summary(summary, taught, truth)
    # Ties as an explanation of the same observations breaks them.
    posterior = Posterior(primitive, space, preference, Observations(
        dict(Counter(taught.demonstrations)), frozenset(taught.confirmed)))
    first = explain(posterior, 1).hypotheses[0]
    assert first.phrase == cartesian_phrase(primitive, summary.most_probable,
                                            preference.noun_parameter,
                                            [c.family for c in space.cart_sets])
    assert _close(first.probability, summary.most_probable_probability)


def _steady_cycle(primitive: Primitive) -> list[list[tuple[str, str]]]:
    longest = max(len(v) for v in primitive.value_sets)
    return [[(v.parameter, v.values[k % len(v)]) for v in primitive.value_sets]
            for k in range(longest)]


@pytest.mark.parametrize('name', ['grip', 'section3', 'mixed_cart_sets', 'two_primitives'])
def test_configured_streams_are_the_exact_posterior(name):
    for config in primitives_config(load_params_file(str(CONFIG / f'{name}.yaml'))).values():
        learner = config.learner()
        taught = Taught(config.primitive, config.initial_space, config.preference)
        cycle = _steady_cycle(config.primitive)
        for step in range(4 * len(cycle) + 3):
            pairs = cycle[step % len(cycle)]
            taught.apply('demo', learner.demonstrate(pairs))
            assert_exact_report(learner, taught)
            # Without noise only a collapsed space (no consistent hypothesis) has no posterior.
            report = learner.report()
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
def test_refusals_name_their_reason(explicit):
    # A value set past the posterior's limit.
    primitive, space, preference = _power_set_primitive(20_001, 0.0)
    learner = IntentionLearner(primitive, space, preference=preference)
    report = learner.report().posterior
    assert not report.available
    assert report.note == str(value_set_too_large('grip'))
    with pytest.raises(PosteriorUnavailable, match='a value set is too large'):
        learner.posterior()
    # 200 noisy demonstrations over 20 000 values pass the grid limit; with explicit cubes and
    # balls both confirmed, the first parameter has no weight left and is what is reported.
    primitive, space, preference = _power_set_primitive(20_000, 0.1, explicit)
    learner = IntentionLearner(primitive, space, preference=preference)
    learner.feedback([('type', 'cube'), ('colour', 'v0')], True)
    learner.feedback([('type', 'ball'), ('colour', 'v0')], True)
    for j in range(200):
        learner.demonstrate([('type', 'cube'), ('colour', f'v{1 + j % 3}')])
    report = learner.report().posterior
    assert not report.available
    assert ('no hypothesis is consistent' in report.note) == explicit
    assert report.note == (str(no_weight('grip')) if explicit else (
        f'200 noisy demonstrations over 20000 values exceed the posterior grid limit '
        f'({MAX_GRID_CELLS} cells)'))
    with pytest.raises(PosteriorUnavailable) as refused:
        learner.posterior().summary()
    assert str(refused.value) == report.note


def test_big_noise_free_power_set_is_the_exact_posterior():
    # More than 64 free values: a Posterior's weights sum a NumPy grid, the factors a size row.
    primitive, space, preference = _power_set_primitive(500, 0.0)
    learner = IntentionLearner(primitive, space, preference=preference)
    taught = Taught(primitive, space, preference)
    for instance in product(('cube', 'ball'), ('v3', 'v1', 'v3', 'v7')):
        taught.apply('demo', learner.demonstrate(list(zip(('type', 'colour'), instance))))
        assert_exact_report(learner, taught)
    assert learner.report().posterior.most_probable == 'grip a v1, v3 or v7 object'


@pytest.mark.parametrize('shown', [3, 12])
def test_noisy_power_set_in_python_and_on_the_grid(shown):
    # 3 demonstrated colours: exact subset counts in plain Python; 12: too many, the NumPy grid.
    primitive, space, preference = _power_set_primitive(30, 0.1)
    learner = IntentionLearner(primitive, space, preference=preference)
    taught = Taught(primitive, space, preference)
    for step in range(3 * shown):
        pairs = [('type', ('cube', 'ball')[step % 2]), ('colour', f'v{step % shown}')]
        taught.apply('demo', learner.demonstrate(pairs))
        assert_exact_report(learner, taught)
    colour = learner._factors.factors[1]
    free = primitive.value_sets[1].ordered(colour.counts)
    in_python = noisy_power_set(30, 0.5, 0.1, colour.counts, frozenset(), free, lambda extra: ())
    assert (in_python is None) == (shown > SMALL_FREE)


def _pooled_by_the_general_sums(terms) -> tuple[float, float]:
    """Pool's sums over any number of live cells: the top, the scaled shares, their sums."""
    live = [t for t in terms if t[0] > -math.inf]
    top = max(t[0] for t in live)
    scaled = [math.exp(t[0] - top) for t in live]
    total = sum(scaled)
    return top + math.log(total), sum(s * t[1] for s, t in zip(scaled, live)) / total


@settings(max_examples=500, deadline=None)
@given(st.floats(-1e6, 0.0) | st.sampled_from([0.0, -0.0]),
       st.floats(-1e3, 1e3) | st.sampled_from([0.0, -0.0]),
       st.lists(st.floats(-1e6, 0.0), max_size=3))
def test_one_live_cell_pools_to_the_same_bits_as_the_general_sums(log_w, log_count, dead):
    # A saturated power set has one live cell: pool's short path must give the same floats.
    terms = [(-math.inf, x) for x in dead[:1]] + [(log_count + log_w, log_w)] + [
        (-math.inf, x) for x in dead[1:]]
    pooled = pool(terms)
    assert struct.pack('<2d', pooled.log_total, pooled.mean_log) == struct.pack(
        '<2d', *_pooled_by_the_general_sums(terms))


def test_a_kept_posterior_copies_the_factors_and_equals_one_replayed_from_its_observations():
    primitive = Primitive('grip', (ValueSet('type', ('cube', 'ball', 'cone')),
                                   ValueSet('colour', tuple(f'c{k}' for k in range(300)))))
    space = CartesianSpace(primitive, tuple(CartSet(PowerSetFamily(v))
                                            for v in primitive.value_sets))
    for noise in (0.0, 0.1):
        learner = IntentionLearner(primitive, space, preference=Preference(noise))
        learner.demonstrate([('type', 'cube'), ('colour', 'c1')])
        learner.demonstrate([('type', 'ball'), ('colour', 'c1')])
        learner.feedback([('type', 'cone'), ('colour', 'c2')], True)
        kept = learner.posterior()
        observations = Observations(dict(learner.demonstrated), learner.confirmed)
        candidates = [('cube', 'c1'), ('cone', 'c7'), ('ball', 'c2')]
        before = (kept.normaliser, [kept.total(x) for x in candidates], kept.top(2))
        assert kept.factors is not learner._factors
        learner.demonstrate([('type', 'cone'), ('colour', 'c9')])     # moves the learner's
        replayed = Posterior(primitive, space, learner.preference, observations)
        assert kept.normaliser == replayed.normaliser == before[0]
        assert [kept.total(x) for x in candidates] == [replayed.total(x) for x in candidates]
        assert [kept.total(x) for x in candidates] == before[1]
        assert kept.top(2) == replayed.top(2) == before[2]
        assert [f.counts for f in kept.factors.factors] == [
            f.counts for f in replayed.factors.factors]
        # The prior tables are one per (family, prior, noise): shared, never rebuilt.
        assert kept.factors.factors[1]._template is replayed.factors.factors[1]._template
