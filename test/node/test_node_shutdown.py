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


"""A callback still running when Ctrl-C shuts rclpy down must not crash the node."""

import signal

from lfd_ambiguity.core import Journal
from lfd_ambiguity.node import spinning
from lfd_ambiguity.node.ambiguity_node import AmbiguityNode
from lfd_ambiguity.tools.launching import PACKAGE_ROOT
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
