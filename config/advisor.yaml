# Launch advisor: Monte-Carlo prediction settings (rescue_craft_sim/decision/advisory.py AdvisorSettings;
# docs/decision.md). Plain YAML (the launch_advisor node maps its ROS parameters onto these).
n_runs: 400                 # ensemble size (launches per prediction): bounded by the 15 s freshness budget after a
                            # sea-state change, measured in the live graph (docs/decision.md §4), not by period_s
seed: 1                     # first seed of the ensemble: seeds seed .. seed + n_runs - 1, the same every cycle
period_s: 30.0              # how often the node re-predicts
source: auto                # auto: measured window once it holds min_window_s, sea state before | sea_state | measured
min_window_s: 1200.0        # 20 min of FPSO motion for a sound spectral estimate (about 8 Welch segments of 256 s)
max_window_s: 1800.0        # rolling window length kept
stale_after_s: 1.8          # s, STALE when the newest valid motion sample is older (<= 2 s; read-only in the node)
check_period_s: 0.1         # s, staleness check period: stale_after_s + check_period_s <= 2 s (read-only)
future_tolerance_s: 1.0     # s, a sample stamped further ahead of the receiving clock is rejected (read-only)
max_gap_s: 1.0              # a gap longer than this between motion samples restarts the window
stationarity_factor: 2.0    # NO-GO when a channel's variance differs by more than this between the window's halves
welch_segment_s: 256.0      # Welch segment length (frequency resolution 1/256 Hz = 0.025 rad/s)
resample_rate_hz: 4.0       # the window is resampled to this rate before the estimate
band_min_hz: 0.02           # spectral bins kept: FPSO first-order motions (0.13 - 3.1 rad/s)
band_max_hz: 0.5
keep_mean_offset: true      # add the window's mean (e.g. a static heel) to the synthesised motions
workers: 0                  # processes for the ensemble (0 = all cores)
