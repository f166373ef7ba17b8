# Launch-window search (MODEL.md §11; rescue_craft_sim/windows/launch_window.py WindowSettings).
# ASSUMPTIONS are this package's choices, not data.
horizon_s: 90.0               # candidate winch starts over the next 90 s (MODEL.md §11)
candidate_step_s: 5.0         # every 5 s (MODEL.md §11: 2-5 s) -> 19 nominal runs
ensemble_runs: 25             # per ensemble candidate: the §8 policy's minimum for a GO at 10 % / 95 %
ensemble_candidates: 3        # ensembles for "now" and the 3 best nominal candidates (100 runs)
ensemble_seed: 1000000        # base of the ensemble members' seeds (gusts, random phases, fit error): one per member and candidate start, the same every search
launch_duration_s: 60.0       # ASSUMPTION: winch start to release + 5 s (water ~33 s, release <= 30 s after); the known band must cover it
concept_launch_duration_s: 100.0  # ASSUMPTION: concept, swing-out start to release + 5 s (swing-out ~35 s, then as above)
recovery_duration_s: 70.0    # ASSUMPTION: lift window, haul-in start to stowed + 5 s (conventional, 1.0 m/s lift, 0.3 m/s hoist: stowed ~60 s after it); the known band must cover it
record_after_start_s: 130.0   # FPSO motion record after the winch start (a run ends ~50-70 s after it)
blend_s: 10.0                 # motion source: taper from the AR forecast into statistics past its horizon
start_grace_s: 5.0            # ASSUMPTION: a window whose best start passed more than this ago is STALE
radar_stale_after_s: 7.5      # ASSUMPTION: three missed 2.5 s scans make the radar input stale
motion_stale_after_s: 2.0     # ARCHITECTURE.md fail-safe for motion input
future_tolerance_s: 1.0       # s, a radar scan or motion sample stamped further ahead of the receiving clock is dropped (as config/advisor.yaml's)
