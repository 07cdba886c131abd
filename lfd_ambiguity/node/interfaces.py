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
Every topic and service of the node, with its type and QoS, in one place.

The node creates its entities from these; the client, the tools and the tests talk to it with
the same names and profiles, so a ros2 topic echo user and our own code see one graph.
Names are relative: they follow the node's namespace (-r __ns:=/robot1), except
/diagnostics, which is absolute as in diagnostic_updater.
"""

from dataclasses import dataclass
from typing import Any, Optional

from diagnostic_msgs.msg import DiagnosticArray
from lfd_ambiguity_msgs.msg import Ambiguity, Demonstration, Feedback, Intent
from lfd_ambiguity_msgs.srv import (ChooseParameters, ExplainHypotheses, GiveFeedback, Reset,
                                    SuggestDemonstration)
from lifecycle_msgs.srv import ChangeState, GetAvailableTransitions, GetState
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ..core.errors import ConfigError

#: Demonstrations must not be dropped: RELIABLE and KEEP_ALL (docs/benchmarks.md says why).
DEMONSTRATION_QOS = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                               reliability=ReliabilityPolicy.RELIABLE,
                               durability=DurabilityPolicy.VOLATILE)
#: Verdicts must not be dropped either: like demonstrations, RELIABLE and KEEP_ALL.
FEEDBACK_QOS = DEMONSTRATION_QOS
#: Latched: a subscriber that joins late still gets each primitive's current state.
AMBIGUITY_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                           reliability=ReliabilityPolicy.RELIABLE,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: Latched like the ambiguity: a late intent consumer still gets each primitive's intention.
INTENT_QOS = AMBIGUITY_QOS
#: As diagnostic_updater publishes /diagnostics: reliable, volatile, depth 1.
DIAGNOSTICS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.VOLATILE)


@dataclass(frozen=True)
class Interface:
    """One topic or service of the node: its name, type (``type_``) and QoS (topics only)."""

    name: str
    type_: Any
    qos: Optional[QoSProfile] = None


DEMONSTRATIONS = Interface('demonstrations', Demonstration, DEMONSTRATION_QOS)
FEEDBACK = Interface('feedback', Feedback, FEEDBACK_QOS)
DIAGNOSTICS = Interface('/diagnostics', DiagnosticArray, DIAGNOSTICS_QOS)
CHOOSE_PARAMETERS = Interface('choose_parameters', ChooseParameters)
RESET = Interface('reset', Reset)
GIVE_FEEDBACK = Interface('give_feedback', GiveFeedback)
EXPLAIN_HYPOTHESES = Interface('explain_hypotheses', ExplainHypotheses)
SUGGEST_DEMONSTRATION = Interface('suggest_demonstration', SuggestDemonstration)
SERVICES = (CHOOSE_PARAMETERS, RESET, GIVE_FEEDBACK, EXPLAIN_HYPOTHESES, SUGGEST_DEMONSTRATION)
#: rclpy's standard lifecycle services of the managed node (what ros2 lifecycle calls).
CHANGE_STATE = Interface('ambiguity_node/change_state', ChangeState)
GET_STATE = Interface('ambiguity_node/get_state', GetState)
GET_AVAILABLE_TRANSITIONS = Interface('ambiguity_node/get_available_transitions',
                                      GetAvailableTransitions)


def ambiguity_topic(primitive: str) -> Interface:
    """Return the latched ambiguity/<primitive> topic of one primitive."""
    return Interface(f'ambiguity/{primitive}', Ambiguity, AMBIGUITY_QOS)


def demonstration_topic(name: str) -> Interface:
    """Return one recognised-behaviour topic (demonstration_topics): the demonstrations QoS."""
    return Interface(name, Demonstration, DEMONSTRATION_QOS)


def intent_topic(primitive: str, type_: Any = Intent) -> Interface:
    """Return the latched intent/<primitive> topic (lfd_ambiguity_msgs or hri_actions_msgs)."""
    return Interface(f'intent/{primitive}', type_, INTENT_QOS)


def intent_message_type(package: str) -> Any:
    """Return the Intent type of ``package`` (intent_type); refuse hri_actions_msgs if absent."""
    if package != 'hri_actions_msgs':
        return Intent
    try:
        from hri_actions_msgs.msg import Intent as HriIntent
    except ImportError:
        raise ConfigError('intent_type hri_actions_msgs: that package is not installed (a full '
                          'ROS 2 install has ros-jazzy-hri-actions-msgs); use intent_type '
                          'lfd_ambiguity_msgs', 'invalid_parameter') from None
    return HriIntent
