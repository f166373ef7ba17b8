"""Indices shared by the compiled kernel and the Python wrapper (model spec v4).

numba treats module-level integers as compile-time constants, so the kernel reads
``p[P_CRAFT_MASS]`` at no cost while Python builds the same vector by name. The constants
are written out (not made through ``globals()``) so that linters and type checkers see
them; ``test/test_dynamics.py`` checks that they match the name tuples.
"""
from __future__ import annotations

PARAM_NAMES = (
    'design_concept', 'gravity', 'rho_air', 'rho_water', 'craft_mass', 'craft_length',
    'craft_beam', 'craft_height', 'craft_roll_inertia', 'cog_above_keel', 'drag_area_y',
    'drag_coef_y', 'damping_y', 'damping_z', 'slam_area', 'slam_coef', 'slam_depth',
    'roll_damping_ratio', 'capsize_heel_rad', 'added_mass_mode', 'added_mass_coef_z',
    'added_mass_coef_y', 'deadrise_rad', 'hook_mass', 'hook_to_cog', 'initial_length',
    'axial_stiffness', 'arm_stiffness', 'absorber_on', 'absorber_stiffness',
    'absorber_preload', 'wire_damping_ratio', 'arm_damping_ratio', 'swing_damping_ratio',
    'joint_damping_ratio', 'davit_friction_ratio', 'fender_stiffness', 'fender_damping',
    'fender_max_compression', 'winch_mode', 'payout_speed', 'winch_accel',
    'payout_after_contact', 'stop_decel', 'drive_tau', 'ct_tension', 'ct_speed', 'ct_accel',
    'ct_bandwidth', 'ct_ramp', 'static_draft_ct', 'ramp_s', 'time_origin',
    'release_after_contact', 'release_draft', 'release_timeout', 'run_after_release',
    'max_duration', 'sail_thrust', 'sail_build_up', 'cog_z', 'half_beam_fpso', 'nock_by',
    'nock_bz', 'hinge_by', 'hinge_bz', 'boom_mass', 'boom_length', 'sheave_above_hinge',
    'boom_max_rad', 'tip_speed', 'tip_accel', 'luff_parts', 'luff_base_stiffness',
    'luff_damping_ratio', 'boom_settle', 'dt', 'output_interval', 'wave_bound',
    'gust_interval', 'gust_first_index', 'static_draft', 'roll_damping', 'beta0',
    'boom_rest_rad', 'boom_stop_stiffness', 'boom_stop_damping', 'painter_on', 'painter_by',
    'painter_bz', 'painter_forward', 'painter_pretension', 'painter_stiffness', 'wave_gate',
    'dry_stride', 'wind_y', 'wind_force_factor',
    # recovery (MODEL.md §13; config/recovery.yaml); operation 0 = launch, 1 = recovery
    'operation', 'hook_on_mode', 'hooked_s', 'lift_speed', 'lift_accel', 'hoist_speed',
    'hoist_clearance', 'suspension_z', 'stowed_payout', 'run_after_stowed',
)

STATE_NAMES = ('beta', 'u', 'phi', 'theta', 'beta_dot', 'u_dot', 'phi_dot', 'theta_dot', 's',
               's_dot')

CONTROL_NAMES = (
    'fall_speed_cmd', 'fall_accel_limit', 'tension_mode', 'swing_active', 'released', 'phase',
    't_contact', 't_release', 't_boom_reached', 't_craft_winch', 't_brake', 'was_taut',
    'was_contact', 'next_output', 'status', 'failure', 'release_timed_out', 't_swing',
    'in_water_prev', 'done_step', 'equilibrated', 'ct_integral', 'ct_t0', 'ct_tension0',
    'painter_length0', 'run_start', 'winch_start', 'ramp_on', 'hold_payout', 'hold_resume',
    't_hold', 't_resume', 'stride_anchor_t', 'stride_anchor_y', 'stride_anchor_zeta',
    'stride_anchor_zeta_t', 'stride_anchor_zeta_y',
    't_hook_on', 't_lift', 't_first_liftoff', 't_liftoff', 't_hoist', 't_stowed', 'wet_prev',
    't_winch_stopped', 't_luff_in',
)

