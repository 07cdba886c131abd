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
The paper's part: value sets, cart sets, hypothesis spaces, Algorithm 1, ambiguity.

Read this subpackage first.

Bensch and Hellström, "On Ambiguity in Robot Learning from Demonstration", side by side:

- Definition 1, instance: a tuple of values, :data:`value_sets.Instance`.
- Definition 2, instance space I = V_1 x ... x V_k: :class:`value_sets.Primitive` (its value sets
  are :class:`value_sets.ValueSet`; ``Primitive.instance_space_size`` is |I|).
- Definitions 3 and 4, hypotheses and the unrestricted space 2^I minus the empty set:
  :class:`hypothesis_spaces.UnrestrictedSpace` (counted in closed form, never listed).
- Definition 5, ambiguity A = |H|: :class:`ambiguity.Ambiguity`, an exact integer kept symbolic
  (odd factors times a power of two) so that 2^144 - 1 or 2^(10^8) costs nothing.
- Definition 6, cart sets: a family of non-empty subsets of one value set,
  :class:`cart_sets.CartSetFamily` (power set H', value-or-? H'', singletons H''', explicit).
- Definition 7, the restricted (Cartesian) space C_1 x ... x C_k:
  :class:`hypothesis_spaces.CartesianSpace`.
- Definition 8, the successor space: ``HypothesisSpace.successor``.
- Definition 9 and Algorithm 1, successor cart sets {e in C_ij | d_i in e}: ``CartSet.successor``,
  O(1) per demonstration because the demonstrated values are a
  :class:`persistent_sets.PersistentSet`.
- Theorem 1, H_(j+1) = C_(1,j+1) x ... x C_(k,j+1): ``CartesianSpace.successor`` applies
  Algorithm 1 per parameter; test/core/test_theorem1.py checks it against Definition 8.
"""
