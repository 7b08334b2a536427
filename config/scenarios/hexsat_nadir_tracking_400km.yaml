# HexSat (s = 0.8 m) at 400 km (docs/physics.md section 2, "Propellant endurance": the case
# that flies several orbits), flown by fsw over CAN: Nadir pointing (body z to zenith, an
# edge into the flow) with the DuPS compensating the drag for three orbits, then active
# ground tracking of targets scheduled along the ground track at a duty cycle of 0.2 for
# three more. fsw's pixel scheduler turns the controller's torque and the drag force into
# pixel firings within the power of the array and the battery. The density at 400 km is
# about 20 times lower than at 250 km (hexsat_250km_to_exhaustion), so the plate's 4.0 N s of
# edge impulse lasts many orbits.
name: hexsat_nadir_tracking_400km
description: >-
  HexSat s = 0.8 m at 400 km, six orbits: Nadir pointing with DuPS drag compensation, then
  active ground tracking of 27 targets; altitude held, pointing bounded, every target
  tracked, DuPS energy against Eqs. 33-35, the battery above its reserve.
mission: hexsat
mission_overrides:
  spacecraft.side_length_m: 0.8       # the issue's design point
  fsw.bdot.min_inertia_kg_m2: 2.259   # Eq. 2 at s = 0.8 m: (sqrt(3)/8) s^2 t rho (5/2 s^2 + t^2)
  # fsw's Sentman drag estimate for this orbit: the mission file's figures are 250 km's. The
  # plant's Jacchia-77 at 400 km (F10.7 150, ap 15; `atmosphere_table`) gives 960..1157 K and
  # 16.1..16.7 amu night to day; with 250 km's 1000 K and 19.5 amu fsw compensated 0.83 of
  # the drag (short version, measured): the edge-on drag is mostly the facesheet's grazing
  # term, which the speed ratio sqrt(m / T) sets.
  fsw.drag.temperature_k: 1060.0
  fsw.drag.mean_molecular_mass_amu: 16.4
  # Scheduled along this orbit's predicted ground track at docs/physics.md's n_cycles =
  # floor(T zeta / (2 dt_tracking)) = floor(5554 x 0.2 / (2 x 61.7)) = 9 a tracking orbit
  # (dt_tracking: the +-2 deg window at the orbital rate), evenly spaced from the ground
  # tracking command on; made by `python -m pixelrig_campaign.ground_track --altitude-km 400
  # --inclination-deg 51.6 --u0-deg 90 --from-s 16661 --to-s 33322 --duty 0.2 --epoch
  # 2025-03-20T12:00:00Z` (J2's secular drift included; the truth decides which are passed).
  fsw.ground_tracking.targets:
    - {name: t01, latitude_deg: 47.007, longitude_deg: 51.836}   # pass near t = 16970 s
    - {name: t02, latitude_deg: 22.273, longitude_deg: 88.501}   # pass near t = 17587 s
    - {name: t03, latitude_deg: -8.685, longitude_deg: 111.782}   # pass near t = 18204 s
    - {name: t04, latitude_deg: -37.609, longitude_deg: 139.842}   # pass near t = 18821 s
    - {name: t05, latitude_deg: -51.587, longitude_deg: -168.513}   # pass near t = 19438 s
    - {name: t06, latitude_deg: -36.133, longitude_deg: -118.366}   # pass near t = 20055 s
    - {name: t07, latitude_deg: -6.860, longitude_deg: -91.098}   # pass near t = 20672 s
    - {name: t08, latitude_deg: 24.001, longitude_deg: -67.578}   # pass near t = 21289 s
    - {name: t09, latitude_deg: 47.931, longitude_deg: -29.448}   # pass near t = 21906 s
    - {name: t10, latitude_deg: 46.891, longitude_deg: 28.686}   # pass near t = 22523 s
    - {name: t11, latitude_deg: 22.065, longitude_deg: 65.180}   # pass near t = 23140 s
    - {name: t12, latitude_deg: -8.904, longitude_deg: 88.436}   # pass near t = 23757 s
    - {name: t13, latitude_deg: -37.784, longitude_deg: 116.596}   # pass near t = 24374 s
    - {name: t14, latitude_deg: -51.580, longitude_deg: 168.414}   # pass near t = 24991 s
    - {name: t15, latitude_deg: -35.953, longitude_deg: -141.623}   # pass near t = 25609 s
    - {name: t16, latitude_deg: -6.640, longitude_deg: -114.445}   # pass near t = 26226 s
    - {name: t17, latitude_deg: 24.208, longitude_deg: -90.894}   # pass near t = 26843 s
    - {name: t18, latitude_deg: 48.036, longitude_deg: -52.584}   # pass near t = 27460 s
    - {name: t19, latitude_deg: 46.773, longitude_deg: 5.535}   # pass near t = 28077 s
    - {name: t20, latitude_deg: 21.856, longitude_deg: 41.858}   # pass near t = 28694 s
    - {name: t21, latitude_deg: -9.123, longitude_deg: 65.090}   # pass near t = 29311 s
    - {name: t22, latitude_deg: -37.958, longitude_deg: 93.351}   # pass near t = 29928 s
    - {name: t23, latitude_deg: -51.571, longitude_deg: 145.342}   # pass near t = 30545 s
    - {name: t24, latitude_deg: -35.773, longitude_deg: -164.881}   # pass near t = 31162 s
    - {name: t25, latitude_deg: -6.421, longitude_deg: -137.793}   # pass near t = 31779 s
    - {name: t26, latitude_deg: 24.414, longitude_deg: -114.209}   # pass near t = 32396 s
    - {name: t27, latitude_deg: 48.141, longitude_deg: -75.717}   # pass near t = 33013 s
