# Simulated X-band wave radar (MODEL.md §11; rescue_craft_sim/sea/wave_radar.py RadarSettings).
# It returns the sea-surface elevation along the incoming-wave line, upwind (+y) of the
# FPSO, ranges measured from the FPSO CoG. Sources: MODEL.md §11 defaults; typical of
# commercial X-band wave radars (antenna rotation ~2-3 s, range cells ~7.5 m, useful
# range out to 1.5-2 km, near field shadowed by the hull and sea clutter).
scan_period_s: 2.5        # one scan per antenna revolution (MODEL.md §11)
range_m: 1500.0           # outer range R (MODEL.md §11)
r_min_m: 200.0            # inner range: the near field is shadowed by the hull (MODEL.md §11)
spacing_m: 7.5            # range-cell spacing; Nyquist k <= pi/spacing (about 2.03 rad/s in deep water)
noise_fraction: 0.10      # additive white noise std as a fraction of the elevation std (MODEL.md §11)
# The polar scan (MODEL.md §12.6): the same ranges on every azimuth of a sector.
scan: auto                   # line (v4), polar, or auto: the line for a long-crested sea from one direction, else polar
sector_half_width_deg: 60.0  # polar sector ±60 deg about its centre (MODEL.md §12.6); 180: the full circle
azimuth_step_deg: 2.0        # azimuth spacing, deg (MODEL.md §12.6)
sector_centre_deg: null      # sector centre, deg from the bow; null: the dominant wave system's mean direction (MODEL.md §12.6)
