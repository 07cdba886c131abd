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
Every executable exits 0 on SIGINT: ros2 launch reports any other exit as 'process has died'.

The node also on SIGTERM (systemd, docker), at any moment: during a long replay, during a
burst, and on a second signal; no traceback, and the journal still replays to one state.
"""

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from benchmarks.bench_journal import append, demonstrations, write_journal
from lfd_ambiguity.client import AmbiguityClient
from lfd_ambiguity.core import Journal, load_params_file, primitives_config, TeachingSession
from lfd_ambiguity.tools.launching import PACKAGE_ROOT, ros_environment, start_ambiguity_node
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


def _interrupted(command: list[str], log: Path, after: float = 4.0,
                 number: int = signal.SIGINT) -> int:
    """Start ``python command``, Ctrl-C it after ``after`` seconds; return its exit code."""
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    with open(log, 'wb') as out:
        process = subprocess.Popen([sys.executable, *command], env=env, stdout=out,
                                   stderr=subprocess.STDOUT, cwd=log.parent,
                                   start_new_session=True)
        time.sleep(after)   # past start-up: imports, rclpy.init, the first spin
        assert process.poll() is None, log.read_text()
        os.killpg(process.pid, number)   # SIGINT: what a terminal's Ctrl-C sends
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


@pytest.mark.parametrize('module', ['lfd_ambiguity.node.ambiguity_node',
                                    'lfd_ambiguity.node.lifecycle_node'])
def test_sigterm_ends_the_node_and_the_managed_node_with_exit_code_0(tmp_path, module):
    log = tmp_path / 'out.log'
    code = _interrupted(['-m', module, '--ros-args', '--params-file', GRIP, '-p',
                         f'journal_path:={tmp_path / "journal.sqlite3"}'], log,
                        number=signal.SIGTERM)
    assert code == 0, f'{module} exited {code} on SIGTERM:\n{log.read_text()}'
    assert 'Traceback' not in log.read_text(), log.read_text()


@pytest.mark.parametrize('number', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
@pytest.mark.parametrize('after', [0.3, 0.8])   # past the interpreter's own start
def test_a_signal_while_the_console_script_still_loads_rclpy_exits_0(tmp_path, number, after):
    log = tmp_path / 'out.log'
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    script = ('import sys; from lfd_ambiguity.node.executables import ambiguity_node; '
              'sys.exit(ambiguity_node())')   # what the ambiguity_node console script runs
    with open(log, 'wb') as out:
        process = subprocess.Popen(
            [sys.executable, '-c', script, '--ros-args', '--params-file', GRIP, '-p',
             f'journal_path:={tmp_path / "journal.sqlite3"}'], env=env, stdout=out,
            stderr=subprocess.STDOUT, cwd=tmp_path, start_new_session=True)
        time.sleep(after)   # imports (rclpy and more) take longer than this
        code, seconds = _signalled(process, [number])
    assert code == 0, f'exit {code} after {seconds:.2f} s:\n{log.read_text()}'
    assert 'Traceback' not in log.read_text(), log.read_text()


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


# -- the node on SIGINT and SIGTERM at any moment -----------------------------------------

#: Events of the long replay: enough that it lasts seconds on any machine.
LONG_REPLAY = 300_000


def _node(journal: Path, log: Path) -> subprocess.Popen:
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    with open(log, 'ab') as out:
        return start_ambiguity_node(GRIP, env, ['-p', f'journal_path:={journal}'],
                                    stdout=out, stderr=subprocess.STDOUT, cwd=log.parent)


def _holds_open(process: subprocess.Popen, path: Path) -> bool:
    """Tell whether the process has ``path`` open (it opened the journal: replay is next)."""
    folder = Path(f'/proc/{process.pid}/fd')
    try:
        return any(os.readlink(fd) == str(path) for fd in folder.iterdir())
    except OSError:
        return False


def _signalled(process: subprocess.Popen, signals: list[int], gap: float = 0.05
               ) -> tuple[int, float]:
    """Send the signals to the process group ``gap`` apart; return its exit code and seconds."""
    started = time.monotonic()
    for number in signals:
        os.killpg(process.pid, number)
        time.sleep(gap)
    try:
        code = process.wait(30)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    return code, time.monotonic() - started


def _state(journal: Path):
    """Replay a journal in this process; return grip's state and the events journaled."""
    configs = primitives_config(load_params_file(GRIP))
    with Journal(journal) as opened:
        session = TeachingSession(configs, opened, snapshot_every=0)
        return session.report('grip'), opened.health().events


