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
The posterior weights of a cart-set family, chosen by the family's class.

The spaces know nothing of posteriors: this layer registers, per family class, the closed form
that weighs its members (:func:`functools.singledispatch`). A family without a registration is
weighed member by member from its list (:class:`~member_lists.ListedWeights`), which is exact
for any family small enough to list; a new family with a closed form registers it here.
"""

from functools import singledispatch

from .interval_sums import IntervalWeights
from .member_lists import ListedWeights, SingleOrWildcardWeights
from .member_weights import Evidence, MemberWeights, PowerSetWeights
from ..spaces.cart_sets import (CartSetFamily, IntervalFamily, PowerSetFamily, SingletonFamily,
                                ValueOrWildcardFamily)


@singledispatch
def family_weights(family: CartSetFamily, relevant: float, evidence: Evidence) -> MemberWeights:
    """Return the weighted members of one cart-set family under ``evidence`` (listed)."""
    return ListedWeights(tuple(family.members_containing(frozenset())), len(family.value_set),
                         relevant, evidence)


@family_weights.register
def _(family: PowerSetFamily, relevant: float, evidence: Evidence) -> MemberWeights:
    values = family.value_set.values
    return PowerSetWeights(len(values), lambda: values, relevant, evidence)


@family_weights.register
def _(family: ValueOrWildcardFamily, relevant: float, evidence: Evidence) -> MemberWeights:
    return SingleOrWildcardWeights(family.value_set.values, True, relevant, evidence)


@family_weights.register
def _(family: SingletonFamily, relevant: float, evidence: Evidence) -> MemberWeights:
    return SingleOrWildcardWeights(family.value_set.values, False, relevant, evidence)


@family_weights.register
def _(family: IntervalFamily, relevant: float, evidence: Evidence) -> MemberWeights:
    return IntervalWeights(family, relevant, evidence)
