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


def test_bench_runs_both_targets_and_writes_its_report(tmp_path):
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    out = tmp_path / 'bench'
    command = [sys.executable, '-m', 'benchmarks.bench_ros', '--latency-count', '20',
               '--burst', '150', '--bursts', '1', '--service-count', '6', '--rounds', '2',
               '--warmup', '3', '--candidates', '10', '--domain-id', env['ROS_DOMAIN_ID'],
               '--node-param', 'demonstration_log:=all', '--out', str(out)]
    result = subprocess.run(command, env=env, cwd=PACKAGE_ROOT, capture_output=True,
                            text=True, timeout=300)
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
    assert [g['ratio'] for g in report['goals']] == \
        ['throughput', 'latency_p50', 'service_p50', 'service_compact_p50']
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
