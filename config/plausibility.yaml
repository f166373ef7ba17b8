# Physical plausibility bounds on FPSO CoG motion samples (rescue_craft_sim/vessel/plausibility.py).
# A sample with |value| > bound in any quantity is implausible: a broken
# sensor, a unit error or a spoofed publisher, never an input to a GO.
#
# These are a GARBAGE FILTER, not operating limits. Source of every number:
#   10 x the significant amplitude (2 sqrt(m_n) of |H_j|^2 S(omega), n = 0 / 2 / 4 for
#   displacement / rate / acceleration) of the FPSO CoG response in sea state 9 of
#   config/sea_states.yaml (">8": Hs 14 m, Tp 20 s, ITTC spectrum; MODEL.md §2) through the
#   shipped RAO table config/rao/generic_fpso_beam_seas.rao (docs/rao.md), rounded UP to two
#   significant figures. Re-derive (and compare) with:
#       .venv/bin/python -m rescue_craft_sim.vessel.plausibility
#   Sea state 9 significant amplitudes: sway 5.38 m, heave 8.17 m, roll 0.142 rad (8.1 deg);
#   rates 1.94 m/s, 3.24 m/s, 0.063 rad/s; accelerations 0.80 m/s2, 1.39 m/s2, 0.029 rad/s2.
#   The largest over every row of the table at both ends of its Tp range, ITTC and JONSWAP
#   gamma 7 at the row's upper Hs, is at most 2x those (heave 9.7 m, roll 0.22 rad): each
#   bound is still >= 5x any sea state of MODEL.md §2. The expected 3-hour maximum of a
#   narrow-band response is about 1.9x its significant amplitude, so no real sea of the
#   table comes near these bounds; 1e6 m sway, 1e3 m heave, 10 rad/s roll rate all fail.
# Known coarseness (accepted for a garbage filter): the roll bound (1.5 rad, 86 deg) and
# heave acceleration (14 m/s2 > g) are physically impossible for an intact FPSO already.
# Displacements are from the mean (moored) position and the still-water heave; an MRU
# adapter that reports a mean offset beyond 54 m of sway must remove it first.
# Another hull: derive from its RAO table, keeping the factor 10.
bounds:
  sway_m: 54.0               # m        (10 x 5.38)
  heave_m: 82.0              # m        (10 x 8.17)
  roll_rad: 1.5              # rad      (10 x 0.142)
  sway_rate_m_s: 20.0        # m/s      (10 x 1.94)
  heave_rate_m_s: 33.0       # m/s      (10 x 3.24)
  roll_rate_rad_s: 0.63      # rad/s    (10 x 0.063)
  sway_accel_m_s2: 8.1       # m/s^2    (10 x 0.802)
  heave_accel_m_s2: 14.0     # m/s^2    (10 x 1.39)
  roll_accel_rad_s2: 0.30    # rad/s^2  (10 x 0.0291)
