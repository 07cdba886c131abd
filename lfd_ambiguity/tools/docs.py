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
Render the parameter tables of the docs from the node's parameter specs, so they cannot drift.

The tables sit in README.md and docs/configuration.md between marker comments
(``<!-- parameters:node -->`` ... ``<!-- /parameters:node -->``); ``--write`` rewrites the
blocks from ``NODE_PARAMETERS`` and the per-primitive spec builders, ``--check`` exits 1 and
names every stale file. A developer tool for the source tree: the docs are not installed.
"""

import argparse
from pathlib import Path
import re
import sys
from typing import Callable, Iterable, Mapping, Optional, Sequence

from rclpy.parameter import Parameter

from ..core.persistence.journal import default_journal_path
from ..node.parameters import (JOURNAL_PLACEHOLDER, NODE_PARAMETERS, parameter_specs,
                               ParameterSpec, primitive_specs, PRIMITIVES)

ROOT = Path(__file__).resolve().parents[2]
PRIMITIVE = '<primitive>'
PARAMETER = '<parameter>'
TYPE_NAMES = {Parameter.Type.STRING: 'string', Parameter.Type.STRING_ARRAY: 'string[]',
              Parameter.Type.INTEGER: 'integer', Parameter.Type.DOUBLE: 'double',
              Parameter.Type.BOOL: 'bool', Parameter.Type.DOUBLE_ARRAY: 'double[]'}
HEADER = ('| parameter | type | default | at run time | meaning |\n'
          '| --- | --- | --- | --- | --- |\n')
COMMAND = 'python -m lfd_ambiguity.tools.docs --write'


def node_specs() -> tuple[ParameterSpec, ...]:
    """Return the node-wide parameter specs, as the node declares them."""
    return NODE_PARAMETERS


def primitive_key_specs() -> tuple[ParameterSpec, ...]:
    """Return ``primitives`` and the per-primitive and per-parameter keys, with placeholders."""
    return ((PRIMITIVES,) + primitive_specs(PRIMITIVE)
            + parameter_specs(PRIMITIVE, PARAMETER))


#: Each block: its name in the markers, and where its specs come from.
BLOCKS: dict[str, Callable[[], Sequence[ParameterSpec]]] = {
    'node': node_specs, 'primitive': primitive_key_specs}
#: Which file holds which blocks (relative to the repository root).
FILES: dict[str, tuple[str, ...]] = {
    'README.md': ('node', 'primitive'), 'docs/configuration.md': ('node', 'primitive')}


def _cell(text: str) -> str:
    """Make text safe in a table cell: placeholders in code, pipes escaped."""
    return re.sub(r'<(\w+)>', r'`<\1>`', text.replace('|', '\\|'))


def _default(spec: ParameterSpec) -> str:
    if spec.default is None:
        return 'none'
    if spec.name == 'journal_path' and spec.node_default is not None:
        portable = default_journal_path({'ROS_HOME': '$ROS_HOME'}, JOURNAL_PLACEHOLDER)
        return f'`{portable}` (`ROS_HOME` defaults to `~/.ros`)'
    if isinstance(spec.default, str):
        return f"`'{spec.default}'`" if spec.default == '' else f'`{spec.default}`'
    return f'`{spec.default}`'


def _meaning(spec: ParameterSpec) -> str:
    notes = [spec.description]
    if spec.constraints:
        notes.append(spec.constraints[0].upper() + spec.constraints[1:] + '.')
    if spec.choices:
        notes.append('One of: ' + ', '.join(f'`{c}`' for c in spec.choices) + '.')
    for bounds in (spec.integer_range, spec.float_range):
        if bounds is not None:
            notes.append(f'Range {bounds[0]} to {bounds[1]}.')
    if spec.dynamic_typing:
        notes.append('An integer such as 0 is accepted.')
    return _cell(' '.join(notes))


def render_table(specs: Iterable[ParameterSpec]) -> str:
    """Return the markdown table of ``specs``: name, type, default, writability, meaning."""
    rows = [f'| `{spec.name}` | {TYPE_NAMES.get(spec.kind, spec.kind.name.lower())} '
            f'| {_default(spec)} | {"read-only" if spec.read_only else "writable"} '
            f'| {_meaning(spec)} |\n' for spec in specs]
    return HEADER + ''.join(rows)


def _markers(block: str) -> tuple[str, str]:
    return f'<!-- parameters:{block} -->', f'<!-- /parameters:{block} -->'


def rewrite(text: str, tables: Mapping[str, str], blocks: Iterable[str]) -> str:
    """Return ``text`` with each named block's content replaced by its table."""
    for block in blocks:
        start, end = _markers(block)
        pattern = re.compile(re.escape(start) + r'\n.*?' + re.escape(end), re.S)
        if not pattern.search(text):
            raise ValueError(f'no {start} ... {end} block; add the two marker lines '
                             'where the table belongs')
        text = pattern.sub(lambda _: f'{start}\n{tables[block]}{end}', text, count=1)
    return text


def stale_files(root: Path = ROOT,
                tables: Optional[Mapping[str, str]] = None) -> dict[str, str]:
    """Return each doc whose tables differ from the specs, with what is wrong."""
    tables = tables if tables is not None else {b: render_table(f()) for b, f in BLOCKS.items()}
    stale = {}
    for name, blocks in FILES.items():
        path = root / name
        if not path.exists():
            stale[name] = 'missing'
            continue
        text = path.read_text()
        try:
            if rewrite(text, tables, blocks) != text:
                stale[name] = 'parameter tables differ from lfd_ambiguity/node/parameters.py'
        except ValueError as error:
            stale[name] = str(error)
    return stale


def write(root: Path = ROOT) -> list[str]:
    """Rewrite every stale table block; return the names of the files changed."""
    tables = {b: render_table(f()) for b, f in BLOCKS.items()}
    changed = []
    for name, blocks in FILES.items():
        path = root / name
        text = path.read_text()
        try:
            new = rewrite(text, tables, blocks)
        except ValueError as error:
            raise ValueError(f'{name}: {error}') from None
        if new != text:
            path.write_text(new)
            changed.append(name)
    return changed


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Check (exit 1 naming stale files) or rewrite the generated parameter tables."""
    parser = argparse.ArgumentParser(
        prog='python -m lfd_ambiguity.tools.docs', description=__doc__.strip().splitlines()[0])
    action = parser.add_mutually_exclusive_group(required=True)
    action.add_argument('--check', action='store_true', help='exit 1 if a table is stale')
    action.add_argument('--write', action='store_true', help='rewrite the table blocks')
    parser.add_argument('--root', type=Path, default=ROOT, help='repository root')
    args = parser.parse_args(argv)
    if args.write:
        try:
            changed = write(args.root)
        except (OSError, ValueError) as error:
            print(f'docs: {error}', file=sys.stderr)
            return 2
        print('rewrote ' + ', '.join(changed) if changed else 'parameter tables up to date')
        return 0
    stale = stale_files(args.root)
    for name, problem in stale.items():
        print(f'{name}: {problem}; run {COMMAND}', file=sys.stderr)
    return 1 if stale else 0


if __name__ == '__main__':
    sys.exit(main())
