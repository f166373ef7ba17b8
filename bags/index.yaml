# Scenario library (scripts/record_scenarios.py). Each entry: the bag folder, its sea
# state (Hs m, Tp s, wind kn), seed, length, design, and the advisories it recorded
# (the last non-STALE one as "advisory"). docs/bags.md explains the bags.
version: 1
scenarios:
- name: ss2_conventional
  path: ss2_conventional
  design: conventional
  sea_state: '2'
  hs_m: 0.3
  tp_s: 7.5
  wind_mean_kn: 8.5
  wind_std_kn: 0.75
  spectrum: ittc
  seed: 200
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6446
  advisory:
    level: CAUTION
    reason: 'CAUTION: accel_y_splash (horizontal acceleration, splash zone) reaching
      0.200 g in 1 of 25 runs: P = 4.0 %, upper bound 16.1 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_splash
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: CAUTION
    reason: 'CAUTION: accel_y_splash (horizontal acceleration, splash zone) reaching
      0.200 g in 1 of 25 runs: P = 4.0 %, upper bound 16.1 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_splash
    source: sea_state
  launch:
    status: released
    time_to_water_s: 30.075000000000003
    launch_accel_y_max_g: 0.006608432919152723
    splash_accel_z_up_max_g: 0.2751255183738107
    wire_tension_max_n: 36900.18661366834
    collision_count: 0
    hull_clearance_min_m: 0.3426297502569753
    slack_events: 1
- name: ss2_concept
  path: ss2_concept
  design: concept
  sea_state: '2'
  hs_m: 0.3
  tp_s: 7.5
  wind_mean_kn: 8.5
  wind_std_kn: 0.75
  spectrum: ittc
  seed: 201
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6997
  advisory:
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch: null
- name: ss3_conventional
  path: ss3_conventional
  design: conventional
  sea_state: '3'
  hs_m: 0.88
  tp_s: 7.5
  wind_mean_kn: 13.5
  wind_std_kn: 1.25
  spectrum: ittc
  seed: 300
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6479
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 4 of 25 runs: P = 16.0 %, upper bound 31.2 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 4 of 25 runs: P = 16.0 %, upper bound 31.2 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: released
    time_to_water_s: 30.47
    launch_accel_y_max_g: 0.016125114167815608
    splash_accel_z_up_max_g: 0.34331768950429586
    wire_tension_max_n: 36986.191498278444
    collision_count: 1
    hull_clearance_min_m: -0.02375156101457776
    slack_events: 1
- name: ss3_concept
  path: ss3_concept
  design: concept
  sea_state: '3'
  hs_m: 0.88
  tp_s: 7.5
  wind_mean_kn: 13.5
  wind_std_kn: 1.25
  spectrum: ittc
  seed: 301
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6995
  advisory:
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch: null
- name: ss4_conventional
  path: ss4_conventional
  design: conventional
  sea_state: '4'
  hs_m: 1.88
  tp_s: 8.8
  wind_mean_kn: 19.0
  wind_std_kn: 1.0
  spectrum: ittc
  seed: 400
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6531
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 22 of 25 runs: P = 88.0 %, upper bound 95.1 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 22 of 25 runs: P = 88.0 %, upper bound 95.1 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: released
    time_to_water_s: 31.119999999999997
    launch_accel_y_max_g: 1.9262878755220139
    splash_accel_z_up_max_g: 0.3525811656557528
    wire_tension_max_n: 37250.981944187195
    collision_count: 1
    hull_clearance_min_m: -0.027549493740927744
    slack_events: 1
- name: ss4_concept
  path: ss4_concept
  design: concept
  sea_state: '4'
  hs_m: 1.88
  tp_s: 8.8
  wind_mean_kn: 19.0
  wind_std_kn: 1.0
  spectrum: ittc
  seed: 401
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6997
  advisory:
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch: null
- name: ss5_conventional
  path: ss5_conventional
  design: conventional
  sea_state: '5'
  hs_m: 3.25
  tp_s: 9.7
  wind_mean_kn: 24.5
  wind_std_kn: 1.25
  spectrum: ittc
  seed: 500
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6341
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 24 of 25 runs: P = 96.0 %, upper bound 99.1 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 24 of 25 runs: P = 96.0 %, upper bound 99.1 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: released
    time_to_water_s: 28.71
    launch_accel_y_max_g: 2.0774143805367036
    splash_accel_z_up_max_g: 0.3895436759295737
    wire_tension_max_n: 38060.87612981442
    collision_count: 3
    hull_clearance_min_m: -0.02978470204800132
    slack_events: 1
