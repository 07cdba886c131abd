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
The pure-Python core of lfd_ambiguity: no ROS import anywhere below this package.

Subpackages by concept, in reading order: ``spaces`` (the paper), ``feedback``, ``bayes``,
``acting``, ``persistence``, ``recordings``; ``session.TeachingSession`` is the facade the node
uses. The names below are re-exported lazily, so importing one subpackage (say the journal)
loads nothing else.
"""

from importlib import import_module

_EXPORTS = {
    'Ambiguity': 'spaces.ambiguity',
    'CartSet': 'spaces.cart_sets', 'CartSetFamily': 'spaces.cart_sets',
    'ExplicitFamily': 'spaces.cart_sets', 'FAMILIES': 'spaces.cart_sets',
    'PowerSetFamily': 'spaces.cart_sets', 'SingletonFamily': 'spaces.cart_sets',
    'ValueOrWildcardFamily': 'spaces.cart_sets',
    'CartesianSpace': 'spaces.hypothesis_spaces', 'HypothesisSpace': 'spaces.hypothesis_spaces',
    'UnrestrictedSpace': 'spaces.hypothesis_spaces',
    'Instance': 'spaces.value_sets', 'Primitive': 'spaces.value_sets',
    'ValueSet': 'spaces.value_sets',
    'Choice': 'acting.choosers', 'choose': 'acting.choosers',
    'ParameterChoice': 'acting.choosers',
    'load_params_file': 'config', 'primitive_config': 'config', 'PrimitiveConfig': 'config',
    'primitives_config': 'config',
    'ConfigError': 'errors', 'DemonstrationError': 'errors', 'JournalError': 'errors',
    'LfdError': 'errors',
    'Applied': 'persistence.events', 'DEMONSTRATION': 'persistence.events',
    'Event': 'persistence.events', 'FEEDBACK': 'persistence.events',
    'RESET': 'persistence.events',
    'default_journal_path': 'persistence.journal', 'Journal': 'persistence.journal',
    'JournalHealth': 'persistence.journal',
    'CartSetReport': 'learner', 'IntentionLearner': 'learner', 'SpaceReport': 'learner',
    'TeachingSession': 'session',
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    """Import a re-exported name from its module on first use (PEP 562)."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
    value = getattr(import_module(f'.{module}', __name__), name)
    globals()[name] = value
    return value
