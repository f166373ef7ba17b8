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
