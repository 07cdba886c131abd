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

"""The node in a robot's ROS graph: param dump round trip, two robots, the old journal."""

import os
from pathlib import Path
import sqlite3
from typing import Any

from lfd_ambiguity.client import AmbiguityClient
from lfd_ambiguity.core import load_params_file, primitives_config
from lfd_ambiguity.core.persistence.fingerprint import describe
from lfd_ambiguity.tools.launching import PACKAGE_ROOT, ros_environment, start_module
import pytest
from rcl_interfaces.msg import ParameterType
from rcl_interfaces.srv import GetParameters, ListParameters
from rclpy.parameter import parameter_value_to_python
from ros_peer import LoggedProcess, NodeProcess, Peer
import yaml

CONFIG = PACKAGE_ROOT / 'config'


class ShortPathNode(LoggedProcess):
    """``python -m lfd_ambiguity.ambiguity_node`` on a shipped file, its journal the default."""

    def __init__(self, params_file: Path, log: Path, ros_home: Path, *ros_args: str) -> None:
        env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
        env['ROS_HOME'] = str(ros_home)
        self.process = start_module('lfd_ambiguity.ambiguity_node',
                                    ['--params-file', str(params_file), *ros_args], env,
                                    **self._open_log(log))


def _call(peer: Peer, kind, service: str, request) -> Any:
    client = peer.create_client(kind, service)
    try:
        assert peer.spin_until(client.service_is_ready, 20.0), f'{service} not available'
        future = client.call_async(request)
        assert peer.spin_until(future.done, 15.0), f'{service} did not answer'
        return future.result()
    finally:
        peer.destroy_client(client)


def param_dump(peer: Peer, node: str) -> dict[str, Any]:
    """Do what ``ros2 param dump`` does: list every name, then get them all in one call."""
    names = _call(peer, ListParameters, f'{node}/list_parameters',
                  ListParameters.Request()).result.names
    values = _call(peer, GetParameters, f'{node}/get_parameters',
                   GetParameters.Request(names=names)).values
    assert len(values) == len(names), 'get_parameters answered nothing: a name has no value'
    assert all(v.type != ParameterType.PARAMETER_NOT_SET for v in values)
    return {name: parameter_value_to_python(v) for name, v in zip(names, values)}


def params_file(path: Path, key: str, flat: dict[str, Any]) -> Path:
    """Write a dump as the CLI does: keyed by the node (or /**), nested by the dots."""
    nested: dict[str, Any] = {}
    for name, value in sorted(flat.items()):
        *parents, leaf = name.split('.')
        section = nested
        for parent in parents:
            section = section.setdefault(parent, {})
        section[leaf] = list(value) if isinstance(value, (list, tuple)) else value
    path.write_text(yaml.safe_dump({key: {'ros__parameters': nested}}))
    return path


def first_values(shipped: Path) -> tuple[str, dict[str, str]]:
    """Return the first primitive of a shipped file and the first value of each parameter."""
    mapping = load_params_file(str(shipped))
    primitive = mapping['primitives'][0]
    section = mapping[primitive]
    return primitive, {p: section[p]['values'][0] for p in section['parameters']}


def descriptions(path: Path) -> dict[str, Any]:
    """Return describe() of every primitive of a params file: what the journal fingerprints."""
    return {name: describe(config)
            for name, config in primitives_config(load_params_file(str(path))).items()}


@pytest.mark.parametrize('shipped, key', [('grip.yaml', '/**'),
                                          ('mixed_cart_sets.yaml', '/ambiguity_node')])
def test_a_param_dump_given_back_starts_a_node_with_the_same_learning(ros, tmp_path, shipped,
                                                                      key):
    primitive, demonstrated = first_values(CONFIG / shipped)
    journal = tmp_path / 'journal.sqlite3'
    peer = Peer(primitives=(primitive,))
    try:
        first = NodeProcess(CONFIG / shipped, tmp_path / 'first.log', journal=journal)
        peer.wait_ready(primitive)
        peer.demonstrate(primitive, 'dump-1', **demonstrated)
        taught = peer.wait_demonstrations(1, primitive)
        dumped = param_dump(peer, '/ambiguity_node')
        assert {'primitives', 'journal_path', f'{primitive}.space'} <= set(dumped)
        assert first.stop() == 0, first.log()
        dump = params_file(tmp_path / 'dump.yaml', key, dumped)
        assert descriptions(dump) == descriptions(CONFIG / shipped)
        peer.latest.clear()
        # Same journal: the node refuses (exit 2) a journal whose configuration fingerprint
        # differs, so starting and replaying it shows the same learning configuration.
        second = NodeProcess(dump, tmp_path / 'second.log', journal=journal)
        replayed = peer.wait_ready(primitive)
        assert (replayed.ambiguity, replayed.demonstrations, replayed.log2_ambiguity) == \
            (taught.ambiguity, taught.demonstrations, taught.log2_ambiguity)
        assert param_dump(peer, '/ambiguity_node') == dumped
        assert second.stop() == 0, second.log()
    finally:
        peer.destroy_node()


