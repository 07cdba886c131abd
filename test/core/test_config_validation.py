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

"""Configuration mistakes refused by the core: params files rcl would misread, bad values."""

import copy
from pathlib import Path
import unicodedata

from bad_input_catalogue import GRIP
from lfd_ambiguity.core import ConfigError, load_params_file, primitives_config
from lfd_ambiguity.core.config import scan_params_file
from lfd_ambiguity.core.limits import MAX_PAIRS, MAX_TEXT
import pytest

CONFIG = Path(__file__).resolve().parents[2] / 'config'
HEAD = '/**:\n  ros__parameters:\n    primitives: [grip]\n'


def _scan_refusal(tmp_path: Path, body: str, head: str = HEAD) -> ConfigError:
    path = tmp_path / 'params.yaml'
    path.write_text(head + body)
    with pytest.raises(ConfigError) as raised:
        scan_params_file(str(path))
    return raised.value


@pytest.mark.parametrize('body, reason, fragment', [
    ("    grip:\n      space: !!python/object/apply:os.system ['echo hi']\n", 'yaml_tag',
     'grip.space: YAML tag !!python/object/apply:os.system: rcl ignores tags and reads what '
     'is beneath as plain values; remove the tag (in FILE line 5)'),
    ('    grip:\n      colour:\n        values: [red, !!str 5]\n', 'yaml_tag',
     'grip.colour.values[1]: YAML tag !!str'),
    ('    grip:\n      space: !local power_set\n', 'yaml_tag', 'YAML tag !local'),
    ('    !!str grip: {space: power_set}\n', 'yaml_tag', 'grip: YAML tag !!str'),
    ('    journal_path: ~\n', 'null_value',
     "journal_path: no value (YAML null '~'): rcl reads it as the text '~'; give a value, or "
     'remove the key for its default (in FILE line 4)'),
    ('    grip:\n      space: null\n', 'null_value', 'grip.space: no value'),
    ('    grip:\n      space: power_set\n      space: singletons\n', 'duplicate_key',
     'grip.space: set twice (first on line 5); rcl keeps only the last one: merge them (in '
     'FILE line 6)'),
    ('    grip.space: power_set\n    grip:\n      space: singletons\n', 'duplicate_key',
     'grip.space: set twice (first on line 4); rcl keeps only the last one: keep one (in FILE '
     'line 6)'),
    ('    grip:\n      colour: {values: [red, [green]]}\n', 'nested_list',
     'grip.colour.values[1]: a list or mapping inside a list'),
    ('    grip:\n      colour: {values: [red, {green: 1}]}\n', 'nested_list',
     'grip.colour.values[1]'),
    ('    grip:\n      noun_parameter: "ty\\0pe"\n', 'bad_text',
     'grip.noun_parameter: a NUL character: rcl cuts the text there; remove it (in FILE line '
     '5)'),
    ('    grip: &g {space: power_set}\n    place: *g\n', 'yaml_alias',
     'a YAML alias (*g): rcl does not read aliases; write the value out (in FILE line 5)'),
])
def test_a_params_file_rcl_would_misread_is_refused_naming_key_file_and_line(
        tmp_path, body, reason, fragment):
    error = _scan_refusal(tmp_path, body)
    assert error.reason == reason
    assert fragment.replace('FILE', str(tmp_path / 'params.yaml')) in str(error), str(error)
    assert '\n' not in str(error)


def test_two_node_keys_may_set_the_same_parameter_but_one_key_not_twice(tmp_path):
    path = tmp_path / 'two.yaml'
    path.write_text(HEAD + 'ambiguity_node:\n  ros__parameters:\n    primitives: [place]\n')
    assert scan_params_file(str(path)) == {'primitives': 6}   # the last key that sets it
    error = _scan_refusal(tmp_path, '/**:\n  other: 1\n')
    assert error.reason == 'duplicate_key' and 'set twice (first on line 1)' in str(error)


def test_a_params_file_that_is_not_utf8_is_refused_with_its_line(tmp_path):
    path = tmp_path / 'latin1.yaml'
    path.write_bytes(HEAD.encode() + b'    grip:\n      space: \xe9\n')
    with pytest.raises(ConfigError, match=r'latin1.yaml: malformed YAML: not valid UTF-8 '
                       r'\(line 5, byte \d+\); save the file as UTF-8') as raised:
        scan_params_file(str(path))
    assert raised.value.reason == 'malformed_yaml'


def test_the_demo_reader_refuses_what_the_node_refuses(tmp_path):
    path = tmp_path / 'tagged.yaml'
    path.write_text(HEAD + '    grip:\n      space: !!str power_set\n')
    with pytest.raises(ConfigError, match='grip.space: YAML tag !!str') as raised:
        load_params_file(str(path))
    assert raised.value.reason == 'yaml_tag'


