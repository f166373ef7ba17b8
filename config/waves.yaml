# Wave realisation settings (MODEL.md §2).
n_components: 256          # number of random-phase components
omega_min_rad_s: 0.2       # lower edge of the band (extended down automatically if the tail holds >= max_tail_fraction of m0)
omega_max_rad_s: 3.0       # upper edge (extended up automatically likewise: needed for Tp <~ 7 s)
max_tail_fraction: 0.01    # largest share of m0 allowed outside the band
spectrum: ittc             # ittc (two-parameter Bretschneider, the reference study's) or jonswap
gamma: 3.3                 # JONSWAP peak enhancement (used when spectrum: jonswap)
# Directions (MODEL.md §12.1-12.2, spec v5): where the waves come FROM, deg from the bow,
# positive towards the launch side: 0 head, 90 beam from the launch side (v4), 180 following.
direction_deg: 90.0        # the wind sea's mean direction
# Spreading cos^n: n, or null for long-crested. MODEL.md §12.2 names n = 4 for a wind sea;
# the shipped default stays long-crested so that the defaults are v4's special case (the
# scenario bags and studies are v4's bit for bit): --spreading 4 for the directional model.
spreading_n: null
swell_hs_m: 0.0            # a swell system when > 0 (its own seeded streams: the wind sea is unchanged)
swell_tp_s: 12.0
swell_direction_deg: 90.0
swell_spreading_n: 10.0    # MODEL.md §12.2 default for a swell; null: long-crested
swell_spectrum: jonswap    # ASSUMPTION
swell_gamma: 3.3
wind_direction_deg: null   # the wind's direction, deg from the bow; null: the wind sea's (MODEL.md §12.5)
directions_mirrored: false  # true: the spread offsets mirrored, the same sea seen from the other side's davit (MODEL.md §12.7)
# The wave at the craft: incident (the undisturbed wave, v4) or bem (the hull's near field,
# MODEL.md §12.4, from the BEM table below: reflection on the weather side, shadow in the lee).
near_field: incident
near_field_file: rao/generic_fpso_near_field.tf
