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

"""
Posterior weights of one parameter's members, summed in closed form (never enumerated).

A member e of a cart set gets the weight w(e) = prior(e) x likelihood(e):

- prior: the wildcard V (the parameter is irrelevant) has 1 - rho, where rho is the prior
  belief that the parameter matters; the other members share rho, uniformly over their sizes
  and then uniformly among members of one size (a family without the wildcard gives them all).
- likelihood (strong sampling with noise eps): each demonstrated value is drawn uniformly from
  e with probability 1 - eps, or uniformly from V (recognition noise) with probability eps, so
  n demonstrations, n_in of them inside e, give ((1 - eps)/|e| + eps/|V|)^n_in (eps/|V|)^(n -
  n_in). With eps = 0 this is the size principle: (1/|e|)^n for e holding every demonstration.

The weight depends on e only through |e| and n_in, so for the power set the sum over members
containing R and avoiding X is a binomial sum over sizes, with a subset-sum table over the few
demonstrated values: polynomial in |V| and n, never 2^|V|. The small families (H'', H''',
explicit lists) are weighed in :mod:`member_lists`.
"""

from abc import ABC, abstractmethod
from collections import OrderedDict
from functools import lru_cache
from itertools import combinations, islice
import math
from typing import Any, Callable, Hashable, Iterator, Mapping, Optional, Sequence, TypeVar

import numpy as np

from .size_sums import log_factorial_table, noise_free_size_sum
from .tail_sums import avoiding_size_sum
from ..errors import LfdError
from ..feedback.hypothesis_search import Complement, listed
from ..feedback.semirings import WeightSum

Member = frozenset[Hashable]
Scored = tuple[float, Member]
NEG_INF = -math.inf
_new = object.__new__
_T = TypeVar('_T')
#: Largest value set (or instance space, for Ĥ) whose binomial sums the posterior runs.
POSTERIOR_MAX_UNIVERSE = 20_000
#: Most (count inside, size) cells one power-set sum may hold (memory bound, 8 bytes each).
MAX_GRID_CELLS = 4_000_000
#: Up to this many free values, a noise-free power-set sum runs in plain Python.
SMALL_ROW = 64


class PosteriorUnavailable(LfdError):
    """No posterior can be given: no hypothesis has weight, or the sums would be too large."""

    def __init__(self, message: str) -> None:
        super().__init__(message, 'posterior_unavailable')


def value_set_too_large(primitive: str) -> PosteriorUnavailable:
    """Return the refusal for a value set past POSTERIOR_MAX_UNIVERSE."""
    return PosteriorUnavailable(f'{primitive}: a value set is too large for the posterior '
                                f'(limit {POSTERIOR_MAX_UNIVERSE})')


def no_weight(primitive: str) -> PosteriorUnavailable:
    """Return the refusal for a state in which no hypothesis has posterior weight."""
    return PosteriorUnavailable(
        f'{primitive}: no hypothesis is consistent with the demonstrations and feedback '
        '(set a noise rate > 0 to tolerate an inconsistent demonstration)')


def log_comb(n: int, k: int) -> float:
    """Return log C(n, k) (float; exact enough for weights, never used for counts)."""
    return math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1)


def pool(terms: Sequence[tuple[float, float]]) -> WeightSum:
    """Sum terms (log of count x weight, log weight): total mass and mass-weighted mean log."""
    live = [t for t in terms if t[0] > NEG_INF]
    if not live:
        return WeightSum(NEG_INF, 0.0)
    if len(live) == 1:   # one live cell (a saturated power set): the sums below, unrolled
        top, log_w = live[0]
        scale = math.exp(top - top)
        total = 0.0 + scale
        return WeightSum(top + math.log(total), (0.0 + scale * log_w) / total)
    top = max(t[0] for t in live)
    scaled = [math.exp(t[0] - top) for t in live]
    total = sum(scaled)
    return WeightSum(top + math.log(total),
                     sum(s * t[1] for s, t in zip(scaled, live)) / total)


