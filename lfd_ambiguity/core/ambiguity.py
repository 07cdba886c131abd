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

"""Ambiguity (paper, Definition 5) as an exact integer, with its log2 and decimal form."""

from dataclasses import dataclass
from math import log2
import sys
from typing import Iterable, Optional

#: Above this many bits the exact integer is not materialised; log2 stays exact.
MAX_EXACT_BITS = 1 << 24
#: Above this many decimal digits the decimal string is omitted (conversion is quadratic).
MAX_DECIMAL_DIGITS = 40_000
_LOG10_2 = 0.30102999566398120


@dataclass(frozen=True)
class Ambiguity:
    """
    The size of a hypothesis space, exact.

    ``value`` is the exact integer, or None when it has more than ``MAX_EXACT_BITS`` bits
    (e.g. 2^(10^8) for an unrestricted space over 10^8 instances); ``log2`` is then still
    exact to float precision because it is computed from the closed form, never rounded
    from a float approximation of the value.
    """

    value: Optional[int]
    log2: float

    @classmethod
    def of(cls, value: int) -> 'Ambiguity':
        """Wrap an exact non-negative integer."""
        if value < 0:
            raise ValueError(f'ambiguity cannot be negative: {value}')
        return cls(value, log2(value) if value else float('-inf'))

    @classmethod
    def power_of_two(cls, exponent: int, minus_one: bool = False) -> 'Ambiguity':
        """Return 2^exponent (or 2^exponent - 1) without building it when it is huge."""
        if exponent < 0:
            raise ValueError('negative exponent')
        if exponent <= MAX_EXACT_BITS:
            return cls.of((1 << exponent) - (1 if minus_one else 0))
        # 2^e - 1 and 2^e agree in log2 far below float resolution for such e.
        return cls(None, float(exponent))

    @classmethod
    def product(cls, factors: Iterable['Ambiguity']) -> 'Ambiguity':
        """Size of a Cartesian product: multiply exactly, add the log2s."""
        factors = list(factors)
        if any(f.value == 0 for f in factors):
            return cls.of(0)
        total_log2 = sum(f.log2 for f in factors)
        if all(f.value is not None for f in factors) and total_log2 <= MAX_EXACT_BITS:
            result = 1
            for f in factors:
                result *= f.value  # type: ignore[operator]
            return cls.of(result)
        return cls(None, total_log2)

    @property
    def collapsed(self) -> bool:
        """Tell whether no hypothesis is left."""
        return self.value == 0

    @property
    def decimal_digits(self) -> int:
        """Count the decimal digits of the exact value (estimated from log2 when omitted)."""
        if self.value is not None and self.value < 10 ** 18:
            return len(str(self.value))
        return int(self.log2 * _LOG10_2) + 1

    def decimal(self, max_digits: int = MAX_DECIMAL_DIGITS) -> Optional[str]:
        """Return the exact decimal string, or None when it would exceed ``max_digits``."""
        if self.value is None or self.decimal_digits > max_digits:
            return None
        limit = sys.get_int_max_str_digits()
        if limit and self.decimal_digits >= limit:
            sys.set_int_max_str_digits(0)
            try:
                return str(self.value)
            finally:
                sys.set_int_max_str_digits(limit)
        return str(self.value)

    def __str__(self) -> str:
        text = self.decimal()
        return text if text is not None else f'2^{self.log2:.6g} (decimal omitted)'