DIAG_NAMES = (
    'nock_y_m', 'nock_z_m', 'nock_vy_m_s', 'nock_vz_m_s', 'nock_ay_m_s2', 'nock_az_m_s2',
    'craft_y_m', 'craft_z_m', 'craft_vy_m_s', 'craft_vz_m_s', 'craft_ay_m_s2', 'craft_az_m_s2',
    'theta_rad', 'wire_tension_n', 'collision_force_n', 'indentation_m', 'slam_force_n',
    'buoyancy_n', 'damping_z_n', 'damping_y_n', 'wind_force_n', 'zeta_at_craft_m',
    'hull_clearance_m', 'draft_m', 'heel_from_slope_rad', 'beta_rad', 'luff_tension_n',
    'keel_above_water_m', 'winch_payout_m', 'winch_speed_m_s', 'wire_length_m', 'ct_saturated',
    'theta_dot_rad_s', 'wire_angle_rad', 'added_mass_z_kg', 'added_mass_force_n',
    'painter_tension_n', 'painter_length_m', 'sail_thrust_n',
)

PEAK_NAMES = (
    'launch_accel_y_max', 'launch_accel_z_up_max', 'launch_accel_z_down_max',
    'splash_accel_y_max', 'splash_accel_z_up_max', 'splash_accel_z_down_max',
    'released_accel_y_max', 'wire_tension_max', 'collision_force_max', 'indentation_max',
    'hull_clearance_min', 'collision_count', 'released_collision_force_max',
    'released_indentation_max', 'released_collision_count', 'slack_events', 'snap_events',
    'ct_saturated_s', 'release_keel_height', 'luff_tension_max', 'steps',
    'painter_tension_max',
    'recontact_count', 'liftoff_snap_count', 'liftoff_tension_max', 'hooked_rel_speed_max',
    'recontact_accel_z_up_max', 'stowing_luff_tension_max',
)

# the recovery (MODEL.md §13) adds its own phases and ends 'stowed' again (phase 0)
PHASES = ('stowed', 'lowering', 'splash_zone', 'released', 'alongside', 'hooked', 'lift_off',
          'hoisting', 'stowing')
STATUS_NAMES = ('running', 'released', 'capsized', 'diverged', 'no_water_contact', 'fender_limit',
                'hook_above_davit', 'recovered', 'not_recovered')
FAILURES = ('', 'state is not finite (NaN or inf)', 'wire angle beyond 90 deg',
            'fender compressed to its abort limit (fender.max_compression_m)',
            'hook release timed out before the craft was waterborne',
            'hook above the nock (negative wire length)',
            'craft speed beyond 50 m/s',
            'hook thrown above the davit head / boom tip on a slack wire: the craft reaches its davit')

