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

``ros2 launch lfd_ambiguity lfd_ambiguity.launch.py [namespace:=robot1] [params_file:=...]
[journal_path:=...] [log_level:=debug] [script:=...] [teacher:=false]``; ``--show-args`` lists
them. Installed to share/lfd_ambiguity/launch/ by setup.py; two_robots.launch.py includes it.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchContext, LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = 'lfd_ambiguity'
#: The journal_path argument that leaves the node its own default (one journal per node).
NODE_DEFAULT = 'default'


def _nodes(context: LaunchContext) -> list[Node]:
    """Return the node and the teacher in the namespace; journal_path only when given."""
    namespace = LaunchConfiguration('namespace')
    journal = LaunchConfiguration('journal_path').perform(context)
    parameters = [LaunchConfiguration('params_file')]
    if journal != NODE_DEFAULT:
        parameters.append({'journal_path': journal})
    log_level = ['--log-level', LaunchConfiguration('log_level')]
    return [
        Node(package=PACKAGE, executable='ambiguity_node', name='ambiguity_node',
             namespace=namespace, parameters=parameters, ros_arguments=log_level,
             output='screen'),
        Node(package=PACKAGE, executable='teacher_node', name='teacher_node',
             namespace=namespace, parameters=[{'script': LaunchConfiguration('script')}],
             ros_arguments=log_level, output='screen',
             condition=IfCondition(LaunchConfiguration('teacher'))),
    ]


def generate_launch_description() -> LaunchDescription:
    """Describe the node, the teacher and their arguments."""
    config = os.path.join(get_package_share_directory(PACKAGE), 'config')
    return LaunchDescription([
        DeclareLaunchArgument(
            'namespace', default_value='',
            description='Namespace of both nodes, e.g. robot1: topics become '
                        '/robot1/demonstrations, /robot1/ambiguity/<primitive>, ...'),
        DeclareLaunchArgument(
            'params_file', default_value=os.path.join(config, 'grip.yaml'),
            description='ROS params file of ambiguity_node (primitives, value sets, spaces); '
                        'keyed /**: so it fits any namespace.'),
        DeclareLaunchArgument(
            'journal_path', default_value=NODE_DEFAULT,
            description=f'SQLite journal replayed at start; {NODE_DEFAULT}: '
                        '$ROS_HOME/lfd_ambiguity/<namespace>/ambiguity_node/journal.sqlite3 '
                        "(one per node), '' disables it (learning dies with the process)."),
        DeclareLaunchArgument(
            'log_level', default_value='info',
            description='Log level of both nodes: debug, info, warn, error or fatal '
                        '(debug also shows duplicate demonstrations).'),
        DeclareLaunchArgument(
            'script', default_value=os.path.join(config, 'grip_demonstrations.yaml'),
            description="The simulated teacher's demonstration script."),
        DeclareLaunchArgument(
            'teacher', default_value='true',
            description='Start the simulated teacher (false: demonstrations come from a real '
                        'behaviour-recognition node).'),
        OpaqueFunction(function=_nodes),
    ])
