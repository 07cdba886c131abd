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
Bounded cost per DDS peer message: memory given back, logs rate-limited, text checked.

A peer that floods the node with oversized or refused demonstrations, or sends bytes that are
not UTF-8, must not bloat the node, fill its log files or have its text taken as a value.
"""

from collections import Counter
import os
from pathlib import Path
import re
import signal

from bad_input_catalogue import GRIP
from lfd_ambiguity.core import LfdError, primitives_config, TeachingSession
from lfd_ambiguity.core.limits import check_text
from lfd_ambiguity.node.ambiguity_node import MAX_BURST
from lfd_ambiguity.node.interfaces import DEMONSTRATIONS, RESET
from lfd_ambiguity.node.memory import PROFILES, use_node_profiles
from lfd_ambiguity.node.message_handlers import Outcome, RefusalLog
from lfd_ambiguity.tools.launching import ros_environment, start_module
from lfd_ambiguity_msgs.msg import Demonstration, ParameterValue
from lfd_ambiguity_msgs.srv import Reset
import pytest
from rclpy.duration import Duration
from rclpy.serialization import serialize_message

from ros_peer import LoggedProcess, NodeProcess, write_params

#: The test's flood: the issue's 1 GB of 10 MB strings, scaled down.
OVERSIZED = 5_000_000
FLOOD = 100


def rss_mb(pid: int) -> float:
    """Resident memory of a process, in MB."""
    for line in Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith('VmRSS:'):
            return int(line.split()[1]) / 1024
    raise AssertionError(f'no VmRSS for process {pid}')


def demonstration(ident: str, colour: str, kind: str = 'ball') -> Demonstration:
    return Demonstration(id=ident, primitive='grip', parameters=[
        ParameterValue(name='type', value=kind), ParameterValue(name='colour', value=colour)])


@pytest.fixture
def grip_node(ros, tmp_path: Path):
    """Start a node on the grip example with /diagnostics twice a second."""
    process = NodeProcess(write_params(tmp_path / 'params.yaml', GRIP), tmp_path / 'node.log',
                          ['-p', 'diagnostics_period:=0.5'])
    yield process
    assert process.stop() == 0, process.log()


# -- memory ---------------------------------------------------------------------------------

def test_memory_after_a_flood_of_oversized_demonstrations_stays_within_twice_idle(
        peer, grip_node):
    peer.wait_ready()
    peer.client.wait_until(lambda: False, 1.0)   # settled after start
    idle = rss_mb(grip_node.process.pid)
    for index in range(FLOOD):
        peer.publisher.publish(demonstration(f'big-{index}', 'x' * OVERSIZED))
        peer.client.wait_until(lambda: False, 0.001)
    peer.publisher.publish(demonstration('after', 'red'))
    peer.wait_demonstrations(1, timeout=120)   # in order: every oversized one was taken
    peer.wait_diagnostics(lambda d: peer.counter('refused.oversized_string') == FLOOD)
    after = rss_mb(grip_node.process.pid)
    assert after <= 2 * idle, f'RSS {idle:.0f} MB idle, {after:.0f} MB after the flood'


def test_the_node_uses_its_fast_dds_profile_unless_the_user_has_one(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    environ: dict[str, str] = {}
    assert use_node_profiles(environ)
    assert environ == {'FASTRTPS_DEFAULT_PROFILES_FILE': str(PROFILES),
                       'RMW_FASTRTPS_USE_QOS_FROM_XML': '1'}
    assert '<historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>' in PROFILES.read_text()
    for setting in ({'FASTRTPS_DEFAULT_PROFILES_FILE': '/etc/mine.xml'},
                    {'RMW_FASTRTPS_USE_QOS_FROM_XML': '0'},
                    {'RMW_FASTRTPS_PUBLICATION_MODE': 'ASYNCHRONOUS'},
                    {'RMW_IMPLEMENTATION': 'rmw_cyclonedds_cpp'}):
        given = dict(setting)
        assert not use_node_profiles(given) and given == setting
    (tmp_path / 'DEFAULT_FASTRTPS_PROFILES.xml').write_text('<dds/>')
    assert not use_node_profiles({})


# -- rate-limited refusal warnings ----------------------------------------------------------

class Clock:
    """A clock the test moves."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def refusal(reason: str, text: str = 'refused demonstration') -> Outcome:
    return Outcome('warning', f'{text}: {reason}', refusal=('demonstration', reason))


