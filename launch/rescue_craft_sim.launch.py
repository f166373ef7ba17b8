"""The rescue_craft_sim node graph for ``ros2 launch`` on a full ROS 2 Jazzy install.

    ros2 launch rescue_craft_sim rescue_craft_sim.launch.py [design:=concept] [sea_state:=6]
        [seed:=1] [use_sim_time:=true] [record:=/path/to/new_bag] [windows:=true] [timed_entry:=true]
        [lift_window:=true]
        [display:=true] [scene:=false]
        [display_port:=8080] [alerts:=true] [alerts_host:=127.0.0.1] [alerts_port:=60010]
        [discovery_range:=LOCALHOST] [log_level:=warn]
        [launch_side:=starboard] [namespace:=starboard]

The same nodes and params files as ``rescue-craft-sim graph`` (rescue_craft_sim/supervisor/graph.py):
fpso_motion, launch_dynamics, limit_monitor and launch_advisor, each with
share/rescue_craft_sim/config/nodes/<node>.yaml, plus wave_radar and launch_window with
``windows:=true`` (``graph --windows``; ``timed_entry:=true`` is ``graph --timed-entry``:
the timed water entry, passed to launch_window and launch_dynamics; ``lift_window:=true`` with
``windows:=true`` is ``graph --lift-window``: a second launch_window named lift_window with
``operation: recovery``) and bag_recorder with
``record:=DIR`` (the bag folder to create). ``display:=true`` adds the bridge display (web
page on 127.0.0.1:``display_port``). ``alerts:=true`` adds bridge_alerts (``graph --alerts
HOST:PORT``: IEC 61162-1 bridge alerts over UDP to ``alerts_host``:``alerts_port``).
page on 127.0.0.1:``display_port``). The ``scene`` node (visualization_msgs/MarkerArray on
``scene`` for RViz and Foxglove, config/rviz/ and config/foxglove/) runs unless ``scene:=false``
(``graph --no-scene``).
The nodes that ``graph`` restarts and the bridge display are respawned ``RESPAWN_DELAY_S``
after they die (ros2 launch has a fixed delay and no restart limit; the graph backs off from
1 s to 16 s and gives up after 3); bag_recorder is not (graph restarts it into a new bag
folder; a respawn here would give it its existing one, which it refuses). DDS stays on this
computer by default (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, ROS_LOCALHOST_ONLY unset,
the package's Fast DDS profile for quick discovery); ``discovery_range:=SUBNET`` spreads
the graph over the ship's network.

``launch_side`` (port | starboard, default port) is the davit's side: frames stay REP-103
(x forward, y to port), and the nodes that build or read motion messages mirror the model
plane for starboard. ``namespace`` puts every node under ``/<namespace>`` (topics and the
diagnostic status names, which come from the fully qualified node names); ``/diagnostics``
and ``/clock`` stay global, so two namespaced graphs share one clock here (``rescue-craft-sim
graph --namespace`` gives each its own).

With ``use_sim_time:=true`` something must publish /clock (e.g. ``ros2 bag play --clock``);
``rescue-craft-sim graph --sim-time`` brings its own clock (graph_driver), which is a
session runner, not a node of this graph.

The launch package is not installable from PyPI: test/test_launch_file.py checks this file
with ``ast`` (node set, executables in lib/rescue_craft_sim, params files, arguments).
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, SetEnvironmentVariable, UnsetEnvironmentVariable
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, NotEqualsSubstitution, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import FindPackageShare

PACKAGE = 'rescue_craft_sim'
RESPAWN_DELAY_S = 2.0
"""Seconds before a dead safety node is started again: quick, but no hot restart loop."""


def _params(node: str):
    """share/rescue_craft_sim/config/nodes/<node>.yaml"""
    return PathJoinSubstitution([FindPackageShare(PACKAGE), 'config', 'nodes', node + '.yaml'])


def generate_launch_description() -> LaunchDescription:
    design = LaunchConfiguration('design')
    sea_state = ParameterValue(LaunchConfiguration('sea_state'), value_type=str)  # "5", not 5
    seed = ParameterValue(LaunchConfiguration('seed'), value_type=int)
    use_sim_time = ParameterValue(LaunchConfiguration('use_sim_time'), value_type=bool)
    record = LaunchConfiguration('record')
    timed_entry = ParameterValue(LaunchConfiguration('timed_entry'), value_type=bool)
    log_level = ['--log-level', LaunchConfiguration('log_level')]
    side = LaunchConfiguration('launch_side')
    namespace = LaunchConfiguration('namespace')
    return LaunchDescription([
        DeclareLaunchArgument('design', default_value='conventional', choices=['conventional', 'concept'],
                              description='davit design'),
        DeclareLaunchArgument('sea_state', default_value='5',
                              description='sea state 1-9 of config/sea_states.yaml'),
        DeclareLaunchArgument('seed', default_value='1', description='wave realisation seed'),
        DeclareLaunchArgument('use_sim_time', default_value='false', choices=['true', 'false'],
                              description='run on /clock (something must publish it)'),
        DeclareLaunchArgument('record', default_value='',
                              description='bag folder to record into (created; empty: no recording)'),
        DeclareLaunchArgument('windows', default_value='false', choices=['true', 'false'],
                              description='also run wave_radar and launch_window (launch windows)'),
        DeclareLaunchArgument('timed_entry', default_value='false', choices=['true', 'false'],
                              description='timed water entry (with windows): launch_window searches entry times, '
                                          'launch_dynamics holds and enters at the best one'),
        DeclareLaunchArgument('lift_window', default_value='false', choices=['true', 'false'],
                              description='with windows: also run the lift window (launch_window named lift_window, '
                                          'operation recovery, on lift_window)'),
        DeclareLaunchArgument('display', default_value='false', choices=['true', 'false'],
                              description='also start the bridge display (web page)'),
        DeclareLaunchArgument('scene', default_value='true', choices=['true', 'false'],
                              description='also start the scene node (MarkerArray on scene, for RViz / Foxglove)'),
        DeclareLaunchArgument('display_port', default_value='8080', description='TCP port of the bridge display'),
        DeclareLaunchArgument('alerts', default_value='false', choices=['true', 'false'],
                              description='also start bridge_alerts (IEC 61162-1 alert sentences over UDP)'),
        DeclareLaunchArgument('alerts_host', default_value='127.0.0.1',
                              description='IPv4 address the alert sentences go to'),
        DeclareLaunchArgument('alerts_port', default_value='60010', description='UDP port the alert sentences go to'),
        DeclareLaunchArgument('discovery_range', default_value='LOCALHOST',
                              choices=['LOCALHOST', 'SUBNET', 'SYSTEM_DEFAULT', 'OFF'],
                              description='ROS_AUTOMATIC_DISCOVERY_RANGE of the nodes'),
        DeclareLaunchArgument('log_level', default_value='warn', description='log level of the nodes'),
        DeclareLaunchArgument('launch_side', default_value='port', choices=['port', 'starboard'],
                              description="the davit's side (frames stay REP-103: y to port)"),
        DeclareLaunchArgument('namespace', default_value='',
                              description='ROS namespace of every node (empty: none)'),
        UnsetEnvironmentVariable('ROS_LOCALHOST_ONLY'),
        SetEnvironmentVariable('ROS_AUTOMATIC_DISCOVERY_RANGE', LaunchConfiguration('discovery_range')),
        SetEnvironmentVariable('FASTRTPS_DEFAULT_PROFILES_FILE',
                               PathJoinSubstitution([FindPackageShare(PACKAGE), 'config', 'fastdds_localhost.xml'])),
        Node(package='rescue_craft_sim', executable='fpso_motion', name='fpso_motion', output='screen',
             namespace=namespace,
             parameters=[_params('fpso_motion'),
                         {'sea_state': sea_state, 'seed': seed, 'use_sim_time': use_sim_time, 'launch_side': side}],
             ros_arguments=log_level, respawn=True, respawn_delay=RESPAWN_DELAY_S),
        Node(package='rescue_craft_sim', executable='launch_dynamics', name='launch_dynamics', output='screen',
             namespace=namespace,
             parameters=[_params('launch_dynamics'), {'design': design, 'seed': seed, 'use_sim_time': use_sim_time,
                                                       'launch_side': side, 'timed_entry': timed_entry}],
             ros_arguments=log_level, respawn=True, respawn_delay=RESPAWN_DELAY_S),
        Node(package='rescue_craft_sim', executable='limit_monitor', name='limit_monitor', output='screen',
             namespace=namespace,
             parameters=[_params('limit_monitor'), {'design': design, 'use_sim_time': use_sim_time}],
             ros_arguments=log_level, respawn=True, respawn_delay=RESPAWN_DELAY_S),
        Node(package='rescue_craft_sim', executable='launch_advisor', name='launch_advisor', output='screen',
             namespace=namespace,
             parameters=[_params('launch_advisor'), {'design': design, 'use_sim_time': use_sim_time, 'launch_side': side}],
             ros_arguments=log_level, respawn=True, respawn_delay=RESPAWN_DELAY_S),
        Node(package='rescue_craft_sim', executable='wave_radar', name='wave_radar', output='screen',
             namespace=namespace,
             parameters=[{'sea_state': sea_state, 'seed': seed, 'use_sim_time': use_sim_time, 'launch_side': side}],
             ros_arguments=log_level, respawn=True, respawn_delay=RESPAWN_DELAY_S,
             condition=IfCondition(LaunchConfiguration('windows'))),
        Node(package='rescue_craft_sim', executable='launch_window', name='launch_window', output='screen',
             namespace=namespace,
             parameters=[{'sea_state': sea_state, 'design': design, 'seed': seed, 'use_sim_time': use_sim_time,
                          'launch_side': side, 'timed_entry': timed_entry}],
             ros_arguments=log_level, respawn=True, respawn_delay=RESPAWN_DELAY_S,
             condition=IfCondition(LaunchConfiguration('windows'))),
        Node(package='rescue_craft_sim', executable='launch_window', name='lift_window', output='screen',
             namespace=namespace,
             parameters=[{'sea_state': sea_state, 'design': design, 'seed': seed, 'use_sim_time': use_sim_time,
                          'launch_side': side, 'operation': 'recovery'}],
             ros_arguments=log_level, respawn=True, respawn_delay=RESPAWN_DELAY_S,
             condition=IfCondition(LaunchConfiguration('lift_window'))),
        Node(package='rescue_craft_sim', executable='bag_recorder', name='bag_recorder', output='screen',
             namespace=namespace,
             parameters=[_params('bag_recorder'), {'output': ParameterValue(record, value_type=str), 'use_sim_time': use_sim_time,
                                                    'launch_side': side}],
             ros_arguments=log_level, condition=IfCondition(NotEqualsSubstitution(record, ''))),
        Node(package='rescue_craft_sim', executable='bridge_display', name='bridge_display', output='screen',
             namespace=namespace,
             parameters=[_params('bridge_display'),
                         {'design': design, 'use_sim_time': use_sim_time, 'launch_side': side,
                          'port': ParameterValue(LaunchConfiguration('display_port'), value_type=int)}],
             ros_arguments=log_level, respawn=True, respawn_delay=RESPAWN_DELAY_S,
             condition=IfCondition(LaunchConfiguration('display'))),
        Node(package='rescue_craft_sim', executable='bridge_alerts', name='bridge_alerts', output='screen',
             namespace=namespace,
             parameters=[{'use_sim_time': use_sim_time,
                          'destination_host': ParameterValue(LaunchConfiguration('alerts_host'), value_type=str),
                          'destination_port': ParameterValue(LaunchConfiguration('alerts_port'), value_type=int)}],
             ros_arguments=log_level, respawn=True, respawn_delay=RESPAWN_DELAY_S,
             condition=IfCondition(LaunchConfiguration('alerts'))),
        Node(package='rescue_craft_sim', executable='scene', name='scene', output='screen',
             namespace=namespace,
             parameters=[{'design': design, 'use_sim_time': use_sim_time, 'launch_side': side}],
             ros_arguments=log_level, respawn=True, respawn_delay=RESPAWN_DELAY_S,
             condition=IfCondition(LaunchConfiguration('scene'))),
    ])
