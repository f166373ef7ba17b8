gravity_m_s2: 9.81
air_density_kg_m3: 1.225
water_density_kg_m3: 1025.0
gust_interval_s: 1.0                # wind: normal draws at this interval, linearly interpolated (MODEL.md §5)
gust_std_factor: 1.0                # scales the gust standard deviation (1 = MODEL.md §5's quarter of the table's range)
lee_wind_factor: 0.5                # wind force on the craft when the wind blows from the far side (hull shelter), MODEL.md §12.5: ASSUMPTION
