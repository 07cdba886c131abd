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
Benchmark of the core (not a test): prints two ratios, each against a baseline run alongside.

1. Algorithm 1 (per-demonstration update + exact ambiguity) against Definition 8 explicit
   elimination over the enumerated H' of Section 3 (19 845 hypotheses). Target >= 1000x.
2. Algorithm 1 update + exact ambiguity with the power-set family at |V| = 10 against
   |V| = 10^4 (same primitive shape, same demonstrations). Target <= 2x. 2b: the same for the
   interval family over 10 and 10^4 ordered values.

For information it also prints 50 parameters of 10^4 values (3.), and (4.) the report published
after each demonstration (exact count, cart sets and the posterior from its per-parameter
factors) for the configured primitives, grip and Section 3 first.

5. The full path of one demonstration of a new value: validation, Algorithm 1, the report with
   the posterior and the node's message fill (lfd_ambiguity.node.conversion, journal off), at
   |V| = 10 and 10^4 (4 parameters) and at 50 parameters of 10^4 values; choose ``bayesian``
   with 3 candidates on the same states; the exact decimal of an ambiguity of 10^6 digits after
   one demonstration. These print the lines a checker reads (goals: ratio <= 3, 50 x 10^4 <=
   2000 us, decimal <= 50 ms). Beside them (round 6), 50 parameters of 50 distinct sizes
   10^4 + i with the noise-free results forgotten before each call: what a parameter costs
   when it shares no sum with another.
7. The cases issue 12 left (round 4): the same full path and the intent after it, at |V| = 10
   and 10^4, for a noisy power set with more than 8 distinct demonstrated values, the interval
   family with noise, and every report after a wrong verdict (lines "<case> ratio ...").
   7b. The report after negatives at its worst (round 6): one demonstration after 15 negatives
   forming a matching over 18 x 18 values, noise-free and noisy (lines "negatives report ...").

8. The sums behind 7, one parameter at |V| = 10 against 10^4 (issue 12, round 5): the noisy
   power-set measure (eps 0.05; 12 demonstrations over 9 values, then 60 over 9) and the
   noise-free measure of the members avoiding one forbidden value (after a wrong verdict),
   each from fresh evidence, the last also with its kept sums dropped before each call
   ("not kept": a new demonstration count) (lines "<sum> ratio |V|=10^4 / |V|=10: <x>").

Timings are medians of many repeats, the compared cases interleaved so load on a shared
machine hits both alike. Run: ``make bench-core`` (or python benchmarks/bench_core.py).
"""

from dataclasses import replace
import gc
from itertools import combinations, product
import math
import os
from pathlib import Path
import platform
import statistics
import sys
import time
from typing import Any, Callable, Optional

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from lfd_ambiguity.core import (Ambiguity, CartesianSpace, CartSet,  # noqa: E402
                                CartSetFamily, IntentionLearner, load_params_file,
                                PowerSetFamily, Primitive, primitives_config, ValueSet)
from lfd_ambiguity.core.bayes.preference import Preference  # noqa: E402
from lfd_ambiguity.core.recordings.demonstration_sources import from_script  # noqa: E402
from lfd_ambiguity.core.spaces.cart_sets import IntervalFamily  # noqa: E402

from benchmarks.machine import cpu_model  # noqa: E402, I100

REPO = Path(__file__).resolve().parent.parent
REPEATS = int(os.environ.get('BENCH_REPEATS', '41'))


def machine() -> str:
    """Describe the machine: cores and CPU model, for the record."""
    return (f'{os.cpu_count()} CPUs (nproc), {cpu_model() or "unknown CPU"}; '
            f'Python {platform.python_version()}; load average {os.getloadavg()[0]:.2f}')


def interleaved(cases: dict[str, Callable[[], int]], repeats: int = REPEATS,
                sample_seconds: float = 0.02) -> dict[str, float]:
    """
    Return the median seconds per operation of each case (each call returns its op count).

    Each sample loops a case for about ``sample_seconds`` (so a cold cache after the other
    case is amortised), and the cases alternate sample by sample, so load on a shared machine
    hits all of them alike.
    """
    loops = {}
    for name, run in cases.items():
        start, count = time.perf_counter(), 0
        while time.perf_counter() - start < sample_seconds / 4:
            run()
            count += 1
        loops[name] = max(1, round(count * 4))
    samples: dict[str, list[float]] = {name: [] for name in cases}
    gc.disable()
    try:
        for _ in range(repeats):
            for name, run in cases.items():
                operations = 0
                start = time.perf_counter()
                for _ in range(loops[name]):
                    operations += run()
                samples[name].append((time.perf_counter() - start) / operations)
    finally:
        gc.enable()
    return {name: statistics.median(times) for name, times in samples.items()}


def section3_demonstrations() -> tuple[CartesianSpace, list[tuple[str, ...]]]:
    """Return H'_0 of Section 3 and the 12 demonstrations of Figure 2 as instances."""
    config = primitives_config(load_params_file(str(REPO / 'config' / 'section3.yaml')))['grip']
    demos = [config.primitive.instance(d.parameters) for d in from_script(
        str(REPO / 'config' / 'figure2_demonstrations.yaml'))]
    return config.initial_space, demos


