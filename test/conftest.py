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

"""Shared test set-up: one ROS domain per test run, localhost-only discovery."""

import os
from pathlib import Path
import sys
import tempfile

import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))


def _reserve_domain() -> int:
    from lfd_ambiguity.launching import reserve_domain_id  # needs the path above
    return reserve_domain_id()


# Before anything imports rclpy: every node of this run, ours and the tests', shares a domain
# no other concurrent run is likely to use, and discovery never leaves the machine.
os.environ['ROS_DOMAIN_ID'] = str(_reserve_domain())
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
# Nodes of this run keep their default journal and logs in a temp ROS_HOME, never in ~/.ros.
_ROS_HOME = tempfile.TemporaryDirectory(prefix='lfd-test-ros-home-')
os.environ['ROS_HOME'] = _ROS_HOME.name


@pytest.fixture
def grip_config() -> dict:
    """Give the paper's two-parameter grip example as a parameter mapping."""
    return {
        'primitives': ['grip'],
        'grip': {
            'space': 'power_set',
            'parameters': ['type', 'colour'],
            'type': {'values': ['cube', 'ball']},
            'colour': {'values': ['red', 'blue', 'green']},
        },
    }
