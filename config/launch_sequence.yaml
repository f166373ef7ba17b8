# Launch sequence (MODEL.md §5). Times in s; reported times are from winch start.
ramp_s: 10.0                        # FPSO motion and wind taper in from rest (10x³-15x⁴+6x⁵)
winch_start_s: 10.0                 # T (s, model time). T <= ramp_s: from rest. T > ramp_s: a launch in the running
                                    # sea (v4): no ramp; the conventional craft hangs free from T - hang_s; the concept's
                                    # swing-out starts at T (its craft is secured to the boom until then)
hang_s: 10.0                        # the craft hangs free this long before the winch starts (conventional, MODEL.md §5)
release_after_contact_s: 3.0        # earliest hook release after first water contact ...
release_draft_fraction: 0.8         # ... once the draft is at least this fraction of the static floating draft
release_timeout_s: 30.0             # released anyway this long after contact (drop height reported)
run_after_release_s: 5.0
max_duration_s: 400.0               # a run that never reaches the water stops here ('no_water_contact')
sail_thrust_n: 3000.0               # after release the coxswain motors clear (v4): outboard thrust, ASSUMPTION (well below bollard pull)
sail_build_up_s: 1.0                # the thrust builds up linearly over this time from the release
# Timed water entry (MODEL.md §11, an option, off by default; rescue_craft_sim/craft/timed_entry.py):
# lower to a hold height above the water, hold, pay out again so that the keel reaches the
# still waterline at entry_time_s (model time; the window command's --timed-entry picks it)
timed_entry: false
hold_height_m: 0.0                  # keel above the still waterline; 0: hold_sigma_factor x sigma of the keel's motion relative to the wave surface (spectrum + RAOs)
hold_sigma_factor: 3.0              # MODEL.md §11: the hold must clear the waves by >= 3 sigma
entry_time_s: 0.0                   # 0: hold hold_s, then enter
hold_s: 10.0                        # ASSUMPTION
max_hold_s: 120.0                   # live graph (launch_dynamics): the longest hold without a fresh launch window before
                                    # the craft enters anyway, untimed, reported "entered without a fresh launch window".
                                    # ASSUMPTION: the window horizon (90 s, config/launch_window.yaml) plus ~30 s for the
                                    # next search: a hold this long means the windows stopped coming, and every second
                                    # beside the hull costs (docs/studies/windows/timed_entry.md)
