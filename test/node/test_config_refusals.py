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

"""Every configuration mistake: exit 2 at start, one line naming it and the fix, no traceback."""

import copy
import os
from pathlib import Path
import re
import subprocess
import time

from bad_input_catalogue import GRIP
from lfd_ambiguity.core.limits import MAX_PAIRS
from lfd_ambiguity.tools.launching import ros_environment, start_ambiguity_node, start_module
from ros_peer import NodeProcess, write_params

CONFIG = Path(__file__).resolve().parents[2] / 'config'
#: How long the refusal cases, all started at once, may take together to exit (a safety net).
STARTS_WAIT = 300.0
HEAD = '/**:\n  ros__parameters:\n    primitives: [grip]\n'
GRIP_TEXT = ('    grip:\n      parameters: [type, colour]\n      type: {values: [cube, ball]}\n'
             '      colour: {values: [red, green, blue]}\n')


def grip_with(**settings) -> dict:
    """Return the grip mapping with dotted ``settings`` (``grip__colour__values``) applied."""
    config = copy.deepcopy(GRIP)
    for dotted, value in settings.items():
        *parents, leaf = dotted.split('__')
        section = config
        for parent in parents:
            section = section.setdefault(parent, {})
        section[leaf] = value
    return config


def _many_parameters(count: int) -> dict:
    names = [f'p{k}' for k in range(count)]
    return {'primitives': ['wide'], 'wide': {'parameters': names, **{
        name: {'values': ['a', 'b']} for name in names}}}


