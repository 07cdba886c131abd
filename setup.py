from glob import glob

from setuptools import find_packages, setup

package_name = 'lfd_ambiguity'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools', 'PyYAML'],
    zip_safe=True,
    maintainer='lfd_ambiguity maintainers',
    maintainer_email='maintainers@lfd-ambiguity.org',
    description='Intention learning from demonstration with exact ambiguity (ROS 2 node).',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'ambiguity_node = lfd_ambiguity.ambiguity_node:main',
            'teacher_node = lfd_ambiguity.teacher_node:main',
            'lfd_demo = lfd_ambiguity.demo:main',
        ],
    },
)
