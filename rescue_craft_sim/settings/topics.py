"""The node graph's topic names, in one place (pure: no imports, so every layer can use them).

Relative names resolve under a node's namespace (``graph --namespace NS`` puts a whole graph
under ``/NS``); the absolute ones are the session's (``/clock`` and ``/sim_progress`` are
remapped per namespace by :func:`rescue_craft_sim.supervisor.graph.namespace_arguments`,
``/diagnostics`` is the ROS aggregator's). docs/ros_interface.md says what each carries.
"""

# FPSO motion (fpso_motion node, or mru_adapter from a real MRU) and the sea state
FPSO_ODOM = 'fpso/odom'
FPSO_ACCEL = 'fpso/accel'
NOCK_ODOM = 'nock/odom'
NOCK_ACCEL = 'nock/accel'
SEA_STATE = 'sea_state'
# a real MRU's input to mru_adapter
MRU_IMU = 'mru/imu'
MRU_ODOM = 'mru/odom'
FPSO_HEADING = 'fpso/heading'
WAVE_DIRECTION = 'wave_direction'   # the sea's true directions (a wave radar, a forecast, the crew; fpso_motion)
# the launch (launch_dynamics)
CRAFT_ODOM = 'craft/odom'
CRAFT_ACCEL = 'craft/accel'
CRAFT_IMU = 'craft/imu'
WIRE_TENSION = 'wire/tension'
LAUNCH_PHASE = 'launch/phase'
LAUNCH_EVENTS = 'launch/events'
# judging and advising (limit_monitor, launch_advisor, wave_radar, launch_window)
LIMIT_STATUS = 'limit_status'
ADVISORY = 'advisory'
LEE_ADVICE = 'lee_advice'
RECOVERY_ADVISORY = 'recovery_advisory'
WAVE_RADAR_SCAN = 'wave_radar/scan'
LAUNCH_WINDOW = 'launch_window'
LIFT_WINDOW = 'lift_window'         # launch_window with operation: recovery (the lift window)
# the session's
DIAGNOSTICS = '/diagnostics'
CLOCK = '/clock'
SIM_PROGRESS = '/sim_progress'
RECORDER_READY = 'bag_recorder/ready'

MOTION_TOPICS = (FPSO_ODOM, FPSO_ACCEL)
"""The FPSO motion the advisor and the window judge (one sample is an odom and an accel)."""
CRAFT_TOPICS = (CRAFT_ACCEL, CRAFT_ODOM, CRAFT_IMU, WIRE_TENSION)
"""One craft sample's messages, in publication order (craft/accel first: the latency measured ends there)."""
