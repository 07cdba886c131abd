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
Exact at any scale: 10^4 values, 50 parameters, astronomically large spaces.

Structural checks, not timings (the benchmark times): nothing enumerates a power set, nothing
multiplies huge integers that nobody reads, and every number is exact or flagged.
"""

import random
import sys

from lfd_ambiguity.core import (Ambiguity, CartesianSpace, CartSet, ExplicitFamily,
                                IntentionLearner, PowerSetFamily, Primitive, UnrestrictedSpace,
                                ValueSet)
from lfd_ambiguity.core.spaces import ambiguity as ambiguity_module
from lfd_ambiguity.core.spaces.ambiguity import MAX_DECIMAL_DIGITS
import pytest

N = 10_000
VALUES = tuple(f'x{k}' for k in range(N))


def no_enumeration(monkeypatch):
    """Make any power-set enumeration or big-product multiplication fail the test."""
    def refuse(*_):
        raise AssertionError('enumerated or multiplied out where a closed form counts')
    monkeypatch.setattr(PowerSetFamily, 'members_containing', refuse)
    monkeypatch.setattr(ambiguity_module, '_product', refuse)


@pytest.fixture(scope='module')
def wide():
    """Return a primitive with 50 parameters of 10^4 values each, in the power-set space."""
    primitive = Primitive('grip', tuple(ValueSet(f'p{i}', VALUES) for i in range(50)))
    return primitive, CartesianSpace(primitive, tuple(
        CartSet(PowerSetFamily(v)) for v in primitive.value_sets))


def test_fifty_parameters_of_ten_thousand_values_update_and_report(wide, monkeypatch):
    primitive, space = wide
    no_enumeration(monkeypatch)
    learner = IntentionLearner(primitive, space)
    initial = learner.report().ambiguity
    assert initial.log2 == pytest.approx(50 * N, abs=1e-6)      # (2^10000 - 1)^50
    assert initial.decimal() is None and initial.exact           # 150 515 digits: omitted
    learner.demonstrate([(f'p{i}', 'x7') for i in range(50)])
    learner.demonstrate([(f'p{i}', f'x{i}') for i in range(50)])
    report = learner.report()
    # p7 saw one distinct value, the 49 others two: 2^9999 * 2^(49 * 9998), exactly.
    assert report.ambiguity.log2 == 9999 + 49 * 9998
    assert report.ambiguity.decimal() is None
    assert str(report.ambiguity) == f'2^{9999 + 49 * 9998} (decimal omitted)'
    assert [c.size.log2 for c in report.cart_sets][6:9] == [9998, 9999, 9998]
    assert report.cart_sets[0].demonstrated_values == ('x0', 'x7')


def test_the_exact_value_is_still_there_when_asked_for(wide):
    _, space = wide
    assert space.ambiguity().value == (2 ** N - 1) ** 50
    after = space.successor(('x1',) * 50)
    assert after.ambiguity().value == 2 ** (50 * (N - 1))


def test_a_long_session_over_a_huge_value_set_stays_exact(monkeypatch):
    no_enumeration(monkeypatch)
    cart_set = CartSet(PowerSetFamily(ValueSet('colour', VALUES)))
    order = list(VALUES)
    random.Random(3).shuffle(order)
    history = [cart_set]
    for value in order:                     # every value demonstrated, one after another
        history.append(history[-1].successor(value))
    assert [c.size_ambiguity().log2 for c in history[1::2500]] == [9999, 7499, 4999, 2499]
    assert history[-1].size() == 1 and len(history[-1].demonstrated) == N
    assert history[5000].size() == 2 ** 5000                    # old states are untouched
    assert history[5000].demonstrated == frozenset(order[:5000])
    assert history[-1].demonstrated_values() == VALUES


def test_explicit_family_over_a_huge_value_set_counts_its_members():
    rng = random.Random(5)
    members = {frozenset(rng.sample(VALUES, rng.randint(1, 40))) for _ in range(300)}
    members.add(frozenset(VALUES))
    cart_set = CartSet(ExplicitFamily(ValueSet('colour', VALUES), [sorted(m) for m in members]))
    for value in rng.sample(VALUES, 6):
        cart_set = cart_set.successor(value)
        expected = sum(1 for m in members if cart_set.demonstrated <= m)
        assert cart_set.size() == expected == len(list(cart_set.members()))
    assert cart_set.size() >= 1                                 # V itself always survives


def test_unrestricted_space_over_ten_to_the_eight_instances(monkeypatch):
    no_enumeration(monkeypatch)
    primitive = Primitive('grip', (ValueSet('colour', VALUES), ValueSet('type', VALUES)))
    space = UnrestrictedSpace(primitive)
    ambiguity = space.ambiguity()                  # 2^(10^8) - 1: more than 30 million digits
    assert (ambiguity.value, ambiguity.decimal(), ambiguity.log2) == (None, None, 1e8)
    assert not ambiguity.collapsed
    for instance in [('x1', 'x2'), ('x3', 'x4'), ('x1', 'x2'), ('x5', 'x5')]:
        space = space.successor(instance)
    assert space.ambiguity().log2 == 1e8 - 3                   # the repeat changed nothing
    assert str(space.ambiguity()) == f'2^{10 ** 8 - 3} (decimal omitted)'
    assert space.ambiguity().exact                             # 2^k is exact, just not printed


def test_decimal_is_omitted_exactly_past_the_limit_never_rounded():
    at_limit = Ambiguity.of(10 ** (MAX_DECIMAL_DIGITS - 1))     # 40 000 digits
    past = Ambiguity.of(10 ** MAX_DECIMAL_DIGITS)               # 40 001 digits
    assert at_limit.decimal() == '1' + '0' * (MAX_DECIMAL_DIGITS - 1)
    assert past.decimal() is None and past.value == 10 ** MAX_DECIMAL_DIGITS
    assert past.decimal_digits == MAX_DECIMAL_DIGITS + 1
    assert Ambiguity.of(10 ** 5 - 1).decimal_digits == 5


def test_products_keep_log2_and_exactness_without_multiplying(monkeypatch):
    no_enumeration(monkeypatch)
    odd = Ambiguity.of(3 ** 20_000)                           # 31 700 bits, 9 543 digits
    big = Ambiguity.product([odd] * 20)                       # 190 852 digits: omitted
    assert big.decimal() is None and big.exact
    assert big.log2 == pytest.approx(20 * 20_000 * 1.584962500721156, rel=1e-15)
    assert Ambiguity.product([big, Ambiguity.of(0)]).collapsed
    huge = Ambiguity.power_of_two(10 ** 9, minus_one=True)    # 2^(10^9) - 1, never built
    assert not huge.exact and huge.value is None and huge.log2 == 1e9
    assert Ambiguity.product([huge, Ambiguity.power_of_two(5)]).log2 == 1e9 + 5
    assert 'approximately' in str(Ambiguity.product([huge, odd]))


def test_exact_values_compare_by_value_whatever_their_factors():
    assert Ambiguity.product([Ambiguity.of(6), Ambiguity.of(10)]) == Ambiguity.of(60)
    assert Ambiguity.power_of_two(70) == Ambiguity.of(2 ** 70)
    assert Ambiguity.power_of_two(3, minus_one=True) == Ambiguity.of(7)
    assert Ambiguity.of(7) != Ambiguity.of(8)
    assert Ambiguity.power_of_two(0, minus_one=True).collapsed


def test_decimals_written_from_a_cached_power_of_two_are_exact():
    # Long powers of two are written from the decimal power of two of an earlier state, up
    # or down by a few bits, times a small odd part; each must be the exact decimal.
    limit = sys.get_int_max_str_digits()
    sys.set_int_max_str_digits(0)
    try:
        rng = random.Random(7)
        start = ambiguity_module.POWER_DECIMAL_BITS + 1000
        for step in range(40):
            shift = start + 20_000 * (step % 5) + rng.choice([-3, -1, 0, 1, 2, 500, -500])
            odd = rng.choice([1, 3, 2 ** 61 - 1, rng.getrandbits(3000) | 1])
            assert ambiguity_module.decimal_text(odd, shift) == str(odd << shift)
            made = Ambiguity.product([Ambiguity.of(odd), Ambiguity.power_of_two(shift)])
            assert made.decimal(10 ** 6) == str(odd << shift)
    finally:
        sys.set_int_max_str_digits(limit)


def test_the_bound_on_published_digits_is_above_the_default():
    assert MAX_DECIMAL_DIGITS <= ambiguity_module.MAX_PUBLISHED_DIGITS == 300_000
    # Up to the bound a number is written in full, one digit past it is omitted exactly.
    shift = int((ambiguity_module.MAX_PUBLISHED_DIGITS - 1) / 0.30103)
    text = Ambiguity.power_of_two(shift).decimal(ambiguity_module.MAX_PUBLISHED_DIGITS)
    assert text is not None and len(text) <= ambiguity_module.MAX_PUBLISHED_DIGITS
    assert Ambiguity.power_of_two(shift).decimal(len(text) - 1) is None
