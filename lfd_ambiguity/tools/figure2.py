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
Reproduce the paper's Figure 2, or replay recorded demonstrations, through the node's core.

Given a params file (value sets and spaces), the spaces to compare and a demonstration
sequence (a teacher script, a CSV or a rosbag2 recorded off the demonstration topic), write a
CSV of the exact ambiguity per step per space and a log-scale PNG. No rclpy: it runs anywhere
the core does. ``lfd_figure2 --help`` lists the options; README.md shows examples.
"""

import argparse
from copy import deepcopy
from dataclasses import replace
from math import ceil, floor, log2
from pathlib import Path
import sys
from typing import Optional, Sequence, TextIO

from .launching import shipped
from ..core.config import load_params_file, SPACE_KINDS
from ..core.errors import LfdError
from ..core.recordings.demonstration_sources import from_csv, from_script
from ..core.recordings.replay import (CONFIGURED, PAPER_NAMES, PAPER_SPACES, RecordedDemonstration,
                                      Replay, replay, with_space, write_csv)

SECTION3 = 'section3.yaml'
FIGURE2_DEMONSTRATIONS = 'figure2_demonstrations.yaml'
#: Console cells show the decimal up to this length, else 2^log2 (the CSV has every digit).
CONSOLE_DIGITS = 48
_LOG2_10 = log2(10)
#: How a curve is labelled: the paper's names, and ours for the interval curves.
NAMES = dict(PAPER_NAMES)
INTERVAL_SUFFIX = '_interval'


def interval_space(parameter: str) -> str:
    """Name the curve of H' with ``parameter`` as an interval family (ours, not the paper's)."""
    name = f'{parameter}{INTERVAL_SUFFIX}'
    NAMES[name] = f"H' with {parameter} as intervals (ours, not the paper's)"
    return name


def with_interval(mapping, parameter: str) -> dict:
    """Return the configuration in H' with ``parameter`` an interval family wherever it occurs."""
    from ..core.errors import ConfigError
    changed = with_space(mapping, 'power_set')
    found = False
    for name in changed.get('primitives') or []:
        section = changed.get(name)
        if isinstance(section, dict) and parameter in (section.get('parameters') or []):
            section[parameter] = dict(deepcopy(section.get(parameter) or {}),
                                      cart_set='interval')
            found = True
    if not found:
        raise ConfigError(f'--interval {parameter}: no primitive has a parameter {parameter!r}; '
                          'name one of the parameters in the params file', 'unknown_parameter')
    return changed


def replay_with_intervals(mapping, demonstrations: Sequence[RecordedDemonstration],
                          spaces: Sequence[str], ordered: Sequence[str]) -> Replay:
    """Replay in ``spaces``, plus one curve per ``ordered`` parameter as an interval family."""
    result = replay(mapping, demonstrations, spaces)
    rows = list(result.rows)
    for parameter in ordered:
        extra = replay(with_interval(mapping, parameter), demonstrations, (CONFIGURED,))
        name = interval_space(parameter)
        rows += [replace(r, space=name) for r in extra.rows]
    rows.sort(key=lambda r: r.step)    # stable: each step keeps its spaces in order
    return Replay(tuple(rows), result.refusals)


def load_demonstrations(path: str, topic: str = 'demonstrations') -> list[RecordedDemonstration]:
    """Read demonstrations from a rosbag2 (folder or its .db3/.mcap), a .csv or a .yaml script."""
    from ..core.errors import ConfigError
    if not Path(path).exists():
        raise ConfigError(f'{path}: no such file or folder', 'missing_file')
    suffix = Path(path).suffix.lower()
    if Path(path).is_dir() or suffix in ('.db3', '.mcap'):
        from .rosbag import from_bag   # rosbags only when a bag is read
        return from_bag(path, topic)
    if suffix == '.csv':
        return from_csv(path)
    if suffix in ('.yaml', '.yml'):
        return from_script(path)
    raise ConfigError(f'{path}: expected a rosbag2 folder, a .db3/.mcap, a .csv or a teacher '
                      'script .yaml', 'unknown_format')


def _cell(row) -> str:
    text = row.report.ambiguity.decimal(CONSOLE_DIGITS)
    return text if text is not None else f'2^{row.report.ambiguity.log2:.6f}'


