# Deterministic wave prediction from radar scans (MODEL.md §11;
# rescue_craft_sim/windows/wave_prediction.py PredictionSettings). ASSUMPTIONS are this package's choices.
history_s: 120.0             # Δ: scans of the last Δ s are fitted; Δ >= r_min/c_g,min puts "now" in the zone (MODEL.md §11)
omega_step_rad_s: 0.01       # fitted frequency grid step (ASSUMPTION: ~1/5 of 2π/Δ; denser is regularised)
regularisation: 1.0e-3       # Tikhonov λ as a fraction of the mean diagonal of AᵀA (ASSUMPTION; tests pass with 1e-6..1e-2)
zone_variance_fraction: 0.90 # band of the predictable zone: central part of the predicted quantity's spectrum holding this share (MODEL.md §11)
# The fit of polar scans (MODEL.md §12.6; rescue_craft_sim/windows/directional_fit.py):
fit: directional                    # directional (frequency x direction grid) or long-crested (v4's fit of the ray along the sector's centre)
direction_step_deg: 10.0            # direction bins every 10 deg across the spreading (MODEL.md §12.6)
directional_omega_step_rad_s: 0.025 # frequency step of the directional fit (ASSUMPTION: MODEL.md §11's time budget, docs/launch_windows.md §9)
fit_points: 6000                    # polar cells drawn per fit (ASSUMPTION: the time budget, docs/launch_windows.md §9)