def test_a_refusal_lines_period_starts_again_once_written_so_late_writes_keep_a_second_apart():
    clock = Clock()
    log = RefusalLog(1.0, clock)
    assert log.line(refusal('unknown_value')) == 'refused demonstration: unknown_value'
    clock.now += 0.004                  # the line reached the log 4 ms after it was decided
    log.said(('demonstration', 'unknown_value'))
    clock.now += 0.998                  # a second after the decision, not after the write
    assert log.line(refusal('unknown_value')) is None
    clock.now += 0.006
    assert log.line(refusal('unknown_value')) == \
        'refused demonstration: unknown_value (and 1 more like it)'


def test_refusal_log_says_one_line_per_reason_a_second_and_how_many_it_held_back():
    clock = Clock()
    log = RefusalLog(1.0, clock)
    assert log.line(refusal('unknown_value')) == 'refused demonstration: unknown_value'
    assert log.line(refusal('empty_id')) == 'refused demonstration: empty_id'   # its own kind
    assert [log.line(refusal('unknown_value')) for _ in range(41)] == [None] * 41
    assert log.overdue() == []          # within the period: nothing yet
    clock.now += 0.99
    assert log.line(refusal('unknown_value')) is None
    clock.now += 0.02
    assert log.line(refusal('unknown_value')) == \
        'refused demonstration: unknown_value (and 42 more like it)'
    log.line(refusal('unknown_value'))
    log.line(refusal('unknown_value'))
    clock.now += 1.0
    assert log.overdue() == [
        'refused demonstration: 2 more like the last one (unknown_value); /diagnostics '
        'counts every one as refused.unknown_value']
    assert log.overdue() == []
    clock.now += 0.5
    assert log.line(refusal('unknown_value')) is None   # the overdue line counts as a line


STAMP = re.compile(r'^\[WARN\] \[(\d+\.\d+)\] \[ambiguity_node\]: refused demonstration')
HELD = re.compile(r'\(and (\d+) more like it\)$|: (\d+) more like the last one')


def test_a_flood_of_refusals_logs_a_line_a_second_and_accounts_for_every_one(
        peer, grip_node):
    peer.wait_ready()
    flood = 3000
    for index in range(flood):
        peer.publisher.publish(demonstration(f'purple-{index}', 'purple'))
    peer.publisher.publish(demonstration('after', 'red'))
    peer.wait_demonstrations(1, timeout=120)
    peer.wait_diagnostics(lambda d: peer.counter('refused.unknown_value') == flood)

    def lines() -> list[str]:
        return [line for line in grip_node.log().splitlines() if STAMP.match(line)]

    def accounted() -> int:
        return sum(1 + int(next(g for g in HELD.search(line).groups() if g))
                   if HELD.search(line) else 1 for line in lines())
    # The last held-back count is said once the kind went quiet (on the diagnostics timer).
    assert peer.spin_until(lambda: accounted() - len([
        line for line in lines() if 'more like the last one' in line]) == flood), lines()
    stamps = [float(STAMP.match(line).group(1)) for line in lines()]
    assert all(later - earlier >= 1.0 for earlier, later in zip(stamps, stamps[1:])), stamps
    assert len(lines()) < flood / 10
    assert all(len(line) < 1000 for line in grip_node.log().splitlines())


# -- text that is not valid -----------------------------------------------------------------