epoch_utc: "2025-03-20T12:00:00Z"     # *assumed*: equinox noon: the Sun near ECI +x, over u = 0
duration_s: 33322.0                   # six orbits of 5553.6 s at 400 km
step_s: 0.1
seed: 404
initial_orbit:
  altitude_km: 400.0
  inclination_deg: 51.6               # *assumed*
  # Released at argument of latitude 90 deg, 305 s before the night: the shadow (cylindrical,
  # the Sun at the ascending node) spans u = 180 -+ acos(R_E / a) = 109.8 .. 250.2 deg, so
  # the short version (600 s) flies 295 s of it on the battery.
  true_anomaly_deg: 90.0
initial_attitude:
  # *assumed*: released in the Nadir attitude at u = 90 deg (body x along track = ECI -x,
  # z to zenith, y along the orbit normal) turning with it at the orbital rate n = 0.0648
  # deg/s: the pointing, the drag and the power budget are this scenario's to test.
  q_ib_wxyz: [0.0, 0.0, -0.328867, -0.944376]
  rate_deg_s: 0.0648
  rate_axis_body: [0.0, 1.0, 0.0]
loop:
  cage: false
output:
  interval_s: 1.0
faults: []
campaign:
  telecommands:
    - {at_s: 2.0, command: arm}
    - {at_s: 2.0, command: fire-enable}
    - {at_s: 16661.0, command: set-mode, argument: GroundTracking}   # after three orbits
  short:
    duration_s: 600.0
    criteria:
      ground_tracking: skip
      targets_tracked: skip
      nadir_mode: {until_s: 600.0}
      pointing_error: {to_s: 600.0}
      # The short version's 300 s are in the night, where Harris-Priester's density at 400 km
      # (fsw's: 2.25e-12 kg/m^3) is 17 % below the plant's Jacchia-77 (2.7e-12): an onboard
      # model's error, which the full length's orbit average is judged on at 0.95. Measured:
      # 0.90 (seed 404). The band still fails no compensation, a doubled one, and fsw's
      # Sentman left at 250 km's temperature and molecular mass (0.83, measured).
      drag_compensation: {to_s: 600.0, min: 0.85, max: 1.15}
      dups_energy: {to_s: 600.0}
      altitude_held: skip
      battery_reserve: skip
criteria:
  - name: nadir_mode
    check: mode_reached
    mode: NadirPointing
    after_s: 0.0
    within_s: 300.0
    until_s: 16661.0                  # ... and kept until the ground commands ground tracking
  - name: pointing_error
    check: nadir_pointing_error       # body x along track, z to zenith (hexsat_attitude)
    from_s: 300.0
    to_s: 16600.0
    # fsw holds the error inside its 0.3 deg deadband (hexsat_attitude.controller_attitude_deadband_deg)
    # plus the estimate's noise: measured p95 0.35, max 0.35 deg over [300, 600] s (short version).
    p95_deg: 1.0
    max_deg: 2.0
  - name: drag_compensation
    check: drag_compensated           # the DuPS' along-track impulse against the drag's
    from_s: 300.0
    min: 0.95
    max: 1.05
  - name: altitude_held
    check: mean_altitude_held         # the orbit-mean altitude (the flattening's swing averaged out)
    # The issue's +-2 km could not fail: uncompensated, six orbits of this drag (1.2 N s on
    # the 16.9 kg plate, 0.07 m/s) lower the orbit by 2 dv / n = 123 m. 50 m fails a flight
    # compensating less than ~60 %; measured 6 m over 20,000 s (`--duration 20000`).
    max_change_km: 0.05
    needs_run:
      s: 13500.0
      why: >-
        with no compensation at all the orbit-mean altitude falls 50 m only after 13,500 s
        (123 m in the six orbits' 33,322 s)
  - name: dups_energy
    check: dups_energy_vs_equations   # Eqs. 33-35 and 38 against what the pixels burned
    from_s: 300.0
    rel_tolerance: 0.15               # measured -4.7 % (short version, seed 404); -6 % at 250 km
  - name: propellant_book_agrees
    check: telemetry_at_most          # fsw's propellant book held against the DupsStatus reports
    signal: HkDups.mismatches
    max: 0
  - name: power_kept
    check: total_at_most              # the battery never left a load unpowered (a brown-out)
    column: power_unmet_j
    max: 0.0
    unit: J
  - name: battery_reserve
    check: truth_min_at_least         # fsw.power.battery_reserve_pct: the store kept for the avionics
    column: battery_state_of_charge
    min: 0.30
    needs_run:
      s: 8110.0
      why: >-
        from 0.8 the battery reaches the 30 % reserve only after 75 Wh drawn beyond what the
        array gives: at its 120 W maximum out, 2250 s of night, more than the first night's
        2170 s (t = 305 .. 2475 s); the second night ends at t = 8030 s
  - name: ground_tracking
    check: mode_reached
    mode: GroundTracking
    after_s: 16661.0
    within_s: 10.0
  - name: targets_tracked
    check: targets_tracked            # every target of fsw.ground_tracking.targets passed and pointed at
    from_s: 16661.0
    # Fails today (measured over the first 3,340 s of tracking, `--duration 20000`): each pass
    # p95 24.5 .. 25.7 deg, about the Nadir plate's 29 deg at the window's edge. fsw's AGT
    # reference jumps ~39 deg at 1 deg before the window and the PD (omega_n 0.05 rad/s)
    # needs about a minute to follow; the window lasts 62 s. A preparation slew (docs/physics.md:
    # "preparation and streamlining each take half the tracking time") is the fix to come.
    p95_deg: 5.0
