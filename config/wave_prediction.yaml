# Deterministic wave prediction from radar scans (MODEL.md §11;
# rescue_craft_sim/windows/wave_prediction.py PredictionSettings). ASSUMPTIONS are this package's choices.
history_s: 120.0             # Δ: scans of the last Δ s are fitted; Δ >= r_min/c_g,min puts "now" in the zone (MODEL.md §11)
omega_step_rad_s: 0.01       # fitted frequency grid step (ASSUMPTION: ~1/5 of 2π/Δ; denser is regularised)
regularisation: 1.0e-3       # Tikhonov λ as a fraction of the mean diagonal of AᵀA (ASSUMPTION; tests pass with 1e-6..1e-2)
zone_variance_fraction: 0.90 # band of the predictable zone: central part of the predicted quantity's spectrum holding this share (MODEL.md §11)
