# Operational limit policy -- spec v4, THE DEFAULT (MODEL.md §8; docs/decision.md explains
# every entry). The earlier reading is shipped as config/limits_v3.yaml: select it with
# `--limits v3` (predict, workability, simulate) or the node parameter that names a policy.
#
# THESE DEFAULTS ARE ENGINEERING CHOICES, NOT REGULATION. The acceleration levels come
# from published criteria (Nordforsk 1987 for vertical accelerations on fast small craft,
# the HSC Code 2000 safety levels for horizontal accelerations), the wire criteria from
# the wire datasheet and the LSA safety factor, and the fender's abort limit from
# config/fender.yaml; but which level makes CAUTION or NO-GO, the fender's rated
# compression, the drop-height thresholds, the trigger probabilities and the confidence
# are choices of this package. An operator must review them against the installation's
# own safety case before relying on them.
#
# What v4 reads differently from v3:
# - Vertical: Nordforsk's levels are RMS values for SUSTAINED seakeeping (level 1 at the
#   bridge, level 2 at the forward perpendicular), not limits on one transient peak; a
#   single peak judged against level 1 made every water entry, even in a flat calm, a
#   CAUTION. A launch's vertical peaks are CAUTION from level 2 and NO-GO from level 3
#   (1.0 g, the maximum).
# - Horizontal: the HSC Code levels are for single events: as in v3 (CAUTION from level 1,
#   NO-GO from level 2), now in the released phase too.
# - Hull contact: a contact is a CAUTION; NO-GO when its horizontal acceleration reaches
#   the HSC NO-GO level (the accel_y criteria) or the fender is compressed to its rated
#   compression. Before and after hook release alike (the craft motors clear, MODEL.md §5).
#   The v3 NO-GO on any contact above 1 kN is gone; the contact force stays a reported peak.
# - Wire: the concept's luffing tackle is judged like the fall wire (MBL / 6).
# - The concept's hull-clearance NO-GO is gone: the concept has the hull contact model now.
name: v4

# Peaks reported with every prediction (P50, P90 and max over the valid runs, in the
# advisory's values as reported.<quantity>.p50 ...) but NOT judged: the contact force was a
# NO-GO criterion in v3 (> 1 kN); v4 judges contact by its acceleration and compression.
reported: [collision_force_max_n, released_collision_force_max_n, wire_tension_mbl_ratio,
           luff_tension_max_n, hull_clearance_min_m]

# Levels (fractions of g) that criteria refer to by name.
level_sets:
  vertical_g: [0.275, 0.65, 1.0]      # Nordforsk 1987: at bridge, at forward perpendicular, maximum (RMS levels)
  horizontal_g: [0.20, 0.35, 2.0]     # HSC Code 2000: minor effect, major effect, hazardous (> 2.0 catastrophic)

# Wire rope: the level set 'wire' is [MBL / safety_factor, MBL] in N, and 'mbl_ratio' the
# same levels as fractions of an MBL, [1 / safety_factor, 1] (for the luffing tackle,
# whose peak LaunchPeaks gives as a fraction of the tackle's own MBL).
wire_mbl_n: 298000.0                  # datasheet minimum breaking load, 18 mm rope (MODEL.md §4)
wire_safety_factor: 6.0               # LSA Code factor for launching appliances (man-riding cranes use 10)

# Fender: the level set 'fender_rated' is [fender_rated_compression_m].
# ENGINEERING CHOICE: half of the dynamics' abort limit, config/fender.yaml
# max_compression_m = 0.5 m (MODEL.md §9: a deeper indentation stops the run, status
# fender_limit). It must not exceed the abort limit (checked before every prediction), so a
# run stopped at the abort limit (indentation >= 0.5 m) is always NO-GO through this rule.
fender_rated_compression_m: 0.25

# How a DOWNWARD vertical peak is judged (a craft in free fall reads exactly 1 g down,
# which is not an impact):
#   excess_over_free_fall: judge max(0, a_down - 1 g) against the vertical levels; a
#     downward kinematic acceleration beyond 1 g means something pulls the craft down
#     (e.g. hydrodynamic suction) and occupants are lifted out of their seats. The free
#     fall itself is reported (slack events) and the snap that ends it is an UPWARD peak.
#   magnitude: judge the downward magnitude itself (every free fall then reads 1 g).
vertical_downward: excess_over_free_fall    # as in v3

