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

"""The pure-Python core of lfd_ambiguity: no ROS import anywhere below this package."""

from .ambiguity import Ambiguity
from .cart_sets import (CartSet, CartSetFamily, ExplicitFamily, FAMILIES, PowerSetFamily,
                        SingletonFamily, ValueOrWildcardFamily)
from .choosers import Choice, choose, ParameterChoice
from .config import load_params_file, primitive_config, PrimitiveConfig, primitives_config
from .errors import ConfigError, DemonstrationError, JournalError, LfdError
from .events import Applied, DEMONSTRATION, Event, FEEDBACK, RESET
from .hypothesis_spaces import CartesianSpace, HypothesisSpace, UnrestrictedSpace
from .journal import default_journal_path, Journal, JournalHealth
from .learner import CartSetReport, IntentionLearner, SpaceReport
from .session import TeachingSession
from .value_sets import Instance, Primitive, ValueSet

__all__ = [
    'Applied', 'DEMONSTRATION', 'default_journal_path', 'Event', 'FEEDBACK', 'Journal',
    'JournalError', 'JournalHealth', 'RESET',
    'Ambiguity', 'CartesianSpace', 'CartSet', 'CartSetFamily', 'CartSetReport', 'Choice',
    'choose', 'ConfigError', 'DemonstrationError', 'ExplicitFamily', 'FAMILIES',
    'HypothesisSpace', 'Instance', 'IntentionLearner', 'LfdError', 'load_params_file',
    'ParameterChoice', 'PowerSetFamily', 'Primitive', 'primitive_config', 'PrimitiveConfig',
    'primitives_config', 'SingletonFamily', 'SpaceReport', 'TeachingSession', 'UnrestrictedSpace',
    'ValueOrWildcardFamily', 'ValueSet',
]
