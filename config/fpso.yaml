# Generic VLCC-size turret-moored FPSO in beam seas (MODEL.md §3). All ASSUMPTIONS of a
# generic hull, not a specific unit; replace with your FPSO's data.
beam_m: 58.0               # B; side shell is the body line b_y = B/2
draft_m: 20.0              # T
cog_z_m: -5.0              # z_G: CoG 5 m below the still waterline
rao_file: rao/generic_fpso_beam_seas.rao   # relative to config/, or absolute; format in docs/rao.md
# A sea with any component from other than 90 deg needs the six-DoF directional table (MODEL.md
# §12.3; docs/rao.md §7): this one is used then, unless rao_file is itself a six-DoF table.
directional_rao_file: rao/generic_fpso_6dof.rao
# The davit's station along the hull from the CoG, forward positive (MODEL.md §12.1: ASSUMPTION,
# aft beside the accommodation). With a six-DoF table the planar model is driven by the hull's
# section here (sway + x yaw, heave - x pitch, roll); the near-field table is made for -100 m.
davit_station_m: -100.0
# Conventional davit nock: outreach beyond the side shell (davit datasheet) and height
# above the still waterline (the davit's maximum lowering height is 31 m).
davit_outreach_m: 2.0
davit_nock_height_m: 26.0
# Concept boom hinge on the side shell, height above the still waterline (MODEL.md §7).
boom_hinge_height_m: 12.0
# The davit's side, port or starboard. Frames stay REP-103 (x forward, y to port, z up); the
# model plane (y outboard) is mirrored onto them for a starboard davit (docs/ros_interface.md).
launch_side: port
