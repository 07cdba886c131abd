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

"""One lookup of shipped files: the source tree, else an installed share/ folder."""

from pathlib import Path
import sys

from lfd_ambiguity.core.errors import ConfigError
from lfd_ambiguity.tools import demo, launching, rosbag
from lfd_ambiguity.tools.launching import PACKAGE_ROOT, shipped
import pytest


def test_the_source_tree_comes_first():
    assert shipped('config/grip.yaml') == PACKAGE_ROOT / 'config' / 'grip.yaml'
    assert shipped('msg_defs/msg', 'lfd_ambiguity_msgs', 'msg') == PACKAGE_ROOT / 'msg_defs/msg'


def test_the_demo_and_the_bag_reader_use_it():
    assert demo.DEFAULT_CONFIG == PACKAGE_ROOT / 'config' / 'grip.yaml'
    assert demo.DEFAULT_SCRIPT == PACKAGE_ROOT / 'config' / 'grip_demonstrations.yaml'
    assert rosbag.msg_directory() == PACKAGE_ROOT / 'msg_defs' / 'msg'


def test_without_a_source_tree_the_share_folders_are_searched_in_order(tmp_path, monkeypatch):
    first, second = tmp_path / 'first', tmp_path / 'second'
    for prefix in (first, second):
        (prefix / 'share' / 'lfd_ambiguity' / 'config').mkdir(parents=True)
        (prefix / 'share' / 'lfd_ambiguity' / 'config' / 'grip.yaml').write_text('{}')
    (second / 'share' / 'pkg_msgs' / 'msg').mkdir(parents=True)
    monkeypatch.setattr(launching, 'PACKAGE_ROOT', tmp_path / 'no-source-tree')
    monkeypatch.setenv('AMENT_PREFIX_PATH', f'{first}:{second}')
    assert shipped('config/grip.yaml') == first / 'share/lfd_ambiguity/config/grip.yaml'
    assert shipped('msg_defs/msg', 'pkg_msgs', 'msg') == second / 'share/pkg_msgs/msg'


def test_this_pythons_prefix_is_searched_last(tmp_path: Path, monkeypatch):
    monkeypatch.setattr(launching, 'PACKAGE_ROOT', tmp_path)
    monkeypatch.setenv('AMENT_PREFIX_PATH', '')
    found = shipped('msg_defs/msg', 'lfd_ambiguity_msgs', 'msg')
    assert found == Path(sys.prefix) / 'share' / 'lfd_ambiguity_msgs' / 'msg'   # our venv
    assert (found / 'Demonstration.msg').is_file()


def test_a_file_shipped_nowhere_is_named_with_where_it_was_looked_for(tmp_path, monkeypatch):
    monkeypatch.setattr(launching, 'PACKAGE_ROOT', tmp_path)
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(tmp_path / 'prefix'))
    monkeypatch.setattr(sys, 'prefix', str(tmp_path / 'python'))
    with pytest.raises(FileNotFoundError, match=f'cannot find config/gone.yaml of '
                       f'lfd_ambiguity \\(looked in {tmp_path}/config/gone.yaml and '
                       'share/lfd_ambiguity under AMENT_PREFIX_PATH and '):
        shipped('config/gone.yaml')
    monkeypatch.setattr(rosbag, 'PACKAGE_ROOT', tmp_path)
    with pytest.raises(ConfigError, match='cannot find the .msg files of lfd_ambiguity_msgs '
                       f'\\(looked in {tmp_path}/msg_defs/msg and AMENT_PREFIX_PATH\\)'):
        rosbag.msg_directory()