class Evidence:
    """The demonstrations seen on one parameter: value counts, their total, the noise rate."""

    def __init__(self, universe: int, counts: Mapping[Hashable, int], noise: float) -> None:
        self.universe = universe
        self.counts = {v: c for v, c in counts.items() if c > 0}
        self.n = sum(self.counts.values())
        self.noise = noise
        self._log_b = math.log(noise / universe) if noise > 0 else NEG_INF

    def log_likelihood(self, size: int, inside: int) -> float:
        """Log-likelihood of the demonstrations for a member of ``size`` holding ``inside``."""
        outside = self.n - inside
        if outside and self.noise == 0:
            return NEG_INF
        log_a = math.log((1 - self.noise) / size + self.noise / self.universe)
        return inside * log_a + (outside * self._log_b if outside else 0.0)

    def inside(self, member: Member) -> int:
        """How many demonstrations fall inside ``member``."""
        return sum(c for v, c in self.counts.items() if v in member)


def shallow_copy(obj: _T) -> _T:
    """Return a new ``type(obj)`` holding ``obj``'s attributes: copy.copy without its protocol."""
    copied = _new(type(obj))
    copied.__dict__.update(obj.__dict__)
    return copied


class MemberWeights(ABC):
    """The weighted members of one parameter's cart set."""

    evidence: Evidence

    @abstractmethod
    def log_prior(self, member: Member) -> float:
        """Log prior of one member."""

    def log_weight(self, member: Member) -> float:
        """Log of prior x likelihood of one member."""
        return self.log_prior(member) + self.evidence.log_likelihood(
            len(member), self.evidence.inside(member))

    @abstractmethod
    def measure(self, required: Member, forbidden: Member) -> WeightSum:
        """Total weight (and mean log weight) of the members containing R and avoiding X."""

    @abstractmethod
    def stream(self, required: Member, forbidden: Member) -> Iterator[Scored]:
        """Those members, heaviest first, each with its log weight."""

    def search_stream(self, required: Member, forbidden: Member
                      ) -> Iterator[tuple[float, 'Member | Complement']]:
        """As :meth:`stream`, but a member of nearly every value may come as a Complement."""
        return self.stream(required, forbidden)

    def likely_values(self, values: Sequence[Hashable], tolerance: float
                      ) -> Sequence[Hashable]:
        """
        Return, in order, the ``values`` whose share may be the largest (all, by default).

        A family that can bound every value's share at once keeps those whose log share may
        lie within ``tolerance`` x max(1, |log share|) of the largest, so an intent measures
        only them.
        """
        return values

    def log_masses(self, values: Sequence[Hashable]) -> list[float]:
        """Return log M({v}) per value: the total weight of the members holding it."""
        return [self.measure(frozenset((v,)), frozenset()).log_total for v in values]

    def heaviest_of(self, values: Sequence[Hashable]) -> Optional[int]:
        """
        Return the index of the most probable of ``values`` where bounded sums decide it.

        None when they do not (by default: the caller then weighs them exactly).
        """
        return None

    def with_evidence(self, evidence: Evidence) -> 'MemberWeights':
        """Weigh the same members by new evidence (same universe and noise), sharing the prior."""
        assert evidence.noise == self.evidence.noise and evidence.universe == (
            self.evidence.universe), 'the prior tables depend on the universe and the noise'
        weighed = shallow_copy(self)
        weighed.evidence = evidence
        weighed._forget()
        return weighed

    def _forget(self) -> None:
        """Drop what was derived from the evidence (nothing, unless a subclass caches)."""


