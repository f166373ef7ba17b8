# Motion-only FPSO prediction (MODEL.md §11; rescue_craft_sim/windows/motion_prediction.py).
# ASSUMPTIONS (this package's choices): AR models per channel, order by AIC.
step_s: 0.5               # resampling step of the measured motion (26 samples per 13 s roll period)
max_order: 40             # largest AR order tried (20 s of memory)
history_s: 600.0          # measured history fitted (10 min)
train_fraction: 0.7       # the horizon is estimated on the last 30 %, which the trial fit has not seen
min_correlation: 0.8      # horizon: longest lead with corr(forecast, truth) >= this on held-out data
max_lead_s: 120.0         # longest lead examined
