# launch_advisor node parameters (ROS 2 params-file format; "/**" matches any node name).
# The prediction settings (n_runs ... workers, stale_after_s, check_period_s, the motion bounds) come from
# config/advisor.yaml (rescue_craft_sim.decision.advisory.AdvisorSettings), their one source; set one here only to
# override it for the node. Every key is validated at start-up: a typo or a wrong type ends the node (status 2).
/**:
  ros__parameters:
    design: conventional        # conventional | concept
    sea_state_input: topic      # topic: follow the sea_state topic (parameters below until it speaks) | parameters
    predict_on_sea_state_change: true
    sea_state: "5"              # used before the sea_state topic speaks, or with sea_state_input: parameters
    hs_m: 3.25
    tp_s: 9.7
    wind_mean_kn: 24.5
    wind_std_kn: 1.25
    spectrum: ittc
    gamma: 3.3