#: (family, case, params mapping or raw YAML text, extra ROS arguments, line fragments).
#: FILE in a fragment stands for the case's params file.
MISTAKES = [
    ('unknown key', 'a typo of a primitive setting', grip_with(grip__spcae='singletons'), (),
     ["grip.spcae: unknown setting of primitive 'grip'; did you mean 'space'?", '(in FILE line']),
    ('unknown key', 'a typo of a parameter setting',
     grip_with(grip__colour__cartset='singletons'), (),
     ["grip.colour.cartset: unknown setting of parameter 'colour' of 'grip'; did you mean "
      "'cart_set'?"]),
    ('unknown key', 'a typo of the noise', grip_with(grip__noize=0.1), (),
     ["grip.noize: unknown setting of primitive 'grip'; did you mean 'noise'?"]),
    ('unknown key', 'a typo of a node parameter', grip_with(jounral_path='/tmp/j.sqlite3'), (),
     ["jounral_path: unknown parameter of /ambiguity_node; did you mean 'journal_path'?"]),
    ('unknown key', 'a section of a parameter not listed',
     grip_with(grip__size={'values': ['s', 'm']}), (),
     ["grip.size.values: 'size' is not in grip.parameters (type, colour); add it there or "
      'drop its values']),
    ('unknown key', 'a section of a primitive not listed',
     grip_with(place={'space': 'power_set'}), (),
     ["place.space: 'place' is not in primitives (grip); add it there or drop the place "
      'section']),
    ('unknown key', 'a typo above the keys it hangs on to',
     {'primitives': ['grip'], 'grip': {'parameter': ['type'], 'type': {'values': ['a']}}}, (),
     ["grip.parameter: unknown setting of primitive 'grip'; did you mean 'parameters'?",
      '(also unknown: grip.type.values)']),
    ('unknown key', 'a typo given with -p', GRIP, ('-p', 'jounral_path:=/tmp/j.sqlite3'),
     ["jounral_path: unknown parameter of /ambiguity_node; did you mean 'journal_path'?",
      '(given with -p)']),
    ('duplicated primitive', 'primitives [grip, grip]', grip_with(primitives=['grip', 'grip']),
     (), ["primitives: 'grip' is listed twice"]),
    ('limit', 'more parameters than a demonstration carries', _many_parameters(MAX_PAIRS + 1),
     (), [f'wide.parameters lists {MAX_PAIRS + 1} parameters (limit {MAX_PAIRS} per '
          'demonstration']),
    ('limit', 'a primitive name longer than any message may carry',
     {'primitives': ['g' * 300], 'g' * 300: GRIP['grip']}, (),
     ['is 300 characters long (limit 256: no message could name it)']),
    ('diagnostics period', 'a period of a microsecond', grip_with(diagnostics_period=0.000001),
     (), ['diagnostics_period: 1e-06 is below 0.1 (0 switches it off); give 0 or at least 0.1']),
    ('YAML tag', 'a python object tag',
     HEAD + "    grip:\n      space: !!python/object/apply:os.system ['echo tagged']\n", (),
     ['grip.space: YAML tag !!python/object/apply:os.system: rcl ignores tags',
      '(in FILE line 5)']),
    ('YAML tag', 'a tag on a value of a list',
     HEAD + GRIP_TEXT.replace('green,', '!!str green,'), (),
     ['grip.colour.values[1]: YAML tag !!str']),
    ('value text', 'values with whitespace around', grip_with(
        grip__colour__values=['red', 'red ', ' red']), (),
     ["grip.colour.values[1] 'red ' has leading or trailing whitespace; write 'red'"]),
    ('value text', 'values that differ only in case', grip_with(
        grip__colour__values=['red', 'green', 'Red']), (),
     ["grip.colour.values: 'red' (position 0) and 'Red' (position 2) differ only in case"]),
    ('wrong type', 'numbers for a value set', grip_with(grip__colour__values=[1, 2, 3]), (),
     ["grip.colour.values: Trying to set parameter 'grip.colour.values' to '[1, 2, 3]' of type "
      "'INTEGER_ARRAY', expecting type 'STRING_ARRAY'; write a list of texts such as [red, "
      "green], quoting those YAML reads as numbers or booleans: ['1', 'yes']"]),
    ('wrong type', 'a boolean for a period', grip_with(diagnostics_period=True), (),
     ['diagnostics_period: True is not a number']),
    ('silent default', 'an empty list ROS drops', grip_with(grip__colour__cart_set=[]), (),
     ['grip.colour.cart_set is not set (ROS drops an empty list [] from a params file: it '
      "has no type); remove the key for its default ''"]),
    ('silent default', 'a YAML null rcl reads as text', HEAD + GRIP_TEXT
     + '    journal_path: ~\n', (), ["journal_path: no value (YAML null '~')"]),
    ('silent default', 'a key set twice', HEAD + GRIP_TEXT + '      space: singletons\n'
     '      space: interval\n', (),
     ['grip.space: set twice (first on line 8); rcl keeps only the last one: merge them']),
    ('silent default', 'a key set twice through a dotted name', HEAD + GRIP_TEXT
     + '    grip.parameters: [type]\n', (),
     ['grip.parameters: set twice (first on line 5); rcl keeps only the last one: keep one']),
    ('silent default', 'a list inside a list', HEAD + GRIP_TEXT.replace(
        '[red, green, blue]', '[red, [green, blue]]'), (),
     ['grip.colour.values[1]: a list or mapping inside a list']),
    ('silent default', 'an empty list of bins', grip_with(grip__colour__bins=[]), (),
     ['grip.colour.bins is not set (ROS drops an empty list [] from a params file: it has '
      'no type); remove the key, or give at least one item']),
    ('silent default', 'an empty list of primitives', grip_with(primitives=[]), (),
     ['primitives is not set (ROS drops an empty list [] from a params file: it has no '
      'type); give at least one item']),
]


def _params(tmp_path: Path, index: int, params) -> Path:
    path = tmp_path / f'case{index}.yaml'
    if isinstance(params, str):
        path.write_text(params)
        return path
    return write_params(path, params)


#: A log line of Fast DDS itself (e.g. a shared-memory port error when 25 nodes start at once).
_MIDDLEWARE_LINE = re.compile(r'^(\x1b\[[0-9;]*m)*\d{4}-\d\d-\d\d [0-9:.]+ (\x1b\[[0-9;]*m)*\['
                              r'(\x1b\[[0-9;]*m)*RTPS_')


