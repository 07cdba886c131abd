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

"""lfd_plot: a PNG of ambiguity over demonstrations, from a CSV, any point iterable or live."""

import os
import subprocess
import sys

from lfd_ambiguity.tools.launching import PACKAGE_ROOT, ros_environment, start_teacher, stop
from lfd_ambiguity.tools.plot import plot_history
import pytest

from ros_peer import NodeProcess, write_params

PNG = b'\x89PNG\r\n\x1a\n'


def run_plot(*args: str, env=None, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, '-m', 'lfd_ambiguity.tools.plot', *args], env=env,
                          cwd=PACKAGE_ROOT, capture_output=True, text=True, timeout=timeout)


def test_csv_history_becomes_a_png_with_a_summary(tmp_path):
    history = tmp_path / 'history.csv'
    history.write_text('stamp,primitive,demonstrations,log2_ambiguity\n'
                       '0,grip,0,4.392317422778761\n1,grip,1,3.0\n2,place,0,3.0\n'
                       '3,grip,2,2.0\n4,place,1,-inf\n')
    result = run_plot('--csv', str(history), '--out', str(tmp_path / 'a.png'))
    assert result.returncode == 0, result.stderr
    assert 'grip: 3 points, log2 ambiguity 4.392 -> 2.000' in result.stdout
    assert 'place: 2 points, log2 ambiguity 3.000 -> 3.000, collapsed' in result.stdout
    assert (tmp_path / 'a.png').read_bytes()[:8] == PNG


def test_long_replay_reports_progress(tmp_path):
    history = tmp_path / 'long.csv'
    rows = [f'grip,{k},{max(0.0, 100 - k / 300):.6f}' for k in range(25_000)]
    history.write_text('primitive,demonstrations,log2_ambiguity\n' + '\n'.join(rows) + '\n')
    result = run_plot('--csv', str(history), '--out', str(tmp_path / 'b.png'),
                      '--progress-every', '10000')
    assert result.returncode == 0, result.stderr
    progress = [line for line in result.stderr.splitlines() if 'read ' in line]
    assert [line.split(' points')[0] for line in progress] == \
        ['lfd_plot: read 10000', 'lfd_plot: read 20000']
    assert 'grip: 25000 points, log2 ambiguity 100.000 -> 16.670' in result.stdout


@pytest.mark.parametrize('content, fragment', [
    ('primitive,demonstrations\ngrip,1\n', 'missing column(s) log2_ambiguity'),
    ('primitive,demonstrations,log2_ambiguity\ngrip,0,4\ngrip,one,3\n',
     ":3: demonstrations must be an integer and log2_ambiguity a number, got 'one'"),
    ('primitive,demonstrations,log2_ambiguity\ngrip,-1,4\n', 'impossible state (-1, 4.0)'),
])
def test_bad_history_exits_2_naming_the_problem(tmp_path, content, fragment):
    history = tmp_path / 'bad.csv'
    history.write_text(content)
    result = run_plot('--csv', str(history), '--out', str(tmp_path / 'c.png'))
    assert result.returncode == 2 and fragment in result.stderr, result.stderr
    assert not (tmp_path / 'c.png').exists()


def test_any_point_iterable_plots(tmp_path):
    def journal_like():   # what a journal reader will hand over: lazily, in order
        yield from (('grip', k, 4.0 - k) for k in range(4))
    summary = plot_history(journal_like(), tmp_path / 'd.png', title='replay')
    assert summary == {'grip': {'points': 4, 'first_log2': 4.0, 'last_log2': 1.0,
                                'collapsed': False}}
    assert (tmp_path / 'd.png').read_bytes()[:8] == PNG


def test_live_system_is_plotted_while_a_teacher_demonstrates(tmp_path, grip_config):
    env = ros_environment(int(os.environ['ROS_DOMAIN_ID']))
    node = NodeProcess(write_params(tmp_path / 'params.yaml', grip_config),
                       tmp_path / 'node.log')
    plot = teacher = None
    try:
        plot = subprocess.Popen(
            [sys.executable, '-m', 'lfd_ambiguity.tools.plot', '--live', '--until', '3',
             '--duration', '90', '--out', str(tmp_path / 'live.png')],
            env=env, cwd=PACKAGE_ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            text=True, start_new_session=True)   # its own group, as stop() expects
        assert 'watching ambiguity/grip' in plot.stderr.readline()   # found by discovery
        teacher = start_teacher(str(PACKAGE_ROOT / 'config' / 'grip_demonstrations.yaml'), env)
        out, err = plot.communicate(timeout=120)
        assert plot.returncode == 0, err
        assert 'grip: ' in out and 'log2 ambiguity 4.392 -> 1.000' in out, out
        assert (tmp_path / 'live.png').read_bytes()[:8] == PNG
        assert teacher.wait(timeout=60) == 0
    finally:
        for process in (plot, teacher):
            if process is not None and process.poll() is None:
                stop(process)
        assert node.stop() == 0, node.log()


def test_a_journal_is_replayed_into_a_plot(tmp_path, grip_config):
    from lfd_ambiguity.core import Journal, primitives_config, TeachingSession
    params = write_params(tmp_path / 'params.yaml', grip_config)
    journal = tmp_path / 'journal.sqlite3'
    with Journal(journal) as opened:
        session = TeachingSession(primitives_config(grip_config), opened)
        for k, colour in enumerate(('green', 'red', 'blue')):
            session.demonstrate('grip', {'type': 'ball', 'colour': colour}, f'd{k}')
    result = run_plot('--journal', str(journal), '--params', str(params),
                      '--out', str(tmp_path / 'j.png'))
    assert result.returncode == 0, result.stderr
    # H' of the grip example: 21 -> 8 -> 4 -> 2; the journal holds the three events.
    assert 'grip: 3 points, log2 ambiguity 3.000 -> 1.000' in result.stdout
    assert (tmp_path / 'j.png').read_bytes()[:8] == PNG
    grip_config['grip']['colour']['values'] = ['red', 'green']
    other = write_params(tmp_path / 'other.yaml', grip_config)
    refused = run_plot('--journal', str(journal), '--params', str(other),
                       '--out', str(tmp_path / 'x.png'))
    assert refused.returncode == 2 and 'different configuration' in refused.stderr
    missing = run_plot('--journal', str(journal), '--out', str(tmp_path / 'y.png'))
    assert missing.returncode == 2 and '--journal needs --params' in missing.stderr
