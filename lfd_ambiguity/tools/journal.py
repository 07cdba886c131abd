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
`lfd_journal`: check, export, back up or salvage a node's journal, also while the node runs.

Every subcommand is one row of :data:`SUBCOMMANDS` (its name, help, arguments and what it
runs); exit 0 when done, 2 with one line per problem. The node holds its journal with an
exclusive ``flock`` but SQLite's normal locking, so these readers see a consistent state of a
running node's journal (``backup`` uses SQLite's online backup API).
"""

import argparse
import csv
from dataclasses import dataclass
import json
from pathlib import Path
import sys
from typing import Any, Callable, Mapping, Optional, Sequence, TextIO

from ..core.errors import ConfigError, JournalError
from ..core.persistence.journal import Journal

PROGRAM = 'lfd_journal'
EXPORT_FIELDS = ('sequence', 'stamp', 'kind', 'primitive', 'event_id', 'payload')


@dataclass(frozen=True)
class Subcommand:
    """One subcommand: its name, one line of help, its arguments and what it runs."""

    name: str
    summary: str
    arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace, TextIO], int]


def _fail(lines: Sequence[str]) -> int:
    for line in lines:
        print(f'{PROGRAM}: {line}', file=sys.stderr)
    return 2


def configuration_problems(journal: Journal, params_file: str) -> list[str]:
    """Compare the journal's configuration with a params file's, as the node would at start."""
    from ..core import load_params_file, primitives_config
    from ..core.persistence.fingerprint import describe, differences, fingerprint
    try:
        configured = {name: describe(config) for name, config in
                      primitives_config(load_params_file(params_file)).items()}
    except (ConfigError, OSError) as error:
        return [f'{params_file}: {error}']
    problems = []
    for primitive, (print_, journaled) in journal.configuration().items():
        if primitive not in configured:
            problems.append(f'{primitive}: in the journal but not configured in {params_file}')
        elif fingerprint(configured[primitive]) != print_:
            problems.extend(differences(primitive, journaled, configured[primitive])
                            or [f'{primitive}: configuration fingerprint differs'])
    return problems


def check(args: argparse.Namespace, out: TextIO) -> int:
    """Verify every checksum, snapshot and the configuration table (and a params file's)."""
    try:
        with Journal.reader(args.path) as journal:
            problems = list(journal.problems())
            if args.params_file and not problems:
                problems = configuration_problems(journal, args.params_file)
            health = journal.health()
            snapshot = None if problems else journal.latest_snapshot()
    except JournalError as error:
        return _fail([str(error)])
    if problems:
        return _fail(problems)
    print(f'journal {args.path}: {health.events} events, last #{health.last_sequence}'
          + (f', snapshot at #{snapshot[0]}' if snapshot else '')
          + ': every checksum matches', file=out)
    return 0


def export(args: argparse.Namespace, out: TextIO) -> int:
    """Write every event, verified, as JSON lines or CSV (payload as JSON text)."""
    writer = csv.writer(out) if args.format == 'csv' else None
    if writer is not None:
        writer.writerow(EXPORT_FIELDS)
    try:
        with Journal.reader(args.path) as journal:
            for entry in journal.entries():
                event = entry.event
                row = (entry.sequence, entry.stamp, event.kind, event.primitive,
                       event.event_id, dict(event.payload))
                if writer is None:
                    print(json.dumps(dict(zip(EXPORT_FIELDS, row)), sort_keys=True), file=out)
                else:
                    writer.writerow(row[:-1] + (json.dumps(row[-1], sort_keys=True),))
    except JournalError as error:
        return _fail([str(error)])
    return 0


def backup(args: argparse.Namespace, out: TextIO) -> int:
    """Copy the journal into DEST, consistently while the node runs, then verify the copy."""
    try:
        with Journal.reader(args.path) as journal:
            events = journal.backup(args.dest)
        with Journal.reader(args.dest) as copy:
            problems = list(copy.problems())
    except JournalError as error:
        return _fail([str(error)])
    if problems:
        return _fail(problems)
    print(f'journal {args.path}: backed up {events} events to {args.dest} (verified; it '
          'is one self-contained file)', file=out)
    return 0


def salvage(args: argparse.Namespace, out: TextIO) -> int:
    """Accept the loss of a missing -wal: let a node open the events the main file holds."""
    try:
        events = Journal.salvage(args.path)
    except JournalError as error:
        return _fail([str(error)])
    print(f'journal {args.path}: salvaged; a node now starts from its {events} events (the '
          'events only its lost -wal held are gone)', file=out)
    return 0


def journaled_configuration(descriptions: Mapping[str, Any]) -> dict[str, Any]:
    """
    Rebuild the primitives a journal was written under from its configuration table.

    The table describes every space, value set and cart set (what replay depends on); bins
    and the preference bias are not in it (replay needs neither), so they take defaults.
    The journal's bind then checks every fingerprint against the rebuilt configuration.
    """
    from ..core import primitives_config
    mapping: dict[str, Any] = {'primitives': list(descriptions)}
    for name, description in descriptions.items():
        unrestricted = description.get('space') == 'unrestricted'
        section: dict[str, Any] = {'space': 'unrestricted' if unrestricted else 'power_set',
                                   'parameters': []}
        for entry in description.get('parameters', []):
            parameter = {'values': list(entry['values'])}
            if not unrestricted:
                parameter['cart_set'] = entry['cart_set']
                if 'members' in entry:
                    parameter['members'] = [', '.join(m) for m in entry['members']]
            section['parameters'].append(entry['name'])
            section[entry['name']] = parameter
        mapping[name] = section
    return primitives_config(mapping)


def compact(args: argparse.Namespace, out: TextIO) -> int:
    """
    Fold the whole history into a snapshot at its last event, verified by a full replay.

    The next start then restores it and replays nothing. Events stay: their ids remain
    known (a re-sent one is still a duplicate) and ``export`` still has the history.
    """
    from ..core import load_params_file, primitives_config, TeachingSession
    if not Path(args.path).exists():
        return _fail([f'journal {args.path} does not exist'])
    try:
        with Journal(args.path) as journal:
            configs = (primitives_config(load_params_file(args.params_file))
                       if args.params_file else journaled_configuration(
                           {name: d for name, (_, d) in journal.configuration().items()}))
            whole = TeachingSession(configs)
            for _ in whole.replay(journal):
                pass
            started = TeachingSession(configs, journal, snapshot_every=0)
            if _states(started) != _states(whole):
                return _fail([f'journal {args.path}: its snapshot at event '
                              f'#{started.restored_from} and the events after it do not '
                              'replay to the state of the whole history; nothing written'])
            if whole.last_sequence and started.restored_from != whole.last_sequence:
                journal.write_snapshot(whole.last_sequence, whole.snapshot_state())
    except (ConfigError, JournalError, KeyError, TypeError) as error:
        return _fail([f'journal {args.path}: cannot compact it: {error}'])
    print(f'journal {args.path}: compacted: the snapshot at event #{whole.last_sequence} '
          f'holds the state of its {whole.replayed} events (verified against a replay of '
          'every event); the next start replays none of them', file=out)
    return 0


def _states(session: Any) -> dict[str, Any]:
    return {name: (session.report(name), session.learners[name].state())
            for name in session.primitives}


def _path(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('path', help='the journal (journal_path of the node)')


def _check_arguments(parser: argparse.ArgumentParser) -> None:
    _path(parser)
    parser.add_argument('--params-file', default='',
                        help="also compare the journal's configuration with this params file")


def _export_arguments(parser: argparse.ArgumentParser) -> None:
    _path(parser)
    parser.add_argument('--format', choices=('jsonl', 'csv'), default='jsonl')


def _backup_arguments(parser: argparse.ArgumentParser) -> None:
    _path(parser)
    parser.add_argument('dest', help='the copy to create (must not exist)')


def _compact_arguments(parser: argparse.ArgumentParser) -> None:
    _path(parser)
    parser.add_argument('--params-file', default='',
                        help="replay under this params file (default: the journal's own "
                             'configuration table)')


#: The subcommands in the order of --help; a new one is a new row.
SUBCOMMANDS: list[Subcommand] = [
    Subcommand('check', 'verify every checksum, snapshot and the configuration (exit 0/2)',
               _check_arguments, check),
    Subcommand('export', 'print every event as JSON lines or CSV', _export_arguments, export),
    Subcommand('backup', 'copy the journal consistently, also while the node runs',
               _backup_arguments, backup),
    Subcommand('salvage', 'open a journal whose -wal was lost with the events it holds',
               _path, salvage),
    Subcommand('compact', 'fold the history into a snapshot at its last event, so the next '
               'start replays nothing (the node must be stopped)', _compact_arguments,
               compact),
]


def parser() -> argparse.ArgumentParser:
    """Build the command line of every subcommand in :data:`SUBCOMMANDS`."""
    top = argparse.ArgumentParser(prog=PROGRAM, description=__doc__.strip().splitlines()[0])
    commands = top.add_subparsers(dest='command', required=True, metavar='COMMAND')
    for subcommand in SUBCOMMANDS:
        sub = commands.add_parser(subcommand.name, help=subcommand.summary,
                                  description=subcommand.summary)
        subcommand.arguments(sub)
        sub.set_defaults(run=subcommand.run)
    return top


def main(argv: Optional[Sequence[str]] = None, out: TextIO = sys.stdout) -> int:
    """Run one subcommand; exit 0 when done, 2 with one line per problem."""
    args = parser().parse_args(argv)
    args.path = str(Path(args.path))
    return args.run(args, out)


if __name__ == '__main__':
    sys.exit(main())
