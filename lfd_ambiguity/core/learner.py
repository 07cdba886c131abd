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

"""One primitive's learning state: its hypothesis space and what has been demonstrated."""

from dataclasses import dataclass, field, replace
from typing import Mapping, Optional, Sequence

from .ambiguity import Ambiguity
from .hypothesis_spaces import CartesianSpace, HypothesisSpace
from .value_sets import Instance, Primitive


@dataclass(frozen=True)
class CartSetReport:
    """The state of one parameter's cart set, ready to publish."""

    parameter: str
    family: str
    size: Ambiguity
    demonstrated_values: tuple[str, ...]


@dataclass(frozen=True)
class SpaceReport:
    """What the node publishes about one primitive after each accepted demonstration."""

    primitive: str
    space_kind: str
    demonstrations: int
    ambiguity: Ambiguity
    cart_sets: tuple[CartSetReport, ...]

    @property
    def collapsed(self) -> bool:
        """Tell whether the demonstrations left no hypothesis."""
        return self.ambiguity.collapsed


@dataclass
class IntentionLearner:
    """Positive examples in, a shrinking hypothesis space out (paper, Section 2.2)."""

    primitive: Primitive
    initial_space: HypothesisSpace
    space: HypothesisSpace = field(init=False)
    demonstrations: int = 0
    #: The last report and the space it describes: reused while the space stays the same.
    _report: Optional[tuple[HypothesisSpace, SpaceReport]] = field(
        default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.space = self.initial_space

    def demonstrate(self, pairs: Sequence[tuple[str, str]] | Mapping[str, str]) -> Instance:
        """Validate a demonstration and apply it; on refusal nothing changes."""
        instance = self.primitive.instance(pairs)
        self.space = self.space.successor(instance)
        self.demonstrations += 1
        return instance

    def reset(self) -> None:
        """Forget every demonstration of this primitive."""
        self.space = self.initial_space
        self.demonstrations = 0

    def report(self) -> SpaceReport:
        """
        Summarise the current space: exact ambiguity and per-parameter cart sets.

        While the space is unchanged (a demonstration of already-demonstrated values) the
        ambiguity and cart-set parts of the previous report are reused, as the same objects.
        """
        if self._report is not None and self._report[0] is self.space:
            previous = self._report[1]
            if previous.demonstrations != self.demonstrations:
                previous = replace(previous, demonstrations=self.demonstrations)
                self._report = (self.space, previous)
            return previous
        report = self._summarise()
        self._report = (self.space, report)
        return report

    def _summarise(self) -> SpaceReport:
        cart_sets: tuple[CartSetReport, ...] = ()
        if isinstance(self.space, CartesianSpace):
            cart_sets = tuple(
                CartSetReport(
                    parameter=c.parameter,
                    family=c.family.name,
                    size=Ambiguity.of(c.size()),
                    demonstrated_values=c.family.value_set.ordered(c.demonstrated))
                for c in self.space.cart_sets)
        return SpaceReport(self.primitive.name, self.space.kind, self.demonstrations,
                           self.space.ambiguity(), cart_sets)