@pytest.mark.parametrize('text, named', [
    ('d\ufffd04', 'U+FFFD (what bytes that are not UTF-8 become: send UTF-8) at character 1'),
    ('tab\there', 'the control character U+0009 at character 3'),
    ('new\nline', 'the control character U+000A at character 3'),
    ('esc\x1b[2J', 'the control character U+001B at character 3'),
    ('c1 \x85', 'the control character U+0085 at character 3'),
    ('para\u2029', 'the line separator U+2029 at character 4'),
    ('lone \ud800', 'a lone surrogate U+D800 at character 5'),
])
def test_text_that_is_not_valid_is_refused_and_named(text, named):
    with pytest.raises(LfdError) as refused:
        check_text(text, 'demonstration id')
    assert refused.value.reason == 'bad_text'
    assert str(refused.value) == f'demonstration id is not valid text: {named} of {text!r}'


@pytest.mark.parametrize('text', ['ball', 'café', 'Würfel', '立方体', 'a b', 'x' * 256,
                                  'emoji \U0001f916', 'nbsp\u00a0ok'])
def test_valid_text_is_accepted_as_it_is(text):
    assert check_text(text, 'value') == text


def test_every_place_a_peer_names_something_refuses_text_that_is_not_valid():
    session = TeachingSession(primitives_config(GRIP))
    ball = [('type', 'ball'), ('colour', 'red')]
    attempts = {
        'id': lambda: session.demonstrate('grip', ball, 'd\x0704'),
        'value': lambda: session.demonstrate('grip', [('type', 'ba\ufffdll'),
                                                      ('colour', 'red')], 'd1'),
        'name': lambda: session.demonstrate('grip', [('ty\x00pe', 'ball'),
                                                     ('colour', 'red')], 'd2'),
        'primitive': lambda: session.demonstrate('gr\x1bip', ball, 'd3'),
        'verdict id': lambda: session.give_feedback('grip', ball, False, 'f\ufffd'),
        'candidate': lambda: session.choose('grip', [[('type', 'ball'), ('colour', 'r\ned')]]),
        'compact candidate': lambda: session.choose_rows('grip', ['type', 'colour'],
                                                         ['ball', 'r\x85ed']),
        'strategy': lambda: session.choose('grip', [], 'support\x00'),
        'reset id': lambda: session.reset('grip', 'r\u2028'),
    }
    for where, attempt in attempts.items():
        with pytest.raises(LfdError) as refused:
            attempt()
        assert refused.value.reason == 'bad_text', (where, refused.value)
    assert session.refused == Counter({'bad_text': len(attempts)})
    assert session.report('grip').demonstrations == 0


def test_bytes_that_are_not_utf8_over_dds_are_refused_not_learned(peer, grip_node):
    peer.wait_ready()
    wire = serialize_message(demonstration('dXX04', 'red'))
    assert wire.count(b'dXX04') == 1
    peer.publisher.publish(wire.replace(b'dXX04', b'd\xff\xfe04'))   # raw CDR: not UTF-8
    peer.publisher.publish(demonstration('after', 'green', 'cube'))
    state = peer.wait_demonstrations(1)
    peer.wait_diagnostics(lambda d: peer.counter('refused.bad_text') == 1)
    assert (state.demonstrations, peer.counter('demonstration.accepted')) == (1, 1)
    assert 'demonstration id is not valid text: U+FFFD' in grip_node.log(), grip_node.log()


# -- services during a flood ----------------------------------------------------------------

def test_choose_parameters_answers_during_a_flood_of_refused_demonstrations(peer, grip_node):
    peer.wait_ready()
    sent = 0
    answers = []
    while sent < 20_000:
        for _ in range(2000):
            peer.publisher.publish(demonstration(f'p{sent}', 'purple'))
            sent += 1
        answers.append(peer.choose(timeout=60))
    assert all(answer.success for answer in answers), [a.message for a in answers]
    peer.wait_diagnostics(lambda d: peer.counter('refused.unknown_value') == sent, timeout=120)
    assert os.path.getsize(grip_node.log_path) < 200 * 1000


class ManagedNode(LoggedProcess):
    """The managed node on the grip example, started unconfigured."""

    def __init__(self, folder: Path) -> None:
        self.process = start_module(
            'lfd_ambiguity.node.lifecycle_node',
            ['--params-file', str(write_params(folder / 'params.yaml', GRIP)),
             '-p', f'journal_path:={folder / "managed.sqlite3"}'],
            ros_environment(int(os.environ['ROS_DOMAIN_ID'])),
            **self._open_log(folder / 'managed.log'))


