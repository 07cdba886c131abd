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

"""Brute-force oracles: enumerate every hypothesis of a small space and count or weigh it."""

from itertools import chain, combinations, product
from math import comb, log2, prod
from typing import Iterable, Optional, Sequence

from hypothesis import strategies as st
from lfd_ambiguity.core import (CartesianSpace, CartSet, ExplicitFamily, FAMILIES, Primitive,
                                UnrestrictedSpace)

Hypothesis = tuple[frozenset, ...]


def drawn_cartesian_space(draw, primitive: Primitive, max_members: int,
                          power_set_above: Optional[int] = None) -> CartesianSpace:
    """Draw a family per parameter (explicit ones with random members) for hypothesis tests."""
    families = []
    for v in primitive.value_sets:
        kind = draw(st.sampled_from(sorted(FAMILIES) + ['explicit']))
        if power_set_above is not None and len(v) > power_set_above:
            kind = 'power_set'
        if kind == 'explicit':
            members = draw(st.lists(st.sets(st.sampled_from(v.values), min_size=1),
                                    min_size=1, max_size=max_members, unique_by=frozenset))
            families.append(ExplicitFamily(v, [sorted(m) for m in members]))
        else:
            families.append(FAMILIES[kind](v))
    return CartesianSpace(primitive, tuple(CartSet(f) for f in families))


def subsets(values: Sequence) -> Iterable[frozenset]:
    """Yield every non-empty subset."""
    return (frozenset(c) for c in chain.from_iterable(
        combinations(values, r) for r in range(1, len(values) + 1)))


def initial_members(space) -> list[list[frozenset]]:
    """List each initial cart set (Cartesian), or the subsets of I (unrestricted)."""
    if isinstance(space, UnrestrictedSpace):
        instances = list(product(*(v.values for v in space.primitive.value_sets)))
        return [list(subsets(instances))]
    return [list(c.family.members_containing(frozenset())) for c in space.cart_sets]


def all_instances(space) -> list[tuple]:
    """List the instance space in value-set order."""
    return list(product(*(v.values for v in space.primitive.value_sets)))


def contains(space, hypothesis: Hypothesis, instance: tuple) -> bool:
    """Tell whether a hypothesis contains an instance."""
    if isinstance(space, UnrestrictedSpace):
        return instance in hypothesis[0]
    return all(v in e for v, e in zip(instance, hypothesis))


def hypotheses(space, positives: Iterable[tuple] = (),
               negatives: Iterable[tuple] = ()) -> list[Hypothesis]:
    """List every hypothesis of the initial space with all positives and no negative."""
    positives, negatives = list(positives), list(negatives)
    return [h for h in product(*initial_members(space))
            if all(contains(space, h, x) for x in positives)
            and not any(contains(space, h, n) for n in negatives)]


def member_prior(members: list[frozenset], member: frozenset, universe: int,
                 relevant: float) -> float:
    """Return the documented prior: wildcard 1-rho, the rest uniform over sizes, members."""
    wildcard = [m for m in members if len(m) == universe]
    others = [m for m in members if len(m) != universe]
    if not others:
        return 1.0
    rest = relevant if wildcard else 1.0
    if len(member) == universe:
        return 1 - relevant
    sizes = {len(m) for m in others}
    same = sum(1 for m in others if len(m) == len(member))
    return rest / len(sizes) / same


def weights(space, relevant: Sequence[float], noise: float, demonstrations: Sequence[tuple],
            confirmed: Iterable[tuple] = (), negatives: Iterable[tuple] = ()
            ) -> dict[Hypothesis, float]:
    """Weigh every hypothesis (unnormalised), straight from the generative model."""
    members = initial_members(space)
    confirmed, negatives = list(confirmed), list(negatives)
    result = {}
    unrestricted = isinstance(space, UnrestrictedSpace)
    if unrestricted:
        size_i = space.primitive.instance_space_size
    for h in product(*members):
        if not all(contains(space, h, x) for x in confirmed):
            continue
        if any(contains(space, h, n) for n in negatives):
            continue
        if unrestricted:
            e = h[0]
            w = (1 / size_i) / comb(size_i, len(e))
            for x in demonstrations:
                w *= (1 - noise) * (x in e) / len(e) + noise / size_i
        else:
            w = 1.0
            for k, e in enumerate(h):
                universe = len(space.cart_sets[k].family.value_set)
                w *= member_prior(members[k], e, universe, relevant[k])
                for x in demonstrations:
                    w *= (1 - noise) * (x[k] in e) / len(e) + noise / universe
        if w > 0:
            result[h] = w
    return result


def entropy_bits(weights_by_h: dict) -> float:
    """Return the entropy of the normalised weights, in bits."""
    total = sum(weights_by_h.values())
    return -sum(w / total * log2(w / total) for w in weights_by_h.values() if w > 0)


def predictive(space, weights_by_h: dict, instance: tuple) -> float:
    """Return the posterior probability that the intention contains ``instance``."""
    total = sum(weights_by_h.values())
    return sum(w for h, w in weights_by_h.items() if contains(space, h, instance)) / total


def size_of(space, hypothesis: Hypothesis) -> int:
    """Count the instances in a hypothesis."""
    return len(hypothesis[0]) if isinstance(space, UnrestrictedSpace) else prod(
        len(e) for e in hypothesis)


def smallest(space, candidates: list[Hypothesis]) -> Optional[Hypothesis]:
    """Return the smallest hypothesis (fewest instances), or None."""
    return min(candidates, key=lambda h: size_of(space, h)) if candidates else None


__all__ = ['CartesianSpace', 'Primitive', 'contains', 'entropy_bits', 'hypotheses',
           'initial_members', 'predictive', 'size_of', 'smallest', 'subsets', 'weights']