def enumerate_h_prime(space: CartesianSpace) -> list[tuple[frozenset, ...]]:
    """Enumerate every hypothesis of H'_0 from the value sets (the explicit representation)."""
    def subsets(values):
        return [frozenset(c) for n in range(1, len(values) + 1)
                for c in combinations(values, n)]
    return list(product(*(subsets(v.values) for v in space.primitive.value_sets)))


def definition_8(hypotheses: list, demonstration: tuple) -> list:
    """Definition 8, straightforwardly: keep the hypotheses whose every e_i contains d_i."""
    return [h for h in hypotheses if all(d in e for d, e in zip(demonstration, h))]


def algorithm_1_vs_definition_8() -> None:
    """Print ratio 1: one demonstration on H'_0, and the whole 12-demonstration sequence."""
    space, demos = section3_demonstrations()
    explicit = enumerate_h_prime(space)
    assert len(explicit) == 19845 == space.ambiguity().value

    def algorithm_1_first() -> int:
        for d in demos:
            assert space.successor(d).ambiguity().value is not None
        return len(demos)

    def definition_8_first() -> int:
        for d in demos:
            assert len(definition_8(explicit, d)) >= 0
        return len(demos)

    def definition_8_sequence() -> int:
        current = explicit
        for d in demos:
            current = definition_8(current, d)
            len(current)
        return len(demos)

    # Both give the same numbers (the property tests prove it in general; checked here too).
    current, hypotheses = space, explicit
    for d in demos:
        current, hypotheses = current.successor(d), definition_8(hypotheses, d)
        assert current.ambiguity().value == len(hypotheses)
    times = interleaved({'a1_first': algorithm_1_first, 'd8_first': definition_8_first,
                         'a1_seq': _updates(space, demos), 'd8_seq': definition_8_sequence})
    print("1. Algorithm 1 vs Definition 8 on H' of Section 3 (19 845 hypotheses), "
          'per demonstration, median')
    print("   one demonstration on H'_0 (each of the 12 in turn): Algorithm 1 "
          f'{times["a1_first"] * 1e6:8.2f} us   Definition 8 {times["d8_first"] * 1e6:10.1f} us'
          f'   ratio {times["d8_first"] / times["a1_first"]:7.0f}x   (target >= 1000x)')
    print("   the 12-demonstration sequence (H' shrinks to 8):  Algorithm 1 "
          f'{times["a1_seq"] * 1e6:8.2f} us   Definition 8 {times["d8_seq"] * 1e6:10.1f} us'
          f'   ratio {times["d8_seq"] / times["a1_seq"]:7.0f}x')


def power_set_space(size: int, parameters: int,
                    family: type[CartSetFamily] = PowerSetFamily) -> CartesianSpace:
    """Return a Cartesian space of ``family`` over ``parameters`` value sets of ``size`` values."""
    values = tuple(f'v{k}' for k in range(size))
    primitive = Primitive('grip', tuple(ValueSet(f'p{i}', values) for i in range(parameters)))
    return CartesianSpace(primitive, tuple(CartSet(family(v)) for v in primitive.value_sets))


