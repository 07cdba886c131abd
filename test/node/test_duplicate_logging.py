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

"""A re-sent demonstration or verdict is routine: counted on /diagnostics, logged at DEBUG."""

import pytest

from ros_peer import NodeProcess, write_params

RESENT = 50


@pytest.mark.parametrize('level', ['info', 'debug'])
def test_fifty_re_sent_demonstrations_log_no_info_line_and_are_counted(
        peer, tmp_path, grip_config, level):
    node = NodeProcess(write_params(tmp_path / 'params.yaml', grip_config),
                       tmp_path / 'node.log',
                       extra_ros_args=['--log-level', f'ambiguity_node:={level}'])
    try:
        peer.wait_ready()
        for _ in range(1 + RESENT):
            peer.demonstrate('grip', 'resent-1', type='ball', colour='green')
        peer.client.publish_feedback('grip', {'type': 'ball', 'colour': 'green'}, True,
                                     'verdict-1')
        peer.client.publish_feedback('grip', {'type': 'ball', 'colour': 'green'}, True,
                                     'verdict-1')
        peer.wait_diagnostics(lambda d: peer.counter('demonstration.duplicate') == RESENT
                              and peer.counter('feedback.duplicate') == 1)
        assert peer.counter('demonstration.accepted') == 1
        assert peer.latest['grip'].demonstrations == 1
    finally:
        assert node.stop() == 0, node.log()
    lines = node.log().splitlines()
    duplicates = [line for line in lines if 'duplicate demonstration' in line]
    verdicts = [line for line in lines if 'duplicate feedback' in line]
    assert not [line for line in lines if '[INFO]' in line and 'resent-1' in line]
    assert not [line for line in lines if '[INFO]' in line and 'verdict-1' in line]
    if level == 'info':
        assert duplicates == [] and verdicts == []
    else:   # still there for whoever asks for them
        assert len(duplicates) == RESENT and all('[DEBUG]' in line for line in duplicates)
        assert len(verdicts) == 1 and '[DEBUG]' in verdicts[0]
