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
A stop never crashes the node; it closes everything the node opened, then leaves at once.

A callback still running when Ctrl-C shuts rclpy down must not crash the node.
"""

import os
from pathlib import Path
import signal
import subprocess
import sys

from lfd_ambiguity.core import Journal
from lfd_ambiguity.node import spinning
from lfd_ambiguity.node.ambiguity_node import AmbiguityNode
from lfd_ambiguity.tools.launching import (PACKAGE_ROOT, ros_environment, start_ambiguity_node,
                                           start_module)
import pytest
import rclpy
from rclpy.context import Context


class _Failing:
    """A publisher whose publish fails as rclpy's does (RCLError is a RuntimeError)."""

    def publish(self, msg) -> None:
        raise RuntimeError('Failed to publish: something else went wrong')


@pytest.fixture
def own_node(tmp_path):
    """Give our node in this process on its own context, so the test can shut it down."""
    context = Context()
    rclpy.init(context=context, args=[
        '--ros-args', '--params-file', str(PACKAGE_ROOT / 'config' / 'grip.yaml'),
        '-p', f'journal_path:={tmp_path / "journal.sqlite3"}'])
    node = AmbiguityNode(context=context)
    yield node, context
    node.destroy_node()
    context.try_shutdown()


def test_publishing_after_shutdown_is_skipped_not_raised(own_node):
    node, context = own_node
    node.publish_diagnostics()   # fine while running
    context.try_shutdown()       # what rclpy's SIGINT handler does
    with pytest.raises(RuntimeError, match='context is invalid'):
        node._diagnostics.publish(node._diagnostics.msg_type())   # rclpy itself refuses
    node.publish_diagnostics()   # the /diagnostics timer firing late
    node._publish_all()          # a demonstration callback finishing late


def test_a_publish_failure_while_running_is_not_hidden(own_node):
    node, _ = own_node
    with pytest.raises(RuntimeError, match='something else'):
        node._send(_Failing(), None)


def test_a_stop_request_ends_the_spin_and_the_clean_stop_snapshots(tmp_path, monkeypatch):
    context = Context()
    journal = tmp_path / 'journal.sqlite3'
    rclpy.init(context=context, args=[
        '--ros-args', '--params-file', str(PACKAGE_ROOT / 'config' / 'grip.yaml'),
        '-p', f'journal_path:={journal}'])
    node = AmbiguityNode(context=context)
    node.session.demonstrate('grip', {'type': 'ball', 'colour': 'red'}, 'd1')
    monkeypatch.setattr(spinning.STOP, 'signal', signal.SIGTERM)   # as the handler records
    try:
        assert spinning.spin_until_shutdown(node, 'single_threaded') == 0
    finally:
        context.try_shutdown()
    with Journal(journal) as opened:
        assert opened.latest_snapshot()[0] == 1   # written by the clean stop


#: Loaded by every Python process started with it on PYTHONPATH: says when finalisation runs.
FINALISATION_PROBE = '\n'.join([
    'import atexit, sys',
    'atexit.register(lambda: print("python finalisation ran", file=sys.stderr, flush=True))',
    ''])


@pytest.mark.parametrize('how', [('lfd_ambiguity.node.ambiguity_node', signal.SIGINT),
                                 ('lfd_ambiguity.node.executables', signal.SIGTERM)])
def test_a_stopped_node_closes_what_it_opened_then_leaves_without_python_finalisation(
        how, peer, tmp_path: Path):
    module, number = how
    probe = tmp_path / 'site'
    probe.mkdir()
    (probe / 'sitecustomize.py').write_text(FINALISATION_PROBE)
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    env['PYTHONPATH'] = f'{probe}{os.pathsep}{env["PYTHONPATH"]}'
    journal, log = tmp_path / 'journal.sqlite3', tmp_path / 'node.log'
    args = ['--params-file', str(PACKAGE_ROOT / 'config' / 'grip.yaml'),
            '-p', f'journal_path:={journal}']
    with open(log, 'wb') as out:
        process = (start_ambiguity_node(str(args[1]), env, args[2:], stdout=out,
                                        stderr=subprocess.STDOUT)
                   if module.endswith('ambiguity_node') else
                   start_module(module, args, env, stdout=out, stderr=subprocess.STDOUT))
        try:
            peer.wait_ready(timeout=60)
            for index in range(3):
                peer.demonstrate(ident=f'd{index}', type='ball', colour='red')
            peer.wait_demonstrations(3)
        finally:
            os.killpg(process.pid, number)
            code = process.wait(60)
    text = log.read_text()
    assert code == 0, text
    assert 'python finalisation ran' not in text, text
    assert 'Traceback' not in text, text
    assert not Path(f'{journal}-wal').exists()   # checkpointed: one file is the journal
    with Journal(journal) as opened:
        assert opened.latest_snapshot()[0] == 3   # the clean stop's snapshot
    # Its DDS participant was deleted, not left to time out: the peer sees the node go.
    assert peer.spin_until(lambda: 'ambiguity_node' not in peer.get_node_names(), 30)


def test_without_a_stop_python_still_finalises_a_started_process(tmp_path: Path):
    probe = tmp_path / 'site'
    probe.mkdir()
    (probe / 'sitecustomize.py').write_text(FINALISATION_PROBE)
    done = subprocess.run([sys.executable, '-c', 'pass'], capture_output=True, text=True,
                          env={**os.environ, 'PYTHONPATH': str(probe)})
    assert 'python finalisation ran' in done.stderr   # the probe itself works