- name: ss5_concept
  path: ss5_concept
  design: concept
  sea_state: '5'
  hs_m: 3.25
  tp_s: 9.7
  wind_mean_kn: 24.5
  wind_std_kn: 1.25
  spectrum: ittc
  seed: 501
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6995
  advisory:
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch: null
- name: ss6_conventional
  path: ss6_conventional
  design: conventional
  sea_state: '6'
  hs_m: 5.0
  tp_s: 12.4
  wind_mean_kn: 37.5
  wind_std_kn: 4.75
  spectrum: ittc
  seed: 600
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6584
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 25 of 25 runs: P = 100.0 %, upper bound 100.0 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 25 of 25 runs: P = 100.0 %, upper bound 100.0 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: released
    time_to_water_s: 31.740000000000002
    launch_accel_y_max_g: 2.5860737377396172
    splash_accel_z_up_max_g: 0.44198481278303586
    wire_tension_max_n: 39310.51174204303
    collision_count: 6
    hull_clearance_min_m: -0.03766649479299744
    slack_events: 1
- name: ss6_concept
  path: ss6_concept
  design: concept
  sea_state: '6'
  hs_m: 5.0
  tp_s: 12.4
  wind_mean_kn: 37.5
  wind_std_kn: 4.75
  spectrum: ittc
  seed: 601
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6995
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 1 of 25 runs: P = 4.0 %, upper bound 16.1 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 1 of 25 runs: P = 4.0 %, upper bound 16.1 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch: null
- name: ss7_conventional
  path: ss7_conventional
  design: conventional
  sea_state: '7'
  hs_m: 7.5
  tp_s: 15.0
  wind_mean_kn: 51.5
  wind_std_kn: 1.75
  spectrum: ittc
  seed: 700
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6227
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 25 of 25 runs: P = 100.0 %, upper bound 100.0 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 25 of 25 runs: P = 100.0 %, upper bound 100.0 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: released
    time_to_water_s: 27.075000000000003
    launch_accel_y_max_g: 1.712998581403032
    splash_accel_z_up_max_g: 0.6827603740262674
    wire_tension_max_n: 40115.342395235675
    collision_count: 21
    hull_clearance_min_m: -0.05348684426355632
    slack_events: 1
- name: ss7_concept
  path: ss7_concept
  design: concept
  sea_state: '7'
  hs_m: 7.5
  tp_s: 15.0
  wind_mean_kn: 51.5
  wind_std_kn: 1.75
  spectrum: ittc
  seed: 701
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6998
  advisory:
    level: NO-GO
    reason: 'NO-GO: wire_tension (peak fall-wire tension) reaching 49.7 kN in 8 of
      25 runs: P = 32.0 %, upper bound 48.4 % at 95 % confidence >= 10.0 % trigger'
    limiting_criterion: wire_tension
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: wire_tension (peak fall-wire tension) reaching 49.7 kN in 8 of
      25 runs: P = 32.0 %, upper bound 48.4 % at 95 % confidence >= 10.0 % trigger'
    limiting_criterion: wire_tension
    source: sea_state
  launch: null
- name: ss8_conventional
  path: ss8_conventional
  design: conventional
  sea_state: '8'
  hs_m: 11.5
  tp_s: 16.4
  wind_mean_kn: 59.5
  wind_std_kn: 1.75
  spectrum: ittc
  seed: 800
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 5997
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 25 of 25 runs: P = 100.0 %, upper bound 100.0 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 25 of 25 runs: P = 100.0 %, upper bound 100.0 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: capsized
    time_to_water_s: 29.78
    launch_accel_y_max_g: 4.6620398512671235
    splash_accel_z_up_max_g: 0.9078934995432572
    wire_tension_max_n: 44897.93595399562
    collision_count: 18
    hull_clearance_min_m: -0.20027115463997802
    slack_events: 1