@pytest.mark.parametrize('signals', [[signal.SIGTERM], [signal.SIGINT],
                                     [signal.SIGINT, signal.SIGINT]],
                         ids=['SIGTERM', 'SIGINT', 'a second SIGINT'])
def test_a_signal_during_a_long_replay_exits_0_at_once(tmp_path, signals):
    journal = tmp_path / 'journal.sqlite3'
    write_journal(journal, LONG_REPLAY)
    log = tmp_path / 'node.log'
    process = _node(journal, log)
    deadline = time.monotonic() + 60
    while not _holds_open(process, journal):
        assert process.poll() is None and time.monotonic() < deadline, log.read_text()
        time.sleep(0.01)
    time.sleep(0.5)   # into the replay
    code, seconds = _signalled(process, signals)
    text = log.read_text()
    assert code == 0, f'exit {code} after {seconds:.2f} s:\n{text}'
    assert 'Traceback' not in text, text
    assert 'learning ' not in text, 'the replay ended before the signal: make it longer'
    print(f'{signals}: exit 0 {seconds:.3f} s after the first signal, during the replay')
    with Journal(journal) as opened:   # whole, and no snapshot of a half-replayed state
        assert opened.health().events == LONG_REPLAY and opened.latest_snapshot() is None


@pytest.mark.parametrize('signals', [[signal.SIGTERM], [signal.SIGINT, signal.SIGINT]],
                         ids=['SIGTERM', 'two SIGINTs'])
def test_a_signal_during_a_burst_exits_0_and_the_journal_replays_to_what_was_applied(
        ros, tmp_path, signals):
    journal = tmp_path / 'journal.sqlite3'
    log = tmp_path / 'node.log'
    process = _node(journal, log)
    with AmbiguityClient(f'test_sigint_{os.getpid()}') as client:
        client.wait_for_node(timeout=30.0)
        for k in range(3000):      # back to back: the node takes them in bursts
            client.demonstrate('grip', {'type': ('cube', 'ball')[k % 2],
                                        'colour': ('red', 'green', 'blue')[k % 3]}, f'b{k}')
        code, seconds = _signalled(process, signals)
    text = log.read_text()
    assert code == 0, f'exit {code} after {seconds:.2f} s:\n{text}'
    assert 'Traceback' not in text, text
    print(f'{signals}: exit 0 {seconds:.3f} s after the first signal, during a burst')
    report, events = _state(journal)
    assert report.demonstrations == events   # every journaled event applied, none twice
    configs = primitives_config(load_params_file(GRIP))
    with Journal(journal) as opened:         # the clean-stop snapshot agrees with the events
        whole = TeachingSession(configs)
        for _ in whole.replay(opened):
            pass
        assert whole.report('grip') == report


def test_a_journal_of_many_events_restarts_from_its_snapshot(tmp_path):
    journal = tmp_path / 'journal.sqlite3'
    write_journal(journal, 20_000)
    log = tmp_path / 'first.log'
    first = NodeProcess(Path(GRIP), log, journal=journal)    # replays all, then snapshots
    deadline = time.monotonic() + 120
    while 'learning ' not in first.log():
        assert first.process.poll() is None and time.monotonic() < deadline, first.log()
        time.sleep(0.05)
    assert first.stop() == 0, first.log()
    assert 'replayed 20000 events in' in first.log(), first.log()
    with Journal(journal) as opened:
        append(opened, demonstrations(5, 20_000))
    second = NodeProcess(Path(GRIP), tmp_path / 'second.log', journal=journal)
    deadline = time.monotonic() + 60
    while 'learning ' not in second.log():
        assert second.process.poll() is None and time.monotonic() < deadline, second.log()
        time.sleep(0.05)
    assert second.stop() == 0, second.log()
    assert 'replayed 20005 events (20000 from the snapshot at event #20000, 5 after it)' \
        in second.log(), second.log()