class PowerSetWeights(MemberWeights):
    """
    All non-empty subsets of a value set, weighted by size and demonstrated count.

    ``relevant`` is rho (the wildcard V gets 1 - rho, each other size rho / (|V| - 1)); None
    gives every size the same mass (the unrestricted space). Sums run over a (demonstrated
    count, size) grid in NumPy: O(|W| n |V|) for |W| distinct demonstrated values that are free
    to be in or out, never over members.
    """

    def __init__(self, universe: int, values: Callable[[], Sequence[Hashable]],
                 relevant: Optional[float], evidence: Evidence) -> None:
        self.universe = universe
        self._values = values
        self._relevant = relevant
        self.evidence = evidence
        self._log_prior, self._log_a = size_arrays(universe, relevant, evidence.noise)
        self._forget()

    def _forget(self) -> None:
        self._measures: dict[tuple, WeightSum] = {}
        self._last_grid: tuple = (None, None)

    def log_prior(self, member: Member) -> float:
        return float(self._log_prior[len(member)])

    def _grid(self, required: Member, forbidden: Member):
        """Log member counts and log weights over (count inside c, size s), with the layout."""
        key = (required, forbidden)
        if self._last_grid[0] != key:   # keep one: a report measures, then streams, the same
            self._last_grid = (key, self._compute_grid(required, forbidden))
        return self._last_grid[1]

    def _compute_grid(self, required: Member, forbidden: Member):
        counts = self.evidence.counts
        n = self.evidence.n
        if required & forbidden or (self.evidence.noise == 0 and any(
                v in forbidden for v in counts)):
            return None
        if self.evidence.noise == 0:
            required = required | frozenset(counts)
        free = tuple(sorted(counts[v] for v in counts if v not in required
                            and v not in forbidden))
        s0 = len(required)
        c0 = sum(counts.get(v, 0) for v in required)
        others = self.universe - len(required) - len(forbidden) - len(free)
        check_grid(n, c0, self.universe)
        subsets = _log_subset_table(free, n - c0)
        log_fact = log_factorials(others)
        log_choose = log_fact[others] - log_fact - log_fact[::-1]
        log_count = np.full((n - c0 + 1, self.universe + 1), -math.inf)
        for t in range(len(free) + 1):
            window = log_count[:, s0 + t:s0 + t + others + 1]
            np.logaddexp(window, subsets[t][:, None] + log_choose[None, :], out=window)
        log_count[:, 0] = -math.inf     # the empty set is no member
        inside = c0 + np.arange(n - c0 + 1)[:, None]
        outside = n - inside
        log_b = self.evidence._log_b
        with np.errstate(invalid='ignore'):
            miss = np.where(outside == 0, 0.0, outside * log_b)
        log_weight = self._log_prior[None, :] + inside * self._log_a[None, :] + miss
        return log_count, log_weight, (required, free, s0, others, subsets)

    def measure(self, required: Member, forbidden: Member) -> WeightSum:
        if required & forbidden:
            return WeightSum(NEG_INF, 0.0)
        # Values no demonstration names are interchangeable: only how many are in or out counts.
        counted = self.evidence.counts.keys()
        key = (frozenset(v for v in required if v in counted),
               frozenset(v for v in forbidden if v in counted),
               sum(1 for v in required if v not in counted),
               sum(1 for v in forbidden if v not in counted))
        cached = self._measures.get(key)
        if cached is None:
            cached = self._measures[key] = self._measure(required, forbidden)
        return cached

    def _sizes(self, required: Member, forbidden: Member):
        """
        Without noise: (base, others, [(size, log count, log weight)]), else None.

        Every member then holds R and all demonstrated values, so only its size varies: a
        short row summed in plain Python (cheaper than NumPy for the few sizes of a small set).
        """
        if self.evidence.noise != 0:
            return None
        counts = self.evidence.counts
        if required & forbidden or any(v in forbidden for v in counts):
            return required, 0, []
        base = required | frozenset(counts)
        others = self.universe - len(base) - len(forbidden)
        if others > SMALL_ROW:
            return None
        n = self.evidence.n
        return base, others, [(size, lc, lp + n * la) for size, lc, lp, la in noise_free_row(
            self.universe, self._relevant, len(base), others)]

    def _closed_base(self, required: Member, forbidden: Member) -> Optional[Member]:
        """Return the values every member holds when only its size varies (past SMALL_ROW)."""
        counts = self.evidence.counts
        if self.evidence.noise != 0 or required & forbidden or any(
                v in forbidden for v in counts):
            return None
        base = required | frozenset(counts)
        return base if self.universe - len(base) - len(forbidden) > SMALL_ROW else None

    def _measure(self, required: Member, forbidden: Member) -> WeightSum:
        small = self._sizes(required, forbidden)
        if small is not None:
            return pool([(lc + lw, lw) for _, lc, lw in small[2]])
        base = self._closed_base(required, forbidden)
        if base is not None and self._relevant is not None:
            summed = noise_free_size_sum(self.universe, self._relevant, len(base),
                                         self.evidence.n) if not forbidden else (
                avoiding_size_sum(self.universe, self._relevant, len(base), len(forbidden),
                                  self.evidence.n))
            if summed is not None:
                return summed
        if self.evidence.noise > 0 and not forbidden and not required & forbidden:
            summed = self._noisy_by_size(required)
            if summed is not None:
                return summed
        grid = self._grid(required, forbidden)
        if grid is None:
            return WeightSum(NEG_INF, 0.0)
        log_count, log_weight, _ = grid
        terms = log_count + log_weight
        live = np.isfinite(terms)
        if not live.any():
            return WeightSum(NEG_INF, 0.0)
        top = terms[live].max()
        scaled = np.exp(terms[live] - top)
        total = scaled.sum()
        return WeightSum(float(top + math.log(total)),
                         float((scaled * log_weight[live]).sum() / total))

    def _noisy_by_size(self, required: Member) -> Optional[WeightSum]:
        """Sum the noisy members holding R by size, without the grid (None: sum the grid)."""
        # Imported here: noisy_sums builds on this module's size tables.
        from .noisy_sums import noisy_by_size
        found = noisy_by_size(self.universe, self._relevant, self.evidence.noise,
                              self.evidence.counts, required)
        return None if found is None else found[0]

    def _sizes_by_weight(self, base: Member, forbidden: int = 0) -> Iterator[tuple[int, float]]:
        """
        Yield the sizes from |base| to |V| - x heaviest first (ties: the smaller), lazily.

        Without noise log w is convex in the size below |V| (-log C(N, s) and -n log s both
        are), so it falls from both ends of the range: merging the two ends orders it, and
        the wildcard |V| joins where its weight falls (none avoids x > 0 forbidden values).
        """
        n = self.evidence.n
        log_prior, log_a = self._log_prior, self._log_a

        def weight(size: int) -> float:
            return float(log_prior[size]) + n * float(log_a[size])
        low, high = max(len(base), 1), self.universe - max(1, forbidden)
        wildcard: Optional[float] = None if forbidden else weight(self.universe)
        while low <= high or wildcard is not None:
            left = weight(low) if low <= high else NEG_INF
            right = weight(high) if low < high else NEG_INF
            best = max(left, right)
            if wildcard is not None and (wildcard > best or low > high):
                yield self.universe, wildcard
                wildcard = None
            elif left >= right:
                yield low, left
                low += 1
            else:
                yield high, right
                high -= 1

    def _closed_stream(self, base: Member, forbidden: Member
                       ) -> Iterator[tuple[float, 'Member | Complement']]:
        """
        Yield the members holding ``base``, avoiding ``forbidden``, heaviest first, lazily.

        A member holding more of the anonymous values than it leaves out comes as a
        Complement, its left-out values read from the end of V: O(|base| + |left out|) each.
        """
        values = self._values()
        excluded = base | forbidden if forbidden else base
        for size, log_w in self._sizes_by_weight(base, len(forbidden)):
            if log_w == NEG_INF:
                return
            extra = size - len(base)
            left_out = len(values) - len(excluded) - extra
            if extra == 0:
                yield log_w, base
            elif size == self.universe:
                yield log_w, every_value(values)
            elif left_out < extra:
                # combinations(anonymous, extra) in order, each as the values it leaves out.
                whole = every_value(values)
                for dropped in colex_from_end(values, excluded, left_out):
                    yield log_w, Complement(whole, forbidden | dropped)
            elif extra == 1:
                for v in values:
                    if v not in excluded:
                        yield log_w, base | {v}
            else:
                # V is read only as far as the stream is, unless a member holds much of it.
                anonymous = (v for v in values if v not in excluded)
                picks = combinations(list(anonymous), extra) if 3 * extra > len(values) else (
                    lazy_combinations(anonymous, extra))
                for picked in picks:
                    yield log_w, base | frozenset(picked)

    def stream(self, required: Member, forbidden: Member) -> Iterator[Scored]:
        for log_w, member in self.search_stream(required, forbidden):
            yield log_w, listed(member)

    def search_stream(self, required: Member, forbidden: Member
                      ) -> Iterator[tuple[float, 'Member | Complement']]:
        base = self._closed_base(required, forbidden)
        if base is not None:
            yield from self._closed_stream(base, forbidden)
            return
        small = self._sizes(required, forbidden)
        if small is not None:
            base, others, row = small
            excluded = base | forbidden
            anonymous = [v for v in self._values() if v not in excluded] if others else []
            for size, _, log_w in sorted(row, key=lambda r: (-r[2], r[0])):
                for extra in combinations(anonymous, size - len(base)):
                    yield log_w, base | frozenset(extra)
            return
        grid = self._grid(required, forbidden)
        if grid is None:
            return
        log_count, log_weight, (base, free, s0, others, subsets) = grid
        counts = self.evidence.counts
        live = np.isfinite(log_count + log_weight)
        cs, ss = np.nonzero(live)
        weights = log_weight[cs, ss]
        values = self._values()
        demonstrated = [v for v in values if v in counts and v not in base
                        and v not in forbidden]
        demonstrated_counts = tuple(counts[v] for v in demonstrated)
        anonymous: Optional[list] = None
        for k in _descending(weights, ss, cs):
            c, size, log_w = int(cs[k]), int(ss[k]), float(weights[k])
            for t in range(len(free) + 1):
                j = size - s0 - t
                if not 0 <= j <= others or subsets[t][c] == NEG_INF:
                    continue
                if anonymous is None and j:
                    excluded = base | forbidden | set(demonstrated)
                    anonymous = [v for v in values if v not in excluded]
                for picked in subsets_summing(tuple(demonstrated), demonstrated_counts, t, c):
                    for extra in combinations(anonymous or (), j):
                        yield log_w, base | frozenset(picked) | frozenset(extra)