# Probability of exceedance that triggers each outcome, and the one-sided confidence of
# the Wilson upper bound used on it. A criterion drives the outcome when the UPPER BOUND
# of its exceedance probability is >= the trigger (ties go to the worse outcome). With no
# exceedance at all the bound is z^2 / (n + z^2): a GO needs at least 25 valid runs at
# 10 % and 95 % (fewer: the advisory says "ensemble too small"). ENGINEERING CHOICES.
caution_probability: 0.10
nogo_probability: 0.10
confidence: 0.95

# Criteria. quantity: what is judged (see rescue_craft_sim/decision/limits.py QUANTITIES, which
# gives each one's phase and unit); levels: a level-set name or a list (unit of the
# quantity); a value AT a level counts as reaching it (>=, or <= for sense: below).
# caution_above_level / nogo_above_level: reaching that level (1-based) gives CAUTION /
# NO-GO; null = never. designs: only these designs are judged on it (omit = all).
criteria:
  # Horizontal, HSC Code 2000 single-event levels: CAUTION from 0.20 g, NO-GO from 0.35 g.
  # These also make a hull contact NO-GO when its impact acceleration reaches 0.35 g
  # (~2.6 g per m/s of closing speed with the default fender: faster than ~0.13 m/s).
  accel_y_launch:        {quantity: launch_accel_y_max_g,      levels: horizontal_g, caution_above_level: 1, nogo_above_level: 2}
  accel_y_splash:        {quantity: splash_accel_y_max_g,      levels: horizontal_g, caution_above_level: 1, nogo_above_level: 2}
  accel_y_released:      {quantity: released_accel_y_max_g,    levels: horizontal_g, caution_above_level: 1, nogo_above_level: 2}
  # Vertical, Nordforsk 1987: CAUTION from level 2 (0.65 g), NO-GO from level 3 (1.0 g).
  # ENGINEERING CHOICE (v4): the levels are RMS seakeeping values, judged here on one peak.
  accel_z_up_launch:     {quantity: launch_accel_z_up_max_g,   levels: vertical_g,   caution_above_level: 2, nogo_above_level: 3}
  accel_z_down_launch:   {quantity: launch_accel_z_down_max_g, levels: vertical_g,   caution_above_level: 2, nogo_above_level: 3}
  accel_z_up_splash:     {quantity: splash_accel_z_up_max_g,   levels: vertical_g,   caution_above_level: 2, nogo_above_level: 3}
  accel_z_down_splash:   {quantity: splash_accel_z_down_max_g, levels: vertical_g,   caution_above_level: 2, nogo_above_level: 3}
  # Fall wire: NO-GO from MBL / 6 = 49.7 kN (LSA safety factor; datasheet MBL).
  wire_tension:          {quantity: wire_tension_max_n,        levels: wire,         caution_above_level: null, nogo_above_level: 1}
  # Concept's luffing tackle (4 parts of the 18 mm rope: tackle MBL 4 x 298 kN, MODEL.md §7):
  # NO-GO from tackle MBL / 6, as the fall wire.
  luff_tension:          {quantity: luff_tension_mbl_ratio,    levels: mbl_ratio,    caution_above_level: null, nogo_above_level: 1, designs: [concept]}
  # Hull contact before release: any contact is a CAUTION (the crew is told, the launch can
  # go on; ENGINEERING CHOICE); NO-GO when the fender reaches its rated compression.
  hull_contact:          {quantity: collision_count,           levels: [1],          caution_above_level: 1, nogo_above_level: null}
  fender_compression: {quantity: collision_indentation_max_m, levels: fender_rated, caution_above_level: null, nogo_above_level: 1}
  # Hull contact after release, judged the same way (the craft motors clear, so it is real).
  hull_contact_released: {quantity: released_collision_count,  levels: [1],          caution_above_level: 1, nogo_above_level: null}
  fender_compression_released: {quantity: released_indentation_max_m, levels: fender_rated, caution_above_level: null, nogo_above_level: 1}
  # Keel height above the water at hook release (a timed-out release drops the craft):
  # CAUTION from 0.3 m, NO-GO from 1.0 m. ENGINEERING CHOICE, as in v3.
  release_drop:          {quantity: release_keel_height_m,     levels: [0.3, 1.0],   caution_above_level: 1, nogo_above_level: 2}
  # A craft in the water heeling more than 45° from the wave slope (MODEL.md §6): NO-GO.
  capsize:               {quantity: capsized,                  levels: [1.0],        caution_above_level: null, nogo_above_level: 1}
  # A slack wire with the hook above the davit head: a wave threw the craft up to its davit.
  hook_above_davit:      {quantity: hook_above_davit,          levels: [1.0],        caution_above_level: null, nogo_above_level: 1}
