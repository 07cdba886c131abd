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


"""make bench judges the issue's goals for its durability setting; the large configuration."""

import pstats
import subprocess
import sys

from benchmarks.bench_ros import goals, side_by_side
from benchmarks.large_config import large_mapping, read_params, write_params
from lfd_ambiguity.core import primitives_config
from lfd_ambiguity.tools.launching import PACKAGE_ROOT

MEASURED = {'throughput': 2.0, 'latency_p50': 1.5, 'latency_floor_p50': 1.4,
            'latency_over_floor_p50': 1.5 / 1.4, 'service_p50': 2.5,
            'service_compact_p50': 1.3, 'lost': 0.0}


def test_with_journal_sync_full_latency_is_judged_against_the_durability_floor():
    judged = {g['ratio']: g['met'] for g in goals(MEASURED, 'full')}
    assert judged == {'throughput': True, 'latency_over_floor_p50': True,
                      'service_compact_p50': False, 'lost': True}


def test_with_journal_sync_normal_or_no_journal_latency_is_judged_against_bare():
    for sync in ('normal', None):
        judged = {g['ratio']: g['met'] for g in goals(MEASURED, sync)}
        assert judged == {'throughput': True, 'latency_p50': False,
                          'service_compact_p50': False, 'lost': True}


def test_a_lost_message_or_a_timeout_fails_the_nothing_lost_goal():
    (lost,) = [g for g in goals({**MEASURED, 'lost': 1.0}, 'full') if g['ratio'] == 'lost']
    assert not lost['met'] and lost['target'] == '== 0'


def test_side_by_side_prints_one_column_per_run_and_a_dash_where_one_lacks_a_ratio():
    table = side_by_side({'small': MEASURED, 'large': {'throughput': 3.0}}).splitlines()
    assert table[0].split() == ['ratio', 'ours/bare', 'small', 'large']
    assert table[1].split() == ['throughput', '2.000', '3.000']
    assert table[2].split() == ['latency_p50', '1.500', '-']


def test_the_large_configuration_is_50_parameters_of_10_4_values_written_without_aliases(
        tmp_path):
    mapping = large_mapping()
    (config,) = primitives_config(mapping).values()
    assert [len(v.values) for v in config.primitive.value_sets] == [10_000] * 50
    path = write_params(tmp_path / 'large.yaml', large_mapping(3, 5))
    assert '&id' not in path.read_text() and '*id' not in path.read_text()
    assert read_params(path) == large_mapping(3, 5)


def test_profiled_writes_cpu_time_stats_even_when_the_module_exits_with_an_error(tmp_path):
    stats = tmp_path / 'large_config.prof'
    result = subprocess.run([sys.executable, '-m', 'benchmarks.profiled', str(stats),
                             'benchmarks.large_config'], cwd=PACKAGE_ROOT, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 2   # the module's own exit status
    assert 'usage: python -m benchmarks.large_config' in result.stderr
    functions = {name for _, _, name in pstats.Stats(str(stats)).stats}
    assert 'main' in functions and 'large_mapping' not in functions