def colex_from_end(values: Sequence[Hashable], excluded: Member, r: int) -> Iterator[Member]:
    """
    Yield what each of combinations(A, |A| - r) leaves out, in its order, reading A lazily.

    A is ``values`` without ``excluded``. Lexicographic order of the combinations is colex
    order of the left-out r-sets counted from the end of A, so V is read from its end only as
    far as the left-out values reach.
    """
    source = (v for v in reversed(values) if v not in excluded)
    items = list(islice(source, r))
    if len(items) < r:
        return
    index = list(range(r))
    yield frozenset(items)
    while r:
        # The lowest position that can move up one (the top one needs one more value read).
        i = next((i for i in range(r - 1) if index[i] + 1 < index[i + 1]), r - 1)
        if i == r - 1 and index[i] + 1 >= len(items):
            items.extend(islice(source, 1))
            if index[i] + 1 >= len(items):
                return
        index[i] += 1
        index[:i] = range(i)
        yield frozenset(map(items.__getitem__, index))


def lazy_combinations(source: Iterator[Hashable], r: int) -> Iterator[tuple]:
    """Yield the r-combinations of ``source`` in itertools.combinations order, read lazily."""
    items = list(islice(source, r))
    if r < 1 or len(items) < r:
        return
    index = list(range(r))
    yield tuple(items)
    while True:
        # The rightmost position that can move on with room for the ones after it.
        for i in reversed(range(r)):
            need = index[i] + r - i
            if need >= len(items):
                items.extend(islice(source, need + 1 - len(items)))
            if need < len(items):
                break
        else:
            return
        index[i] += 1
        for k in range(i + 1, r):
            index[k] = index[k - 1] + 1
        yield tuple(map(items.__getitem__, index))


