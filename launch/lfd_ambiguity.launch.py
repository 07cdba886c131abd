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
Launch the ambiguity node on a params file, with the simulated teacher beside it.

``ros2 launch lfd_ambiguity lfd_ambiguity.launch.py [params_file:=...] [script:=...]
[teacher:=false]``. Installed to share/lfd_ambiguity/launch/ by setup.py.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = 'lfd_ambiguity'


def generate_launch_description() -> LaunchDescription:
    """Describe the node, the teacher and their arguments."""
    config = os.path.join(get_package_share_directory(PACKAGE), 'config')
    return LaunchDescription([
        DeclareLaunchArgument(
            'params_file', default_value=os.path.join(config, 'grip.yaml'),
            description='ROS params file of ambiguity_node (primitives, value sets, spaces).'),
        DeclareLaunchArgument(
            'script', default_value=os.path.join(config, 'grip_demonstrations.yaml'),
            description="The simulated teacher's demonstration script."),
        DeclareLaunchArgument(
            'teacher', default_value='true',
            description='Start the simulated teacher (false: demonstrations come from a real '
                        'behaviour-recognition node).'),
        Node(package=PACKAGE, executable='ambiguity_node', name='ambiguity_node',
             parameters=[LaunchConfiguration('params_file')], output='screen'),
        Node(package=PACKAGE, executable='teacher_node', name='teacher_node',
             parameters=[{'script': LaunchConfiguration('script')}], output='screen',
             condition=IfCondition(LaunchConfiguration('teacher'))),
    ])