def _demonstrations(parameters: int) -> list[tuple[str, ...]]:
    """Return the 12 demonstrations of section 2 (values v0..v9)."""
    return [tuple(f'v{(3 * j + 7 * i) % 10}' for i in range(parameters)) for j in range(12)]


def _updates(space: CartesianSpace, demos: list) -> Callable[[], int]:
    """Return a run of Algorithm 1 update + exact ambiguity over ``demos`` from ``space``."""
    def run() -> int:
        current = space
        for d in demos:
            current = current.successor(d)
            current.ambiguity().value
        return len(demos)
    return run


def interval_value_sets(parameters: int = 4) -> None:
    """Print 2b: the interval family flat in |V|, 10 against 10^4 ordered values."""
    demos = _demonstrations(parameters)
    spaces = {size: power_set_space(size, parameters, IntervalFamily) for size in (10, 10_000)}
    times = interleaved({size: _updates(space, demos) for size, space in spaces.items()})
    print(f'2b. Update + exact ambiguity, interval family, {parameters} parameters, '
          '12 demonstrations, per demonstration, median')
    print(f'   |V| = 10: {times[10] * 1e6:8.2f} us   |V| = 10^4: {times[10_000] * 1e6:8.2f} us'
          f'   interval family |V|=10^4 / |V|=10: {times[10_000] / times[10]:5.2f}x'
          '   (target <= 2x)')


