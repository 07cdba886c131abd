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

"""Draw the benchmark's figure: latency and service CDFs and burst rates, ours beside bare."""

import math
from pathlib import Path
from typing import Any

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the headless backend)
import numpy  # noqa: E402

COLOURS = {'bare': 'tab:grey', 'ours': 'tab:blue', 'ours_compact': 'tab:cyan',
           'base': 'tab:orange', 'base_compact': 'tab:red'}


def _cdf(axis, samples: dict[str, list[float]], title: str) -> None:
    for name, values in samples.items():
        if values:
            ordered = numpy.sort(values)
            axis.plot(ordered, numpy.arange(1, len(ordered) + 1) / len(ordered),
                      label=f'{name} (p50 {numpy.median(ordered):.0f} us)',
                      color=COLOURS.get(name))
    axis.set_xscale('log')
    axis.set_xlabel('microseconds')
    axis.set_ylabel('share of samples')
    axis.set_title(title)
    axis.grid(True, which='both', alpha=0.3)
    axis.legend(loc='lower right')


def write_figure(report: dict[str, Any], path: Path) -> None:
    """Write a three-panel PNG of one benchmark report."""
    settings, ratio = report['settings'], report['ratios']
    figure, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    _cdf(axes[0], report['samples_us']['latency'],
         f'demonstration -> ambiguity (ratio p50 {ratio["latency_p50"]:.2f})')
    compact = ratio.get('service_compact_p50')
    _cdf(axes[1], report['samples_us']['service'],
         f'round trip, {settings["candidates"]} candidates vs Trigger (p50 ratio '
         f'{ratio.get("service_p50", math.nan):.2f}'
         + (f', compact {compact:.2f})' if compact else ')'))
    names = list(report['results'])
    for offset, name in enumerate(names):
        rates = [b['per_second'] for b in report['results'][name]['bursts']]
        positions = [k * (len(names) + 1) + offset for k in range(len(rates))]
        axes[2].bar(positions, rates, color=COLOURS.get(name), label=name)
    axes[2].set_xticks([])
    axes[2].set_xlabel(f'bursts of {settings["burst"]} (alternating)')
    axes[2].set_ylabel('demonstrations per second')
    axes[2].set_title(f'burst throughput (ratio of medians {ratio.get("throughput", 0):.2f})')
    axes[2].legend()
    info = report['machine']
    what = 'A/A: bare relay / bare relay' if settings.get('aa') else 'ours / bare rclpy relay'
    executor = settings['executor']
    if settings.get('bare_executor') and settings['bare_executor'] != executor:
        executor = f'ours {executor}, bare {settings["bare_executor"]}'
    figure.suptitle(f'{what}, executor {executor}; '
                    f'{info["nproc"]} x {info["cpu_model"]}', fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)