def test_every_shipped_file_scans_clean_and_names_each_parameter_by_its_line():
    lines = scan_params_file(str(CONFIG / 'grip.yaml'))
    assert set(lines) == {'primitives', 'grip.space', 'grip.parameters', 'grip.type.values',
                          'grip.colour.values'}
    text = (CONFIG / 'grip.yaml').read_text().splitlines()
    assert all(name.rsplit('.', 1)[-1] in text[line - 1] for name, line in lines.items())
    for path in sorted(CONFIG.glob('*.yaml')):
        scan_params_file(str(path))   # scripts too: nothing tagged, nothing twice


def _refusal(change) -> ConfigError:
    config = copy.deepcopy(GRIP)
    change(config)
    with pytest.raises(ConfigError) as raised:
        primitives_config(config)
    return raised.value


def _colour(values):
    return lambda c: c['grip']['colour'].update(values=values)


@pytest.mark.parametrize('change, reason, fragment', [
    (_colour(['red', 'red ', ' red']), 'untrimmed_value',
     "grip.colour.values[1] 'red ' has leading or trailing whitespace; write 'red'"),
    (_colour([' red', 'green']), 'untrimmed_value', "grip.colour.values[0] ' red'"),
    (_colour(['red', 'green', 'Red']), 'duplicate_value',
     "grip.colour.values: 'red' (position 0) and 'Red' (position 2) differ only in case or "
     'Unicode form; keep one'),
    (_colour(['caf\u00e9', 'cafe\u0301']), 'duplicate_value', 'differ only in case or Unicode'),
    (_colour(['red', 'gr\teen']), 'bad_text', "grip.colour.values[1] 'gr\\teen' is not "
     'printable text'),
    (_colour(['red', 'gr\u200been']), 'bad_text', 'is not printable text'),
    (_colour(['red', '\ud800']), 'bad_text', 'a lone surrogate'),
    (lambda c: c.update(primitives=['g' * (MAX_TEXT + 1)]), 'oversized_string',
     f'primitive {"g" * 20!r}... is {MAX_TEXT + 1} characters long (limit {MAX_TEXT}'),
    (lambda c: c['grip'].update(parameters=['type', 'c' * (MAX_TEXT + 1)]), 'oversized_string',
     f'is {MAX_TEXT + 1} characters long'),
    (lambda c: c['grip'].update(size={'values': ['s', 'm']}), 'unlisted_parameter',
     "grip.size.values: 'size' is not in grip.parameters (type, colour); add it there or "
     'drop its values'),
])
def test_a_value_set_no_teacher_could_demonstrate_is_refused(change, reason, fragment):
    error = _refusal(change)
    assert error.reason == reason
    assert fragment in str(error), str(error)


def test_exact_twins_keep_their_message():
    error = _refusal(_colour(['red', 'red']))
    assert (error.reason, str(error)) == ('duplicate_value',
                                          "value set of parameter 'colour' lists 'red' twice")


def _with_parameters(count: int) -> dict:
    names = [f'p{k}' for k in range(count)]
    section = {'space': 'power_set', 'parameters': names}
    section.update({name: {'values': ['a', 'b']} for name in names})
    return {'primitives': ['wide'], 'wide': section}


def test_more_parameters_than_a_demonstration_carries_are_refused_naming_the_limit():
    assert primitives_config(_with_parameters(MAX_PAIRS))['wide'].learner()
    with pytest.raises(ConfigError) as raised:
        primitives_config(_with_parameters(MAX_PAIRS + 1))
    assert raised.value.reason == 'too_many_parameters'
    assert str(raised.value) == (
        f'wide.parameters lists {MAX_PAIRS + 1} parameters (limit {MAX_PAIRS} per '
        'demonstration: every demonstration of wide would be refused); split wide into '
        f'primitives of at most {MAX_PAIRS} parameters')


def test_printable_unicode_values_are_kept_as_written():
    config = copy.deepcopy(GRIP)
    config['grip']['colour']['values'] = ['rot', 'gr\u00fcn',
                                          unicodedata.normalize('NFD', 'bl\u00e4u')]
    assert primitives_config(config)['grip'].primitive.value_sets[1].values[1] == 'gr\u00fcn'


def test_a_params_file_nested_too_deeply_is_refused_not_a_recursion_error(tmp_path):
    path = tmp_path / 'deep.yaml'
    path.write_text('/**:\n  ros__parameters:\n    a: ' + '{b: ' * 3000 + '1' + '}' * 3000 + '\n')
    with pytest.raises(ConfigError, match='nested too deeply') as raised:
        scan_params_file(str(path))
    assert raised.value.reason == 'malformed_yaml'
