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
Posterior weights of an interval family, summed over sizes (never over its n(n + 1)/2 ranges).

A range's weight depends on its size k and on how many demonstrations fall inside it. The
prior is the one an ``explicit`` family listing every range gets: the full range (the
parameter is irrelevant) has 1 - rho, each smaller size rho / (n - 1), shared by its n - k + 1
ranges. For one size the demonstrations inside change only where a range's ends cross a
demonstrated position, so the starts fall into a few runs of equal weight: O(n |W|) runs for
|W| distinct demonstrated values, one per size when every demonstration lies in the required
span (always so without noise).
"""

import math
from typing import Hashable, Iterator, Mapping, Optional, Sequence

import numpy as np

from .member_weights import (Evidence, MAX_GRID_CELLS, Member, MemberWeights, NEG_INF,
                             PosteriorUnavailable, Scored)
from .range_sums import (_FAR, closed_sums, demonstrated_blocks, heaviest_range, MAX_BLOCKS,
                         size_tables, window_pieces)
from ..feedback.semirings import WeightSum
from ..spaces.cart_sets import IntervalFamily

#: Runs (sizes x cuts) below which summing the runs costs less than the closed form.
RUN_CELLS = 4096


class IntervalWeights(MemberWeights):
    """The ranges of an ordered value set, weighed by size and demonstrations inside."""

    def __init__(self, family: IntervalFamily, relevant: float, evidence: Evidence) -> None:
        self.family = family
        self.evidence = evidence
        # The prior and a(k) by size, and the closed forms' pyramids: shared per universe.
        self._tables = size_tables(len(family.value_set), relevant, evidence.noise)
        self._log_prior, self._log_a = self._tables.log_prior, self._tables.log_a
        self._forget()

    def _forget(self) -> None:
        self._last: tuple = (None, None)
        self._sums: dict[tuple, tuple[WeightSum, Optional[float], Optional[tuple]]] = {}
        self._blocks: Optional[tuple] = None
        #: The demonstrated positions and, per neighbours p < q, the queries (q not p, p not q).
        self._steps: Optional[tuple[list[int], list[tuple]]] = None
        #: log M({v}) and its error bound of the demonstrated values, from those steps.
        self._shares: dict[tuple, tuple[float, float]] = {}
        position = self.family.value_set.position
        shown = sorted((position(v), c) for v, c in self.evidence.counts.items())
        self._positions = np.array([p for p, _ in shown], dtype=np.int64)
        self._counts = np.array([c for _, c in shown], dtype=np.int64)
        self._shown_before: Optional[np.ndarray] = None

    def _before(self) -> np.ndarray:
        """Return the demonstrations at positions before i, for i = 0..n (for the runs)."""
        if self._shown_before is None:
            by_position = np.zeros(len(self.family.value_set) + 1, dtype=np.int64)
            np.add.at(by_position, self._positions + 1, self._counts)
            self._shown_before = np.cumsum(by_position)
        return self._shown_before

    def log_prior(self, member: Member) -> float:
        return float(self._log_prior[len(member)])

    def _runs(self, required: Member, forbidden: Member):
        """Return the runs (log weight, size, first start, last start) for (R, X), kept."""
        if self._last[0] != (required, forbidden):
            parts = [self._window_runs(*w) for w in self.family.windows(required, forbidden)]
            runs = tuple(np.concatenate([p[i] for p in parts]) if parts else np.empty(0)
                         for i in range(4))
            live = runs[0] > NEG_INF
            self._last = ((required, forbidden), tuple(r[live] for r in runs))
        return self._last[1]

    def _window_runs(self, first: int, last: int, span):
        """Return the runs of the ranges within first..last holding ``span`` (None: any)."""
        smallest = 1 if span is None else span[1] - span[0] + 1
        sizes = np.arange(smallest, last - first + 2)
        if span is None:
            low, high = np.full_like(sizes, first), last - sizes + 1
        else:
            low = np.maximum(first, span[1] - sizes + 1)
            high = np.minimum(span[0], last - sizes + 1)
        keep = low <= high
        sizes, low, high = sizes[keep], low[keep], high[keep]
        positions = self._positions
        n = self.evidence.n
        if span is not None and (not len(positions) or (
                span[0] <= positions[0] and positions[-1] <= span[1])):
            # Every demonstration lies in the span, so in every range: one run per size.
            inside = np.full_like(sizes, n)
            begins, ends, run_sizes = low, high, sizes
        else:
            # The demonstrations inside change only where an end crosses a demonstrated value.
            if len(sizes) * (2 * len(positions) + 2) > MAX_GRID_CELLS:
                raise PosteriorUnavailable(
                    f'{len(positions)} demonstrated values over {len(self.family.value_set)} '
                    f'ordered values exceed the posterior grid limit ({MAX_GRID_CELLS} cells)')
            cuts = np.concatenate([low[:, None], high[:, None] + 1,
                                   np.broadcast_to(positions + 1, (len(sizes), len(positions))),
                                   positions[None, :] - sizes[:, None] + 1], axis=1)
            cuts = np.sort(np.clip(cuts, low[:, None], high[:, None] + 1), axis=1)
            begins, nexts = cuts[:, :-1], cuts[:, 1:]
            run_sizes = np.broadcast_to(sizes[:, None], begins.shape)
            used = nexts > begins
            begins, ends, run_sizes = begins[used], nexts[used] - 1, run_sizes[used]
            inside = self._before()[begins + run_sizes] - self._before()[begins]
        # As Evidence.log_likelihood and MemberWeights.log_weight, term by term.
        outside = n - inside
        with np.errstate(invalid='ignore'):
            missed = np.where(outside == 0, 0.0, outside * self.evidence._log_b)
        weights = self._log_prior[run_sizes] + (inside * self._log_a[run_sizes] + missed)
        return weights, run_sizes, begins, ends

    def measure(self, required: Member, forbidden: Member) -> WeightSum:
        return self.bounded_measures([(required, forbidden)])[0][0]

    def bounded_measures(self, queries: Sequence[tuple[Member, Member]],
                         windows: Optional[Mapping[tuple, list]] = None
                         ) -> list[tuple[WeightSum, Optional[float]]]:
        """
        Return measure(R, X) of each query and a bound on its log's error (None: no bound).

        Past RUN_CELLS runs, block by block in closed form over sizes (:mod:`range_sums`),
        O(|W|^2 log n) for |W| demonstrated values, every query at once; else, or when that
        bound is not met, over the runs of starts (O(n |W|), float rounding only). ``windows``:
        a query's ``IntervalFamily.windows``, when the caller knows them.
        """
        missing = [q for q in dict.fromkeys(queries) if q not in self._sums]
        if missing:
            closed = self._closed(missing, windows) if self._closed_pays() else [None] * len(
                missing)
            for query, found in zip(missing, closed):
                self._sums[query] = found if found is not None else (
                    self._run_measure(*query), None, None)
        return [self._sums[q][:2] for q in queries]

    def _closed_pays(self) -> bool:
        """Whether the closed form is cheaper than the runs (and small enough to build)."""
        w = len(self._positions)
        return (len(self.family.value_set) * (2 * w + 2) > RUN_CELLS
                and w * (w + 1) // 2 <= MAX_BLOCKS)

    def _closed(self, queries: Sequence[tuple[Member, Member]],
                known: Optional[Mapping[tuple, list]] = None
                ) -> list[Optional[tuple[WeightSum, float, tuple]]]:
        """Return per query the closed-form sum, its bound and its pieces, or None (runs)."""
        if self._blocks is None:
            self._blocks = demonstrated_blocks(self._positions, self._counts)
        known = known or {}
        windows = [(first, last) + ((_FAR, -_FAR) if span is None else span) + (q,)
                   for q, query in enumerate(queries)
                   for first, last, span in (known[query] if query in known
                                             else self.family.windows(*query))]
        if windows:
            columns = window_pieces(self._positions, self._blocks, *np.array(
                windows, dtype=np.int64).T)
        else:
            columns = np.zeros((9, 0), dtype=np.int64)
        found = closed_sums(self._tables, self.evidence.n, columns, columns[8], len(queries))
        if len(queries) == 1:
            return [None if found[0] is None else found[0] + (columns,)]
        return [None if f is None else f + (None,) for f in found]

    def _run_measure(self, required: Member, forbidden: Member) -> WeightSum:
        """Sum the runs of starts (every size, every block of starts): O(n |W|)."""
        weights, _, begins, ends = self._runs(required, forbidden)
        if not len(weights):
            return WeightSum(NEG_INF, 0.0)
        terms = np.log(ends - begins + 1) + weights
        top = terms.max()
        scaled = np.exp(terms - top)
        total = scaled.sum()
        return WeightSum(float(top + math.log(total)), float((scaled * weights).sum() / total))

    def stream(self, required: Member, forbidden: Member) -> Iterator[Scored]:
        # The heaviest range first, from the closed form's pieces when the sum had them (a
        # report reads one member); the runs' full order only if read further.
        self.bounded_measures([(required, forbidden)])
        columns = self._sums[required, forbidden][2]
        if columns is None and self._sums[required, forbidden][1] is not None:
            again = self._closed([(required, forbidden)])[0]    # summed in a batch: again
            columns = None if again is None else again[2]
        first = None
        if columns is not None:
            first = heaviest_range(self._tables, self.evidence.n, columns)
            if first is None:
                return
            log_w, size, start = first
            yield log_w, self.family.member(start, size)
        yield from self._run_stream(required, forbidden, first)

    def _run_stream(self, required: Member, forbidden: Member, skip: Optional[tuple]
                    ) -> Iterator[Scored]:
        """Yield the members by the runs: heaviest first (ties: smaller, then earlier)."""
        weights, sizes, begins, ends = self._runs(required, forbidden)
        if not len(weights):
            return
        # The heaviest runs first, sorted alone; the full order (which starts with the same
        # runs) only if read further. ``skip`` (log weight, size, start): already yielded.
        heaviest = np.flatnonzero(weights == weights.max())
        first = heaviest[np.lexsort((begins[heaviest], sizes[heaviest]))].tolist()
        yield from self._run_members(first, weights, sizes, begins, ends, skip)
        order = np.lexsort((begins, sizes, -weights))[len(first):].tolist()
        yield from self._run_members(order, weights, sizes, begins, ends, skip)

    def _run_members(self, order, weights, sizes, begins, ends, skip: Optional[tuple]
                     ) -> Iterator[Scored]:
        """Yield every member of the runs in ``order``, each run's starts in turn."""
        for k in order:
            log_w, size = float(weights[k]), int(sizes[k])
            for start in range(int(begins[k]), int(ends[k]) + 1):
                if skip is not None and (size, start) == skip[1:]:
                    continue
                yield log_w, self.family.member(start, size)

    def likely_values(self, values: Sequence[Hashable], tolerance: float
                      ) -> Sequence[Hashable]:
        """
        Keep the positions whose share may be the largest, from every position's at once.

        A run of ranges of size k starting at b..e covers position i as often as there are
        starts in [max(b, i - k + 1), min(e, i)]: a trapezoid in i, whose second difference
        is +1 at b and e + k + 1, -1 at e + 1 and b + k. Two cumulative sums of those give
        every position's share in O(runs + n); their rounding is bounded (recursive summation,
        every term >= 0 before the differences) and the bound widens the kept window, so the
        most probable position is always kept. Only the hypotheses holding nothing required
        are weighed here (as an intent's: no value certain).
        """
        n = len(self.family.value_set)
        if len(values) != n or n < 3:
            return values
        kept = self._likely_by_bounds(values, tolerance)
        if kept is not None:
            return kept
        weights, sizes, begins, ends = self._runs(frozenset(), frozenset())
        if not len(weights):
            return values
        top = float(weights.max())
        w = np.exp(weights - top)
        ones = np.concatenate((w, -w, -w, w))
        where = np.concatenate((begins, ends + 1, begins + sizes, ends + sizes + 1))
        second = np.bincount(where, weights=ones, minlength=n + 2)
        first = np.cumsum(second)
        share = np.cumsum(first)[:n]
        # Recursive summation: each sum is off by at most (terms) x eps x (sum of |terms|).
        eps = np.finfo(float).eps
        steps = len(ones) + 2 * (n + 2)
        error = 1.01 * steps * eps * (n * 4 * float(w.sum()) + float(np.abs(first).sum()))
        best = float(share.max())
        # The largest share is at least Z / n (each range holds a value) and at most Z.
        log_best = top + math.log(max(best, 1e-300))
        window = tolerance * max(1.0, abs(log_best) + math.log(n)) * 2 + 1e-12
        keep = np.flatnonzero(share >= best * (1 - window) - 2 * error)
        return [values[k] for k in keep.tolist()]

    def _likely_by_bounds(self, values: Sequence[Hashable], tolerance: float
                          ) -> Optional[Sequence[Hashable]]:
        """
        Keep the demonstrated values that may be the most probable, when no gap can hold one.

        In the gap between two demonstrated positions p < q a value x is in the ranges holding
        p (fewer as x moves away from p: at most those holding p and p + 1), those holding q
        but not p (at most those holding q - 1 and q, not p) and those within the gap (at
        most those holding its centre, not p nor q): three closed-form sums bound the whole
        gap. Every demonstrated value and gap in one batch of sums, with their error bounds;
        None (then every position's share) when a bound is missing or a gap may hold the best.
        """
        if not self._closed_pays() or not len(self._positions):
            return None
        n, named = len(values), self.family.value_set.values
        positions = self._positions.tolist()
        empty: frozenset = frozenset()
        singles = [(frozenset((named[p],)), empty) for p in positions]
        queries, gaps = singles[:1], []
        # Each sum's window (first, last, span), as IntervalFamily.windows has them.
        windows = {singles[0]: [(0, n - 1, (positions[0], positions[0]))]}
        edges = [-1] + positions + [n]
        for left, right in zip(edges, edges[1:]):
            if right - left < 2:
                continue
            first, last = left + 1, right - 1
            centre = (first + last) // 2
            outer = frozenset(named[p] for p in (left, right) if 0 <= p < n)
            parts = [(frozenset((named[centre],)), outer)]
            windows[parts[0]] = [(first, last, (centre, centre))]
            if left >= 0:
                parts.append((frozenset((named[left], named[first])), empty))
                windows[parts[-1]] = [(0, n - 1, (left, first))]
            if right < n:
                parts.append((frozenset((named[last], named[right])),
                              frozenset((named[left],)) if left >= 0 else empty))
                windows[parts[-1]] = [(first, n - 1, (last, right))]
            gaps.append(parts)
            queries += parts
        steps = [((frozenset((named[q],)), frozenset((named[p],))),
                  (frozenset((named[p],)), frozenset((named[q],))))
                 for p, q in zip(positions, positions[1:])]
        for (up, down), p, q in zip(steps, positions, positions[1:]):
            windows[up], windows[down] = [(p + 1, n - 1, (q, q))], [(0, q - 1, (p, p))]
        found = self.bounded_measures(queries + [x for pair in steps for x in pair], windows)
        self._steps = (positions, steps)
        if any(error is None for _, error in found):
            return None
        bounds = {q: (m.log_total, e) for q, (m, e) in zip(queries, found)}
        # Each demonstrated value's share from the first's and the steps between neighbours.
        shares = _shares_by_steps(bounds[singles[0]], found[len(queries):])
        if shares is None:
            return None
        bounds.update(zip(singles, shares))
        self._shares = dict(zip(singles, shares))
        lows = [bounds[q][0] - bounds[q][1] for q in singles]
        log_best = max(lows)
        if log_best == NEG_INF:
            return None
        window = tolerance * max(1.0, abs(log_best) + math.log(n)) * 2 + 1e-12
        threshold = log_best + math.log1p(-window)

        def upper(parts) -> float:
            logs = [bounds[q][0] + bounds[q][1] for q in parts]
            top = max(logs)
            return NEG_INF if top == NEG_INF else top + math.log(sum(
                math.exp(x - top) for x in logs))
        if any(upper(parts) >= threshold for parts in gaps):
            return None
        kept = [p for p, q in zip(positions, singles) if bounds[q][0] + bounds[q][1] >= threshold]
        return [values[p] for p in kept]

    def heaviest_of(self, values: Sequence[Hashable]) -> Optional[int]:
        """
        Return the index of the most probable of ``values`` (the first of equals), or None.

        The ranges holding v outweigh those holding u exactly when the ones holding v but not
        u outweigh the ones holding u but not v: sums far smaller than either mass, so their
        difference is not lost in the mass both share. Between demonstrated values the steps
        from each to the next were summed with the shares (:meth:`likely_values`) and add up;
        other values are set against the first in one batch. Decided only where a difference
        exceeds its error bound; None when a bound is missing or two values may tie (then
        the caller weighs them exactly).
        """
        place = [self.family.value_set.position(v) for v in values]
        if self._steps is not None and set(place) <= set(self._steps[0]):
            return self._heaviest_by_steps(place)
        best, beaten = 0, set()
        while True:
            others = [k for k in range(len(values)) if k != best and k not in beaten]
            single = [frozenset((v,)) for v in values]
            found = self.bounded_measures([(single[k], single[best]) for k in others] + [
                (single[best], single[k]) for k in others])
            heavier = []
            for k, (gained, error_gained), (lost, error_lost) in zip(
                    others, found, found[len(others):]):
                decided = _compare(gained, error_gained, lost, error_lost)
                if decided is None:
                    return None
                if decided > 0 or decided == 0 and k < best:
                    heavier.append(k)
            beaten.update(k for k in others if k not in heavier)
            beaten.add(best)
            if not heavier:
                return best
            best = heavier[0]

    def _heaviest_by_steps(self, place: Sequence[int]) -> Optional[int]:
        """Decide :meth:`heaviest_of` for demonstrated values from the summed steps."""
        positions, steps = self._steps
        found = self.bounded_measures([x for pair in steps for x in pair])
        if any(error is None for _, error in found):
            return None
        pairs = list(zip(found[0::2], found[1::2]))   # M(next) - M(this) = gained - lost
        index = {p: k for k, p in enumerate(positions)}
        best = 0
        for k in range(1, len(place)):
            here, there = index[place[k]], index[place[best]]
            sign = _steps_sign(pairs[min(here, there):max(here, there)])
            if sign is None:
                return None
            if (sign if here > there else -sign) > 0:
                best = k
        return best

    def log_masses(self, values: Sequence[Hashable]) -> list[float]:
        """Return log M({v}) per value: from the steps where :meth:`likely_values` had them."""
        singles = [(frozenset((v,)), frozenset()) for v in values]
        missing = [q for q in singles if q not in self._shares]
        found = dict(zip(missing, self.bounded_measures(missing)))
        return [self._shares[q][0] if q in self._shares else found[q][0].log_total
                for q in singles]