# parameter vector (PARAM_NAMES)
P_DESIGN_CONCEPT = 0
P_GRAVITY = 1
P_RHO_AIR = 2
P_RHO_WATER = 3
P_CRAFT_MASS = 4
P_CRAFT_LENGTH = 5
P_CRAFT_BEAM = 6
P_CRAFT_HEIGHT = 7
P_CRAFT_ROLL_INERTIA = 8
P_COG_ABOVE_KEEL = 9
P_DRAG_AREA_Y = 10
P_DRAG_COEF_Y = 11
P_DAMPING_Y = 12
P_DAMPING_Z = 13
P_SLAM_AREA = 14
P_SLAM_COEF = 15
P_SLAM_DEPTH = 16
P_ROLL_DAMPING_RATIO = 17
P_CAPSIZE_HEEL_RAD = 18
P_ADDED_MASS_MODE = 19
P_ADDED_MASS_COEF_Z = 20
P_ADDED_MASS_COEF_Y = 21
P_DEADRISE_RAD = 22
P_HOOK_MASS = 23
P_HOOK_TO_COG = 24
P_INITIAL_LENGTH = 25
P_AXIAL_STIFFNESS = 26
P_ARM_STIFFNESS = 27
P_ABSORBER_ON = 28
P_ABSORBER_STIFFNESS = 29
P_ABSORBER_PRELOAD = 30
P_WIRE_DAMPING_RATIO = 31
P_ARM_DAMPING_RATIO = 32
P_SWING_DAMPING_RATIO = 33
P_JOINT_DAMPING_RATIO = 34
P_DAVIT_FRICTION_RATIO = 35
P_FENDER_STIFFNESS = 36
P_FENDER_DAMPING = 37
P_FENDER_MAX_COMPRESSION = 38
P_WINCH_MODE = 39
P_PAYOUT_SPEED = 40
P_WINCH_ACCEL = 41
P_PAYOUT_AFTER_CONTACT = 42
P_STOP_DECEL = 43
P_DRIVE_TAU = 44
P_CT_TENSION = 45
P_CT_SPEED = 46
P_CT_ACCEL = 47
P_CT_BANDWIDTH = 48
P_CT_RAMP = 49
P_STATIC_DRAFT_CT = 50
P_RAMP_S = 51
P_TIME_ORIGIN = 52
P_RELEASE_AFTER_CONTACT = 53
P_RELEASE_DRAFT = 54
P_RELEASE_TIMEOUT = 55
P_RUN_AFTER_RELEASE = 56
P_MAX_DURATION = 57
P_SAIL_THRUST = 58
P_SAIL_BUILD_UP = 59
P_COG_Z = 60
P_HALF_BEAM_FPSO = 61
P_NOCK_BY = 62
P_NOCK_BZ = 63
P_HINGE_BY = 64
P_HINGE_BZ = 65
P_BOOM_MASS = 66
P_BOOM_LENGTH = 67
P_SHEAVE_ABOVE_HINGE = 68
P_BOOM_MAX_RAD = 69
P_TIP_SPEED = 70
P_TIP_ACCEL = 71
P_LUFF_PARTS = 72
P_LUFF_BASE_STIFFNESS = 73
P_LUFF_DAMPING_RATIO = 74
P_BOOM_SETTLE = 75
P_DT = 76
P_OUTPUT_INTERVAL = 77
P_WAVE_BOUND = 78
P_GUST_INTERVAL = 79
P_GUST_FIRST_INDEX = 80
P_STATIC_DRAFT = 81
P_ROLL_DAMPING = 82
P_BETA0 = 83
P_BOOM_REST_RAD = 84
P_BOOM_STOP_STIFFNESS = 85
P_BOOM_STOP_DAMPING = 86
P_PAINTER_ON = 87
P_PAINTER_BY = 88
P_PAINTER_BZ = 89
P_PAINTER_FORWARD = 90
P_PAINTER_PRETENSION = 91
P_PAINTER_STIFFNESS = 92
P_WAVE_GATE = 93
P_DRY_STRIDE = 94
P_WIND_Y = 95              # the gust speed's component along y: -sin μ_w (MODEL.md §12.5)
P_WIND_FORCE_FACTOR = 96  # 1 from the launch side, lee_wind_factor from the far side
P_OPERATION = 97          # 0 launch, 1 recovery (MODEL.md §13)
P_HOOK_ON_MODE = 98       # recovery: 0 slack (winch holds), 1 constant tension while hooked afloat
P_HOOKED_S = 99           # recovery: hooked afloat this long before the haul-in
P_LIFT_SPEED = 100        # recovery: haul-in speed at lift-off (m/s)
P_LIFT_ACCEL = 101        # recovery: winch acceleration limit for the haul-in (m/s²)
P_HOIST_SPEED = 102       # recovery: hoisting speed once clear of the waves (m/s)
P_HOIST_CLEARANCE = 103   # recovery: keel height (nock frame, above still water) to hoist at
P_SUSPENSION_Z = 104      # recovery: the still-water height of the nock / the boom tip at β_max
P_STOWED_PAYOUT = 105     # recovery: pay-out s at which the winch stops (stowed wire length - l0)
P_RUN_AFTER_STOWED = 106  # recovery: the run ends this long after the winch stopped

# state vector
X_BETA = 0
X_U = 1
X_PHI = 2
X_THETA = 3
X_BETA_DOT = 4
X_U_DOT = 5
X_PHI_DOT = 6
X_THETA_DOT = 7
X_S = 8
X_S_DOT = 9

# control / sequence memory (CONTROL_NAMES)
C_FALL_SPEED_CMD = 0
C_FALL_ACCEL_LIMIT = 1
C_TENSION_MODE = 2
C_SWING_ACTIVE = 3
C_RELEASED = 4
C_PHASE = 5
C_T_CONTACT = 6
C_T_RELEASE = 7
C_T_BOOM_REACHED = 8
C_T_CRAFT_WINCH = 9
C_T_BRAKE = 10
C_WAS_TAUT = 11
C_WAS_CONTACT = 12
C_NEXT_OUTPUT = 13
C_STATUS = 14
C_FAILURE = 15
C_RELEASE_TIMED_OUT = 16
C_T_SWING = 17
C_IN_WATER_PREV = 18
C_DONE_STEP = 19
C_EQUILIBRATED = 20
C_CT_INTEGRAL = 21
C_CT_T0 = 22
C_CT_TENSION0 = 23
C_PAINTER_LENGTH0 = 24
C_RUN_START = 25
C_WINCH_START = 26
C_RAMP_ON = 27
C_HOLD_PAYOUT = 28     # timed water entry: pay-out (m) to hold at; NaN = off (the default)
C_HOLD_RESUME = 29     # model time to pay out again from the hold
C_T_HOLD = 30          # when the winch was braked for the hold (NaN: not yet)
C_T_RESUME = 31        # when it paid out again (NaN: not yet)
# the dry stride's wave anchor (integrator.dry_stride): where and when (model time; NaN:
# none yet) the wave at the craft was last evaluated for it, with ζ, ∂ζ/∂t, ∂ζ/∂y there.
# Kept with the run (not in scratch) so that a run fed in pieces strides as in one go.
C_STRIDE_ANCHOR_T = 32
C_STRIDE_ANCHOR_Y = 33
C_STRIDE_ANCHOR_ZETA = 34
C_STRIDE_ANCHOR_ZETA_T = 35
C_STRIDE_ANCHOR_ZETA_Y = 36
# recovery (MODEL.md §13): event times (kernel time; NaN: not yet) and the wet flag
C_T_HOOK_ON = 37
C_T_LIFT = 38            # haul-in start
C_T_FIRST_LIFTOFF = 39   # the first time the keel left the water after the haul-in started
C_T_LIFTOFF = 40         # the latest such time: lift-off "for good" once the run has ended
C_T_HOIST = 41
C_T_STOWED = 42          # stowed: the winch brakes at the stowed wire length (the concept: its boom is luffed in)
C_WET_PREV = 43
C_T_WINCH_STOPPED = 44   # the concept: the fall winch at rest at the stowed wire length
C_T_LUFF_IN = 45         # the concept: its boom starts to luff in (the tip profile reversed)