- name: ss8_concept
  path: ss8_concept
  design: concept
  sea_state: '8'
  hs_m: 11.5
  tp_s: 16.4
  wind_mean_kn: 59.5
  wind_std_kn: 1.75
  spectrum: ittc
  seed: 801
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 7010
  advisory:
    level: NO-GO
    reason: 'NO-GO: hook_above_davit (a wave threw the craft up to its davit head
      / boom tip (1) or not (0)) reaching 1 in 14 of 25 runs: P = 56.0 %, upper bound
      70.9 % at 95 % confidence >= 10.0 % trigger'
    limiting_criterion: hook_above_davit
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: hook_above_davit (a wave threw the craft up to its davit head
      / boom tip (1) or not (0)) reaching 1 in 14 of 25 runs: P = 56.0 %, upper bound
      70.9 % at 95 % confidence >= 10.0 % trigger'
    limiting_criterion: hook_above_davit
    source: sea_state
  launch: null
- name: ss3_conventional_window
  path: ss3_conventional_window
  design: conventional
  sea_state: '3'
  hs_m: 0.88
  tp_s: 7.5
  wind_mean_kn: 13.5
  wind_std_kn: 1.25
  spectrum: ittc
  seed: 300
  duration_s: 160.0
  rate_hz: 10.0
  launch_start_s: null
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6818
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 4 of 25 runs: P = 16.0 %, upper bound 31.2 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 4 of 25 runs: P = 16.0 %, upper bound 31.2 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch: null
  windows:
    published: 187
    heartbeats: 134
    radar_warm_up:
      messages: 144
      last_s: 122.0
    messages:
    - stamp_s: 0.0
      level: STALE
      message: 'STALE: no launch window computed yet'
    - stamp_s: 122.5
      level: STALE
      message: 'STALE: no launch window computed yet'
    - stamp_s: 141.0
      level: GO
      message: launch now
    - stamp_s: 146.5
      level: STALE
      message: 'STALE: best start 141.0 s has passed'
    - stamp_s: 161.0
      level: NO-GO
      message: no window in the next 30 s
- name: ss6_concept_window
  path: ss6_concept_window
  design: concept
  sea_state: '6'
  hs_m: 5.0
  tp_s: 12.4
  wind_mean_kn: 37.5
  wind_std_kn: 4.75
  spectrum: ittc
  seed: 601
  duration_s: 160.0
  rate_hz: 10.0
  launch_start_s: null
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6827
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 1 of 25 runs: P = 4.0 %, upper bound 16.1 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 1 of 25 runs: P = 4.0 %, upper bound 16.1 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch: null
  windows:
    published: 196
    heartbeats: 124
    radar_warm_up:
      messages: 144
      last_s: 122.0
    messages:
    - stamp_s: 0.0
      level: STALE
      message: 'STALE: no launch window computed yet'
    - stamp_s: 122.5
      level: STALE
      message: 'STALE: no launch window computed yet'
    - stamp_s: 141.0
      level: GO
      message: wait 30 s
    - stamp_s: 142.0
      level: GO
      message: wait 29 s
    - stamp_s: 142.5
      level: GO
      message: wait 28 s
    - stamp_s: 144.0
      level: GO
      message: wait 27 s
    - stamp_s: 144.5
      level: GO
      message: wait 26 s
    - stamp_s: 146.0
      level: GO
      message: wait 25 s
    - stamp_s: 146.5
      level: GO
      message: wait 24 s
    - stamp_s: 148.0
      level: GO
      message: wait 23 s
    - stamp_s: 148.5
      level: GO
      message: wait 22 s
    - stamp_s: 150.0
      level: GO
      message: wait 21 s
    - stamp_s: 150.5
      level: GO
      message: wait 20 s
    - stamp_s: 152.0
      level: GO
      message: wait 19 s
    - stamp_s: 152.5
      level: GO
      message: wait 18 s
    - stamp_s: 154.0
      level: GO
      message: wait 17 s
    - stamp_s: 154.5
      level: GO
      message: wait 16 s
    - stamp_s: 156.0
      level: GO
      message: wait 15 s
    - stamp_s: 156.5
      level: GO
      message: wait 14 s
    - stamp_s: 158.0
      level: GO
      message: wait 13 s
    - stamp_s: 158.5
      level: GO
      message: wait 12 s
    - stamp_s: 160.0
      level: GO
      message: wait 11 s
    - stamp_s: 160.5
      level: GO
      message: wait 10 s
    - stamp_s: 161.0
      level: GO
      message: launch now
