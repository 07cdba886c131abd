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

from glob import glob

from setuptools import find_packages, setup

package_name = 'lfd_ambiguity'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'benchmarks', 'benchmarks.*']),
    package_data={'lfd_ambiguity.node': ['fastdds_profiles.xml']},   # read by node/memory.py
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
    ],
    install_requires=['setuptools', 'numpy', 'gmpy2', 'PyYAML', 'matplotlib', 'rosbags'],
    zip_safe=True,
    maintainer='lfd_ambiguity maintainers',
    maintainer_email='maintainers@lfd-ambiguity.org',
    description='Intention learning from demonstration with exact ambiguity (ROS 2 node).',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'ambiguity_node = lfd_ambiguity.node.executables:ambiguity_node',
            'ambiguity_lifecycle_node = lfd_ambiguity.node.executables:ambiguity_lifecycle_node',
            'teacher_node = lfd_ambiguity.tools.teacher:main',
            'lfd_demo = lfd_ambiguity.tools.demo:main',
            'lfd_figure2 = lfd_ambiguity.tools.figure2:main',
            'lfd_record = lfd_ambiguity.tools.recorder:main',
            'lfd_plot = lfd_ambiguity.tools.plot:main',
            'lfd_journal = lfd_ambiguity.tools.journal:main',
        ],
    },
)