#: Per value sequence (by identity; the sequence is kept so its id stays unique): the sequence
#: and what was derived from it (all of it as one member, each value's position); the most
#: recently used PER_VALUES_KEPT sequences (Ĥ lists its instances anew per posterior).
_PER_VALUES: 'OrderedDict[int, tuple[Sequence[Hashable], dict]]' = OrderedDict()
PER_VALUES_KEPT = 128


def _derived(values: Sequence[Hashable], what: str, build: Callable) -> Any:
    kept = _PER_VALUES.get(id(values))
    if kept is None or kept[0] is not values:
        kept = _PER_VALUES[id(values)] = (values, {})
        while len(_PER_VALUES) > PER_VALUES_KEPT:
            _PER_VALUES.popitem(last=False)
    _PER_VALUES.move_to_end(id(values))
    if what not in kept[1]:
        kept[1][what] = build(values)
    return kept[1][what]


def every_value(values: Sequence[Hashable]) -> Member:
    """Return all of ``values`` as one member, built once per value sequence."""
    return _derived(values, 'all', frozenset)


def value_positions(values: Sequence[Hashable]) -> Mapping[Hashable, int]:
    """Return each value's position in ``values``, built once per value sequence."""
    return _derived(values, 'positions', lambda vs: {v: k for k, v in enumerate(vs)})