def test_a_node_not_taking_holds_one_burst_and_its_peer_keeps_the_rest_until_taken(
        client, tmp_path):
    # A full KEEP_ALL reader acknowledges nothing more, so a flood waits in the peer's
    # writer instead of lengthening the history Fast DDS scans for every sample it receives.
    managed = ManagedNode(tmp_path)
    try:
        assert client.lifecycle_state(timeout=20.0) == 'unconfigured'
        assert client.set_lifecycle('configure')   # inactive: nothing is taken
        publisher = client.publisher(DEMONSTRATIONS)
        assert client.wait_until(lambda: publisher.get_subscription_count() > 0, 20.0)
        sent = 4 * MAX_BURST
        for index in range(sent):
            publisher.publish(demonstration(f'red-{index}', 'red'))
        assert not publisher.wait_for_all_acked(Duration(seconds=3))
        assert client.set_lifecycle('activate')
        assert client.wait_for_ambiguity('grip', demonstrations=sent,
                                         timeout=60.0).demonstrations == sent
        assert publisher.wait_for_all_acked(Duration(seconds=30))
    finally:
        assert managed.stop() == 0, managed.log()


def flood_with_one_accepted_in_16(peer, start: int, groups: int) -> None:
    """Publish ``groups`` x (1 accepted, 15 refused) demonstrations: mostly refused bursts."""
    for group in range(start, start + groups):
        peer.publisher.publish(demonstration(f'red-{group}', 'red'))
        for index in range(15):
            peer.publisher.publish(demonstration(f'purple-{group}-{index}', 'purple'))


def test_requests_waiting_during_a_refusal_flood_are_answered_before_more_of_it(
        peer, grip_node):
    # The node is held still while a flood, then 8 resets, then more flood reach it: the
    # resets wait together. Each reset says how many accepted demonstrations it cleared; one
    # of every 16 is accepted, so any burst taken between two answers would clear some.
    peer.wait_ready()
    resets = peer.client.service(RESET)
    assert peer.spin_until(resets.service_is_ready)
    os.kill(grip_node.process.pid, signal.SIGSTOP)
    try:
        flood_with_one_accepted_in_16(peer, 0, 8)
        futures = [resets.call_async(Reset.Request(primitive='grip', id=f'r{k}'))
                   for k in range(8)]
        flood_with_one_accepted_in_16(peer, 8, 20)
    finally:
        os.kill(grip_node.process.pid, signal.SIGCONT)
    assert peer.spin_until(lambda: all(f.done() for f in futures), 60)
    answers = [f.result() for f in futures]
    assert all(a.success and not a.duplicate for a in answers), [a.message for a in answers]
    assert [a.demonstrations_cleared for a in answers[1:]] == [0] * 7, answers
    # Nothing accepted lost, nothing refused twice, in order: the last accepted one counts.
    peer.wait_diagnostics(lambda d: peer.counter('demonstration.accepted') == 28
                          and peer.counter('refused.unknown_value') == 28 * 15, timeout=60)
    cleared = answers[0].demonstrations_cleared
    assert peer.wait_demonstrations(28 - cleared).demonstrations == 28 - cleared


def test_a_refusal_lists_a_few_values_of_a_large_value_set_not_all():
    config = {'primitives': ['grip'], 'grip': {
        'space': 'power_set', 'parameters': ['colour'],
        'colour': {'values': [f'c{k}' for k in range(10_000)]}}}
    session = TeachingSession(primitives_config(config))
    with pytest.raises(LfdError) as refused:
        session.demonstrate('grip', [('colour', 'purple')], 'd1')
    assert refused.value.reason == 'unknown_value'
    assert str(refused.value) == ("grip: value 'purple' is not in the value set of 'colour' "
                                  '(c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, ... '
                                  '(9988 more))')
