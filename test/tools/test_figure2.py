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

"""The lfd_figure2 command: Figure 2 from the defaults, and replays of CSV files."""

import csv
import os
from pathlib import Path
import subprocess
import sys

from lfd_ambiguity.core import load_params_file
from lfd_ambiguity.core.recordings.demonstration_sources import from_script
from lfd_ambiguity.core.recordings.replay import PAPER_SPACES, replay
import pytest

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / 'config'
PNG_MAGIC = b'\x89PNG\r\n\x1a\n'


def figure2(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    """Run the documented command (python -m lfd_ambiguity.tools.figure2 = lfd_figure2)."""
    return subprocess.run([sys.executable, '-m', 'lfd_ambiguity.tools.figure2', *args], cwd=cwd,
                          capture_output=True, text=True, timeout=300,
                          env=dict(os.environ, PYTHONPATH=str(REPO)))


def read_rows(path: Path) -> list[dict]:
    with open(path, newline='', encoding='utf-8') as stream:
        return list(csv.DictReader(stream))


def test_defaults_reproduce_figure2_as_csv_and_png(tmp_path):
    done = figure2('--csv', 'f.csv', '--png', 'f.png', '--unrestricted-offset', '100',
                   cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    rows = read_rows(tmp_path / 'f.csv')
    assert len(rows) == 13 * 4
    by_space = {s: [int(r['ambiguity']) for r in rows if r['space'] == s] for s in PAPER_SPACES}
    assert by_space['unrestricted'][:2] == [2 ** 144 - 1, 2 ** 143]      # never offset
    assert by_space['power_set'][0] == 19845 and by_space['value_or_wildcard'][0] == 420
    assert by_space['singletons'][:3] == [144, 1, 0]
    assert [r['collapsed'] for r in rows if r['space'] == 'singletons'][1:3] == ['false', 'true']
    png = (tmp_path / 'f.png').read_bytes()
    assert png.startswith(PNG_MAGIC) and len(png) > 20_000
    assert '22300745198530623141535718272648361505980415' in done.stdout   # the table


def test_committed_figure_is_what_make_figure2_produces(tmp_path):
    done = figure2('--csv', 'f.csv', '--png', '', '--interval', 'size', cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / 'f.csv').read_text() == (REPO / 'docs' / 'figure2.csv').read_text()
    assert (REPO / 'docs' / 'figure2.png').read_bytes().startswith(PNG_MAGIC)


def test_the_interval_curve_is_h_prime_with_size_as_ranges_labelled_as_ours(tmp_path):
    done = figure2('--csv', 'f.csv', '--png', 'f.png', '--interval', 'size', cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    rows = read_rows(tmp_path / 'f.csv')
    assert len(rows) == 13 * 5
    assert [r['space'] for r in rows[:5]] == list(PAPER_SPACES) + ['size_interval']
    curve = [int(r['ambiguity']) for r in rows if r['space'] == 'size_interval']
    # 3 * 7 * 10 * 63 ranges of {s, m, l, xl} at first; sizes s..m leave (0 + 1)(4 - 1) = 3.
    assert curve == [13230, 1024, 256, 96, 48, 24, 12, 6, 6, 6, 6, 6, 6]
    power_set = [int(r['ambiguity']) for r in rows if r['space'] == 'power_set']
    assert all(i <= p for i, p in zip(curve, power_set))
    config = load_params_file(str(CONFIG / 'section3.yaml'))
    config['grip']['size']['cart_set'] = 'interval'
    expected = replay(config, from_script(str(CONFIG / 'figure2_demonstrations.yaml'))).rows
    assert curve == [e.report.ambiguity.value for e in expected]
    assert "H' with size as intervals (ours, not the paper's)" in done.stdout.splitlines()[0]
    assert (tmp_path / 'f.png').read_bytes().startswith(PNG_MAGIC)
    unknown = figure2('--csv', 'g.csv', '--png', '', '--interval', 'weight', cwd=tmp_path)
    assert unknown.returncode == 2 and not (tmp_path / 'g.csv').exists()
    assert unknown.stderr == ('lfd_figure2: --interval weight: no primitive has a parameter '
                              "'weight'; name one of the parameters in the params file\n")


def test_csv_replay_equals_the_script_replay(tmp_path):
    demonstrations = from_script(str(CONFIG / 'figure2_demonstrations.yaml'))
    with open(tmp_path / 'demos.csv', 'w', newline='', encoding='utf-8') as stream:
        writer = csv.writer(stream)
        writer.writerow(['id', 'primitive', 'label', 'size', 'colour', 'type'])  # any order
        for k, d in enumerate(demonstrations):
            named = dict(d.parameters)
            writer.writerow([f'rec-{k}', d.primitive] + [named[p] for p in (
                'label', 'size', 'colour', 'type')])
    done = figure2('--demonstrations', 'demos.csv', '--csv', 'out.csv', '--png', 'out.png',
                   cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    rows = read_rows(tmp_path / 'out.csv')
    expected = replay(load_params_file(str(CONFIG / 'section3.yaml')), demonstrations,
                      PAPER_SPACES).rows
    assert [(r['step'], r['space'], r['ambiguity'], r['log2_ambiguity']) for r in rows] == [
        (str(e.step), e.space, e.report.ambiguity.decimal(), repr(e.report.ambiguity.log2))
        for e in expected]
    assert [r['demonstration_id'] for r in rows[4::4]] == [f'rec-{k}' for k in range(12)]
    assert (tmp_path / 'out.png').read_bytes().startswith(PNG_MAGIC)


def test_refused_rows_leave_a_gap_and_are_reported(tmp_path):
    (tmp_path / 'demos.csv').write_text(
        'primitive,type,colour,size,label\n'
        'grip,ball,green,s,a\n'
        'grip,ball,purple,s,a\n'
        'place,ball,green,s,a\n'
        '\n'
        'grip,cube,green,s,a\n')
    done = figure2('--demonstrations', 'demos.csv', '--spaces', 'configured,singletons',
                   '--csv', 'out.csv', '--png', '', cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "refused demonstration 'line-3' (step 2): grip: value 'purple' is not in the " \
        "value set of 'colour'" in done.stderr
    assert "refused demonstration 'line-4' (step 3): unknown primitive 'place'" in done.stderr
    rows = read_rows(tmp_path / 'out.csv')
    assert [(r['step'], r['space'], r['demonstrations'], r['ambiguity']) for r in rows] == [
        ('0', 'configured', '0', '19845'), ('0', 'singletons', '0', '144'),
        ('1', 'configured', '1', '2048'), ('1', 'singletons', '1', '1'),
        ('4', 'configured', '2', '1024'), ('4', 'singletons', '2', '0')]
    assert not (tmp_path / 'out.png').exists()


@pytest.mark.parametrize('content, fragment', [
    ('type,colour\nball,green\n', 'the header has no "primitive" column'),
    ('primitive,type\ngrip,ball,extra\n', 'line 2: 3 cells for 2 columns'),
    ('primitive,type,type\n', 'repeats or leaves empty a column name'),
    ('', 'empty file'),
])
def test_malformed_csv_is_refused_with_a_message(tmp_path, content, fragment):
    (tmp_path / 'bad.csv').write_text(content)
    done = figure2('--demonstrations', 'bad.csv', cwd=tmp_path)
    assert done.returncode == 2 and fragment in done.stderr, done.stderr
    assert 'Traceback' not in done.stderr


@pytest.mark.parametrize('args, fragment', [
    (['--spaces', 'power_set,fancy'], "unknown space 'fancy'"),
    (['--demonstrations', 'missing.csv'], 'missing.csv: no such file or folder'),
    (['--demonstrations', 'notes.txt'], 'expected a rosbag2 folder'),
    (['--params', 'nowhere.yaml'], 'nowhere.yaml'),
])
def test_bad_arguments_are_refused_with_a_message(tmp_path, args, fragment):
    (tmp_path / 'notes.txt').write_text('x')
    done = figure2(*args, cwd=tmp_path)
    assert done.returncode == 2 and fragment in done.stderr, done.stderr


def test_replay_and_figure_never_import_rclpy(tmp_path):
    code = ('import sys; from lfd_ambiguity.tools import figure2; '
            "assert figure2.main(['--csv', 'a.csv', '--png', 'a.png']) == 0; "
            "assert 'rclpy' not in sys.modules, 'rclpy imported'")
    done = subprocess.run([sys.executable, '-c', code], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300,
                          env=dict(os.environ, PYTHONPATH=str(REPO)))
    assert done.returncode == 0, done.stderr
