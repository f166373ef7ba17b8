# launch_dynamics node parameters (ROS 2 params-file format; "/**" matches any node name).
/**:
  ros__parameters:
    design: conventional        # conventional | concept
    seed: 1                     # wave at the craft and gusts, until the sea_state topic speaks
    sea_state_input: topic      # topic: sea state and seed of the sea_state topic (what fpso_motion runs) | parameters
    output_rate_hz: 50.0        # Hz, craft samples (= the motion rate: one craft sample per motion sample)
    diagnostics_period_s: 1.0   # s
    timed_entry: false          # timed water entry: hold, enter at the newest fresh launch_window best_entry_s
    max_hold_s: 120.0           # s, timed entry: the longest hold without a fresh window (config/launch_sequence.yaml)
    sea_state: "5"              # used until the sea_state topic speaks, or with sea_state_input: parameters
    hs_m: 3.25
    tp_s: 9.7
    wind_mean_kn: 24.5
    wind_std_kn: 1.25
    spectrum: ittc
    gamma: 3.3