def _short(ambiguity) -> str:
    """Label a plotted point exactly: its decimal, 2^k, or an explicit approximation."""
    text = ambiguity.decimal(9)
    if text is not None:
        return text
    value = ambiguity.value
    if value is not None and value & (value - 1) == 0:
        return f'2^{value.bit_length() - 1}'
    return f'≈2^{ambiguity.log2:.2f}'


def print_table(result: Replay, stream: TextIO) -> None:
    """Print one line per step: the ambiguity of each primitive in each space."""
    columns = list(dict.fromkeys((r.report.primitive, r.space) for r in result.rows))
    label = {c: (NAMES.get(c[1], c[1]) if len({p for p, _ in columns}) == 1
                 else f'{c[0]} {NAMES.get(c[1], c[1])}') for c in columns}
    steps: dict[int, dict] = {}
    for row in result.rows:
        steps.setdefault(row.step, {'id': row.demonstration_id})[
            (row.report.primitive, row.space)] = _cell(row)
    widths = {c: max([len(label[c])] + [len(s.get(c, '')) for s in steps.values()])
              for c in columns}
    id_width = max([2] + [len(s['id']) for s in steps.values()])
    print(f'{"step":>4}  {"id":<{id_width}}  '
          + '  '.join(f'{label[c]:>{widths[c]}}' for c in columns), file=stream)
    for step, cells in sorted(steps.items()):
        print(f'{step:>4}  {cells["id"]:<{id_width}}  '
              + '  '.join(f'{cells.get(c, ""):>{widths[c]}}' for c in columns), file=stream)


def plot(result: Replay, path: str, unrestricted_offset: float = 0.0,
         title: Optional[str] = None) -> None:
    """
    Draw log2(ambiguity) per step, one curve per primitive and space, as a PNG.

    ``unrestricted_offset`` is subtracted from the plotted log2 of Ĥ (the paper subtracts 100
    "to increase readability"); a collapsed space (ambiguity 0) is marked on the x axis.
    """
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot
    from matplotlib.ticker import FixedLocator, FuncFormatter

    figure, axes = pyplot.subplots(figsize=(8, 5.2), dpi=120)
    columns = list(dict.fromkeys((r.report.primitive, r.space) for r in result.rows))
    several = len({p for p, _ in columns}) > 1
    curves = []
    for primitive, space in columns:
        rows = result.series(primitive, space)
        offset = unrestricted_offset if space == 'unrestricted' else 0.0
        name = NAMES.get(space, space) + (
            f'  (plotted ÷ 2^{offset:g}: the paper\'s "{offset:g} subtracted")' if offset else '')
        points = [(r.step, r.report.ambiguity.log2 - offset) for r in rows
                  if not r.report.collapsed]
        gone = [r.step for r in rows if r.report.collapsed]
        last = [r for r in rows if not r.report.collapsed][-1:]
        curves.append((f'{primitive}: {name}' if several else name, points, gone,
                       _short(last[0].report.ambiguity) if last else ''))
    bottom = floor(min([0.0] + [y for c in curves for _, y in c[1]])) - 2
    for index, (name, points, gone, final) in enumerate(curves):
        line, = axes.plot([x for x, _ in points], [y for _, y in points],
                          marker='osD^vP*X'[index % 8], label=name)
        if points:
            axes.annotate(final, points[-1], xytext=(6, 5), textcoords='offset points',
                          color=line.get_color(), fontsize=8)
        if gone:
            axes.plot([gone[0]], [bottom + 0.7], marker='x', markersize=10,
                      color=line.get_color(), linestyle='none')
            axes.annotate(f'{name.split("  ")[0]} collapsed: 0 hypotheses from demonstration '
                          f'{gone[0]} on', (gone[0], bottom + 0.7), xytext=(9, -3),
                          textcoords='offset points', color=line.get_color(), fontsize=8)
    top = axes.get_ylim()[1]
    axes.set_ylim(bottom, ceil(top) + 1)
    decades = range(ceil(bottom / _LOG2_10), floor(axes.get_ylim()[1] / _LOG2_10) + 1)
    stride = max(1, ceil(len(decades) / 12))
    axes.yaxis.set_major_locator(FixedLocator([k * _LOG2_10 for k in decades][::stride]))
    axes.yaxis.set_major_formatter(FuncFormatter(lambda y, _: f'$10^{{{round(y / _LOG2_10)}}}$'))
    steps = sorted({r.step for r in result.rows})
    axes.set_xticks(steps)
    axes.set_xlim(min(steps) - 0.5, max(steps) + 1.2)
    axes.set_xlabel('Demonstration #')
    axes.set_ylabel('ambiguity |H_j| (log scale)')
    axes.set_title(title or 'Ambiguity as demonstrations are presented', fontsize=11)
    axes.grid(True, which='major', alpha=0.3)
    axes.legend(loc='center right', fontsize=9)
    figure.tight_layout()
    figure.savefig(path)
    pyplot.close(figure)


