"""ament_python package set-up for rescue_craft_sim.

`pip install -e .` (the bootstrap) puts the console scripts in the venv's bin/;
`colcon build` honours setup.cfg and puts them in lib/rescue_craft_sim/ so that
`ros2 run rescue_craft_sim <node>` finds them on a full ROS 2 install.
"""
from glob import glob
import os

from setuptools import find_packages, setup

PACKAGE = 'rescue_craft_sim'


def _config_files() -> list:
    """Install config/ with its sub-folders under share/rescue_craft_sim/config."""
    entries = []
    for folder, _dirs, files in os.walk('config'):
        paths = [os.path.join(folder, f) for f in files]
        if paths:
            entries.append((os.path.join('share', PACKAGE, folder), paths))
    return entries


# the node list has one home, rescue_craft_sim/settings/node_names.py (read as a file: no package import here)
_NAMES: dict = {}
exec(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), PACKAGE, 'settings', 'node_names.py'),
          encoding='utf-8').read(), _NAMES)
NODES = {name: name for name in _NAMES['NODE_EXECUTABLES']}


def _node_entry_points() -> list:
    return [f'{exe} = {PACKAGE}.ros.nodes.{module}:main' for exe, module in NODES.items()]


setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={PACKAGE: ['py.typed', 'display/web/*']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        *_config_files(),
        ('share/' + PACKAGE + '/bags', glob('bags/*.yaml')),
        ('share/' + PACKAGE + '/launch', glob('launch/*.launch.py') + glob('launch/*.launch.xml')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,  # the web page is read from the installed package folder
    maintainer='rescue_craft_sim maintainers',
    maintainer_email='rescue.craft.sim@example.com',
    description='Rescue craft launch decision support for FPSO davits (ROS 2 Jazzy).',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'rescue-craft-sim = rescue_craft_sim.cli:main',
            # bridge-side example consumer of the advisory (docs/ros_interface.md)
            'rescue-craft-sim-console = rescue_craft_sim.ros.nodes.advisory_console:main',
            *_node_entry_points(),
        ],
    },
)
