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

"""After a wrong verdict the search reads members of nearly every value without listing them."""

from itertools import combinations, islice, product
import random

from lfd_ambiguity.core.bayes.member_weights import colex_from_end, Evidence, PowerSetWeights
from lfd_ambiguity.core.bayes.posterior import Observations, Posterior
from lfd_ambiguity.core.bayes.preference import Preference
from lfd_ambiguity.core.feedback.hypothesis_search import best_first, Complement
from lfd_ambiguity.core.spaces.cart_sets import CartSet, PowerSetFamily
from lfd_ambiguity.core.spaces.hypothesis_spaces import CartesianSpace
from lfd_ambiguity.core.spaces.value_sets import Primitive, ValueSet
import pytest


def test_the_left_out_values_come_in_the_order_of_the_combinations_that_leave_them():
    for n in range(9):
        values = tuple(f'v{k}' for k in range(n))
        for excluded in (frozenset(), frozenset(values[:1]), frozenset(values[1::3])):
            anonymous = [v for v in values if v not in excluded]
            for extra in range(len(anonymous) + 1):
                assert list(colex_from_end(values, excluded, len(anonymous) - extra)) == [
                    frozenset(anonymous) - frozenset(c) for c in combinations(anonymous, extra)]


def test_the_left_out_values_are_read_from_the_end_of_v_only_as_far_as_asked():
    read = []

    class Watched(tuple):
        def __reversed__(self):
            for k in range(len(self) - 1, -1, -1):
                read.append(self[k])
                yield self[k]
    values = Watched(f'v{k}' for k in range(10_000))
    first = list(islice(colex_from_end(values, frozenset({'v9999'}), 2), 3))
    assert first == [frozenset({'v9998', 'v9997'}), frozenset({'v9998', 'v9996'}),
                     frozenset({'v9997', 'v9996'})]
    assert len(read) == 4


def _weights(universe: int, counts: dict) -> PowerSetWeights:
    values = tuple(f'v{k}' for k in range(universe))
    return PowerSetWeights(universe, lambda: values, 0.5, Evidence(universe, counts, 0.0))


@pytest.mark.parametrize('universe', [300, 3000])
def test_the_search_stream_is_the_grids_with_members_of_nearly_every_value_as_complements(
        universe, monkeypatch):
    # No demonstration yet: sizes 1 and |V| - 1 weigh alike, so the stream goes to both ends.
    counts, required, forbidden = {}, frozenset({'v0'}), frozenset({'v5'})
    weights = _weights(universe, counts)
    searched = list(islice(weights.search_stream(required, forbidden), 60))
    listed = list(islice(weights.stream(required, forbidden), 60))
    monkeypatch.setattr(PowerSetWeights, '_closed_base', lambda self, r, x: None)   # the grid
    grid = list(islice(_weights(universe, counts).stream(required, forbidden), 60))
    assert [(w, m.listed() if isinstance(m, Complement) else m) for w, m in searched] == listed
    assert listed == grid
    big = [m for _, m in searched if len(m) > universe // 2]
    assert len(big) > 10 and all(isinstance(m, Complement) and len(m.dropped) <= 3 for m in big)
    assert all(isinstance(m, frozenset) for _, m in searched if len(m) <= universe // 2)
    assert all(len(m) == len(n) and 'v0' in m and 'v5' not in m and not forbidden & n
               for (_, m), (_, n) in zip(searched, listed))


def _after_a_wrong_verdict(size: int, parameters: int) -> Posterior:
    primitive = Primitive('grip', tuple(
        ValueSet(f'p{k}', tuple(f'v{j}' for j in range(size))) for k in range(parameters)))
    space = CartesianSpace(primitive, tuple(
        CartSet(PowerSetFamily(v)) for v in primitive.value_sets))
    demonstrated = {('v0',) * parameters: 1}
    return Posterior(primitive, space, Preference(), Observations(
        demonstrated, negatives=frozenset({('v9',) * parameters})))


def test_the_top_hypothesis_after_a_wrong_verdict_lists_only_the_members_it_returns(
        monkeypatch):
    listed = []
    plain = Complement.listed

    def counted(self):
        listed.append(len(self))
        return plain(self)
    monkeypatch.setattr(Complement, 'listed', counted)
    found = _after_a_wrong_verdict(10_000, 3).top(4)
    returned = [m for _, members in found.hypotheses for m in members]
    assert len(listed) == sum(1 for m in returned if 10_000 // 2 < len(m) < 10_000)
    # The same hypotheses and scores as a search over listed members.
    closed = PowerSetWeights._closed_stream
    monkeypatch.setattr(PowerSetWeights, '_closed_stream', lambda self, base, forbidden: (
        (w, plain(m) if isinstance(m, Complement) else m) for w, m in closed(
            self, base, forbidden)))
    assert _after_a_wrong_verdict(10_000, 3).top(4) == found
    assert found.hypotheses and not found.truncated


def test_a_returned_member_of_nearly_every_value_is_listed_as_a_frozenset():
    found = _after_a_wrong_verdict(300, 2).top(40)
    members = [m for _, h in found.hypotheses for m in h]
    assert any(150 < len(m) < 300 for m in members)
    assert all(type(m) is frozenset for m in members)


def _sorted_search(streams: list[list], negatives: list[tuple], limit: int) -> list:
    """Rank every hypothesis by (weight, index) and keep the valid ones: the search's spec."""
    ranked = sorted(product(*(range(len(s)) for s in streams)), key=lambda index: (
        -sum([streams[a][k][0] for a, k in enumerate(index)]), index))
    valid = [index for index in ranked if not any(
        all(n[a] in streams[a][k][1] for a, k in enumerate(index)) for n in negatives)]
    return [(sum([streams[a][k][0] for a, k in enumerate(index)]),
             tuple(streams[a][k][1] for a, k in enumerate(index))) for index in valid[:limit]]


def test_the_search_finds_the_valid_hypotheses_in_weight_then_index_order():
    rng = random.Random(12)
    for _ in range(300):
        axes = rng.randint(1, 3)
        values = [f'v{k}' for k in range(5)]
        streams = []
        for _ in range(axes):
            scores = sorted((rng.choice([-1.0, -1.5, -2.25, -3.0]) for _ in range(
                rng.randint(1, 6))), reverse=True)    # ties on purpose
            streams.append([(s, frozenset(rng.sample(values, rng.randint(1, 5))))
                            for s in scores])
        negatives = [tuple(rng.choice(values) for _ in range(axes))
                     for _ in range(rng.randint(0, 4))]
        limit = rng.randint(1, 5)
        found = best_first([iter(s) for s in streams], negatives, limit)
        assert list(found.hypotheses) == _sorted_search(streams, negatives, limit)
        assert not found.truncated
