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
Read recorded demonstrations for a replay: a teacher script (YAML) or a CSV.

CSV: a header row with ``primitive``, optionally ``id`` and ``stamp_ns``, and one column per
parameter name; each further row is one demonstration, an empty cell meaning "parameter not
given" (so one file can hold primitives with different parameters)::

    id,primitive,type,colour
    demo-1,grip,ball,green

rosbag2 files are read by ``lfd_ambiguity.tools.rosbag`` (it needs the rosbags
library, the core does not).
"""

import csv
from typing import Iterator, TextIO

from .demonstration_script import load_script
from .replay import RecordedDemonstration
from ..errors import ConfigError

_RESERVED = ('id', 'primitive', 'stamp_ns')


def from_script(path: str) -> list[RecordedDemonstration]:
    """Return the demonstrations of a teacher script, named like the teacher names them."""
    script = load_script(path)
    return [RecordedDemonstration(d.primitive, d.parameters, f'script-{k}')
            for k, d in enumerate(script.demonstrations)]


def read_csv(stream: TextIO, source: str = 'CSV') -> Iterator[RecordedDemonstration]:
    """Yield the demonstrations of a CSV stream; refuse a malformed file by line number."""
    reader = csv.reader(stream)
    header = next(reader, None)
    if header is None:
        raise ConfigError(f'{source}: empty file (expected a header with "primitive")',
                          'bad_csv')
    header = [h.strip() for h in header]
    if 'primitive' not in header:
        raise ConfigError(f'{source}: the header has no "primitive" column', 'bad_csv')
    repeated = sorted({h for h in header if header.count(h) > 1})
    if repeated or '' in header:
        raise ConfigError(f'{source}: the header repeats or leaves empty a column name '
                          f'({", ".join(map(repr, repeated or [""]))})', 'bad_csv')
    for line, cells in enumerate(reader, start=2):
        if not any(c.strip() for c in cells):
            continue
        if len(cells) != len(header):
            raise ConfigError(f'{source}, line {line}: {len(cells)} cells for '
                              f'{len(header)} columns', 'bad_csv')
        row = dict(zip(header, (c.strip() for c in cells)))
        if not row['primitive']:
            raise ConfigError(f'{source}, line {line}: no primitive', 'bad_csv')
        stamp = row.get('stamp_ns') or None
        if stamp is not None and not stamp.isdigit():
            raise ConfigError(f'{source}, line {line}: stamp_ns {stamp!r} is not an integer',
                              'bad_csv')
        yield RecordedDemonstration(
            row['primitive'],
            tuple((k, v) for k, v in row.items() if k not in _RESERVED and v),
            row.get('id') or f'line-{line}', int(stamp) if stamp else None)


def from_csv(path: str) -> list[RecordedDemonstration]:
    """Read every demonstration of a CSV file."""
    with open(path, newline='', encoding='utf-8') as stream:
        return list(read_csv(stream, path))
