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

"""The benchmark runs end to end on tiny counts (a smoke test: no timing is asserted)."""

import json
import os
import subprocess
import sys

from lfd_ambiguity.tools.launching import PACKAGE_ROOT, ros_environment


def bench(out, counts: dict[str, int], *options: str,
          timeout: float = 300) -> subprocess.CompletedProcess:
    """Run make bench's module on tiny counts (one burst, two rounds) on this test's domain."""
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    command = [sys.executable, '-m', 'benchmarks.bench_ros', '--bursts', '1', '--rounds', '2',
               *(a for name, count in counts.items() for a in (f'--{name}', str(count))),
               '--domain-id', env['ROS_DOMAIN_ID'], *options, '--out', str(out)]
    return subprocess.run(command, env=env, cwd=PACKAGE_ROOT, capture_output=True, text=True,
                          timeout=timeout)


def test_bench_runs_both_targets_and_writes_its_report(tmp_path):
    out = tmp_path / 'bench'
    result = bench(out, {'latency-count': 20, 'burst': 150, 'service-count': 6, 'warmup': 3,
                         'candidates': 10}, '--node-param', 'demonstration_log:=all')
    assert result.returncode == 0, result.stdout + result.stderr
    report = json.loads((out / 'bench_ros.json').read_text())
    assert report['exit_codes'] == {'bare': 0, 'ours': 0}
    results = report['results']
    for name in ('bare', 'ours'):
        assert results[name]['latency']['n'] == 20
        assert results[name]['service']['n'] == 6
        assert [(b['sent'], b['delivered']) for b in results[name]['bursts']] == [(150, 150)]
        assert results[name]['lost'] == 0 and results[name]['timeouts'] == 0
    assert results['ours']['service_compact']['n'] == 6
    ratios = report['ratios']
    assert ratios['latency_p50'] == \
        results['ours']['latency']['p50_us'] / results['bare']['latency']['p50_us']
    assert ratios['throughput'] == \
        results['ours']['throughput_median'] / results['bare']['throughput_median']
    # journal_sync full (the default): latency is judged against the durability floor.
    assert report['journal_sync'] == 'full'
    assert [g['ratio'] for g in report['goals']] == \
        ['throughput', 'latency_over_floor_p50', 'service_compact_p50', 'lost']
    assert ratios['latency_over_floor_p50'] == ratios['latency_p50'] / ratios['latency_floor_p50']
    assert ratios['lost'] == 0
    # The durability floor: one commit timed per latency pair, with our journal code.
    assert results['ours']['journal_commit']['n'] == 20
    assert ratios['latency_floor_p50'] == \
        1 + results['ours']['journal_commit']['p50_us'] / results['bare']['latency']['p50_us']
    assert 'latency floor for a node that commits before publishing' in result.stdout
    assert report['machine']['nproc'] >= 1 and report['command'].endswith(str(out))
    assert (out / 'bench_ros.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    for line in ('ratios ours/bare: throughput', 'latency_p50', 'service_p50'):
        assert line in result.stdout
    # --node-param reached our node only: it logged every accepted demonstration.
    assert "accepted demonstration 'bench-" in (out / 'logs' / 'ours.log').read_text()
    assert 'accepted demonstration' not in (out / 'logs' / 'bare.log').read_text()


def test_bench_large_prints_both_configurations_and_the_baseline_side_by_side(tmp_path):
    out = tmp_path / 'bench'
    # This very tree as the baseline; a tiny "large" configuration (3 x 40) to keep it short.
    result = bench(out, {'latency-count': 8, 'burst': 40, 'service-count': 3, 'warmup': 2,
                         'candidates': 5}, '--node-param', "journal_path:=''", '--baseline-tree',
                   str(PACKAGE_ROOT), '--large', '--large-parameters', '3', '--large-values',
                   '40', timeout=400)
    assert result.returncode == 0, result.stdout + result.stderr
    small = json.loads((out / 'bench_ros.json').read_text())
    large = json.loads((out / 'large' / 'bench_ros.json').read_text())
    for report in (small, large):
        assert report['exit_codes'] == {'bare': 0, 'ours': 0, 'base': 0}
        assert report['results']['base']['latency']['n'] == 8
        assert report['results']['base']['service_compact']['n'] == 3
        assert report['ratios_base']['latency_p50'] == (
            report['results']['base']['latency']['p50_us']
            / report['results']['bare']['latency']['p50_us'])
        # The journal is off: latency is judged against bare, and there is no floor.
        assert report['journal_sync'] is None and 'latency_floor_p50' not in report['ratios']
        assert [g['ratio'] for g in report['goals']] == \
            ['throughput', 'latency_p50', 'service_compact_p50', 'lost']
    assert small['settings']['config'].endswith('grip.yaml')
    assert large['settings']['config'] == str(out / 'large_params.yaml')
    assert large['settings']['latency_count'] == 8   # the large counts are upper bounds
    assert large['settings']['timeout'] == 60.0      # and its waits lower bounds
    # Before against after in each run's report; at the end small against large, then
    # before against after for each.
    assert result.stdout.count('before (baseline tree)       after (this tree)') == 2
    assert 'ratio ours/bare                  small         large' in result.stdout
    assert 'small before' in result.stdout and 'large after' in result.stdout
    # The base node ran from the baseline tree's own folder.
    assert 'learning large' in (out / 'large' / 'logs' / 'base.log').read_text()
