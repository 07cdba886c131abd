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

"""Summarise several bench_ros.json reports as a Markdown table of ratios, with medians."""

import argparse
import json
from pathlib import Path
import statistics
import sys
from typing import Optional

COLUMNS = ('throughput', 'latency_p50', 'latency_p99', 'service_p50', 'service_compact_p50')


def row(cells: list[str]) -> str:
    """Return one Markdown table row."""
    return '| ' + ' | '.join(cells) + ' |'


def kind(report: dict) -> str:
    """Name the configuration of a run: executor, A/A, cross comparison."""
    settings = report['settings']
    label = settings['executor'] + (' (A/A)' if settings.get('aa') else '')
    if settings.get('bare_executor') not in (None, settings['executor']):
        label += f' vs bare {settings["bare_executor"]}'
    return label


def table(reports: dict[str, dict]) -> str:
    """Ratios of every report, then their median per configuration."""
    lines = [row(['run', 'configuration', *COLUMNS]), row(['---'] * (len(COLUMNS) + 2))]
    groups: dict[str, dict[str, list[float]]] = {}
    for name, report in reports.items():
        values = groups.setdefault(kind(report), {c: [] for c in COLUMNS})
        cells = []
        for column in COLUMNS:
            value = report['ratios'].get(column)
            cells.append('-' if value is None else f'{value:.2f}')
            if value is not None:
                values[column].append(value)
        lines.append(row([name, kind(report), *cells]))
    for label, values in groups.items():
        lines.append(row([f'**median of {len(next(iter(values.values())) or [0])}**', label,
                          *(f'**{statistics.median(values[c]):.2f}**' if values[c] else '-'
                            for c in COLUMNS)]))
    return '\n'.join(lines)


def main(argv: Optional[list[str]] = None) -> int:
    """Print the table for the given report files (each named by its folder)."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('reports', nargs='+', type=Path, help='bench_ros.json files')
    args = parser.parse_args(argv)
    reports = {p.parent.name: json.loads(p.read_text()) for p in args.reports}
    print(table(reports))
    return 0


if __name__ == '__main__':
    sys.exit(main())
