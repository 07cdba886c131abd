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
import importlib.util
import os
from pathlib import Path
import py_compile
import re
import subprocess
import sys
import types

from lfd_ambiguity.tools.launching import PACKAGE_ROOT
import pytest

VENV_BIN = Path(sys.executable).parent
LAUNCH = PACKAGE_ROOT / 'launch' / 'lfd_ambiguity.launch.py'


def console_scripts() -> set[str]:
    """Return the console script names setup.py declares."""
    text = (PACKAGE_ROOT / 'setup.py').read_text()
    return set(re.findall(r"'(\w+) = lfd_ambiguity\.[\w.]+:\w+'", text))


def test_colcon_installs_executables_share_files_and_the_launch_file(tmp_path):
    env = dict(os.environ, PATH=f'{VENV_BIN}{os.pathsep}{os.environ["PATH"]}')
    result = subprocess.run(
        [str(VENV_BIN / 'colcon'), '--log-base', str(tmp_path / 'log'), 'build',
         '--base-paths', '.',   # only the root package: the interfaces come from the venv
         '--build-base', str(tmp_path / 'build'), '--install-base', str(tmp_path / 'install'),
         '--event-handlers', 'console_cohesion+'],
        cwd=PACKAGE_ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    # colcon-bash: what docs/building.md says to source, the workspace's and the package's.
    assert (tmp_path / 'install' / 'setup.bash').is_file()
    assert (tmp_path / 'install' / 'local_setup.bash').is_file()
    prefix = tmp_path / 'install' / 'lfd_ambiguity'
    assert (prefix / 'share' / 'lfd_ambiguity' / 'package.bash').is_file()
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


class _Recorded:
    """Stands in for a launch class: remembers how the launch file constructed it."""

    def __init__(self, *args, **kwargs) -> None:
        self.args, self.kwargs = args, kwargs

    def perform(self, context: dict) -> str:
        """Resolve like a LaunchConfiguration: the argument's value in ``context``."""
        return context[self.args[0]]


_LAUNCH_MODULES = {
    'launch': ('LaunchContext', 'LaunchDescription'),
    'launch.actions': ('DeclareLaunchArgument', 'IncludeLaunchDescription', 'OpaqueFunction'),
    'launch.conditions': ('IfCondition',),
    'launch.launch_description_sources': ('PythonLaunchDescriptionSource',),
    'launch.substitutions': ('LaunchConfiguration',),
    'launch_ros': (), 'launch_ros.actions': ('Node',),
}


@pytest.fixture
def described(monkeypatch, tmp_path):
    """Run a launch file's generate_launch_description on recording launch classes."""
    # launch/launch_ros are not on PyPI for Jazzy: their classes only record what was asked.
    for module, names in _LAUNCH_MODULES.items():
        fake = types.ModuleType(module)
        for name in names:
            setattr(fake, name, type(name, (_Recorded,), {}))
        monkeypatch.setitem(sys.modules, module, fake)
    share = types.ModuleType('ament_index_python.packages')
    share.get_package_share_directory = lambda package: str(PACKAGE_ROOT)
    monkeypatch.setitem(sys.modules, 'ament_index_python.packages', share)

    def describe(path: Path) -> list[_Recorded]:
        py_compile.compile(str(path), cfile=str(tmp_path / f'{path.stem}.pyc'), doraise=True)
        spec = importlib.util.spec_from_file_location(path.stem.replace('.', '_'), path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module.generate_launch_description().args[0]
    return describe


def _arguments(entities: list) -> dict[str, _Recorded]:
    return {e.args[0]: e for e in entities if type(e).__name__ == 'DeclareLaunchArgument'}


def _show_args(path: Path, arguments: dict[str, _Recorded]) -> str:
    """Return what ``ros2 launch --show-args`` prints: each argument, description, default."""
    return f'{path.name}:\n' + ''.join(
        f"    '{name}':\n        {a.kwargs['description']}\n"
        f"        (default: '{a.kwargs['default_value']}')\n" for name, a in arguments.items())


def test_the_launch_file_declares_each_argument_with_a_description_and_starts_both_nodes(
        described, capsys):
    entities = described(LAUNCH)
    arguments = _arguments(entities)
    print(_show_args(LAUNCH, arguments))
    assert list(arguments) == ['namespace', 'params_file', 'journal_path', 'log_level',
                               'script', 'teacher']
    assert all(len(a.kwargs['description']) > 20 for a in arguments.values())
    for name in ('params_file', 'script'):   # shipped defaults exist
        assert Path(arguments[name].kwargs['default_value']).is_file(), name
    assert Path(arguments['params_file'].kwargs['default_value']).read_text().count('/**:') == 1
    opaque = [e for e in entities if type(e).__name__ == 'OpaqueFunction']
    assert len(opaque) == 1
    defaults = {name: a.kwargs['default_value'] for name, a in arguments.items()}
    nodes = opaque[0].kwargs['function'](defaults)
    assert [n.kwargs['executable'] for n in nodes] == ['ambiguity_node', 'teacher_node']
    assert {n.kwargs['executable'] for n in nodes} <= console_scripts()
    for node in nodes:
        assert node.kwargs['namespace'].args == ('namespace',)
        assert node.kwargs['ros_arguments'][0] == '--log-level'
        assert node.kwargs['ros_arguments'][1].args == ('log_level',)
    assert nodes[1].kwargs['condition'].args[0].args == ('teacher',)
    # journal_path: the node's own per-node default unless one is given ('' disables).
    assert [type(p).__name__ for p in nodes[0].kwargs['parameters']] == ['LaunchConfiguration']
    for given in ('/tmp/j.sqlite3', ''):
        parameters = opaque[0].kwargs['function'](
            dict(defaults, journal_path=given))[0].kwargs['parameters']
        assert parameters[1] == {'journal_path': given}


def test_two_robots_includes_the_launch_file_once_per_namespace_each_teacher_optional(
        described):
    path = PACKAGE_ROOT / 'launch' / 'two_robots.launch.py'
    entities = described(path)
    arguments = _arguments(entities)
    print(_show_args(path, arguments))
    assert set(arguments) == {'params_file', 'log_level', 'robot1_teacher', 'robot1_script',
                              'robot2_teacher', 'robot2_script'}
    assert all(len(a.kwargs['description']) > 20 for a in arguments.values())
    includes = [e for e in entities if type(e).__name__ == 'IncludeLaunchDescription']
    assert [Path(i.args[0].args[0]) for i in includes] == [LAUNCH, LAUNCH]
    single = set(_arguments(described(LAUNCH)))
    given = [dict(i.kwargs['launch_arguments']) for i in includes]
    assert [g['namespace'] for g in given] == ['robot1', 'robot2']
    for robot, passed in zip(('robot1', 'robot2'), given):
        assert set(passed) <= single
        assert passed['teacher'].args == (f'{robot}_teacher',)
        assert 'journal_path' not in passed   # each node its own default journal
    assert arguments['robot1_teacher'].kwargs['default_value'] == 'false'


def test_every_launch_argument_is_documented():
    tools = (PACKAGE_ROOT / 'docs' / 'tools.md').read_text()
    for path in (PACKAGE_ROOT / 'launch').glob('*.launch.py'):
        tree = ast.parse(path.read_text())
        assert 'generate_launch_description' in {
            f.name for f in tree.body if isinstance(f, ast.FunctionDef)}
        names = [call.args[0] for call in ast.walk(tree) if isinstance(call, ast.Call)
                 and getattr(call.func, 'id', '') == 'DeclareLaunchArgument']
        for name in names:
            text = name.value if isinstance(name, ast.Constant) else \
                ''.join(v.value if isinstance(v, ast.Constant) else 'robotN'
                        for v in name.values)
            assert f'`{text}' in tools, f'{path.name}: {text} is not in docs/tools.md'
