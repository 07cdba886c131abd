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
Ambiguity (paper, Definition 5) as an exact integer, with its log2 and decimal form.

An ambiguity is held as a product of odd factors times a power of two and multiplied out only
when its exact value is asked for. Sizes of Cartesian spaces are products of cart-set sizes and
power-set cart sets have power-of-two sizes once a value is demonstrated, so multiplying 50
factors of 2^10000 costs a sum of exponents, not a 500 000-bit multiplication per update.

The decimal is written once per ambiguity (a published state reuses it). GMP (gmpy2) converts
in subquadratic time, where CPython's int-to-str is quadratic. A large power of two times a
small odd part is written from the decimal power of two of an earlier state (libmpdec keeps
base-10 digits, so 2^e from a cached 2^e' is one exact multiplication or division by 2^|e - e'|,
and printing it is linear): a demonstration that changes the exponent by a few costs a small
multiplication and a linear print, not a conversion from scratch (docs/benchmarks.md).
"""

from collections import OrderedDict
import decimal
from functools import lru_cache
from math import fsum, log2 as _log2
from typing import Iterable, Optional

import gmpy2

#: Above this many bits the exact integer is not materialised; log2 stays exact.
MAX_EXACT_BITS = 1 << 24
#: Above this many decimal digits the decimal string is omitted by default.
MAX_DECIMAL_DIGITS = 40_000
#: The largest max_decimal_digits a node accepts: writing a number this long cold (GMP, no
#: earlier state to start from) keeps a publish within the 50 ms of issue 11 on a loaded
#: machine (docs/benchmarks.md).
MAX_PUBLISHED_DIGITS = 300_000
#: Powers of two at least this long (bits) are written from a cached decimal power of two.
POWER_DECIMAL_BITS = 1 << 13
#: Largest odd part (bits) multiplied onto a cached decimal power of two.
SMALL_ODD_BITS = 1 << 12
#: Numbers up to this many bits keep their decimal in a small shared cache.
SHORT_TEXT_BITS = 1 << 15
#: Decimal powers of two kept for the next conversion (each about 0.4 bytes per bit).
_POWERS_KEPT = 8
_EXACT = decimal.Context(prec=decimal.MAX_PREC, Emax=decimal.MAX_EMAX, Emin=decimal.MIN_EMIN,
                         traps=[decimal.Inexact, decimal.Rounded])
_powers: 'OrderedDict[int, decimal.Decimal]' = OrderedDict()
_LOG10_2 = 0.30102999566398120
_new = object.__new__


def _decimal_power_of_two(exponent: int) -> decimal.Decimal:
    """Return 2^exponent in base 10, exactly, from the nearest cached power when there is one."""
    cached = _powers.get(exponent)
    if cached is None:
        nearest = min(_powers, key=lambda e: abs(e - exponent), default=None)
        if nearest is None or abs(nearest - exponent) * 4 > exponent:
            cached = _EXACT.power(decimal.Decimal(2), exponent)
        elif nearest < exponent:
            cached = _EXACT.multiply(_powers[nearest], _EXACT.power(
                decimal.Decimal(2), exponent - nearest))
        else:
            cached = _EXACT.divide_int(_powers[nearest], _EXACT.power(
                decimal.Decimal(2), nearest - exponent))
        _powers[exponent] = cached
        while len(_powers) > _POWERS_KEPT:
            _powers.popitem(last=False)
    _powers.move_to_end(exponent)
    return cached


def decimal_text(odd: int, shift: int) -> str:
    """Write odd x 2^shift in decimal; recent ones are kept (cart sets of one size share it)."""
    if odd.bit_length() + shift <= SHORT_TEXT_BITS:
        return _short_text(int(odd), shift)
    return _long_text(int(odd), shift)


@lru_cache(maxsize=256)
def _short_text(odd: int, shift: int) -> str:
    return _written(odd, shift)


@lru_cache(maxsize=8)
def _long_text(odd: int, shift: int) -> str:
    return _written(odd, shift)


def _written(odd: int, shift: int) -> str:
    """Write by GMP, or from a cached decimal power of two when that is long."""
    if shift >= POWER_DECIMAL_BITS and odd.bit_length() <= SMALL_ODD_BITS:
        power = _decimal_power_of_two(shift)
        if odd > 1:
            power = _EXACT.multiply(power, decimal.Decimal(gmpy2.mpz(odd).digits()))
        return str(power)
    return (gmpy2.mpz(odd) << shift).digits()


def _product(factors: list[int]) -> int:
    """Multiply exactly, pairing similar sizes (far faster than left to right for big ints)."""
    if not factors:
        return 1
    while len(factors) > 1:
        paired = [a * b for a, b in zip(factors[::2], factors[1::2])]
        factors = paired + factors[len(factors) & ~1:]
    return factors[0]


class Ambiguity:
    """
    The size of a hypothesis space, exact.

    ``value`` is the exact integer, or None when it has more than ``MAX_EXACT_BITS`` bits
    (e.g. 2^(10^8) for an unrestricted space over 10^8 instances); ``log2`` is then still
    exact to float precision because it is computed from the closed form (exponents and the
    factors' own log2s), never from a float approximation of the value.

    The 8 hypotheses left of Section 3's 19 845, and a power set far too large to print:

    >>> Ambiguity.product([Ambiguity.of(2), Ambiguity.of(4)]).value
    8
    >>> huge = Ambiguity.power_of_two(10_000)
    >>> huge.log2, huge.decimal_digits
    (10000.0, 3011)
    """

    __slots__ = ('_odd', '_shift', 'log2', '_value', '_text')

    def __init__(self, value: Optional[int], log2: Optional[float] = None) -> None:
        """Wrap an exact ``value``; or, with ``value=None``, an inexact size of known log2."""
        if value is None:
            if log2 is None:
                raise ValueError('an ambiguity needs a value or a log2')
            self._set(None, 0, float(log2))
            return
        if value < 0:
            raise ValueError(f'ambiguity cannot be negative: {value}')
        if value == 0:
            self._set((0,), 0, float('-inf'), 0)
            return
        shift = (value & -value).bit_length() - 1
        odd = value >> shift
        self._set((odd,) if odd > 1 else (), shift, _log2(value), value)

    def _set(self, odd: Optional[tuple[int, ...]], shift: int, log2: float,
             value: Optional[int] = None) -> None:
        self._odd, self._shift, self.log2, self._value = odd, shift, log2, value
        self._text: Optional[str] = None

    @classmethod
    def _make(cls, odd: Optional[tuple[int, ...]], shift: int, log2: float) -> 'Ambiguity':
        made = cls.__new__(cls)
        made._set(odd, shift, log2)
        return made

    @classmethod
    def of(cls, value: int) -> 'Ambiguity':
        """Wrap an exact non-negative integer."""
        return cls(value)

    @classmethod
    def power_of_two(cls, exponent: int, minus_one: bool = False) -> 'Ambiguity':
        """Return 2^exponent (or 2^exponent - 1) without building it when it is huge."""
        if exponent < 0:
            raise ValueError('negative exponent')
        if not minus_one:
            return cls._make((), exponent, float(exponent))
        if exponent <= MAX_EXACT_BITS:
            return cls((1 << exponent) - 1)
        # 2^e - 1 and 2^e agree in log2 far below float resolution for such e.
        return cls(None, float(exponent))

    @classmethod
    def product(cls, factors: Iterable['Ambiguity']) -> 'Ambiguity':
        """Size of a Cartesian product: collect the factors exactly, add the log2s."""
        odd: Optional[list[int]] = []
        logs, shift = [], 0
        for factor in factors:
            if factor._odd == (0,):
                return cls(0)
            logs.append(factor.log2)
            if factor._odd is None or odd is None:
                odd = None
            else:
                odd.extend(factor._odd)
                shift += factor._shift
        if odd is None:
            return cls(None, fsum(logs))
        made = _new(cls)
        made._odd, made._shift, made.log2, made._value = tuple(odd), shift, fsum(logs), None
        made._text = None
        return made

    @property
    def exact(self) -> bool:
        """Tell whether the size is known exactly (always, except 2^e - 1 for huge e)."""
        return self._odd is not None

    @property
    def value(self) -> Optional[int]:
        """Return the exact integer, multiplied out on first use; None above MAX_EXACT_BITS."""
        if self._value is None and self._odd is not None and self.log2 <= MAX_EXACT_BITS:
            odd = self._odd
            self._value = (_product(list(odd)) if odd else 1) << self._shift
        return self._value

    @property
    def collapsed(self) -> bool:
        """Tell whether no hypothesis is left."""
        return self._odd == (0,)

    @property
    def decimal_digits(self) -> int:
        """Count the decimal digits: exact up to 10 * MAX_DECIMAL_DIGITS, beyond from log2 (±1)."""
        if self.collapsed:
            return 1
        estimate = int(self.log2 * _LOG10_2) + 1
        value = self.value if estimate <= 10 * MAX_DECIMAL_DIGITS else None
        if value is None:
            return estimate
        if value >= 10 ** estimate:
            return estimate + 1
        return estimate - 1 if value < 10 ** (estimate - 1) else estimate

    def decimal(self, max_digits: int = MAX_DECIMAL_DIGITS) -> Optional[str]:
        """Return the exact decimal string, or None when it would exceed ``max_digits``."""
        if self.collapsed:
            return '0'
        # log2 is accurate to far better than one digit, so this never drops a short number.
        if self._odd is None or int(self.log2 * _LOG10_2) + 1 > max_digits + 1:
            return None
        if self._text is not None:       # converted before (cart-set sizes are shared)
            return self._text if len(self._text) <= max_digits else None
        if self.log2 > MAX_EXACT_BITS:
            return None
        odd = self._odd
        text = decimal_text(_product([gmpy2.mpz(f) for f in odd]) if odd else 1, self._shift)
        self._text = text
        return text if len(text) <= max_digits else None

    def _key(self) -> tuple:
        value = self.value
        if value is not None:
            return ('exact', value)
        if self._odd is not None and not self._odd:
            return ('power_of_two', self._shift)
        return ('log2', self._odd is not None, self.log2)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Ambiguity):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        if self.decimal(60) is not None:
            return f'Ambiguity({self.decimal(60)})'
        return f'Ambiguity(log2={self.log2!r}, exact={self.exact})'

    def __str__(self) -> str:
        text = self.decimal()
        if text is not None:
            return text
        if self._odd is not None and not self._odd:
            return f'2^{self._shift} (decimal omitted)'
        return f'2^{self.log2:.10g} (approximately; decimal omitted)'
