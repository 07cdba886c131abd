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

"""Shared test set-up: the source tree and test helpers importable, a private ROS_HOME."""

import os
from pathlib import Path
import sys
import tempfile

import pytest

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / 'test'))   # oracles, ros_peer, ros_domain, ... for every folder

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


@pytest.fixture(scope='module')
def ros():
    """Initialise rclpy in the test process, on this run's domain, for one test module."""
    import rclpy
    rclpy.init()
    yield
    rclpy.try_shutdown()


@pytest.fixture
def node(ros, tmp_path: Path, grip_config: dict):
    """Start a fresh node process on the paper's grip example (H')."""
    from ros_peer import NodeProcess, write_params
    process = NodeProcess(write_params(tmp_path / 'params.yaml', grip_config),
                          tmp_path / 'node.log')
    yield process
    assert process.stop() == 0, process.log()


@pytest.fixture
def client(ros):
    """Give the shipped client on its own node, in this test process's rclpy context."""
    from lfd_ambiguity.client import AmbiguityClient
    with AmbiguityClient(f'test_client_{os.getpid()}') as made:
        yield made


@pytest.fixture
def peer(ros):
    """Create a test peer, a recognition node and robot controller in one, on the domain."""
    from ros_peer import Peer
    created = Peer()
    yield created
    created.destroy_node()
