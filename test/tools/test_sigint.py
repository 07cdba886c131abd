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

"""Every executable exits 0 on SIGINT: ros2 launch reports any other exit as 'process has died'."""

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from lfd_ambiguity.tools.launching import PACKAGE_ROOT, ros_environment
import pytest
from ros_peer import NodeProcess
from test_demo import our_processes

GRIP = str(PACKAGE_ROOT / 'config' / 'grip.yaml')
PNG = b'\x89PNG\r\n\x1a\n'
SCRIPT = str(PACKAGE_ROOT / 'config' / 'grip_demonstrations.yaml')


def _commands(tmp_path: Path) -> dict[str, list[str]]:
    """Each executable, started so that it is still running when Ctrl-C comes."""
    journal = f'journal_path:={tmp_path / "journal.sqlite3"}'
    return {
        'ambiguity_node': ['-m', 'lfd_ambiguity.ambiguity_node', '--ros-args',
                           '--params-file', GRIP, '-p', journal],
        'teacher_node (waiting for a subscriber)': [
            '-m', 'lfd_ambiguity.tools.teacher', '--ros-args', '-p', f'script:={SCRIPT}',
            '-p', 'min_subscribers:=5', '-p', 'wait_timeout:=120.0'],
        'lfd_record (discovering its topic)': [
            '-m', 'lfd_ambiguity.tools.recorder', str(tmp_path / 'bag'),
            '--discovery-timeout', '120'],
        'lfd_plot --live (discovering the node)': [
            '-m', 'lfd_ambiguity.tools.plot', '--live', '--duration', '120',
            '--out', str(tmp_path / 'live.png')],
        'lfd_demo (running)': ['-m', 'lfd_ambiguity.tools.demo', '--timeout', '120'],
    }


def _interrupted(command: list[str], log: Path, after: float = 4.0) -> int:
    """Start ``python command``, Ctrl-C it after ``after`` seconds; return its exit code."""
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    with open(log, 'wb') as out:
        process = subprocess.Popen([sys.executable, *command], env=env, stdout=out,
                                   stderr=subprocess.STDOUT, cwd=log.parent,
                                   start_new_session=True)
        time.sleep(after)   # past start-up: imports, rclpy.init, the first spin
        assert process.poll() is None, log.read_text()
        os.killpg(process.pid, signal.SIGINT)   # what a terminal's Ctrl-C sends
        try:
            return process.wait(30)
        finally:
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGKILL)


@pytest.mark.parametrize('name', list(_commands(Path('/tmp'))))
def test_ctrl_c_ends_each_executable_with_exit_code_0(tmp_path, name):
    log = tmp_path / 'out.log'
    code = _interrupted(_commands(tmp_path)[name], log)
    assert code == 0, f'{name} exited {code} on SIGINT:\n{log.read_text()}'
    assert 'Traceback' not in log.read_text(), log.read_text()
    if name.startswith('lfd_demo'):   # it stopped the node and the teacher it started
        assert not our_processes(os.environ['ROS_DOMAIN_ID']), 'left processes behind'


def test_ctrl_c_ends_a_live_plot_with_the_points_it_saw(tmp_path):
    node = NodeProcess(Path(GRIP), tmp_path / 'node.log')
    try:
        log = tmp_path / 'plot.log'
        code = _interrupted(['-m', 'lfd_ambiguity.tools.plot', '--live', '--duration', '120',
                             '--primitives', 'grip', '--out', str(tmp_path / 'live.png')],
                            log, after=6.0)
        assert code == 0, log.read_text()
        assert 'interrupted after 1 points' in log.read_text(), log.read_text()
        assert (tmp_path / 'live.png').read_bytes()[:8] == PNG
    finally:
        assert node.stop() == 0, node.log()
