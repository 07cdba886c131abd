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
Launch two robots side by side, each in its own namespace with its own journal.

``ros2 launch lfd_ambiguity two_robots.launch.py [robot1_teacher:=false] ...``: two
ambiguity nodes, /robot1/ambiguity_node and /robot2/ambiguity_node, from the same /**:-keyed
params file; each learns only from its own namespace's demonstrations topic.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration

PACKAGE = 'lfd_ambiguity'
ROBOTS = ('robot1', 'robot2')


def generate_launch_description() -> LaunchDescription:
    """Describe one included lfd_ambiguity.launch.py per robot, and their arguments."""
    share = get_package_share_directory(PACKAGE)
    config = os.path.join(share, 'config')
    single = os.path.join(share, 'launch', 'lfd_ambiguity.launch.py')
    arguments = [
        DeclareLaunchArgument(
            'params_file', default_value=os.path.join(config, 'grip.yaml'),
            description='ROS params file of both ambiguity nodes (keyed /**:).'),
        DeclareLaunchArgument(
            'log_level', default_value='info',
            description='Log level of every node: debug, info, warn, error or fatal.'),
    ]
    robots = []
    for robot in ROBOTS:
        arguments += [
            DeclareLaunchArgument(
                f'{robot}_teacher', default_value='false',
                description=f'Start a simulated teacher in /{robot} (false: a real '
                            'recogniser publishes there).'),
            DeclareLaunchArgument(
                f'{robot}_script',
                default_value=os.path.join(config, 'grip_demonstrations.yaml'),
                description=f"Demonstration script of /{robot}'s simulated teacher."),
        ]
        robots.append(IncludeLaunchDescription(
            PythonLaunchDescriptionSource(single),
            launch_arguments={
                'namespace': robot,
                'params_file': LaunchConfiguration('params_file'),
                'log_level': LaunchConfiguration('log_level'),
                'teacher': LaunchConfiguration(f'{robot}_teacher'),
                'script': LaunchConfiguration(f'{robot}_script'),
            }.items()))
    return LaunchDescription([*arguments, *robots])
