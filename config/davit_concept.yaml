# Concept davit: a hinged long boom (MODEL.md §7). Hinge height is in fpso.yaml.
boom_mass_kg: 5000.0                # point mass at the tip (as in the reference study)
boom_length_m: 14.4
sheave_above_hinge_m: 6.0           # luffing-wire sheave on the hull above the hinge, ASSUMPTION
boom_start_deg: 10.0                # β at t = 0 (0 = upright); ASSUMPTION: a small lean keeps the luffing wire loaded
boom_max_deg: 95.0                  # β_max, where the luffing winch stops
tip_speed_m_s: 0.8                  # boom TIP speed (reference study: boom lowering speed; v4 prescribes the tip)
tip_accel_m_s2: 0.1                 # its peak acceleration; the speed ramps are jerk-limited (10x³-15x⁴+6x⁵)
# Luffing tackle reeving: parts of the 18 mm fall rope (tackle MBL = parts × 298 kN, stiffness
# parts × EA over the tackle length). MODEL.md §7 proposes 4 parts, reasoning from the ~86 kN
# WEIGHT held; but with the sheave 6 m above the hinge the tackle has a mechanical
# disadvantage of 2.7 at β_max, and its STATIC tension there is 230 kN (moment balance about
# the hinge; the calm-water peak is 231 kN), above the 4-part MBL/6 = 199 kN: every concept
# launch would be a NO-GO on the tackle before the sea does anything. An engineer sizes the
# reeving for the static load with the LSA factor: 6 parts (MBL/6 = 298 kN, 30 % above the
# static load, the fall wire's own margin is 35 %). ASSUMPTION; README "Findings" shows 4 too.
luff_parts: 6
luff_base_stiffness_n_m: 4.0e+6      # k_base in series with the tackle's n EA/L, ASSUMPTION (as the davit arm)
luff_damping_ratio: 0.05            # of 2√(K_boom (M_boom + M_rc + M_lock)), ASSUMPTION
boom_rest_deg: 10.0                # the boom rests against a stop here (a luffing wire can only pull), ASSUMPTION
boom_rest_stiffness_n_m: 5.0e+6     # of the rest, at the tip, ASSUMPTION
boom_rest_damping_ratio: 0.2        # of the rest, ASSUMPTION
boom_settle_s: 2.0                  # wait after the boom stops before the craft winch starts, ASSUMPTION
# Spec v4 (MODEL.md §7): the luffing tackle's unstretched length is prescribed so that a
# rigid boom's tip would follow the tip profile above; the craft is secured to the boom
# until the swing-out starts (launch_sequence.yaml winch_start_s is the swing-out start).