def _ours(err: str) -> list[str]:
    """Return the stderr lines the node wrote, without the middleware's own log lines."""
    return [line for line in err.splitlines() if not _MIDDLEWARE_LINE.match(line)]


def _start(params: Path, tmp_path: Path, extra=(), module='lfd_ambiguity.node.ambiguity_node'):
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    journal = ['-p', f'journal_path:={tmp_path / (params.stem + ".sqlite3")}']
    if module == 'lfd_ambiguity.node.ambiguity_node':
        return start_ambiguity_node(str(params), env, [*journal, *extra],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return start_module(module, ['--params-file', str(params), *journal, *extra], env,
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_every_family_of_mistake_exits_2_with_one_line_naming_it(ros, tmp_path):
    cases = [(_params(tmp_path, index, params), extra, fragments)
             for index, (_, _, params, extra, fragments) in enumerate(MISTAKES)]
    processes = [_start(params, tmp_path, extra) for params, extra, _ in cases]
    deadline = time.monotonic() + STARTS_WAIT   # all start at once: on 2 loaded cores, minutes
    for (family, name, *_), (params, _, fragments), process in zip(MISTAKES, cases, processes):
        try:
            out, err = process.communicate(timeout=max(5.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            process.kill()
            out, err = process.communicate()
        assert process.returncode == 2, f'{family}: {name}: exit {process.returncode}\n{err}'
        assert _ours(out) == [] and 'Traceback' not in err, f'{name}:\n{out}{err}'
        lines = _ours(err)
        assert len(lines) == 1, f'{name}: not one line:\n{err}'
        assert lines[0].startswith('ambiguity_node: configuration error: '), lines[0]
        for fragment in fragments:
            assert fragment.replace('FILE', str(params)) in lines[0], f'{name}:\n{lines[0]}'


def test_the_managed_node_fails_configure_with_the_same_line_and_stays_up(
        ros, tmp_path, client):
    params = write_params(tmp_path / 'typo.yaml', grip_with(grip__spcae='singletons'))
    plain = _start(params, tmp_path)
    managed = _start(params, tmp_path, module='lfd_ambiguity.node.lifecycle_node')
    try:
        _, plain_err = plain.communicate(timeout=60)
        reason = plain_err.strip().split('ambiguity_node: ', 1)[1]
        assert reason.startswith('configuration error: grip.spcae: unknown setting')
        assert client.lifecycle_state(timeout=20.0) == 'unconfigured'
        assert not client.set_lifecycle('configure')
        assert client.lifecycle_state() == 'unconfigured'
        assert managed.poll() is None
    finally:
        managed.send_signal(2)
        _, managed_err = managed.communicate(timeout=30)
    assert managed.returncode == 0, managed_err
    assert f'configure failed: {reason}' in managed_err, managed_err
    assert 'Traceback' not in managed_err


def _started(process: NodeProcess, timeout: float = 60.0) -> bool:
    """Wait until the node says what it learns (it started) or exits."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and process.process.poll() is None:
        if 'learning ' in process.log():
            return True
        time.sleep(0.1)
    return 'learning ' in process.log()


def test_every_shipped_params_file_still_starts_and_zero_still_disables_diagnostics(
        ros, tmp_path):
    shipped = [path for path in sorted(CONFIG.glob('*.yaml'))
               if 'ros__parameters' in path.read_text()]
    assert len(shipped) >= 5
    processes = [NodeProcess(path, tmp_path / f'{path.stem}.log') for path in shipped]
    processes.append(NodeProcess(CONFIG / 'grip.yaml', tmp_path / 'quiet.log',
                                 ['-p', 'diagnostics_period:=0', '-r', '__node:=quiet_node']))
    try:
        for process in processes:
            assert _started(process), process.log()
    finally:
        codes = [process.stop() for process in processes]
    assert codes == [0] * len(processes), [process.log() for process in processes]
