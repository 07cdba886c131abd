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
Fault injection over real DDS: SIGKILL mid-stream, bursts, service calls during a stream.

Never timed: every assertion is about counts and states, with generous timeouts.
"""

from contextlib import closing
import os
import random
import sqlite3
import time

from lfd_ambiguity.core import primitives_config, TeachingSession
from lfd_ambiguity_msgs.msg import Demonstration, ParameterValue
from lfd_ambiguity_msgs.srv import ChooseParameters
import pytest
import rclpy

from ros_peer import NodeProcess, Peer, write_params

STREAM = 1000


def slot_config(values: int) -> dict:
    """One primitive whose every demonstration adds a new value: each prefix has its state."""
    return {'primitives': ['slot'],
            'slot': {'space': 'power_set', 'parameters': ['position'],
                     'position': {'values': [f'p{k}' for k in range(values)]}}}


class Oracle:
    """The state after each prefix of the stream, from the core in this process."""

    def __init__(self, config: dict, values: list[str]) -> None:
        session = TeachingSession(primitives_config(config))
        self.session = session
        self.reports = [session.report('slot')]
        for index, value in enumerate(values):
            self.reports.append(session.demonstrate('slot', [('position', value)], f'd{index}'))

    def matches(self, msg, prefix: int) -> bool:
        """Tell whether a received Ambiguity message is exactly the state after ``prefix``."""
        report = self.reports[prefix]
        return (msg.demonstrations, msg.ambiguity) == (prefix, str(report.ambiguity)) and [
            (c.parameter, c.size, tuple(c.demonstrated_values)) for c in msg.cart_sets] == [
            (c.parameter, str(c.size), c.demonstrated_values) for c in report.cart_sets]


def demonstration(index: int, value: str) -> Demonstration:
    return Demonstration(id=f'd{index}', primitive='slot',
                         parameters=[ParameterValue(name='position', value=value)])


@pytest.mark.parametrize('sync', ['full', 'normal'])
def test_sigkill_at_random_points_loses_no_acknowledged_demonstration(ros, tmp_path, sync):
    seed = int(os.environ.get('LFD_FAULT_SEED', random.SystemRandom().randrange(1 << 30)))
    kill_points = sorted(random.Random(seed).sample(range(20, STREAM - 20), 3))
    print(f'fault injection: seed {seed}, SIGKILL after the subscriber saw {kill_points}')
    config = slot_config(STREAM)
    values = [f'p{k}' for k in range(STREAM)]
    oracle = Oracle(config, values)
    params = write_params(tmp_path / 'params.yaml', config)
    journal = tmp_path / 'journal.sqlite3'
    acknowledged = 0      # the most demonstrations any ambiguity update ever showed
    sent = 0              # the most demonstrations ever published
    for round_index, kill_at in enumerate(kill_points + [None]):
        node = NodeProcess(params, tmp_path / f'node{round_index}.log', journal=journal,
                           extra_ros_args=['-p', 'diagnostics_period:=0.5',
                                           '-p', f'journal_sync:={sync}'])
        peer = Peer(['slot'])
        try:
            recovered = peer.wait_ready('slot', timeout=60).demonstrations
            # Everything a subscriber saw before the crash survived, exactly as it was.
            assert acknowledged <= recovered <= sent, (acknowledged, recovered, sent)
            assert oracle.matches(peer.latest['slot'], recovered)
            # At-least-once delivery: re-send everything not yet acknowledged, in order.
            resent_from = next_index = acknowledged
            while next_index < STREAM:
                batch_end = min(next_index + 25, STREAM)
                for index in range(next_index, batch_end):
                    peer.publisher.publish(demonstration(index, values[index]))
                next_index = sent_now = batch_end
                sent = max(sent, sent_now)
                rclpy.spin_once(peer, timeout_sec=0.01)
                if kill_at is not None and peer.latest['slot'].demonstrations >= kill_at:
                    break
            if kill_at is not None:
                assert peer.spin_until(
                    lambda: peer.latest['slot'].demonstrations >= kill_at, 120)
                node.kill()                                 # as a crash or power cut would
                rclpy.spin_once(peer, timeout_sec=0.05)     # updates already on the wire
            else:
                peer.wait_demonstrations(STREAM, 'slot', timeout=120)
            for msg in peer.history['slot']:    # every state anyone saw was a stream prefix
                assert oracle.matches(msg, msg.demonstrations)
            acknowledged = max(acknowledged, peer.latest['slot'].demonstrations)
            if kill_at is None:
                # The count is exact: re-sent but already journaled ones are duplicates.
                peer.wait_diagnostics(lambda d: int(d.get('ambiguity_node: learning', {}).get(
                    'demonstration.received', 0)) == STREAM - resent_from, timeout=60)
                assert peer.counter('demonstration.duplicate') == recovered - resent_from
                assert peer.counter('demonstration.accepted') == STREAM - recovered
                assert peer.counter('demonstration.refused') == 0
                journal_status = peer.diagnostics['ambiguity_node: journal']
                assert journal_status['journal_sync'] == sync
                assert journal_status['synchronous'] == sync.upper()
        finally:
            peer.destroy_node()
        if kill_at is None:
            assert node.stop() == 0, node.log()
        else:
            print(f'round {round_index}: recovered {recovered}, killed after seeing '
                  f'{acknowledged} of {sent} sent')
    assert acknowledged == STREAM
    with closing(sqlite3.connect(journal)) as db:
        ids = [row[0] for row in db.execute('SELECT event_id FROM events ORDER BY sequence')]
    # Exactly once: every demonstration journaled once, in stream order, nothing else.
    assert ids == [f'd{k}' for k in range(STREAM)]


GRIP = {'primitives': ['grip'],
        'grip': {'space': 'power_set', 'parameters': ['type', 'colour'],
                 'type': {'values': ['cube', 'ball']},
                 'colour': {'values': ['red', 'green', 'blue']}}}
BURST = 5000


def burst_message(index: int) -> tuple[Demonstration, str]:
    """Return the index-th burst message and what must become of it."""
    if index % 10 == 9:   # the previous message again, unchanged: a re-send
        return burst_message(index - 1)[0], 'duplicate' if (index - 1) % 10 != 7 else 'refused'
    colour = ('red', 'green', 'blue')[index % 3]
    primitive, outcome = 'grip', 'accepted'
    if index % 10 == 7:
        colour, outcome = 'purple', 'refused'
    elif index % 50 == 3:
        primitive, outcome = 'wave', 'refused'
    return Demonstration(id=f'b{index}', primitive=primitive, parameters=[
        ParameterValue(name='type', value=('cube', 'ball')[index % 2]),
        ParameterValue(name='colour', value=colour)]), outcome


@pytest.mark.parametrize('journaled', [True, False], ids=['journal', 'no-journal'])
def test_a_burst_of_5000_is_fully_accounted_for(ros, tmp_path, journaled):
    args = ['-p', 'diagnostics_period:=0.2']
    if not journaled:
        args += ['-p', 'journal_path:=""']
    node = NodeProcess(write_params(tmp_path / 'params.yaml', GRIP), tmp_path / 'node.log',
                       extra_ros_args=args)
    peer = Peer()
    try:
        peer.wait_ready(timeout=60)
        messages = [burst_message(k) for k in range(BURST)]
        expected = {o: sum(1 for _, e in messages if e == o)
                    for o in ('accepted', 'duplicate', 'refused')}
        started = time.monotonic()
        for msg, _ in messages:                      # as fast as the publisher can
            peer.publisher.publish(msg)
        published = time.monotonic()
        peer.wait_diagnostics(lambda d: int(d.get('ambiguity_node: learning', {}).get(
            'demonstration.received', 0)) == BURST, timeout=240)
        done = time.monotonic()
        for outcome, count in expected.items():
            assert peer.counter(f'demonstration.{outcome}') == count, outcome
        assert peer.counter('refused.unknown_value') + peer.counter(
            'refused.unknown_primitive') == expected['refused']
        state = peer.wait_demonstrations(expected['accepted'])
        assert state.demonstrations == expected['accepted']
        journal = peer.diagnostics['ambiguity_node: journal']
        if journaled:
            assert int(journal['events']) == expected['accepted'] and journal['errors'] == '0'
        else:
            assert journal['path'] == '' and journal['_level'] == '1'   # WARN: not durable
        print(f'burst ({"journal" if journaled else "no journal"}): {BURST} published in '
              f'{published - started:.2f} s, all accounted for after {done - started:.2f} s '
              f'(~{BURST / (done - started):.0f}/s incl. the diagnostics period)')
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()


def test_service_answers_during_a_stream_follow_a_prefix(ros, tmp_path):
    count = 200
    config = slot_config(count)
    values = [f'p{k}' for k in range(1, count)]     # prefix k accepts exactly p1..pk
    oracle = Oracle(config, values)
    answers = []
    for k, _ in enumerate(oracle.reports):
        session = TeachingSession(primitives_config(config))
        for index, value in enumerate(values[:k]):
            session.demonstrate('slot', [('position', value)], f'd{index}')
        answers.append(session.choose('slot'))
    node = NodeProcess(write_params(tmp_path / 'params.yaml', config), tmp_path / 'node.log')
    peer = Peer(['slot'])
    try:
        peer.wait_ready('slot', timeout=60)
        rng = random.Random(count)
        published, prefixes = 0, []
        while True:
            seen = peer.latest['slot'].demonstrations
            future = peer.choose_client.call_async(ChooseParameters.Request(primitive='slot'))
            burst = rng.randrange(1, 12)
            for index in range(published, min(published + burst, len(values))):
                peer.publisher.publish(demonstration(index, values[index]))
            published = min(published + burst, len(values))
            assert peer.spin_until(future.done, 30), 'choose_parameters did not answer'
            response = future.result()
            got = (response.success, response.message, response.chosen_candidate,
                   response.confidence, [(p.name, tuple(p.acceptable_values), p.value)
                                         for p in response.assignment])
            matching = [k for k in range(seen, published + 1) if got == (
                answers[k].success, answers[k].message, answers[k].chosen_candidate,
                answers[k].confidence, [(p.name, p.acceptable_values, p.value)
                                        for p in answers[k].assignment])]
            # Asked after seeing `seen`, answered before `published` were all applied.
            assert len(matching) == 1, (seen, published, got)
            prefixes.append(matching[0])
            if prefixes[-1] == len(values):
                break
        assert prefixes == sorted(prefixes)            # never an older state than before
        assert prefixes[0] <= 12 and prefixes[-1] == len(values)
        print(f'choose_parameters during the stream answered for prefixes {prefixes}')
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()


def test_a_journal_removed_mid_stream_then_sigkill_loses_nothing_acknowledged(ros, tmp_path):
    import shutil
    count = 300
    config = slot_config(count)
    values = [f'p{k}' for k in range(count)]
    oracle = Oracle(config, values)
    params = write_params(tmp_path / 'params.yaml', config)
    journal = tmp_path / 'home' / 'journal.sqlite3'
    node = NodeProcess(params, tmp_path / 'first.log', journal=journal)
    peer = Peer(['slot'])
    try:
        peer.wait_ready('slot', timeout=60)
        for index in range(count):
            peer.publisher.publish(demonstration(index, values[index]))
            if index == count // 2:
                shutil.rmtree(journal.parent)   # a clean-up mid-stream
            if index % 25 == 0:
                rclpy.spin_once(peer, timeout_sec=0.01)
        peer.wait_demonstrations(count, 'slot', timeout=120)
        acknowledged = peer.latest['slot'].demonstrations
        node.kill()                             # and then a crash
    finally:
        peer.destroy_node()
    assert 'journal restored' in node.log(), node.log()
    node = NodeProcess(params, tmp_path / 'second.log', journal=journal)
    peer = Peer(['slot'])
    try:
        recovered = peer.wait_ready('slot', timeout=60)
        assert recovered.demonstrations == acknowledged == count
        assert oracle.matches(recovered, count)
    finally:
        peer.destroy_node()
        assert node.stop() == 0, node.log()
