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

"""Every ros2 topic pub / service call line in README.md and docs/ fills its type exactly."""

import importlib
from pathlib import Path
import re
import shlex

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
PAGES = [REPO / 'README.md'] + sorted((REPO / 'docs').glob('*.md'))


def _commands(page: Path) -> list[list[str]]:
    """Return the ros2 pub/call command lines of a page's shell blocks, as tokens."""
    blocks = re.findall(r'```sh\n(.*?)```', page.read_text(), re.S)
    lines = '\n'.join(blocks).replace('\\\n', ' ').splitlines()
    found = []
    for line in lines:
        tokens = shlex.split(line)
        if tokens[:3] in (['ros2', 'topic', 'pub'], ['ros2', 'service', 'call']):
            found.append([t for t in tokens[3:] if not t.startswith('--')])
    return found


def _type(name: str):
    package, kind, leaf = name.split('/')
    cls = getattr(importlib.import_module(f'{package}.{kind}'), leaf)
    return cls.Request if kind == 'srv' else cls


def _fill(message, data: dict) -> None:
    """Set fields like ros2's YAML does; unknown names or wrong types raise."""
    fields = message.get_fields_and_field_types()
    for key, value in data.items():
        assert key in fields, f'{type(message).__name__} has no field {key!r}'
        kind = fields[key]
        if isinstance(value, dict):
            _fill(getattr(message, key), value)
        elif isinstance(value, list) and kind.startswith('sequence<') and '/' in kind:
            element = _type(kind[len('sequence<'):-1].replace('/', '/msg/', 1))
            items = []
            for item in value:
                child = element()
                _fill(child, item)
                items.append(child)
            setattr(message, key, items)
        else:
            current = getattr(message, key)
            if isinstance(current, (bool, str)):
                assert type(value) is type(current), f'{key}: {value!r} is no {kind}'
            setattr(message, key, value)   # the generated setter checks the rest


COMMANDS = {page.relative_to(REPO).as_posix(): _commands(page) for page in PAGES}
#: Where each interface must have a command line: the README shows the first step, the pages
#: of docs/ the interfaces they describe.
EXPECTED = {
    'README.md': {'/demonstrations'},
    'docs/interfaces.md': {'/demonstrations', '/choose_parameters', '/reset'},
    'docs/journal.md': {'/reset'},
    'docs/acting.md': {'/feedback', '/give_feedback', '/choose_parameters',
                       '/explain_hypotheses', '/suggest_demonstration'},
}


def test_the_docs_have_commands_for_every_new_interface():
    names = {c[0] for commands in COMMANDS.values() for c in commands}
    assert {'/demonstrations', '/choose_parameters', '/feedback', '/give_feedback',
            '/explain_hypotheses', '/suggest_demonstration', '/reset'} <= names


@pytest.mark.parametrize('page', sorted(EXPECTED))
def test_each_page_has_commands_for_the_interfaces_it_describes(page):
    assert EXPECTED[page] <= {c[0] for c in COMMANDS[page]}


@pytest.mark.parametrize('command', [c for commands in COMMANDS.values() for c in commands],
                         ids=[f'{page}:{c[0]}' for page, commands in COMMANDS.items()
                              for c in commands])
def test_docs_command_fills_its_type(command):
    name, type_name, text = command
    message = _type(type_name)()
    _fill(message, yaml.safe_load(text))