def _shares_by_steps(first: tuple[float, float], steps: Sequence[tuple]
                     ) -> Optional[list[tuple[float, float]]]:
    """
    Return (log M, error bound) of each demonstrated value from the first's and the steps.

    M(next) = M(this) + M(next, not this) - M(this, not next): the steps are sums far below
    the shares, so their rounding (bounded per step) hardly moves the first's bound; None when
    a share is not positive beyond its error.
    """
    scale, error0 = first
    if scale == NEG_INF:
        return None
    share, error = 1.0, math.expm1(error0) + _EPS
    result = [(scale, error0)]
    for (gained, e_gained), (lost, e_lost) in zip(steps[0::2], steps[1::2]):
        a = math.exp(gained.log_total - scale)
        b = math.exp(lost.log_total - scale)
        share += a - b
        error += (a * math.expm1(e_gained + 4 * _EPS) + b * math.expm1(e_lost + 4 * _EPS)
                  + 2 * _TINY + 4 * _EPS * (share + a + b))
        if not share > 2 * error:
            return None
        result.append((scale + math.log(share), 1.01 * error / share + 2 * _EPS))
    return result


def _steps_sign(pairs: Sequence[tuple]) -> Optional[int]:
    """Return the sign of the sum of (gained - lost) over ``pairs`` when bounds decide it."""
    if len(pairs) == 1:
        return _compare(*pairs[0][0], *pairs[0][1])
    logs = [x.log_total for pair in pairs for x, _ in pair]
    scale = max(logs)
    if scale == NEG_INF:
        return 0
    total = error = size = 0.0
    for (gained, e_gained), (lost, e_lost) in pairs:
        if e_gained is None or e_lost is None:
            return None
        a, b = math.exp(gained.log_total - scale), math.exp(lost.log_total - scale)
        total += a - b
        size += a + b
        error += a * math.expm1(e_gained + 4 * _EPS) + b * math.expm1(e_lost + 4 * _EPS)
    error += 2 * len(pairs) * (_TINY + 2 * _EPS * size)
    if abs(total) <= error:
        return None
    return 1 if total > 0 else -1


def _compare(gained: WeightSum, error_gained: Optional[float], lost: WeightSum,
             error_lost: Optional[float]) -> Optional[int]:
    """Return the sign of gained - lost when their bounds decide it (0: both empty), or None."""
    if error_gained is None or error_lost is None:
        return None
    if gained.log_total == lost.log_total == NEG_INF:
        return 0    # neither set has a member: exactly as heavy
    gap = gained.log_total - lost.log_total
    if abs(gap) <= error_gained + error_lost:
        return None
    return 1 if gap > 0 else -1


_EPS = float(np.finfo(float).eps)
_TINY = 2.0 ** -1000
