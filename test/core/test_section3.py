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

"""Section 3 of the paper: the four spaces over 144 instances, and Figure 2's sequence."""

from itertools import combinations, product
from pathlib import Path

from lfd_ambiguity.core import load_params_file, primitives_config
from lfd_ambiguity.core.recordings.demonstration_sources import from_script
from lfd_ambiguity.core.recordings.replay import PAPER_SPACES, replay, with_space
import pytest

CONFIG = Path(__file__).resolve().parents[2] / 'config'
SECTION3 = load_params_file(str(CONFIG / 'section3.yaml'))
FIGURE2 = from_script(str(CONFIG / 'figure2_demonstrations.yaml'))
V = (('cube', 'ball'), ('red', 'green', 'blue'), ('s', 'm', 'l', 'xl'), tuple('abcdef'))


def learner(space: str):
    return primitives_config(with_space(SECTION3, space))['grip'].learner()


def test_value_sets_are_the_papers():
    primitive = primitives_config(SECTION3)['grip'].primitive
    assert tuple(v.values for v in primitive.value_sets) == V
    assert primitive.instance_space_size == 144


@pytest.mark.parametrize('space, initial', [
    ('unrestricted', 2 ** 144 - 1), ('power_set', 19845), ('value_or_wildcard', 420),
    ('singletons', 144)])
def test_initial_ambiguity_is_exactly_the_papers(space, initial):
    ambiguity = learner(space).report().ambiguity
    assert ambiguity.value == initial
    assert ambiguity.decimal() == str(initial)
    assert not ambiguity.collapsed


def test_papers_example_hypotheses_are_in_their_spaces():
    h_prime = learner('power_set').space
    assert set(h_prime.cart_sets[1].members()) >= {frozenset({'red', 'blue'})}
    assert len(set(h_prime.cart_sets[2].members())) == 15    # C_3 as listed in Section 3
    assert len(set(h_prime.cart_sets[3].members())) == 63    # "all 63 combinations"
    h_second = learner('value_or_wildcard').space
    assert [len(set(c.members())) for c in h_second.cart_sets] == [3, 4, 5, 7]


def test_unrestricted_halves_exactly_for_each_new_instance_and_stays_for_a_repeat():
    grip = learner('unrestricted')
    previous = grip.report().ambiguity.value
    seen = set()
    sequence = [d.parameters for d in FIGURE2]
    sequence[4:4] = [sequence[1], sequence[1]]                 # two repeats in the middle
    for pairs in sequence:
        instance = grip.demonstrate(pairs)
        current = grip.report().ambiguity.value
        if instance in seen:
            assert current == previous
        elif not seen:
            assert current == (previous + 1) // 2 == 2 ** 143   # 2^144 - 1 is odd
        else:
            assert current * 2 == previous
        seen.add(instance)
        previous = current
    assert previous == 2 ** (144 - len(seen))


def test_singleton_space_drops_to_one_after_any_single_demonstration():
    for instance in product(*V):                                # all 144 instances
        grip = learner('singletons')
        grip.demonstrate(dict(zip(('type', 'colour', 'size', 'label'), instance)))
        assert grip.report().ambiguity.value == 1
        (hypothesis,) = product(*(c.members() for c in grip.space.cart_sets))
        assert tuple(next(iter(e)) for e in hypothesis) == instance


#: Figure 2 with the default sequence, derived by hand from the closed forms (see the comment
#: in config/figure2_demonstrations.yaml).
EXPECTED_FIGURE2 = {
    'unrestricted': [2 ** 144 - 1] + [2 ** (144 - j) for j in range(1, 13)],
    'power_set': [19845, 2048, 512, 128, 64, 32, 16, 8, 8, 8, 8, 8, 8],
    'value_or_wildcard': [420, 16, 4, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2],
    'singletons': [144, 1] + [0] * 11,
}


def test_figure2_sequence_gives_the_documented_numbers():
    assert len(FIGURE2) == 12
    assert len({d.parameters for d in FIGURE2}) == 12          # every instance is new
    result = replay(SECTION3, FIGURE2, PAPER_SPACES)
    assert not result.refusals
    for space, expected in EXPECTED_FIGURE2.items():
        series = result.series('grip', space)
        assert [r.step for r in series] == list(range(13))
        assert [r.report.ambiguity.value for r in series] == expected


def test_figure2_cartesian_curves_equal_definition_8_elimination_over_h0():
    families = {
        'power_set': lambda vs: [frozenset(c) for n in range(1, len(vs) + 1)
                                 for c in combinations(vs, n)],
        'value_or_wildcard': lambda vs: [frozenset((v,)) for v in vs] + [frozenset(vs)],
        'singletons': lambda vs: [frozenset((v,)) for v in vs]}
    result = replay(SECTION3, FIGURE2, tuple(families))
    for space, family in families.items():
        hypotheses = set(product(*(family(vs) for vs in V)))   # 19845, 420 and 144 of them
        sizes = [len(hypotheses)]
        for demonstration in FIGURE2:
            d = tuple(dict(demonstration.parameters)[p]
                      for p in ('type', 'colour', 'size', 'label'))
            hypotheses = {h for h in hypotheses if all(x in e for x, e in zip(d, h))}
            sizes.append(len(hypotheses))
        assert [r.report.ambiguity.value for r in result.series('grip', space)] == sizes