- name: ss3_concept_lift_window
  path: ss3_concept_lift_window
  design: concept
  sea_state: '3'
  hs_m: 0.88
  tp_s: 7.5
  wind_mean_kn: 13.5
  wind_std_kn: 1.25
  spectrum: ittc
  seed: 301
  duration_s: 160.0
  rate_hz: 10.0
  launch_start_s: null
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6818
  advisory:
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch: null
  lift_windows:
    published: 187
    heartbeats: 134
    radar_warm_up:
      messages: 144
      last_s: 122.0
    messages:
    - stamp_s: 0.0
      level: STALE
      message: 'STALE: no lift window computed yet'
    - stamp_s: 122.5
      level: STALE
      message: 'STALE: no lift window computed yet'
    - stamp_s: 141.0
      level: NO-GO
      message: no lift window in the next 30 s
    - stamp_s: 146.5
      level: STALE
      message: 'STALE: best haul-in 141.0 s has passed'
    - stamp_s: 161.0
      level: NO-GO
      message: no lift window in the next 30 s
- name: ss4_conventional_head
  path: ss4_conventional_head
  design: conventional
  sea_state: '4'
  hs_m: 1.88
  tp_s: 8.8
  wind_mean_kn: 19.0
  wind_std_kn: 1.0
  spectrum: ittc
  seed: 400
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  waves:
    direction_deg: 0.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6414
  advisory:
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: released
    time_to_water_s: 29.675000000000004
    launch_accel_y_max_g: 1.8217620403230826e-18
    splash_accel_z_up_max_g: 0.38282795880084475
    wire_tension_max_n: 36825.3599742045
    collision_count: 0
    hull_clearance_min_m: 0.5500000000000007
    slack_events: 1
- name: ss4_conventional_lee
  path: ss4_conventional_lee
  design: conventional
  sea_state: '4'
  hs_m: 1.88
  tp_s: 8.8
  wind_mean_kn: 19.0
  wind_std_kn: 1.0
  spectrum: ittc
  seed: 400
  duration_s: 60.0
  rate_hz: 10.0
  launch_start_s: 6.0
  waves:
    direction_deg: 270.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 6415
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 16 of 25 runs: P = 64.0 %, upper bound 77.7 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 16 of 25 runs: P = 64.0 %, upper bound 77.7 % at 95 % confidence
      >= 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: released
    time_to_water_s: 29.655
    launch_accel_y_max_g: 0.8064515310394518
    splash_accel_z_up_max_g: 0.328720255085579
    wire_tension_max_n: 37162.89723535259
    collision_count: 1
    hull_clearance_min_m: -0.011138489041179866
    slack_events: 1
- name: ss3_conventional_recovery
  path: ss3_conventional_recovery
  design: conventional
  sea_state: '3'
  hs_m: 0.88
  tp_s: 7.5
  wind_mean_kn: 13.5
  wind_std_kn: 1.25
  spectrum: ittc
  seed: 300
  duration_s: 115.0
  rate_hz: 10.0
  launch_start_s: 6.0
  operation: recovery
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 13310
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 4 of 25 runs: P = 16.0 %, upper bound 31.2 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 4 of 25 runs: P = 16.0 %, upper bound 31.2 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: recovered
    time_to_water_s: nan
    launch_accel_y_max_g: 0.36604512497482583
    splash_accel_z_up_max_g: 0.26194587744986253
    wire_tension_max_n: 39958.31565458011
    collision_count: 1
    hull_clearance_min_m: -0.0048574958808274005
    slack_events: 2
    recovery:
      stowed_s: 69.28
      recontact_count: 0
      liftoff_snap_count: 0
      liftoff_tension_max_n: 39958.31565458011
      hoist_clearance_m: 0.7181639749304024
- name: ss3_conventional_launch_recovery
  path: ss3_conventional_launch_recovery
  design: conventional
  sea_state: '3'
  hs_m: 0.88
  tp_s: 7.5
  wind_mean_kn: 13.5
  wind_std_kn: 1.25
  spectrum: ittc
  seed: 310
  duration_s: 132.0
  rate_hz: 10.0
  launch_start_s: 6.0
  operation: launch_recovery
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 15553
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 4 of 25 runs: P = 16.0 %, upper bound 31.2 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_launch (horizontal acceleration, launch phase) reaching
      0.350 g in 4 of 25 runs: P = 16.0 %, upper bound 31.2 % at 95 % confidence >=
      10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: recovered
    time_to_water_s: nan
    launch_accel_y_max_g: 0.859408263472083
    splash_accel_z_up_max_g: 0.43078875037911446
    wire_tension_max_n: 43805.53669426075
    collision_count: 4
    hull_clearance_min_m: -0.02192789365897596
    slack_events: 2
    recovery:
      stowed_s: 69.35000000000001
      recontact_count: 0
      liftoff_snap_count: 0
      liftoff_tension_max_n: 43397.244268454255
      hoist_clearance_m: 0.7181639749304024
    launch_run:
      status: released
      time_to_water_s: 30.560000000000002
