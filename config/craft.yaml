# Rescue craft: a 7.7 m fast rescue craft of average size qualified for FPSO use (MODEL.md §4).
# Pitch/yaw inertia (19.6, 20.9 t·m²), x-direction data and the listed volume (5 m³) are
# unused by the planar model: the box buoyancy floats the craft at 0.16 m draft.
mass_kg: 3700.0
length_m: 7.7
beam_m: 2.9
height_m: 2.09
roll_inertia_kg_m2: 3900.0          # I_xx, rotation in the y-z plane
cog_above_keel_m: 1.045             # h_g; ASSUMPTION: h/2 (MODEL.md §6)
drag_area_y_m2: 7.0                 # side area for wind, scaled by the exposed fraction of h
drag_coefficient_y: 0.89
linear_damping_y_n_s_m: 2000.0      # in water, relative to the water particle velocity
linear_damping_z_n_s_m: 5300.0      # C_z, ~10 % of critical for the box heave stiffness
slamming_area_m2: 15.4              # A_p
slamming_coefficient: 0.02          # C_s, the reference study's; DNV-RP-H103 gives far more for flat bottoms
slam_depth_m: 0.1                   # d_slam: immersion over which slamming acts and damping ramps in
roll_damping_ratio: 0.10            # ASSUMPTION: 10 % of critical for the floating roll stiffness
capsize_heel_deg: 45.0              # heel from the local wave slope that ends a run as capsized
# Added mass in the splash zone (MODEL.md §6, spec v4; default on since v4). The reference
# study's own model neglected it; the commercial package it was checked against includes it.
#   inertia:    a(d) = C_a ρ l b d on the mass matrix, relative to the water particle (default)
#   momentum:   inertia plus the rate term -ȧ v_rel on entry, with a V-bottom a(d) (deadrise below)
#   lagrangian: inertia plus -½ ȧ v_rel (the energy-consistent form of T = ½ a v²)
#   none:       the reference study's model
added_mass: inertia
added_mass_coefficient_z: 1.36      # C_a,z (MODEL.md §4 craft table)
added_mass_coefficient_y: 1.0       # C_a,y
deadrise_deg: 20.0                  # ASSUMPTION: V-bottom deadrise of a fast rescue craft (momentum form only)
