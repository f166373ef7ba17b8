# Swing restraints (MODEL.md §5, spec v4): options, OFF by default. The reference study names
# the painter line and friction in the davit and winch as likely reasons its model predicts
# more hull contact than model-scale launch experiments showed. Every value is an ASSUMPTION
# (no data in the reference study): they are here so a user can see how much each changes the
# outcome (docs/studies/sensitivity/sensitivity.md; README "Findings"), not tuned to any result.
painter_line: false                 # a line from the craft's bow to a point forward on the FPSO, tended by the crew
painter_anchor_forward_m: 20.0      # ASSUMPTION: anchor 20 m forward of the davit, on the side shell (b_y = B/2)
painter_anchor_height_m: 5.0        # ASSUMPTION: 5 m above the still waterline (low, so the line stays clear of the fall)
painter_pretension_n: 1000.0        # ASSUMPTION: ~100 kgf, what a crew tends by hand
painter_stiffness_n_m: 1.0e+4        # ASSUMPTION: a ~20 m fibre rope with EA ~2e5 N (k = EA/L)
# Friction in the davit sheave and winch as extra swing damping on the wire angle φ, a
# fraction of the pendulum's critical damping added to wire.yaml swing_damping_ratio (taut
# wire only). 0 = off; the sensitivity study uses 0.05 (ASSUMPTION: of the order of the
# hook-joint damping).
davit_friction_damping_ratio: 0.0
