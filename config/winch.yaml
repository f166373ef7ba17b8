# Fall winch (MODEL.md §5). A speed-controlled drive with an acceleration limit: the
# commanded speed steps, the drive ramps at accel_m_s2 (a trapezoidal pay-out).
mode: payout_then_brake             # payout_then_brake | continuous (reference study splash set-up) | constant_tension
payout_speed_m_s: 0.8               # both designs (max lowering speed of the davit is 0.8 m/s)
accel_m_s2: 0.1
payout_after_contact_s: 3.0         # keep paying out after first water contact (operator gives slack)
stop_decel_m_s2: 1.0                # then brake to a stop at this deceleration and hold
drive_time_constant_s: 0.1          # speed loop of the drive, ASSUMPTION
constant_tension_fraction: 0.5      # constant_tension mode: set tension as a fraction of M_rc g
constant_tension_speed_m_s: 2.0     # its speed limit (120 m/min, a high-speed tensioning winch)
constant_tension_accel_m_s2: 2.0    # its acceleration limit, ASSUMPTION
constant_tension_bandwidth_rad_s: 5.0   # PI crossover ω_c: K_p = ω_c / K_wire(L), T_i = 4/ω_c (MODEL.md §5 v4); ASSUMPTION: half the drive's 10 rad/s (2 rad/s left the wire slack 8 s after a 0.8 m/s hand-over)
constant_tension_ramp_s: 2.0        # set point ramps from the tension at hand-over to the set tension (bumpless)
