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
The ROS developer's path: colcon installs what ``ros2 run`` and ``ros2 launch`` expect.

colcon builds the root ament_python package here (the interfaces are already in the venv,
which is the underlay); ``make colcon-build`` / ``make colcon-test`` build and test both.
"""

import ast
import os
from pathlib import Path
import py_compile
import re
import subprocess
import sys

from lfd_ambiguity.tools.launching import PACKAGE_ROOT

VENV_BIN = Path(sys.executable).parent
LAUNCH = PACKAGE_ROOT / 'launch' / 'lfd_ambiguity.launch.py'


def console_scripts() -> set[str]:
    """Return the console script names setup.py declares."""
    text = (PACKAGE_ROOT / 'setup.py').read_text()
    return set(re.findall(r"'(\w+) = lfd_ambiguity\.[\w.]+:main'", text))


def test_colcon_installs_executables_share_files_and_the_launch_file(tmp_path):
    env = dict(os.environ, PATH=f'{VENV_BIN}{os.pathsep}{os.environ["PATH"]}')
    result = subprocess.run(
        [str(VENV_BIN / 'colcon'), '--log-base', str(tmp_path / 'log'), 'build',
         '--base-paths', '.',   # only the root package: the interfaces come from the venv
         '--build-base', str(tmp_path / 'build'), '--install-base', str(tmp_path / 'install'),
         '--event-handlers', 'console_cohesion+'],
        cwd=PACKAGE_ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    prefix = tmp_path / 'install' / 'lfd_ambiguity'
    scripts = console_scripts()
    assert {'ambiguity_node', 'teacher_node', 'lfd_demo', 'lfd_plot'} <= scripts
    for script in scripts:   # where `ros2 run lfd_ambiguity <script>` looks
        assert os.access(prefix / 'lib' / 'lfd_ambiguity' / script, os.X_OK), script
    share = prefix / 'share' / 'lfd_ambiguity'
    assert (share / 'package.xml').read_text() == (PACKAGE_ROOT / 'package.xml').read_text()
    assert {p.name for p in (share / 'config').iterdir()} == \
        {p.name for p in (PACKAGE_ROOT / 'config').glob('*.yaml')}
    assert (share / 'launch' / LAUNCH.name).read_text() == LAUNCH.read_text()
    assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' /
            'lfd_ambiguity').exists()
    site = next((prefix / 'lib').glob('python3*/site-packages'))
    assert (site / 'lfd_ambiguity' / 'core' / 'session.py').exists()
    assert not (site / 'benchmarks').exists() and not (site / 'test').exists()
    # The installed entry point runs from the install prefix alone (not the source tree).
    bad = tmp_path / 'bad.yaml'
    bad.write_text('ambiguity_node:\n  ros__parameters:\n    primitives: [grip]\n'
                   '    grip: {space: fancy, parameters: [type], type: {values: [a]}}\n')
    run_env = dict(env, PYTHONPATH=str(site), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    node = subprocess.run(
        [str(prefix / 'lib' / 'lfd_ambiguity' / 'ambiguity_node'), '--ros-args',
         '--params-file', str(bad)], cwd=tmp_path, env=run_env, capture_output=True,
        text=True, timeout=60)
    assert node.returncode == 2, node.stdout + node.stderr
    assert "grip.space: unknown hypothesis space 'fancy'" in node.stderr
    plot = subprocess.run([str(prefix / 'lib' / 'lfd_ambiguity' / 'lfd_plot'), '--help'],
                          cwd=tmp_path, env=run_env, capture_output=True, text=True,
                          timeout=60)
    assert plot.returncode == 0 and '--live' in plot.stdout, plot.stderr


def test_launch_file_compiles_and_starts_our_executables(tmp_path):
    # launch/launch_ros are not on PyPI for Jazzy: check what can be checked without them.
    py_compile.compile(str(LAUNCH), cfile=str(tmp_path / 'launch.pyc'), doraise=True)
    tree = ast.parse(LAUNCH.read_text())
    functions = {f.name for f in tree.body if isinstance(f, ast.FunctionDef)}
    assert 'generate_launch_description' in functions
    nodes = [call for call in ast.walk(tree) if isinstance(call, ast.Call)
             and getattr(call.func, 'id', '') == 'Node']
    executables = {kw.value.value for call in nodes for kw in call.keywords
                   if kw.arg == 'executable'}
    assert executables == {'ambiguity_node', 'teacher_node'}
    assert executables <= console_scripts()
    arguments = {call.args[0].value for call in ast.walk(tree) if isinstance(call, ast.Call)
                 and getattr(call.func, 'id', '') == 'DeclareLaunchArgument'}
    assert arguments == {'params_file', 'script', 'teacher'}
    defaults = re.findall(r"os\.path\.join\(config, '([\w.]+)'\)", LAUNCH.read_text())
    assert defaults and all((PACKAGE_ROOT / 'config' / name).exists() for name in defaults)