def check_grid(n: int, inside: int, universe: int) -> None:
    """Refuse a (count inside, size) grid past MAX_GRID_CELLS (``inside`` counts are given)."""
    if (n - inside + 1) * (universe + 1) > MAX_GRID_CELLS:
        raise PosteriorUnavailable(
            f'{n} noisy demonstrations over {universe} values exceed the posterior grid limit '
            f'({MAX_GRID_CELLS} cells)')


@lru_cache(maxsize=1024)
def noise_free_row(universe: int, relevant: Optional[float], base: int, others: int
                   ) -> tuple[tuple[int, float, float, float], ...]:
    """(size, log C(others, j), log prior, log a) of the sizes base + j > 0, j = 0..others."""
    log_prior, log_a = size_arrays(universe, relevant, 0.0)
    return tuple((base + j, log_comb(others, j), float(log_prior[base + j]),
                  float(log_a[base + j])) for j in range(others + 1) if base + j)


@lru_cache(maxsize=64)
def size_arrays(universe: int, relevant: Optional[float], noise: float):
    """Log prior of one member of each size, and log((1 - eps)/s + eps/|V|), by size."""
    sizes = np.arange(universe + 1)
    log_fact = log_factorials(universe)
    size_prior = np.empty(universe + 1)
    size_prior[0] = -math.inf
    if relevant is None or universe == 1:
        size_prior[1:] = -math.log(universe)
    else:
        size_prior[1:universe] = math.log(relevant) - math.log(universe - 1)
        size_prior[universe] = math.log(1 - relevant)
    log_prior = size_prior - (log_fact[universe] - log_fact - log_fact[::-1])
    with np.errstate(divide='ignore'):
        log_a = np.log((1 - noise) / np.maximum(sizes, 1) + noise / universe)
    log_a[0] = 0.0    # size 0 is no member: its prior is -inf
    log_prior.flags.writeable = False
    log_a.flags.writeable = False
    return log_prior, log_a


def _descending(weights: np.ndarray, sizes: np.ndarray, inside: np.ndarray) -> Iterator[int]:
    """Yield indices by weight (heaviest first; ties: smaller size, fewer inside), lazily."""
    remaining = np.arange(len(weights))
    batch = 16
    while remaining.size:
        k = min(batch, remaining.size)
        values = weights[remaining]
        threshold = np.partition(values, remaining.size - k)[remaining.size - k]
        take = remaining[values >= threshold]
        yield from take[np.lexsort((inside[take], sizes[take], -weights[take]))].tolist()
        remaining = remaining[values < threshold]
        batch *= 4


def log_factorials(n: int) -> np.ndarray:
    """
    Return log k! for k = 0..n, each to a few ulps (size_sums' lgamma table, cached).

    Not a cumulative sum of logs: at n = 10^4 that drifts by tens of ulps of log n!, which a sum
    over sizes with most of its mass past a few hundred values carries into log Z.
    """
    return log_factorial_table(n)


@lru_cache(maxsize=256)
def _log_subset_table(counts: tuple[int, ...], most: int) -> np.ndarray:
    """L[t, c] = log of the number of t-subsets of positions whose counts sum to c (c <= most)."""
    table = np.full((len(counts) + 1, most + 1), -math.inf)
    table[0, 0] = 0.0
    for count in counts:
        shifted = np.full_like(table, -math.inf)
        shifted[1:, count:] = table[:-1, :most + 1 - count]
        table = np.logaddexp(table, shifted)
    return table


def subsets_summing(values: tuple, counts: tuple[int, ...], size: int, total: int
                    ) -> Iterator[tuple]:
    """Subsets of ``values`` of ``size`` whose counts sum to ``total``, in value order."""
    if size == 0:
        if total == 0:
            yield ()
        return
    for k in range(len(values) - size + 1):
        if counts[k] <= total:
            for rest in subsets_summing(values[k + 1:], counts[k + 1:], size - 1,
                                        total - counts[k]):
                yield (values[k],) + rest
