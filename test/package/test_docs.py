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

"""The docs tell the truth: generated parameter tables match the specs, every link resolves."""

import dataclasses
import inspect
from pathlib import Path
import re
import shutil
import subprocess
import sys

from lfd_ambiguity.node import interfaces
from lfd_ambiguity.node.parameters import declare_primitives, PRIMITIVES
from lfd_ambiguity.tools import docs
import pytest

REPO = Path(__file__).resolve().parents[2]
DOCS = [REPO / 'README.md'] + sorted((REPO / 'docs').glob('*.md'))
LINK = re.compile(r'\[[^\]]*\]\(([^)\s]+)\)')


def _anchors(text: str) -> set[str]:
    """Return the heading anchors GitHub makes for a markdown page (code blocks skipped)."""
    anchors, seen, in_code = set(), {}, False
    for line in text.splitlines():
        in_code = in_code != line.startswith('```')
        heading = re.match(r'#+\s+(.*)', line)
        if heading and not in_code:
            slug = re.sub(r'[^\w\- ]', '', heading.group(1).strip().lower()).replace(' ', '-')
            anchors.add(f'{slug}-{seen[slug]}' if slug in seen else slug)
            seen[slug] = seen.get(slug, 0) + 1
    return anchors


def _tables(**changes) -> dict[str, str]:
    """Render the blocks, with the node spec called ``changes['name']`` modified."""
    name = changes.pop('name', None)
    specs = [dataclasses.replace(s, **changes) if s.name == name else s
             for s in docs.node_specs()]
    return {'node': docs.render_table(specs),
            'primitive': docs.render_table(docs.primitive_key_specs())}


def test_the_parameter_tables_in_the_docs_match_the_specs():
    assert docs.stale_files() == {}


def test_the_check_names_every_file_whose_tables_a_changed_spec_would_make_stale():
    stale = docs.stale_files(tables=_tables(name='choose_strategy', read_only=True))
    assert set(stale) == set(docs.FILES)
    assert all('differ' in problem for problem in stale.values())


def test_a_changed_default_or_description_is_caught_too():
    assert docs.stale_files(tables=_tables(name='diagnostics_period', default=2.0))
    assert docs.stale_files(tables=_tables(name='executor', description='Something else.'))


def test_the_command_line_check_exits_1_naming_the_stale_file(tmp_path):
    for name in docs.FILES:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(REPO / name, tmp_path / name)
    command = [sys.executable, '-m', 'lfd_ambiguity.tools.docs', '--root', str(tmp_path)]
    ok = subprocess.run(command + ['--check'], capture_output=True, text=True, cwd=REPO)
    assert ok.returncode == 0, ok.stderr
    page = tmp_path / 'docs' / 'configuration.md'
    page.write_text(page.read_text().replace('| `executor` | string |', '| `executor` | int |'))
    stale = subprocess.run(command + ['--check'], capture_output=True, text=True, cwd=REPO)
    assert stale.returncode == 1
    assert 'docs/configuration.md' in stale.stderr and 'README.md' not in stale.stderr
    written = subprocess.run(command + ['--write'], capture_output=True, text=True, cwd=REPO)
    assert written.returncode == 0 and 'docs/configuration.md' in written.stdout
    assert page.read_text() == (REPO / 'docs' / 'configuration.md').read_text()


def test_a_doc_without_its_markers_is_reported_not_silently_skipped(tmp_path):
    for name in docs.FILES:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text('# no tables here\n')
    stale = docs.stale_files(tmp_path)
    assert set(stale) == set(docs.FILES)
    assert all('<!-- parameters:node -->' in problem for problem in stale.values())


def test_the_primitives_row_is_the_spec_declare_primitives_declares():
    assert docs.primitive_key_specs()[0] is PRIMITIVES
    assert 'guard.declare(PRIMITIVES)' in inspect.getsource(declare_primitives)


def test_choose_strategy_is_described_as_writable_everywhere():
    for page in DOCS:
        for line in page.read_text().splitlines():
            if line.startswith('| `choose_strategy`'):
                assert '| writable |' in line, f'{page.name}: {line}'


@pytest.mark.parametrize('page', DOCS, ids=lambda p: p.relative_to(REPO).as_posix())
def test_every_relative_link_points_at_an_existing_file_and_heading(page):
    for target in LINK.findall(page.read_text()):
        if re.match(r'[a-z]+:', target):
            continue
        name, _, anchor = target.partition('#')
        path = (page.parent / name).resolve() if name else page
        assert path.exists(), f'{page.relative_to(REPO)}: broken link {target}'
        if anchor and path.suffix == '.md':
            assert anchor in _anchors(path.read_text()), \
                f'{page.relative_to(REPO)}: no heading for {target}'


def test_the_anchor_rule_follows_github():
    text = '# Plotting: `lfd_plot`\n```\n# not a heading\n```\n## A b\n## A b\n'
    assert _anchors(text) == {'plotting-lfd_plot', 'a-b', 'a-b-1'}


def _interfaces() -> list:
    return [interfaces.DEMONSTRATIONS, interfaces.FEEDBACK,
            interfaces.ambiguity_topic('<primitive>'), interfaces.intent_topic('<primitive>'),
            interfaces.DIAGNOSTICS,
            *interfaces.SERVICES]


def _qos_words(qos) -> list[str]:
    history = 'KEEP_ALL' if qos.history.name == 'KEEP_ALL' else f'KEEP_LAST {qos.depth}'
    return [qos.reliability.name, history, qos.durability.name]


@pytest.mark.parametrize('page', ['README.md', 'docs/interfaces.md'])
def test_the_interface_tables_match_node_interfaces(page):
    rows = [line for line in (REPO / page).read_text().splitlines() if line.startswith('| `')]
    for interface in _interfaces():
        row = next((r for r in rows if r.startswith(f'| `{interface.name}` (')), None)
        assert row is not None, f'{page}: no row for {interface.name}'
        package, kind = interface.type_.__module__.split('.')[:2]
        assert f'`{package}/{kind}/{interface.type_.__name__}`' in row, row
        for word in _qos_words(interface.qos) if interface.qos else ['services default']:
            assert word in row, f'{page}: {interface.name} is {word}: {row}'
