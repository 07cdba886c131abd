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

"""The examples in the core types' docstrings run, and hold."""

import doctest
import importlib

import pytest

MODULES = ['lfd_ambiguity.core.spaces.ambiguity', 'lfd_ambiguity.core.spaces.cart_sets',
           'lfd_ambiguity.core.spaces.value_sets', 'lfd_ambiguity.core.feedback.semirings',
           'lfd_ambiguity.core.bayes.posterior_factors', 'lfd_ambiguity.core.limits']


@pytest.mark.parametrize('name', MODULES)
def test_docstring_examples_hold(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
    assert result.attempted >= 1, f'{name} has no example'
