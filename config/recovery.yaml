# Recovery: hook-on, lift-off and hoisting (MODEL.md §13; docs/recovery.md). Times in s,
# model time for hook_on_s; reported times are from hook-on. `simulate --operation recovery`.
hook_on_s: 60.0                     # T (model time) the wire is attached; the sea is running (MODEL.md §13.1 step 2)
alongside_s: 30.0                   # the craft floats alongside, free of the wire, this long before T: the start
                                    # transient (placed at its static draft, at rest) settles. ASSUMPTION (heave
                                    # damping ~10 % of critical at ~5 rad/s: 1/e in ~2 s)
engine_hold: true                   # the coxswain holds station against the mean wind while alongside (MODEL.md
                                    # §13.1 step 1: painter and engine; the §5 sail-away thrust is NOT applied).
                                    # ASSUMPTION: a thrust equal and opposite to the mean wind force on the craft
hook_on_mode: constant_tension      # constant_tension (the §5 PI winch takes up the slack) | slack (the winch holds)
hook_on_tension_fraction: 0.2       # set tension while hooked afloat, fraction of M_rc g (MODEL.md §13.1 step 2)
hooked_s: 10.0                      # hooked afloat this long before the haul-in (MODEL.md §13.1 step 2)
lift_speed_m_s: 1.0                 # haul-in speed at lift-off (MODEL.md §13.1 step 3: ASSUMPTION from fast-recovery
                                    # winches for sea state 5-6; the normal hoist 0.3 m/s is a case to compare)
lift_accel_m_s2: 2.0                # its acceleration limit: the tensioning winch's (config/winch.yaml
                                    # constant_tension_accel_m_s2, ASSUMPTION)
hoist_speed_m_s: 0.3                # hoisting once clear of the waves (MODEL.md §13.1 step 4; davit datasheet 18 m/min)
clearance_sigma_factor: 3.0         # hoist once the keel clears this many sigma of the relative motion (MODEL.md
                                    # §13.1 step 4, as the timed entry's hold, MODEL.md §11)
clearance_min_m: 0.5                # ... and at least this (calm water: sigma = 0). ASSUMPTION
stowed_wire_length_m: 2.0           # the winch stops at this wire length: the launch's start, l0 (MODEL.md §4)
run_after_stowed_s: 5.0             # the run ends this long after the brake (as run_after_release_s, MODEL.md §5)
max_duration_s: 400.0               # a recovery not stowed by then is 'not_recovered'. ASSUMPTION
