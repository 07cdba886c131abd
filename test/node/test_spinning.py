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

import pytest

from ros_peer import NodeProcess, Peer, write_params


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
