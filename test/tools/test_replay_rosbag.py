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
A rosbag2 recorded off DDS replays, through the core, to exactly what the node published.

The real teacher node publishes a script to the real ambiguity node (explicit and mixed cart
sets); lfd_record records the demonstration and ambiguity topics into a bag; lfd_figure2
replays the bag with the rosbags library (no rclpy) and must match, message for message,
what the node published (seen by a test peer, and recorded in the same bag).
"""

import csv
import os
from pathlib import Path
import subprocess
import sys

from lfd_ambiguity.core import load_params_file
from lfd_ambiguity.core.recordings.replay import replay
from lfd_ambiguity.tools.launching import ros_environment, start_module
from lfd_ambiguity.tools.rosbag import AMBIGUITY_TYPE, from_bag, read_messages
import pytest

from ros_peer import LoggedProcess, NodeProcess, Peer, write_params

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / 'config'
PARAMS = CONFIG / 'mixed_cart_sets.yaml'
SCRIPT = CONFIG / 'mixed_demonstrations.yaml'


class Recorder(LoggedProcess):
    """lfd_record in its own process, its output in a file."""

    stop_timeout = 30.0

    def __init__(self, bag: Path, topics: list[str], latched: list[str], log: Path) -> None:
        self.process = subprocess.Popen(
            [sys.executable, '-m', 'lfd_ambiguity.tools.recorder', str(bag)]
            + [a for t in topics for a in ('--topic', t)]
            + [a for t in latched for a in ('--transient-local', t)],
            env=ros_environment(int(os.environ['ROS_DOMAIN_ID'])), start_new_session=True,
            **self._open_log(log))


def _published(messages) -> list[tuple]:
    return [(m.demonstrations, m.ambiguity, m.decimal_omitted, m.collapsed,
             [(c.parameter, c.family, c.size, list(c.demonstrated_values)) for c in m.cart_sets])
            for m in messages]


def _replayed(rows) -> list[tuple]:
    return [(r.report.demonstrations, r.report.ambiguity.decimal(), False, r.report.collapsed,
             [(c.parameter, c.family, c.size.decimal(), list(c.demonstrated_values))
              for c in r.report.cart_sets]) for r in rows]


def test_bag_recorded_off_dds_replays_to_what_the_node_published(ros, tmp_path):
    node = NodeProcess(PARAMS, tmp_path / 'node.log')
    peer = Peer(primitives=('pick',))
    recorder = None
    try:
        assert peer.wait_ready('pick', timeout=60).ambiguity == '280'
        # The latched topic is named as such: the recorder may not have discovered the node's
        # publisher yet (the peer's subscription alone makes the topic known).
        recorder = Recorder(tmp_path / 'bag', ['demonstrations'], ['ambiguity/pick'],
                            tmp_path / 'recorder.log')
        assert peer.spin_until(lambda: 'recording /ambiguity/pick' in recorder.log(), 60), \
            recorder.log()
        assert 'recording /demonstrations (lfd_ambiguity_msgs/msg/Demonstration, volatile)' \
            in recorder.log()
        assert 'recording /ambiguity/pick (lfd_ambiguity_msgs/msg/Ambiguity, transient_local)' \
            in recorder.log()
        # The recorder has the initial latched state, and the node and the recorder both
        # subscribe to demonstrations (the teacher waits for both, too).
        assert peer.spin_until(lambda: '/ambiguity/pick 1' in recorder.log(), 60), \
            recorder.log()
        assert peer.spin_until(lambda: peer.publisher.get_subscription_count() >= 2, 30)
        teacher = start_module('lfd_ambiguity.tools.teacher', [
            '-p', f'script:={SCRIPT}', '-p', 'period:=0.3', '-p', 'min_subscribers:=2'],
            ros_environment(int(os.environ['ROS_DOMAIN_ID'])))
        assert peer.spin_until(lambda: teacher.poll() is not None, 90) and teacher.wait() == 0
        peer.wait_demonstrations(3, 'pick', timeout=30)
        assert peer.spin_until(lambda: '/demonstrations 3' in recorder.log()
                               and '/ambiguity/pick 4' in recorder.log(), 30), recorder.log()
        assert recorder.stop() == 0
        assert 'wrote 3 messages on /demonstrations, 4 messages on /ambiguity/pick' \
            in recorder.log()
    finally:
        if recorder is not None and recorder.process.poll() is None:
            recorder.stop()
        peer.destroy_node()
        assert node.stop() == 0, node.log()
    bag = tmp_path / 'bag'
    seen = peer.history['pick']
    recorded = [m for _, m in read_messages(str(bag), 'ambiguity/pick', AMBIGUITY_TYPE)]
    assert [m.demonstrations for m in recorded] == [0, 1, 2, 3]
    assert _published(seen) == _published(recorded)

    demonstrations = from_bag(str(bag))
    assert [d.demonstration_id.rsplit('-', 1)[1] for d in demonstrations] == ['0', '1', '2']
    result = replay(load_params_file(str(PARAMS)), demonstrations)
    assert _replayed(result.series('pick', 'configured')) == _published(recorded)
    assert [r.report.ambiguity.value for r in result.rows] == [280, 24, 8, 4]
    assert [c.family for c in recorded[0].cart_sets] == [
        'explicit', 'value_or_wildcard', 'singletons', 'power_set']

    # The documented command, on the bag, without rclpy.
    done = subprocess.run(
        [sys.executable, '-c',
         'import sys; from lfd_ambiguity.tools.figure2 import main; code = main(sys.argv[1:]); '
         "assert 'rclpy' not in sys.modules; sys.exit(code)",
         '--params', str(PARAMS), '--demonstrations', str(bag), '--spaces', 'configured',
         '--csv', str(tmp_path / 'replay.csv'), '--png', str(tmp_path / 'replay.png')],
        capture_output=True, text=True, timeout=300, env=dict(os.environ, PYTHONPATH=str(REPO)))
    assert done.returncode == 0, done.stderr
    with open(tmp_path / 'replay.csv', newline='') as stream:
        rows = list(csv.DictReader(stream))
    assert [(int(r['demonstrations']), r['ambiguity']) for r in rows] == [
        (m.demonstrations, m.ambiguity) for m in recorded]
    assert [r['demonstration_id'] for r in rows[1:]] == [
        d.demonstration_id for d in demonstrations]


def test_bad_explicit_members_stop_the_node_with_a_clear_message(ros, tmp_path):
    parameters = load_params_file(str(PARAMS))
    parameters['pick']['object']['members'] = ['cup', 'cup, spoon']
    process = NodeProcess(write_params(tmp_path / 'bad.yaml', parameters), tmp_path / 'n.log')
    code = process.process.wait(timeout=60)
    process.stop()
    log = process.log()
    assert code == 2, log
    assert ("configuration error: pick.object.members: explicit cart set of 'object', member 1 "
            "['cup', 'spoon']: 'spoon' not in the value set") in log
    assert 'Traceback' not in log


def test_members_without_explicit_stop_the_node(ros, tmp_path):
    parameters = load_params_file(str(PARAMS))
    parameters['pick']['object']['cart_set'] = 'power_set'
    process = NodeProcess(write_params(tmp_path / 'bad.yaml', parameters), tmp_path / 'n.log')
    code = process.process.wait(timeout=60)
    process.stop()
    assert code == 2 and 'pick.object.members is set but the cart set is' in process.log()


def test_replay_refuses_a_bag_without_the_topic(tmp_path):
    from lfd_ambiguity.core import ConfigError
    (tmp_path / 'nobag').mkdir()
    with pytest.raises(ConfigError) as raised:
        from_bag(str(tmp_path / 'nobag'))
    assert raised.value.reason == 'bad_bag'