def _spaces(text: str) -> list[str]:
    spaces = [s.strip() for s in text.split(',') if s.strip()]
    known = (CONFIGURED,) + SPACE_KINDS
    for space in spaces:
        if space not in known:
            raise argparse.ArgumentTypeError(
                f'unknown space {space!r} (expected {", ".join(known)})')
    return spaces


def parser() -> argparse.ArgumentParser:
    """Return the command-line interface of lfd_figure2."""
    cli = argparse.ArgumentParser(
        prog='lfd_figure2', description=__doc__.strip().split('\n\n')[0])
    cli.add_argument('--params',
                     help='ROS params YAML with the primitives and value sets '
                          "(default: config/section3.yaml, the paper's Section 3)")
    cli.add_argument('--node-name', default='ambiguity_node',
                     help='node whose ros__parameters to read (default ambiguity_node)')
    cli.add_argument('--demonstrations',
                     help='teacher script .yaml, .csv, or rosbag2 folder '
                          '(default: config/figure2_demonstrations.yaml, 12 demonstrations)')
    cli.add_argument('--topic', default='demonstrations',
                     help='demonstration topic in a rosbag2 (default demonstrations)')
    cli.add_argument('--spaces', type=_spaces, default=list(PAPER_SPACES),
                     help='comma-separated spaces to compare: unrestricted, power_set, '
                          'value_or_wildcard, singletons, interval, or "configured" for the '
                          "params file as written, like the node (default: the paper's four)")
    cli.add_argument('--interval', action='append', default=[], metavar='PARAMETER',
                     help="add a curve: H' with PARAMETER (its values listed in their order) "
                          'as an interval family; ours, not in the paper (repeatable)')
    cli.add_argument('--csv', default='figure2.csv', help='CSV to write (default figure2.csv)')
    cli.add_argument('--png', default='figure2.png',
                     help='PNG to write (default figure2.png); "" for none')
    cli.add_argument('--unrestricted-offset', type=float, default=0.0, metavar='BITS',
                     help='subtract BITS from the plotted log2 of the unrestricted space '
                          '(the paper uses 100 for readability; the CSV is never offset)')
    cli.add_argument('--title', help='plot title')
    return cli


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Replay, print the table, write the CSV and PNG; exit 2 with a message on bad input."""
    try:
        options = parser().parse_args(argv)
        options.params = options.params or str(shipped(f'config/{SECTION3}'))
        options.demonstrations = options.demonstrations or str(
            shipped(f'config/{FIGURE2_DEMONSTRATIONS}'))
        result = replay_with_intervals(
            load_params_file(options.params, options.node_name),
            load_demonstrations(options.demonstrations, options.topic), options.spaces,
            options.interval)
    except (LfdError, OSError) as error:
        print(f'lfd_figure2: {error}', file=sys.stderr)
        return 2
    for refusal in result.refusals:
        print(f'lfd_figure2: refused demonstration {refusal.demonstration_id!r} '
              f'(step {refusal.step}): {refusal.message}', file=sys.stderr)
    print_table(result, sys.stdout)
    with open(options.csv, 'w', encoding='utf-8', newline='') as stream:
        write_csv(result.rows, stream)
    print(f'wrote {options.csv}')
    if options.png:
        plot(result, options.png, options.unrestricted_offset, options.title)
        print(f'wrote {options.png}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
