# Operational limit policy v3 -- THE EARLIER READING, shipped as an alternative to the
# default spec-v4 policy (config/limits.yaml). Select it with `--limits v3` (predict,
# workability, simulate) or the node parameter that names a policy. docs/decision.md
# explains every entry and why v4 changed it.
#
# v3 reads every published level as a limit on ONE PEAK: a vertical peak from Nordforsk
# level 1 (0.275 g, an RMS criterion for sustained seakeeping at the bridge) is a CAUTION,
# from level 2 (0.65 g) a NO-GO -- so every water entry, even in a flat calm, is a CAUTION
# -- and ANY hull contact above 1 kN (0.4 mm of fender compression), before or after hook
# release, is a NO-GO.
#
# THESE DEFAULTS ARE ENGINEERING CHOICES, NOT REGULATION. The acceleration levels come
# from published criteria (Nordforsk 1987 for vertical accelerations on fast small craft,
# the HSC Code 2000 safety levels for horizontal accelerations) and the wire criteria
# from the wire datasheet and the LSA safety factor, but which level makes CAUTION or
# NO-GO, the collision-force, drop-height and clearance thresholds, the trigger
# probabilities and the confidence are choices of this package. An operator must review
# them against the installation's own safety case before relying on them.
name: v3

# Levels (fractions of g) that criteria refer to by name.
level_sets:
  vertical_g: [0.275, 0.65, 1.0]      # Nordforsk 1987: at bridge, at forward perpendicular, maximum
  horizontal_g: [0.20, 0.35, 2.0]     # HSC Code 2000: minor effect, major effect, hazardous (> 2.0 catastrophic)

# Wire rope: levels are MBL / safety_factor (level 1) and MBL (level 2).
wire_mbl_n: 298000.0                  # datasheet minimum breaking load, 18 mm rope
wire_safety_factor: 6.0               # LSA Code factor for launching appliances (man-riding cranes use 10)

# How a DOWNWARD vertical peak is judged (a craft in free fall reads exactly 1 g down,
# which is not an impact):
#   excess_over_free_fall: judge max(0, a_down - 1 g) against the vertical levels; a
#     downward kinematic acceleration beyond 1 g means something pulls the craft down
#     (e.g. hydrodynamic suction) and occupants are lifted out of their seats. The free
#     fall itself is reported (slack events) and the snap that ends it is an UPWARD peak.
#   magnitude: judge the downward magnitude itself (every free fall then reads 1 g).
vertical_downward: excess_over_free_fall

# Probability of exceedance that triggers each outcome, and the one-sided confidence of
# the Wilson upper bound used on it. A criterion drives the outcome when the UPPER BOUND
# of its exceedance probability is >= the trigger (ties go to the worse outcome).
caution_probability: 0.10
nogo_probability: 0.10
confidence: 0.95

# Criteria. quantity: what is judged (see rescue_craft_sim/decision/limits.py QUANTITIES);
# levels: a level-set name, 'wire', or a list (unit of the quantity); a value AT a level
# counts as reaching it (>=, or <= for sense: below). caution_above_level /
# nogo_above_level: reaching that level (1-based) gives CAUTION / NO-GO; null = never.
# designs: only these designs are judged on it (omit = all).
criteria:
  accel_y_launch:        {quantity: launch_accel_y_max_g,      levels: horizontal_g, caution_above_level: 1, nogo_above_level: 2}
  accel_z_up_launch:     {quantity: launch_accel_z_up_max_g,   levels: vertical_g,   caution_above_level: 1, nogo_above_level: 2}
  accel_z_down_launch:   {quantity: launch_accel_z_down_max_g, levels: vertical_g,   caution_above_level: 1, nogo_above_level: 2}
  accel_y_splash:        {quantity: splash_accel_y_max_g,      levels: horizontal_g, caution_above_level: 1, nogo_above_level: 2}
  accel_z_up_splash:     {quantity: splash_accel_z_up_max_g,   levels: vertical_g,   caution_above_level: 1, nogo_above_level: 2}
  accel_z_down_splash:   {quantity: splash_accel_z_down_max_g, levels: vertical_g,   caution_above_level: 1, nogo_above_level: 2}
  wire_tension:          {quantity: wire_tension_max_n,        levels: wire,         caution_above_level: null, nogo_above_level: 1}
  # Any contact with the hull beyond a light touch (1 kN is 0.4 mm of fender compression),
  # over the whole run as v3 judged it: the peaks now split contact at hook release.
  collision_force:       {quantity: collision_force_max_n,     levels: [1000.0],     caution_above_level: null, nogo_above_level: 1}
  collision_force_released: {quantity: released_collision_force_max_n, levels: [1000.0], caution_above_level: null, nogo_above_level: 1}
  # v3: the concept had no hull-collision model, so its clearance was checked, not trusted
  # (kept as v3 judged it; with the v4 model a contact reads a clearance <= 0 as well).
  hull_clearance:        {quantity: hull_clearance_min_m, sense: below, levels: [0.0], caution_above_level: null, nogo_above_level: 1, designs: [concept]}
  # Keel height above the water at hook release (a timed-out release drops the craft).
  release_drop:          {quantity: release_keel_height_m,     levels: [0.3, 1.0],   caution_above_level: 1, nogo_above_level: 2}
  capsize:               {quantity: capsized,                  levels: [1.0],        caution_above_level: null, nogo_above_level: 1}
  # A slack wire with the hook above the davit head: a wave threw the craft up to its davit.
  hook_above_davit:      {quantity: hook_above_davit,          levels: [1.0],        caution_above_level: null, nogo_above_level: 1}
