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
Replay demonstrations through the same core the node uses, in one or several spaces.

A replay feeds recorded demonstrations (a teacher script, a CSV, a rosbag2: see
``demonstration_sources``) to one TeachingSession per hypothesis space and keeps the state of
each primitive after every demonstration: exactly what the node would publish, for Figure 2
(the paper's four spaces side by side) or to check a recorded session.
"""

from copy import deepcopy
import csv
from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Optional, Sequence, TextIO

from ..config import primitives_config, SPACE_KINDS
from ..errors import ConfigError, LfdError
from ..learner import SpaceReport
from ..session import TeachingSession

#: Replay the configuration as written (per-parameter cart sets included), as the node does.
CONFIGURED = 'configured'
#: The paper's four spaces of Section 3, top to bottom in Figure 2.
PAPER_SPACES = ('unrestricted', 'power_set', 'value_or_wildcard', 'singletons')
#: How the paper names each space.
PAPER_NAMES = {'unrestricted': 'Ĥ', 'power_set': "H'", 'value_or_wildcard': "H''",
               'singletons': "H'''", CONFIGURED: 'configured'}
CSV_COLUMNS = ('step', 'demonstration_id', 'primitive', 'space', 'demonstrations',
               'ambiguity', 'decimal_omitted', 'log2_ambiguity', 'collapsed')


@dataclass(frozen=True)
class RecordedDemonstration:
    """One demonstration as recorded: named values, validated only when replayed."""

    primitive: str
    parameters: tuple[tuple[str, str], ...]
    demonstration_id: str = ''
    stamp_ns: Optional[int] = None


@dataclass(frozen=True)
class ReplayRow:
    """The state of one primitive in one space after input demonstration ``step`` (0: initial)."""

    step: int
    demonstration_id: str
    space: str
    report: SpaceReport

    def csv_fields(self) -> dict[str, str]:
        """Return the row as CSV cells: exact decimal, or empty with decimal_omitted."""
        ambiguity = self.report.ambiguity
        decimal = ambiguity.decimal()
        return {
            'step': str(self.step), 'demonstration_id': self.demonstration_id,
            'primitive': self.report.primitive, 'space': self.space,
            'demonstrations': str(self.report.demonstrations),
            'ambiguity': decimal or '', 'decimal_omitted': str(decimal is None).lower(),
            'log2_ambiguity': repr(ambiguity.log2),
            'collapsed': str(self.report.collapsed).lower()}


def with_space(mapping: Mapping[str, Any], space: str) -> dict[str, Any]:
    """Return the configuration with every primitive in ``space`` (per-parameter overrides off)."""
    if space == CONFIGURED:
        return deepcopy(dict(mapping))
    if space not in SPACE_KINDS:
        raise ConfigError(f'unknown space {space!r} (expected {CONFIGURED} or one of '
                          f'{", ".join(SPACE_KINDS)})', 'unknown_space')
    changed = deepcopy(dict(mapping))
    for name in changed.get('primitives') or []:
        section = changed.get(name)
        if not isinstance(section, dict):
            continue   # primitives_config names the missing section
        section['space'] = space
        for parameter in section.get('parameters') or []:
            if isinstance(section.get(parameter), dict):
                section[parameter].pop('cart_set', None)
                section[parameter].pop('members', None)
    return changed


@dataclass(frozen=True)
class Refusal:
    """A demonstration the node would refuse (the same in every space): nothing changed."""

    step: int
    demonstration_id: str
    reason: str
    message: str


@dataclass(frozen=True)
class Replay:
    """Rows of state (initial, then after each accepted demonstration) and the refusals."""

    rows: tuple[ReplayRow, ...]
    refusals: tuple[Refusal, ...]

    def series(self, primitive: str, space: str) -> list[ReplayRow]:
        """Return one primitive's rows in one space, in order."""
        return [r for r in self.rows if r.report.primitive == primitive and r.space == space]


def replay(mapping: Mapping[str, Any], demonstrations: Iterable[RecordedDemonstration],
           spaces: Sequence[str] = (CONFIGURED,)) -> Replay:
    """
    Replay ``demonstrations`` in every space; keep the initial and each new state.

    ``step`` counts every input demonstration, so a refused one leaves a gap in the steps
    (and a Refusal), as the node publishes nothing for it.
    """
    if not spaces:
        raise ConfigError('no space to replay in', 'no_spaces')
    sessions = {space: TeachingSession(primitives_config(with_space(mapping, space)))
                for space in spaces}
    first = next(iter(sessions.values()))
    rows = [ReplayRow(0, '', space, session.report(name))
            for name in first.primitives for space, session in sessions.items()]
    refusals = []
    for step, demonstration in enumerate(demonstrations, start=1):
        try:
            reports = {space: session.demonstrate(demonstration.primitive,
                                                  demonstration.parameters)
                       for space, session in sessions.items()}
        except LfdError as error:
            # Validation depends on the value sets only, so the first space refuses and no
            # session has changed.
            refusals.append(Refusal(step, demonstration.demonstration_id, error.reason,
                                    str(error)))
            continue
        rows.extend(ReplayRow(step, demonstration.demonstration_id, space, report)
                    for space, report in reports.items())
    return Replay(tuple(rows), tuple(refusals))


def write_csv(rows: Iterable[ReplayRow], stream: TextIO) -> None:
    """Write replay rows as CSV, one row per step, primitive and space."""
    writer = csv.DictWriter(stream, fieldnames=CSV_COLUMNS, lineterminator='\n')
    writer.writeheader()
    for row in rows:
        writer.writerow(row.csv_fields())