# diagnostics (DIAG_NAMES, unit suffix dropped)
D_NOCK_Y = 0
D_NOCK_Z = 1
D_NOCK_VY = 2
D_NOCK_VZ = 3
D_NOCK_AY = 4
D_NOCK_AZ = 5
D_CRAFT_Y = 6
D_CRAFT_Z = 7
D_CRAFT_VY = 8
D_CRAFT_VZ = 9
D_CRAFT_AY = 10
D_CRAFT_AZ = 11
D_THETA = 12
D_WIRE_TENSION = 13
D_COLLISION_FORCE = 14
D_INDENTATION = 15
D_SLAM_FORCE = 16
D_BUOYANCY = 17
D_DAMPING_Z = 18
D_DAMPING_Y = 19
D_WIND_FORCE = 20
D_ZETA_AT_CRAFT = 21
D_HULL_CLEARANCE = 22
D_DRAFT = 23
D_HEEL_FROM_SLOPE = 24
D_BETA = 25
D_LUFF_TENSION = 26
D_KEEL_ABOVE_WATER = 27
D_WINCH_PAYOUT = 28
D_WINCH_SPEED = 29
D_WIRE_LENGTH = 30
D_CT_SATURATED = 31
D_THETA_DOT = 32
D_WIRE_ANGLE = 33
D_ADDED_MASS_Z = 34
D_ADDED_MASS_FORCE = 35
D_PAINTER_TENSION = 36
D_PAINTER_LENGTH = 37
D_SAIL_THRUST = 38

# peaks (PEAK_NAMES)
K_LAUNCH_ACCEL_Y_MAX = 0
K_LAUNCH_ACCEL_Z_UP_MAX = 1
K_LAUNCH_ACCEL_Z_DOWN_MAX = 2
K_SPLASH_ACCEL_Y_MAX = 3
K_SPLASH_ACCEL_Z_UP_MAX = 4
K_SPLASH_ACCEL_Z_DOWN_MAX = 5
K_RELEASED_ACCEL_Y_MAX = 6
K_WIRE_TENSION_MAX = 7
K_COLLISION_FORCE_MAX = 8
K_INDENTATION_MAX = 9
K_HULL_CLEARANCE_MIN = 10
K_COLLISION_COUNT = 11
K_RELEASED_COLLISION_FORCE_MAX = 12
K_RELEASED_INDENTATION_MAX = 13
K_RELEASED_COLLISION_COUNT = 14
K_SLACK_EVENTS = 15
K_SNAP_EVENTS = 16
K_CT_SATURATED_S = 17
K_RELEASE_KEEL_HEIGHT = 18
K_LUFF_TENSION_MAX = 19
K_STEPS = 20
K_PAINTER_TENSION_MAX = 21
K_RECONTACT_COUNT = 22          # keel wet again after the first lift-off
K_LIFTOFF_SNAP_COUNT = 23       # slack-to-taut after the first lift-off
K_LIFTOFF_TENSION_MAX = 24      # peak fall-wire tension from the first lift-off on
K_HOOKED_REL_SPEED_MAX = 25     # peak |u̇| while hooked afloat: hook vs lifting point
K_RECONTACT_ACCEL_Z_UP_MAX = 26  # peak upward acceleration (g) while the keel is wet after lift-off
K_STOWING_LUFF_TENSION_MAX = 27  # the concept's luffing-tackle peak while its boom luffs in (stowing)

N_PARAMS = len(PARAM_NAMES)
N_STATE = len(STATE_NAMES)
N_CONTROL = len(CONTROL_NAMES)
N_DIAG = len(DIAG_NAMES)
N_PEAKS = len(PEAK_NAMES)
