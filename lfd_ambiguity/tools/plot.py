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
`lfd_plot`: ambiguity over demonstrations, one line per primitive, as a PNG.

From a running system (``--live``: watch the latched ambiguity topics) or a recorded history
(``--csv``); any iterable of (primitive, demonstrations, log2 ambiguity) points can be drawn
with :func:`plot_history`. Long replays print their progress.
"""

import argparse
import math
from pathlib import Path
import sys
import time
from typing import Callable, Iterable, Iterator, Optional

from .history import csv_points, journal_points, live_points, Point, SourceError

#: Print progress after this many points of a replay (and at the end).
PROGRESS_EVERY = 10_000


def with_progress(points: Iterable[Point], every: int,
                  report: Callable[[str], None]) -> Iterator[Point]:
    """Pass ``points`` through, reporting the count every ``every`` points."""
    start = time.monotonic()
    count = 0
    for count, point in enumerate(points, start=1):
        if count % every == 0:
            report(f'read {count} points ({time.monotonic() - start:.1f} s)')
        yield point


def plot_history(points: Iterable[Point], out: Path, title: str = '') -> dict[str, dict]:
    """Draw the history into ``out`` (PNG); return, per primitive, its count and range."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    series: dict[str, tuple[list[int], list[float]]] = {}
    collapsed: dict[str, list[int]] = {}
    for primitive, demonstrations, log2 in points:
        if log2 == -math.inf:
            collapsed.setdefault(primitive, []).append(demonstrations)
            series.setdefault(primitive, ([], []))
            continue
        xs, ys = series.setdefault(primitive, ([], []))
        xs.append(demonstrations)
        ys.append(log2)
    figure, axis = plt.subplots(figsize=(8, 4.5))
    summary: dict[str, dict] = {}
    for primitive, (xs, ys) in series.items():
        if xs:
            axis.step(xs, ys, where='post', marker='o' if len(xs) <= 50 else None,
                      label=primitive)
        if primitive in collapsed:   # log2 of 0 is -inf: mark them on the bottom edge
            axis.plot(collapsed[primitive], [0.0] * len(collapsed[primitive]), 'rx',
                      transform=axis.get_xaxis_transform(), clip_on=False,
                      label=f'{primitive}: collapsed (ambiguity 0)')
        summary[primitive] = {'points': len(xs) + len(collapsed.get(primitive, ())),
                              'first_log2': ys[0] if ys else None,
                              'last_log2': ys[-1] if ys else None,
                              'collapsed': bool(collapsed.get(primitive))}
    axis.set_xlabel('demonstrations')
    axis.set_ylabel('log2 ambiguity (bits of ambiguity left)')
    axis.set_title(title or 'ambiguity over demonstrations')
    axis.grid(True, alpha=0.3)
    if series:
        axis.legend()
    figure.tight_layout()
    figure.savefig(out, dpi=100)
    plt.close(figure)
    return summary


def parser() -> argparse.ArgumentParser:
    """Command-line options of lfd_plot."""
    p = argparse.ArgumentParser(prog='lfd_plot', description=__doc__.split('\n\n')[1])
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument('--live', action='store_true',
                        help='watch a running node (this ROS_DOMAIN_ID) and plot what it shows')
    source.add_argument('--csv', type=Path,
                        help='recorded history: columns primitive, demonstrations, '
                             'log2_ambiguity')
    source.add_argument('--journal', type=Path,
                        help="a stopped node's SQLite journal, replayed with --params")
    p.add_argument('--params', type=Path,
                   help='the params file the journal was written under (with --journal)')
    p.add_argument('--primitives', default='',
                   help='comma-separated primitives to watch (default: every ambiguity topic)')
    p.add_argument('--duration', type=float, default=30.0, help='seconds to watch (--live)')
    p.add_argument('--until', type=int, default=None,
                   help='stop watching once every primitive counts this many demonstrations')
    p.add_argument('--out', type=Path, default=Path('ambiguity.png'), help='PNG to write')
    p.add_argument('--title', default='')
    p.add_argument('--progress-every', type=int, default=PROGRESS_EVERY)
    return p


def main(argv: Optional[list[str]] = None) -> int:
    """Plot a history; exit 2 with a message naming the problem when it cannot be read."""
    from rclpy.utilities import remove_ros_args
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser().parse_args(remove_ros_args(['lfd_plot', *argv])[1:])

    def report(text: str) -> None:
        print(f'lfd_plot: {text}', file=sys.stderr, flush=True)

    try:
        if args.live:
            names = [n for n in args.primitives.split(',') if n] or None
            points: Iterable[Point] = live_points(names, args.duration, args.until,
                                                  report=report, ros_args=argv)
        elif args.journal is not None:
            if args.params is None:
                raise SourceError("--journal needs --params (the node's params file)")
            points = with_progress(journal_points(str(args.journal), str(args.params)),
                                   args.progress_every, report)
        else:
            points = with_progress(csv_points(str(args.csv)), args.progress_every, report)
        summary = plot_history(points, args.out, args.title)
    except SourceError as error:
        print(f'lfd_plot: {error}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:   # Ctrl-C before any point: nothing to draw, not a failure
        print('lfd_plot: interrupted before any point; nothing written', file=sys.stderr)
        return 0
    if not summary:
        print('lfd_plot: no points to plot', file=sys.stderr)
        return 1
    for primitive, info in summary.items():
        span = (f'log2 ambiguity {info["first_log2"]:.3f} -> {info["last_log2"]:.3f}'
                if info['first_log2'] is not None else 'no finite ambiguity')
        print(f'{primitive}: {info["points"]} points, {span}'
              f'{", collapsed" if info["collapsed"] else ""}')
    print(f'wrote {args.out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
