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

"""The ambiguity message's stamp: the node's clock, system time or ROS time (/clock)."""

import time

from builtin_interfaces.msg import Time
from rclpy.qos import QoSProfile, ReliabilityPolicy
from ros_peer import NodeProcess, write_params
from rosgraph_msgs.msg import Clock

SIM_SECONDS = 4242


def seconds(stamp: Time) -> float:
    """Read a stamp as seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def test_without_sim_time_each_state_is_stamped_with_the_system_time(node, peer):
    peer.wait_ready()
    before = time.time()
    peer.demonstrate(type='ball', colour='green')
    state = peer.wait_demonstrations(1)
    after = time.time()
    assert before - 1.0 <= seconds(state.stamp) <= after + 1.0
    assert 0 <= state.stamp.nanosec < 1_000_000_000


def test_with_sim_time_each_state_is_stamped_with_the_time_on_clock(
        ros, tmp_path, grip_config, peer):
    process = NodeProcess(write_params(tmp_path / 'params.yaml', grip_config),
                          tmp_path / 'node.log', ['-p', 'use_sim_time:=true'])
    try:
        clock = peer.create_publisher(Clock, '/clock', QoSProfile(
            depth=1, reliability=ReliabilityPolicy.BEST_EFFORT))
        tick = peer.create_timer(0.05, lambda: clock.publish(
            Clock(clock=Time(sec=SIM_SECONDS, nanosec=7))))
        peer.wait_ready()
        stamped = []
        for count in range(1, 41):   # until the node has heard /clock
            peer.demonstrate(type='ball', colour='green')
            stamped.append(peer.wait_demonstrations(count).stamp)
            if stamped[-1].sec == SIM_SECONDS:
                break
        assert (stamped[-1].sec, stamped[-1].nanosec) == (SIM_SECONDS, 7), stamped
        assert all(s.sec in (0, SIM_SECONDS) for s in stamped), stamped
        peer.destroy_timer(tick)
    finally:
        assert process.stop() == 0, process.log()