def test_explicit_members_are_dumped_and_unset_members_are_not_declared(ros, tmp_path):
    peer = Peer(primitives=('pick',))
    try:
        node = NodeProcess(CONFIG / 'mixed_cart_sets.yaml', tmp_path / 'node.log')
        peer.wait_ready('pick')
        dumped = param_dump(peer, '/ambiguity_node')
        assert dumped['pick.object.members'] == ['cup', 'bowl', 'plate', 'cup, bowl',
                                                 'cup, bowl, plate']
        assert dumped['pick.object.cart_set'] == 'explicit'
        assert not {'pick.colour.members', 'pick.grasp.members', 'pick.place.members'} & \
            set(dumped)
        assert node.stop() == 0, node.log()
    finally:
        peer.destroy_node()


def _events(journal: Path) -> int:
    with sqlite3.connect(journal) as db:
        return db.execute('SELECT COUNT(*) FROM events').fetchone()[0]


def test_two_robots_from_the_shipped_config_learn_apart_each_with_its_own_journal(ros,
                                                                                  tmp_path):
    grip = CONFIG / 'grip.yaml'
    robots = {ns: ShortPathNode(grip, tmp_path / f'{ns}.log', tmp_path, '-r', f'__ns:=/{ns}')
              for ns in ('robot1', 'robot2')}
    clients = {ns: AmbiguityClient(f'test_teacher_{ns}', namespace=f'/{ns}') for ns in robots}
    try:
        for client in clients.values():
            client.wait_for_node(30.0)
            assert client.wait_for_ambiguity('grip', timeout=20.0).demonstrations == 0
        clients['robot1'].demonstrate('grip', {'type': 'ball', 'colour': 'green'}, 'r1-1')
        for index, colour in enumerate(('red', 'blue')):
            clients['robot2'].demonstrate('grip', {'type': 'cube', 'colour': colour},
                                          f'r2-{index}')
        one = clients['robot1'].wait_for_ambiguity('grip', demonstrations=1, timeout=20.0)
        two = clients['robot2'].wait_for_ambiguity('grip', demonstrations=2, timeout=20.0)
        assert one.ambiguity == '8'   # the paper's H' after one green ball
        assert two.ambiguity != one.ambiguity
        assert clients['robot1'].explain('grip', top_n=1).hypotheses[0].phrase != \
            clients['robot2'].explain('grip', top_n=1).hypotheses[0].phrase
        assert clients['robot1'].latest_ambiguity('grip').demonstrations == 1
        journals = {ns: tmp_path / 'lfd_ambiguity' / ns / 'ambiguity_node' / 'journal.sqlite3'
                    for ns in robots}
        for ns, process in robots.items():
            assert f'journal {journals[ns]}: replayed 0 events' in process.log()
            assert process.stop() == 0, process.log()
        assert (_events(journals['robot1']), _events(journals['robot2'])) == (1, 2)
        assert not (tmp_path / 'lfd_ambiguity' / 'journal.sqlite3').exists()
    finally:
        for client in clients.values():
            client.destroy()
        for process in robots.values():
            process.kill()


def test_a_journal_at_the_old_default_path_is_named_at_warn_with_how_to_move_it(ros, tmp_path):
    old = tmp_path / 'lfd_ambiguity' / 'journal.sqlite3'
    old.parent.mkdir()
    old.write_bytes(b'')
    new = tmp_path / 'lfd_ambiguity' / 'ambiguity_node' / 'journal.sqlite3'
    node = ShortPathNode(CONFIG / 'grip.yaml', tmp_path / 'node.log', tmp_path)
    try:
        with AmbiguityClient('test_old_journal') as client:
            client.wait_for_ambiguity('grip', timeout=30.0)
        log = node.log()
        assert '[WARN]' in log and f'{old} (the default before' in log, log
        assert f'mv {old} {new}' in log and f'journal_path:={old}' in log, log
    finally:
        assert node.stop() == 0, node.log()
    quiet = ShortPathNode(CONFIG / 'grip.yaml', tmp_path / 'again.log', tmp_path)
    try:   # the new journal exists now: nothing to say
        with AmbiguityClient('test_old_journal_again') as client:
            client.wait_for_ambiguity('grip', timeout=30.0)
        assert 'the default before' not in quiet.log(), quiet.log()
    finally:
        assert quiet.stop() == 0, quiet.log()


def test_a_params_file_for_another_node_name_is_refused_naming_the_node_and_its_keys(
        tmp_path):
    keyed = tmp_path / 'keyed.yaml'
    keyed.write_text(yaml.safe_dump({'ambiguity_node': {'ros__parameters': {
        'primitives': ['grip']}}}))
    node = ShortPathNode(keyed, tmp_path / 'node.log', tmp_path, '-r', '__ns:=/robot1')
    node.process.wait(60)
    code = node.stop()
    log = node.log_path.read_text()
    assert code == 2, log
    assert 'primitives is not set for node /robot1/ambiguity_node' in log
    assert f'{keyed} has keys ambiguity_node' in log and '/**:' in log
    assert len([line for line in log.splitlines() if line.startswith('ambiguity_node:')]) == 1


def test_every_shipped_params_file_is_keyed_for_any_namespace_and_node_name():
    shipped = [path for path in sorted(CONFIG.glob('*.yaml'))
               if 'ros__parameters' in path.read_text()]
    assert len(shipped) >= 5
    for path in shipped:
        assert list(yaml.safe_load(path.read_text())) == ['/**'], path.name
