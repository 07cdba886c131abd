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
Floats that may be an exact tie: found once, on the scale they are given in, and refused alike.

The posterior is summed in floats: two values that are exactly equal can come out a rounding
step apart, so every ranking weighs again (exactly) the values these functions call near-ties,
and a near-tie that cannot be weighed within its budget is refused, never ranked by float.
"""

from contextlib import contextmanager
from fractions import Fraction
from numbers import Real
from typing import Iterator, Literal, Sequence

from ..feedback.budget import ComplexityError

#: Two float probabilities this close (relative) may be an exact tie: compare them exactly.
TIE_TOLERANCE = 1e-9
_TOLERANCE_OF = {float: TIE_TOLERANCE, Fraction: Fraction(TIE_TOLERANCE)}

#: 'probability': values in [0, 1] (floats or fractions), close when within TIE_TOLERANCE of
#: the larger; 'log': natural logs, close within TIE_TOLERANCE x max(1, |larger|).
Scale = Literal['probability', 'log']


def may_tie(lower: Real, upper: Real, scale: Scale = 'probability') -> bool:
    """Tell whether ``lower`` <= ``upper`` are equal or close enough on ``scale`` to tie."""
    if lower == upper:
        return True
    if scale == 'log':
        return upper - lower <= TIE_TOLERANCE * max(1.0, abs(upper))
    if not isinstance(lower, float) or not isinstance(upper, float):   # fractions: stay exact
        lower, upper = Fraction(lower), Fraction(upper)
    return upper - lower <= max(abs(lower), abs(upper)) * _TOLERANCE_OF[type(lower)]


def near_ties(values: Sequence[Real], scale: Scale = 'probability') -> list[list[int]]:
    """
    Group indices whose values may tie a neighbour's (groups of two or more, low to high).

    Zeros are left out: a probability of exactly 0 (or -inf as a log) needs no weighing.
    """
    order = sorted(range(len(values)), key=values.__getitem__)
    least = 0 if scale == 'probability' else float('-inf')
    groups, current = [], order[:1]
    for before, k in zip(order, order[1:]):
        if values[k] > least and may_tie(values[before], values[k], scale):
            current.append(k)
        else:
            if len(current) > 1:
                groups.append(current)
            current = [k]
    if len(current) > 1:
        groups.append(current)
    return groups


def near_best(values: Sequence[Real], scale: Scale = 'probability') -> list[int]:
    """Return, in order, the indices whose values may tie the largest (equal ones included)."""
    if not values:
        return []
    top = max(values)
    return [k for k, value in enumerate(values) if may_tie(value, top, scale)]


@contextmanager
def refused_past_budget(tied: str, budget: str = 'the compute budget',
                        alike: str = f'are equally probable to within {TIE_TOLERANCE:g}',
                        way_out: str = 'give only one of them, or demonstrations that tell '
                                       'them apart') -> Iterator[None]:
    """
    Weigh near-ties in the body; past its budget refuse (too_complex) saying what tied, how.

    The refusal reads "<tied> <alike>, and weighing them exactly would take more than
    <budget>; <way_out>", so the sender learns what to change.
    """
    try:
        yield
    except ComplexityError:
        raise ComplexityError(f'{tied} {alike}, and weighing them exactly would take more '
                              f'than {budget}; {way_out}') from None
