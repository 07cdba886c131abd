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

"""The main job end to end: node and teacher processes over DDS, as `make demo` runs it."""

import os
from pathlib import Path
import subprocess
import sys

from lfd_ambiguity.tools.launching import PACKAGE_ROOT, ros_environment


def test_demo_shows_ambiguity_falling_and_answers():
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    result = subprocess.run(
        [sys.executable, '-m', 'lfd_ambiguity.tools.demo', '--domain-id', env['ROS_DOMAIN_ID']],
        env=env, cwd=PACKAGE_ROOT, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = [line for line in result.stdout.splitlines() if line.startswith('grip ')]
    ambiguities = [line.split('ambiguity=')[1].split()[0] for line in lines]
    assert ambiguities == ['21', '8', '4', '2'], result.stdout
    assert "type: use 'ball' (acceptable: ball)" in result.stdout
    assert 'chosen_candidate=1' in result.stdout
    assert not our_processes(env['ROS_DOMAIN_ID']), 'the demo left processes behind'


def our_processes(domain_id: str) -> list[str]:
    """Return command lines of lfd_ambiguity processes running on ``domain_id``."""
    found = []
    for proc in Path('/proc').iterdir():
        try:
            environ = (proc / 'environ').read_bytes().split(b'\0')
            cmdline = (proc / 'cmdline').read_bytes().replace(b'\0', b' ').decode()
        except (OSError, ValueError):
            continue
        if f'ROS_DOMAIN_ID={domain_id}'.encode() in environ and 'lfd_ambiguity.' in cmdline:
            found.append(cmdline)
    return found
