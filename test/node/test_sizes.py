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

"""The shipped config/sizes.yaml over DDS: sizes as an interval, measured widths as numbers."""

from pathlib import Path

from lfd_ambiguity.core import load_params_file, primitives_config
from lfd_ambiguity_msgs.msg import Ambiguity
import pytest

from ros_peer import NodeProcess, Peer

SIZES = Path(__file__).resolve().parents[2] / 'config' / 'sizes.yaml'


def sizes(state: Ambiguity) -> list[tuple[str, str, str]]:
    return [(c.parameter, c.family, c.size) for c in state.cart_sets]


def green_ball(size: str) -> dict[str, str]:
    return {'type': 'ball', 'colour': 'green', 'size': size}


def test_the_shipped_sizes_file_is_read_with_its_wildcard_key():
    configs = primitives_config(load_params_file(str(SIZES)))
    size = configs['grip'].primitive.value_sets[2]
    assert (size.values, size.bins) == (('s', 'm', 'l', 'xl'), (0.03, 0.06, 0.10))


@pytest.fixture
def node(ros, tmp_path: Path):
    """Start a node on the shipped config/sizes.yaml (its ``/**`` key)."""
    process = NodeProcess(SIZES, tmp_path / 'node.log')
    yield process
    assert process.stop() == 0, process.log()


def test_widths_from_perception_narrow_the_size_interval(node):
    peer = Peer()
    try:
        state = peer.wait_ready()
        assert state.ambiguity == '210', node.log()   # 3 * 7 * 10
        assert sizes(state) == [('type', 'power_set', '3'), ('colour', 'power_set', '7'),
                                ('size', 'interval', '10')]

        peer.client.demonstrate('grip', green_ball('0.047'), 'width-0.047')   # m
        state = peer.wait_demonstrations(1)
        assert state.ambiguity == '48', node.log()    # 2 * 4 * 6
        assert [list(c.demonstrated_values) for c in state.cart_sets][2] == ['m']

        peer.client.demonstrate('grip', green_ball('l'), 'size-l')
        state = peer.wait_demonstrations(2)
        assert state.ambiguity == '32', node.log()    # 2 * 4 * 4
        assert [c.size for c in state.cart_sets] == ['2', '4', '4']

        peer.client.demonstrate('grip', green_ball('wide'), 'width-wide')
        answer = peer.client.give_feedback('grip', green_ball('wide'), True, 'verdict-wide')
        assert not answer.success
        assert "value 'wide' of 'size' is neither a bin name nor a number (bins s < 0.03 " \
            '<= m < 0.06 <= l < 0.1 <= xl)' in answer.message, answer.message
        assert peer.spin_until(lambda: "refused demonstration 'width-wide'" in node.log()), \
            node.log()
        peer.client.wait_until(lambda: False, 0.5)   # nothing else may arrive
        assert (peer.latest['grip'].demonstrations, peer.latest['grip'].ambiguity) == (2, '32')
        assert (answer.state.demonstrations, answer.state.ambiguity) == (2, '32')

        choice = peer.client.choose('grip', [green_ball('0.05'), green_ball('0.2')])
        assert choice.success and choice.chosen_candidate == 0, choice.message
        size = choice.assignment[2]
        assert (size.value, list(size.acceptable_values), size.numeric_range) == (
            'm', ['m', 'l'], '[0.03, 0.06)')
    finally:
        peer.destroy_node()
