# Integration (MODEL.md §9): fixed-step classical Runge-Kutta (RK4) for both designs.
time_step_s: 0.005                  # convergence: docs/dynamics.md "Strides" (halving it changes peaks by 0.2 %)
motion_sample_interval_s: 0.05      # FPSO motion is sampled at this interval and interpolated (quintic Hermite)
output_rate_hz: 20.0                # time series output rate (peaks are taken at every step)
wave_gating: true                   # skip the wave sum at the craft where it provably cannot reach the keel (docs/dynamics.md; results unchanged)
dry_stride: 4                       # RK4 steps of up to this many time steps where the craft hangs dry, clear of hull and water (docs/dynamics.md)