def small_vs_large_value_sets(parameters: int = 4) -> None:
    """Print ratio 2: the same 12 demonstrations (values v0..v9) at |V| = 10 and 10^4."""
    demos = _demonstrations(parameters)
    spaces = {size: power_set_space(size, parameters) for size in (10, 10_000)}

    def decimals(size: int) -> Callable[[], int]:
        values = []
        current = spaces[size]
        for d in demos:
            current = current.successor(d)
            values.append(current.ambiguity().value)

        def run() -> int:
            for value in values:
                Ambiguity.of(value).decimal()     # a fresh object: nothing cached
            return len(values)
        return run

    times = interleaved({size: _updates(space, demos) for size, space in spaces.items()})
    print(f'2. Update + exact ambiguity, power-set family, {parameters} parameters, '
          '12 demonstrations, per demonstration, median')
    print(f'   |V| = 10: {times[10] * 1e6:8.2f} us   |V| = 10^4: {times[10_000] * 1e6:8.2f} us'
          f'   ratio {times[10_000] / times[10]:5.2f}x   (target <= 2x)')
    final = spaces[10_000]
    for d in demos:
        final = final.successor(d)
    printing = interleaved({10: decimals(10), 10_000: decimals(10_000)}, max(5, REPEATS // 4))
    print(f'   (for information: printing the exact decimal, {final.ambiguity().decimal_digits} '
          f'digits at |V| = 10^4, costs {printing[10_000] * 1e6:.0f} us vs '
          f'{printing[10] * 1e6:.1f} us; the node does it once per publish)')


def wide_primitive() -> None:
    """Print, for information, 50 parameters of 10^4 values each."""
    space = power_set_space(10_000, 50)
    demos = [tuple(f'v{(j + i) % 10_000}' for i in range(50)) for j in range(12)]

    def run() -> int:
        current = space
        for d in demos:
            current = current.successor(d)
            current.ambiguity().log2
        return len(demos)
    times = interleaved({'wide': run}, max(5, REPEATS // 4))
    print(f'3. For information: 50 parameters x 10^4 values, update + ambiguity (log2, exact '
          f'symbolic): {times["wide"] * 1e6:.1f} us per demonstration')


def posterior_cases() -> dict[str, tuple]:
    """Return the primitives of the posterior benchmark: configured ones and a wide power set."""
    def configured(name: str, primitive: str = 'grip', noise: Optional[float] = None,
                   interval: str = ''):
        mapping = load_params_file(str(REPO / 'config' / f'{name}.yaml'))
        if interval:
            mapping[primitive][interval]['cart_set'] = 'interval'
        config = primitives_config(mapping)[primitive]
        preference = config.preference
        if noise is not None:
            preference = replace(preference, noise=noise)
        return config.primitive, config.initial_space, preference
    wide = power_set_space(100, 4)
    ordered = power_set_space(100, 4, IntervalFamily)
    return {"grip (H', eps 0)": configured('grip'),
            "section3 (H', eps 0)": configured('section3'),
            'section3, size interval (eps 0)': configured('section3', interval='size'),
            'section3, size interval (eps 0.05)': configured('section3', noise=0.05,
                                                             interval='size'),
            "grip (H', eps 0.05)": configured('grip', noise=0.05),
            "place (H'', eps 0.05)": configured('two_primitives', 'place'),
            'pick (mixed cart sets)': configured('mixed_cart_sets', 'pick'),
            "4 x 100 values (H', eps 0)": (wide.primitive, wide, Preference()),
            '4 x 100 values (interval, eps 0)': (ordered.primitive, ordered, Preference()),
            '4 x 100 values (interval, eps 0.05)': (
                ordered.primitive, ordered, Preference(0.05))}


def steady_cycle(primitive: Primitive) -> list[list[tuple[str, str]]]:
    """Show every value of every parameter in turn (benchmarks.bare_relay.steady_cycle)."""
    longest = max(len(v) for v in primitive.value_sets)
    return [[(v.parameter, v.values[k % len(v)]) for v in primitive.value_sets]
            for k in range(longest)]


def report_times(primitive: Primitive, space, preference, demonstrations: int) -> list[float]:
    """Time learner.report() after each demonstration of a steady stream from a fresh learner."""
    learner = IntentionLearner(primitive, space, preference=preference)
    cycle = steady_cycle(primitive)
    times = []
    for step in range(demonstrations):
        learner.demonstrate(cycle[step % len(cycle)])
        start = time.perf_counter()
        learner.report()
        times.append(time.perf_counter() - start)
    return times


def posterior_report(demonstrations: int = 60) -> None:
    """Print 4: learner.report() after each demonstration, per configured primitive."""
    print('4. learner.report() after each demonstration (steady stream, every value in turn), '
          f'{demonstrations} demonstrations per sample, median')
    cases = posterior_cases()
    samples: dict[str, list[float]] = {name: [] for name in cases}
    gc.disable()
    try:
        for _ in range(max(5, REPEATS // 2)):
            for name, (primitive, space, preference) in cases.items():   # interleaved
                samples[name] += report_times(primitive, space, preference, demonstrations)
    finally:
        gc.enable()
    for name, times in samples.items():
        print(f'   {name:36s} {statistics.median(times) * 1e6:8.1f} us')


def _session(size: int, parameters: int, distinct: bool = False) -> tuple[Any, tuple[str, ...]]:
    """
    Return a session (journal off) of one power-set primitive and its parameter names.

    ``distinct``: parameter i has size + i values (no two parameters of one size).
    """
    from lfd_ambiguity.core import PrimitiveConfig, TeachingSession
    space = power_set_space(size, parameters)
    if distinct:
        primitive = Primitive('grip', tuple(
            ValueSet(f'p{i}', tuple(f'v{k}' for k in range(size + i)))
            for i in range(parameters)))
        space = CartesianSpace(primitive, tuple(CartSet(PowerSetFamily(v))
                                                for v in primitive.value_sets))
    return (TeachingSession({'grip': PrimitiveConfig(space.primitive, space, Preference())}),
            space.primitive.parameters)


#: New values per cycle of the full-path benchmark (then a reset, not timed).
NEW_VALUES = 8


def _forget_results() -> None:
    """Empty the memos of noise-free power-set results (the per-universe tables stay)."""
    from lfd_ambiguity.core.bayes.power_set_sums import noise_free_power_set
    from lfd_ambiguity.core.bayes.size_sums import noise_free_size_sum
    for memo in (noise_free_power_set, noise_free_size_sum):
        getattr(memo, 'cache_clear', lambda: None)()    # a tree without these memos: none


def full_path_times(size: int, parameters: int, cycles: int, distinct: bool = False
                    ) -> dict[str, list[float]]:
    """
    Time the full path of each new-value demonstration, and choose bayesian after it.

    ``distinct``: parameters of sizes size + i, and the memo of results emptied before each
    timed call, so no parameter reuses another's sum or an earlier cycle's.
    """
    from builtin_interfaces.msg import Time
    from lfd_ambiguity.core import DEMONSTRATION, Event
    from lfd_ambiguity.node.conversion import AmbiguityMessages, fill_choice
    from lfd_ambiguity_msgs.srv import ChooseParameters
    session, names = _session(size, parameters, distinct)
    chooser, _ = _session(size, parameters, distinct)   # choose on its own copy
    forget = _forget_results if distinct else (lambda: None)
    messages, stamp = AmbiguityMessages(), Time()
    candidates = [[(name, f'v{k}') for name in names] for k in range(3)]
    times: dict[str, list[float]] = {'demonstrate': [], 'choose': [], 'demonstrate wall': []}
    clock, wall = time.thread_time, time.perf_counter
    for cycle in range(cycles):
        events = [Event(DEMONSTRATION, 'grip', f'c{cycle}-{j}',
                        {'parameters': [[name, f'v{j}'] for name in names]})
                  for j in range(NEW_VALUES)]
        for event in events:
            forget()
            start, start_wall = clock(), wall()
            messages.message(session.apply(event).report, stamp)
            times['demonstrate'].append(clock() - start)
            times['demonstrate wall'].append(wall() - start_wall)
        for event in events:
            chooser.apply(event)
            forget()
            start = clock()
            fill_choice(ChooseParameters.Response(),
                        chooser.choose('grip', candidates, 'bayesian'))
            times['choose'].append(clock() - start)
        session.reset('grip')
        chooser.reset('grip')
    return times


def interleaved_samples(keys: list, run: Callable[[Any], dict[str, list[float]]], repeats: int
                        ) -> tuple[dict, dict]:
    """Run each key's cycle in turn (gc off), ``repeats`` rounds: the times and their medians."""
    samples: dict = {key: {} for key in keys}
    gc.disable()
    try:
        for _ in range(repeats):
            for key in keys:        # interleaved
                for kind, times in run(key).items():
                    samples[key].setdefault(kind, []).extend(times)
    finally:
        gc.enable()
    return samples, {key: {kind: statistics.median(t) for kind, t in kinds.items()}
                     for key, kinds in samples.items()}


def full_path() -> None:
    """Print 5: the full path's lines for the checker, and choose bayesian beside them."""
    cases = {'10': (10, 4, False), '10^4': (10_000, 4, False),
             '50 x 10^4': (10_000, 50, False), 'distinct': (10_000, 50, True)}
    for name, (size, parameters, distinct) in cases.items():
        full_path_times(size, parameters, 1, distinct)     # warm the per-universe caches
    samples, median = interleaved_samples(
        list(cases), lambda name: full_path_times(*cases[name][:2], 1, cases[name][2]),
        max(5, REPEATS // 2))
    print('5. Full path of one demonstration of a new value (validation, Algorithm 1, report '
          'with posterior, message fill; journal off), median of '
          f'{len(samples["10"]["demonstrate"])}; then choose bayesian with 3 candidates. CPU '
          'time of the thread (on a loaded shared machine preemption stretches wall time)')
    print(f'   4 parameters: |V| = 10 {median["10"]["demonstrate"] * 1e6:8.1f} us   '
          f'|V| = 10^4 {median["10^4"]["demonstrate"] * 1e6:8.1f} us   (wall: '
          f'{median["10"]["demonstrate wall"] * 1e6:.1f} us, '
          f'{median["10^4"]["demonstrate wall"] * 1e6:.1f} us; 50 x 10^4 '
          f'{median["50 x 10^4"]["demonstrate wall"] * 1e6:.0f} us)')
    print('full path ratio |V|=10^4 / |V|=10: '
          f'{median["10^4"]["demonstrate"] / median["10"]["demonstrate"]:.2f}')
    print(f'full path 50 x 10^4: {median["50 x 10^4"]["demonstrate"] * 1e6:.0f} us')
    print(f'choose bayesian 4 x 10: {median["10"]["choose"] * 1e6:.0f} us')
    print(f'choose bayesian 4 x 10^4: {median["10^4"]["choose"] * 1e6:.0f} us')
    print('choose bayesian ratio |V|=10^4 / |V|=10: '
          f'{median["10^4"]["choose"] / median["10"]["choose"]:.2f}')
    print(f'choose bayesian 50 x 10^4: {median["50 x 10^4"]["choose"] * 1e6:.0f} us')
    print('   50 parameters of distinct sizes 10^4 + i, no noise-free result kept from another '
          'parameter or an earlier call (the per-universe tables stay):')
    print(f'50 distinct sizes, one demonstration with nothing kept: '
          f'{median["distinct"]["demonstrate"] * 1e6:.0f} us; choose bayesian: '
          f'{median["distinct"]["choose"] * 1e6:.0f} us')


#: The cases of section 7: (family, noise, a wrong verdict first, demonstrations per cycle).
FLAT_CASES = {'noisy power set': (PowerSetFamily, 0.05, False, 12),
              'interval family': (IntervalFamily, 0.05, False, 12),
              'after a wrong verdict': (PowerSetFamily, 0.0, True, 12)}


def flat_path_times(case: str, size: int, parameters: int = 4) -> dict[str, list[float]]:
    """Time one cycle of section 7: each demonstration's full path, then its intent."""
    from builtin_interfaces.msg import Time
    from lfd_ambiguity.core import DEMONSTRATION, Event, PrimitiveConfig, TeachingSession
    from lfd_ambiguity.node.conversion import AmbiguityMessages
    family, noise, wrong, demonstrations = FLAT_CASES[case]
    demonstrations = int(os.environ.get('BENCH_FLAT_DEMOS', demonstrations))
    space = power_set_space(size, parameters, family)
    session = TeachingSession({'grip': PrimitiveConfig(space.primitive, space,
                                                       Preference(noise))})
    names = space.primitive.parameters
    if wrong:   # (v9, ..., v9) is wrong: every later report weighs the hypotheses without it
        session.feedback('grip', [(name, 'v9') for name in names], False)
    messages, stamp = AmbiguityMessages(), Time()
    times: dict[str, list[float]] = {'path': [], 'intent': []}
    clock = time.thread_time
    for j in range(demonstrations):
        event = Event(DEMONSTRATION, 'grip', f'd{j}',
                      {'parameters': [[name, f'v{j % 9}'] for name in names]})
        start = clock()
        messages.message(session.apply(event).report, stamp)
        middle = clock()
        session.intent('grip')
        times['path'].append(middle - start)
        times['intent'].append(clock() - middle)
    return times


def flat_everywhere() -> None:
    """Print 7: the cases issue 12 round 4 makes flat in |V|, |V| = 10^4 against 10."""
    repeats = int(os.environ.get('BENCH_FLAT_REPEATS', str(max(3, REPEATS // 8))))
    cases = [c for c in os.environ.get('BENCH_FLAT_CASES', ','.join(FLAT_CASES)).split(',')
             if c in FLAT_CASES]
    keys = [(case, size) for case in cases for size in (10, 10_000)]
    samples, median = interleaved_samples(keys, lambda key: flat_path_times(*key), repeats)
    print('7. Flat in |V| (4 parameters, 12 demonstrations of v0..v8 per cycle): the full path '
          'as in 5 (report with the posterior, message fill), then the intent after it; CPU '
          f'time of the thread, median of {len(next(iter(samples.values()))["path"])}')
    for case in cases:
        small, large = median[case, 10], median[case, 10_000]
        print(f'   {case}: path {small["path"] * 1e6:.1f} / {large["path"] * 1e6:.1f} us, '
              f'intent {small["intent"] * 1e6:.1f} / {large["intent"] * 1e6:.1f} us '
              '(|V| = 10 / 10^4)')
    for case in cases:
        print(f'{case} ratio |V|=10^4 / |V|=10: '
              f'{median[case, 10_000]["path"] / median[case, 10]["path"]:.2f}')
    worst = max(cases, key=lambda c: median[c, 10_000]['intent'] / median[c, 10]['intent'])
    print(f'intent ratio |V|=10^4 / |V|=10: '
          f'{median[worst, 10_000]["intent"] / median[worst, 10]["intent"]:.2f} ({worst}, '
          'the worst case)')
    for case in cases:      # each case's own intent ratio, the worst one above included
        print(f'{case} intent ratio |V|=10^4 / |V|=10: '
              f'{median[case, 10_000]["intent"] / median[case, 10]["intent"]:.2f}')


#: Section 7b: (noise, demonstrations before the timed one, the timed demonstration).
WORST_CASES = {'noise 0': (0.0, 0, ('a17', 'b0')),
               'noise 0.05, 5th demonstration': (0.05, 4, ('a4', 'b4'))}
#: Negatives of 7b: (a_k, b_k+1) for k below this (the most one verdict's budget accepts here).
WORST_NEGATIVES = 15


def _worst_report(noise: float, before: int, timed: tuple[str, str]) -> tuple[float, bool]:
    """Return the CPU seconds of one demonstration after the matching, and its posterior."""
    from lfd_ambiguity.core import TeachingSession
    from lfd_ambiguity.core.feedback.budget import unbounded
    values = {p: {'values': [f'{p}{k}' for k in range(18)]} for p in 'ab'}
    session = TeachingSession(primitives_config({'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['a', 'b'], 'noise': noise, **values}}))
    with unbounded():   # the setting up is not timed, and never refused
        for k in range(WORST_NEGATIVES):
            session.feedback('grip', [('a', f'a{k}'), ('b', f'b{(k + 1) % 18}')], False)
        for j in range(before):
            session.demonstrate('grip', [('a', f'a{j}'), ('b', f'b{j}')])
    start = time.thread_time()
    report = session.demonstrate('grip', list(zip('ab', timed)))
    return time.thread_time() - start, report.posterior.available


def negatives_worst_case() -> None:
    """Print 7b: one demonstration after a matching of 15 negatives over 18 x 18 values."""
    repeats = int(os.environ.get('BENCH_WORST_REPEATS', '3'))
    samples: dict[str, list[tuple[float, bool]]] = {name: [] for name in WORST_CASES}
    for _ in range(repeats):
        for name, case in WORST_CASES.items():
            samples[name].append(_worst_report(*case))
    print(f"7b. The report after negatives at its worst: H' over 18 x 18 values, "
          f'{WORST_NEGATIVES} negatives (a_k, b_k+1) forming a matching, then one '
          f'demonstration (the full report); CPU time of the thread, median of {repeats}')
    for name, runs in samples.items():
        available = sorted({'available' if a else 'unavailable' for _, a in runs})
        print(f'negatives report 18 x 18, {name}: '
              f'{statistics.median(t for t, _ in runs) * 1e3:.0f} ms (posterior '
              f'{" / ".join(available)})')


def _sum_case(size: int, noise: float, counts: list[int], forbidden: int, cold: bool = False
              ) -> Callable[[], int]:
    """
    Return one measure from fresh evidence: values v0.. shown ``counts`` times each.

    ``cold``: the kept forbidden-value sums are dropped before each (as for a new count n).
    """
    from lfd_ambiguity.core.bayes.member_weights import Evidence, PowerSetWeights
    from lfd_ambiguity.core.bayes.tail_sums import avoiding_size_sum
    forget = getattr(avoiding_size_sum, 'cache_clear', lambda: None)  # (older trees keep none)
    values = tuple(f'v{k}' for k in range(size))
    evidence = Evidence(size, {values[k]: c for k, c in enumerate(counts)}, noise)
    weights = PowerSetWeights(size, lambda: values, 0.5, evidence)
    avoided = frozenset(values[len(counts):len(counts) + forbidden])

    def run() -> int:
        if cold:
            forget()
        weights.with_evidence(evidence).measure(frozenset(), avoided)
        return 1
    return run


#: The sums of section 8: (noise, counts of the demonstrated values, forbidden values[, cold]).
SUM_CASES = {'noisy power-set sum (12 over 9 values)': (0.05, [2, 2, 2, 1, 1, 1, 1, 1, 1], 0),
             'noisy power-set sum (60 over 9 values)': (0.05, [7, 7, 7, 7, 7, 7, 6, 6, 6], 0),
             'sum avoiding a forbidden value': (0.0, [2, 2, 2, 1, 1, 1, 1, 1, 1], 1),
             'sum avoiding a forbidden value, not kept': (0.0, [2, 2, 2, 1, 1, 1, 1, 1, 1], 1,
                                                          True)}


def sums_flat() -> None:
    """Print 8: the noisy and the forbidden-value sums, one parameter, |V| = 10^4 against 10."""
    cases = {(name, size): _sum_case(size, *SUM_CASES[name])
             for name in SUM_CASES for size in (10, 10_000)}
    repeats = max(5, REPEATS // 4)
    samples: dict[tuple, list[float]] = {key: [] for key in cases}
    for run in cases.values():
        run()       # the per-universe tables, once
    for _ in range(repeats):    # the cases alternate sample by sample; CPU time of the thread
        for key, run in cases.items():
            start = time.thread_time()
            for _ in range(10):
                run()
            samples[key].append((time.thread_time() - start) / 10)
    median = {key: statistics.median(times) for key, times in samples.items()}
    print("8. One parameter's measure from fresh evidence (PowerSetWeights.measure), CPU time "
          f'of the thread, median of {repeats} samples of 10')
    for name in SUM_CASES:
        print(f'   {name}: {median[name, 10] * 1e6:.1f} / {median[name, 10_000] * 1e6:.1f} us '
              '(|V| = 10 / 10^4)')
    for name in SUM_CASES:
        print(f'{name} ratio |V|=10^4 / |V|=10: '
              f'{median[name, 10_000] / median[name, 10]:.2f}')


#: Conversions the decimal benchmark times (0: its defaults; a quadratic int-to-str needs 1).
DECIMAL_REPEATS = int(os.environ.get('BENCH_DECIMAL_REPEATS', '0'))
#: Bits of the power of two that, times 3, has 10^6 decimal digits.
DECIMAL_BITS = math.ceil((999_999 - math.log10(3)) / math.log10(2)) + 2


def decimal_of_a_million_digits() -> None:
    """Print the decimal of an ambiguity of 10^6 digits after one demonstration, and cold."""
    from lfd_ambiguity.core.spaces import ambiguity as module
    bound = getattr(module, 'MAX_PUBLISHED_DIGITS', 'none')
    digits = 1_000_000
    Ambiguity.power_of_two(DECIMAL_BITS).decimal(digits)    # the state before
    after: list[float] = []
    after_wall: list[float] = []
    cold: list[float] = []
    for step in range(DECIMAL_REPEATS or max(5, REPEATS // 4)):
        ambiguity = Ambiguity.product([Ambiguity.of(3), Ambiguity.power_of_two(
            DECIMAL_BITS - 1 - step % 2)])       # one demonstration later: a fresh object
        forget = getattr(module, '_long_text', None)
        if forget is not None:
            forget.cache_clear()       # a new state: its text was never written
        start, start_wall = time.thread_time(), time.perf_counter()
        text = ambiguity.decimal(digits)
        after.append(time.thread_time() - start)
        after_wall.append(time.perf_counter() - start_wall)
        assert text is not None and len(text) == digits
    for step in range(DECIMAL_REPEATS or 3):
        value = (3 << (DECIMAL_BITS - 1)) + 2 * step + 1       # odd: written by GMP alone
        start = time.thread_time()
        Ambiguity.of(value).decimal(digits)
        cold.append(time.thread_time() - start)
    print(f'6. Exact decimal of an ambiguity of {digits} digits after one demonstration '
          f'(from the power of two of the state before), median of {len(after)}, CPU time '
          f'(wall {statistics.median(after_wall) * 1e3:.1f} ms); cold (an odd number, GMP '
          f'alone): {statistics.median(cold) * 1e3:.1f} ms; a node sends at most '
          f'max_decimal_digits (default {module.MAX_DECIMAL_DIGITS}, at most {bound})')
    print(f'decimal of 10^6 digits: {statistics.median(after) * 1e3:.1f} ms')


def main() -> int:
    """Run every benchmark and print the machine."""
    print(f'bench-core on {machine()}; {REPEATS} repeats, medians')
    algorithm_1_vs_definition_8()
    small_vs_large_value_sets()
    interval_value_sets()
    wide_primitive()
    posterior_report()
    full_path()
    decimal_of_a_million_digits()
    flat_everywhere()
    negatives_worst_case()
    sums_flat()
    print(f'load average after: {os.getloadavg()[0]:.2f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
