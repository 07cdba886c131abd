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

"""The node on rclpy's experimental EventsExecutor: it learns, answers and stops on Ctrl-C."""

from pathlib import Path
import subprocess
import sys

from lfd_ambiguity.tools.launching import PACKAGE_ROOT
import pytest

from ros_peer import NodeProcess, Peer, write_params

#: What a stop just after start-up does: the spin makes its executor on a context the signal
#: has shut down already.
LATE_EXECUTOR = """
import rclpy
from rclpy.context import Context
from lfd_ambiguity.node.spinning import make_executor
context = Context()
rclpy.init(context=context)
context.try_shutdown()
try:
    make_executor('single_threaded', context)
except Exception as error:
    print('refused:', type(error).__name__)
"""

#: A stop request whose wake-up from rclpy came and went (rclpy's handlers are off here): the
#: spin must still end, woken by the request itself.
MISSED_WAKE_UP = """
import signal, threading
import rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from lfd_ambiguity.node.spinning import spin
from lfd_ambiguity.node.stopping import STOP
rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
node = Node('spun_until_stopped')
threading.Timer(0.5, STOP._received, (signal.SIGINT, None)).start()
spin(node, '%s')
print('the spin ended:', STOP.signal == signal.SIGINT, STOP.wakers == [])
"""


@pytest.mark.parametrize('kind', ['single_threaded', 'events'])
def test_a_stop_request_ends_the_spin_even_when_rclpy_woke_it_too_early(kind):
    result = subprocess.run([sys.executable, '-c', MISSED_WAKE_UP % kind], cwd=PACKAGE_ROOT,
                            capture_output=True, text=True, timeout=30)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == 'the spin ended: True True', result.stderr


def test_node_on_the_events_executor(ros, tmp_path: Path, grip_config: dict):
    # Spun without a timeout this executor runs no callback at all (see spinning.py).
    node = NodeProcess(write_params(tmp_path / 'params.yaml', grip_config),
                       tmp_path / 'node.log', ['-p', 'executor:=events'])
    peer = Peer()
    try:
        assert peer.wait_ready().ambiguity == '21'
        for count, colour in enumerate(('green', 'red'), start=1):
            peer.demonstrate(type='ball', colour=colour)
            peer.wait_demonstrations(count)
        assert peer.latest['grip'].ambiguity == '4'
        answer = peer.choose(candidates=[{'type': 'cube', 'colour': 'blue'},
                                         {'type': 'ball', 'colour': 'blue'}])
        assert answer.success and answer.chosen_candidate == 1   # shares 1/4 and 1/2
        assert answer.confidence == pytest.approx(0.5)
    finally:
        peer.destroy_node()
        code = node.stop()
    assert code == 0, node.log()   # Ctrl-C ends it cleanly (no kill needed)


def test_an_executor_made_after_a_signal_shut_rclpy_down_fails_without_a_traceback():
    done = subprocess.run([sys.executable, '-c', LATE_EXECUTOR], capture_output=True,
                          text=True, cwd=PACKAGE_ROOT, timeout=60)
    assert done.returncode == 0, done.stderr
    assert 'refused: RCLError' in done.stdout   # spin_until_shutdown takes it as the stop
    assert 'Traceback' not in done.stderr and 'Exception ignored' not in done.stderr, \
        done.stderr