- name: ss3_concept_launch_recovery
  path: ss3_concept_launch_recovery
  design: concept
  sea_state: '3'
  hs_m: 0.88
  tp_s: 7.5
  wind_mean_kn: 13.5
  wind_std_kn: 1.25
  spectrum: ittc
  seed: 311
  duration_s: 143.0
  rate_hz: 10.0
  launch_start_s: 6.0
  operation: launch_recovery
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 16865
  advisory:
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: GO
    reason: 'GO: highest risk accel_y_launch (horizontal acceleration, launch phase)
      reaching 0.200 g in 0 of 25 runs: P = 0.0 %, upper bound 9.8 % at 95 % confidence
      < 10.0 % trigger'
    limiting_criterion: accel_y_launch
    source: sea_state
  launch:
    status: recovered
    time_to_water_s: nan
    launch_accel_y_max_g: 0.15854797970045237
    splash_accel_z_up_max_g: 0.31815743523356
    wire_tension_max_n: 48461.053741693926
    collision_count: 0
    hull_clearance_min_m: 0.7237972920604108
    slack_events: 3
    recovery:
      stowed_s: 65.12
      recontact_count: 0
      liftoff_snap_count: 0
      liftoff_tension_max_n: 48461.053741693926
      hoist_clearance_m: 0.7246360567345531
    launch_run:
      status: released
      time_to_water_s: 55.38
- name: ss3_conventional_lee_advice
  path: ss3_conventional_lee_advice
  design: conventional
  sea_state: '3'
  hs_m: 0.88
  tp_s: 7.5
  wind_mean_kn: 13.5
  wind_std_kn: 1.25
  spectrum: ittc
  seed: 300
  duration_s: 20.0
  rate_hz: 10.0
  launch_start_s: null
  waves:
    direction_deg: 60.0
  advisor:
    n_runs: 25
    period_s: 600.0
    workers: 1
  messages: 887
  advisory:
    level: NO-GO
    reason: 'NO-GO: accel_y_released (horizontal acceleration, released (hook release
      to the end of the run)) reaching 0.350 g in 2 of 25 runs: P = 8.0 %, upper bound
      21.5 % at 95 % confidence >= 10.0 % trigger'
    limiting_criterion: accel_y_released
    source: sea_state
  advisories:
  - stamp_s: 0.0
    level: STALE
    reason: 'STALE: no valid FPSO motion received yet'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: STALE
    reason: 'STALE: FPSO motion is fresh; prediction running'
    limiting_criterion: none
    source: none
  - stamp_s: 1.1
    level: NO-GO
    reason: 'NO-GO: accel_y_released (horizontal acceleration, released (hook release
      to the end of the run)) reaching 0.350 g in 2 of 25 runs: P = 8.0 %, upper bound
      21.5 % at 95 % confidence >= 10.0 % trigger'
    limiting_criterion: accel_y_released
    source: sea_state
  launch: null
  advisor_node:
    davits: port,starboard
    heading_control: '30'
    heading_input: topic
    wave_direction_input: topic
  heading_deg: 30.0
  lee_advice:
    published: 22
    messages:
    - stamp_s: 0.0
      level: STALE
      reason: 'STALE: the advisory is STALE (no valid FPSO motion received yet)'
    - stamp_s: 1.1
      level: STALE
      reason: 'STALE: the advisory is STALE (FPSO motion is fresh; prediction running)'
    - stamp_s: 1.1
      level: GO
      reason: "NO-GO now on the port davit; GO on the starboard davit; or GO at heading\
        \ -15\xB0 on the starboard davit; or GO at heading -30\xB0; or GO at heading\
        \ -30\xB0 on the starboard davit"
    lee: starboard
    levels:
      heading.+15.port: NO-GO
      heading.+15.starboard: NO-GO
      heading.+30.port: NO-GO
      heading.+30.starboard: NO-GO
      heading.-15.port: NO-GO
      heading.-15.starboard: GO
      heading.-30.port: GO
      heading.-30.starboard: GO
      side.port: NO-GO
      side.starboard: GO
