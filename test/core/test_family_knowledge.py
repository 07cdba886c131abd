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

"""What a cart-set family knows lives in its class: no isinstance on a family elsewhere."""

import ast
from pathlib import Path

from lfd_ambiguity.core import CartSet, CartSetFamily, ValueSet
from lfd_ambiguity.core.bayes.family_weights import family_weights
from lfd_ambiguity.core.bayes.member_weights import Evidence
from lfd_ambiguity.core.bayes.posterior_factors import parameter_factor
import oracles

PACKAGE = Path(__file__).resolve().parents[2] / 'lfd_ambiguity'
CART_SETS = PACKAGE / 'core' / 'spaces' / 'cart_sets.py'


def family_names() -> set[str]:
    """Name every family class defined in cart_sets.py (and the base class)."""
    tree = ast.parse(CART_SETS.read_text())
    names = {'CartSetFamily'}
    grew = True
    while grew:
        grew = False
        for node in ast.walk(tree):
            if isinstance(node, ast.ClassDef) and node.name not in names and any(
                    isinstance(b, ast.Name) and b.id in names for b in node.bases):
                names.add(node.name)
                grew = True
    return names


def _named(node: ast.AST) -> set[str]:
    """Every name a class argument of isinstance mentions (names, attributes, tuples)."""
    return {n.id if isinstance(n, ast.Name) else n.attr for n in ast.walk(node)
            if isinstance(n, (ast.Name, ast.Attribute))}


def family_isinstance_calls() -> list[str]:
    """List 'path:line' of every isinstance naming a family outside cart_sets.py."""
    families = family_names()
    found = []
    for path in sorted(PACKAGE.rglob('*.py')):
        if path == CART_SETS:
            continue
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and (
                    node.func.id == 'isinstance') and len(node.args) == 2:
                named = _named(node.args[1])
                if named & families or any('FAMILIES' in n for n in named):
                    found.append(f'{path.relative_to(PACKAGE.parent)}:{node.lineno}')
    return found


def test_the_named_families_are_found_by_the_checker():
    assert {'PowerSetFamily', 'ValueOrWildcardFamily', 'SingletonFamily',
            'ExplicitFamily'} <= family_names()


def test_no_module_tests_a_family_by_isinstance_outside_cart_sets():
    assert family_isinstance_calls() == []


class EvenValuesFamily(CartSetFamily):
    """A family written for this test only: every non-empty subset of an even size, or {v}."""

    name = 'even_or_single'

    def _members(self) -> list[frozenset]:
        return [m for m in oracles.subsets(self.value_set.values) if len(m) % 2 == 0 or (
            len(m) == 1)]

    def count_containing(self, required) -> int:
        return sum(1 for m in self._members() if set(required) <= m)

    def members_containing(self, required):
        return (m for m in self._members() if set(required) <= m)

    def smallest_containing(self, required):
        return min(self.members_containing(required), key=len, default=None)


def test_a_new_family_is_one_class_the_defaults_answer_for():
    family = EvenValuesFamily(ValueSet('colour', ('red', 'green', 'blue')))
    members = list(family.members_containing(frozenset()))
    assert len(members) == 6
    assert family.count_members({'red'}, {'blue'}) == sum(
        1 for m in members if 'red' in m and 'blue' not in m) == 2
    assert [len(m) for m in family.members_by_size(frozenset(), frozenset({'blue'}))] == [
        1, 1, 2]
    assert family.representative_values({'green'}, set()) == ['green', 'red', 'blue']
    assert family.description() == {'cart_set': 'even_or_single'}
    assert CartSet(family).successor('red').size() == 3
    # The Bayes layer weighs it by listing its members, unregistered.
    weights = family_weights(family, 0.5, Evidence(3, {'red': 1}, 0.0))
    assert weights.measure(frozenset({'red'}), frozenset()).log_total > float('-inf')
    assert type(parameter_factor(family, 0.5, 0.0)).__name__ == 'ParameterFactor'
