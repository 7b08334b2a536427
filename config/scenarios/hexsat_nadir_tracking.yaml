# HexSat (s = 0.8 m) at 250 km (docs/physics.md section 2), flown by fsw over CAN: detumble, then
# Nadir pointing (body z to zenith, an edge into the flow) with the DuPS compensating the
# drag; later the ground commands active ground tracking of the configured targets. fsw's
# pixel scheduler turns the controller's torque and the drag force into pixel firings
# within the power of the array and the battery (config/missions/hexsat.yaml power.battery,
# fsw.power). fsw's drag estimate: Sentman on the plate's eight sides in a
# Harris-Priester atmosphere (config/missions/hexsat.yaml fsw.drag).
name: hexsat_nadir_tracking
description: >-
  HexSat s = 0.8 m at 250 km: Nadir pointing with DuPS drag compensation, then active ground
  tracking; altitude held, pointing error bounded, DuPS energy against Eqs. 33-35.
mission: hexsat
mission_overrides:
  spacecraft.side_length_m: 0.8       # the issue's design point
  fsw.bdot.min_inertia_kg_m2: 2.259   # Eq. 2 at s = 0.8 m: (sqrt(3)/8) s^2 t rho (5/2 s^2 + t^2)
epoch_utc: "2025-03-20T12:00:00Z"     # *assumed*: equinox noon: the Sun near ECI +x, over the start point
duration_s: 32220.0                   # six orbits at 250 km
step_s: 0.1
seed: 808
initial_orbit:
  altitude_km: 250.0
  inclination_deg: 51.6               # *assumed*
initial_attitude:
  # *assumed*: released in the Nadir attitude at t = 0 (body x along track, z to zenith,
  # y along the orbit normal; RAAN 0, anomaly 0, i = 51.6 deg) turning with it at the orbital
  # rate n = 0.0670 deg/s (*assumed*: the detumble is POGSat's scenario to test; here the
  # pointing, the drag and the power budget are).
  q_ib_wxyz: [0.232544, 0.667775, 0.232544, 0.667775]
  rate_deg_s: 0.0670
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
    - {at_s: 16110.0, command: set-mode, argument: GroundTracking}   # after three orbits
  full_blocked: >-
    The full six orbits cannot pass with docs/physics.md's DuPS at s = 0.8 m and 250 km: the
    edge pixels hold about one orbit and a third of drag. A pixel holds T_p m_pixel / mdot_f
    = 7.6 mN s; only edge pixels push in-plane; all 528 hold 4.0 N s against 3.7 N s of
    drag per orbit (edge-on, Nadir held). Measured on the rig (`./pixelrig campaign run
    hexsat_nadir_tracking --duration 7200`, seed 808, the battery carrying the night): with
    wear levelling (five 60 deg turns bringing a fuller side aft) and the yaw-hold allowance
    (pixel_scheduler.in_plane_force_slack_n) fsw delivered 3.53 N s along track, compensated
    0.93 of the drag over [2000, 4000] s, and at t = 7006 s went to drag_comp_exhausted
    (event DragCompExhausted) with nothing left on any side; without wear levelling the
    along-track impulse stopped at 1.32 N s at t = 2217 s. Several orbits need more impulse
    than the plate carries: a higher orbit (the drag falls ~20 times by 400 km) or more
    propellant per pixel -- a mission decision, not a defect of fsw. The short version (the
    first 10 min, sunlit, propellant to spare) passes and CI runs it.
  short:
    duration_s: 600.0
    criteria:
      ground_tracking: skip
      nadir_mode: {until_s: 600.0}
      pointing_error: {to_s: 600.0}
      drag_compensation: {to_s: 600.0}
      # Cannot fail in 10 min: with no thrust at all the drag lowers the orbit by about
      # 0.14 km in 600 s (3.7 N s of drag per orbit, 1.3 km per orbit at 250 km), against a
      # band 15 km below the start; the geodetic altitude's own swing (250.0 .. 253.3 km
      # measured) is the flattening. drag_compensation judges the DuPS in this window.
      altitude_held: skip
      # Cannot fail in 10 min: the run is in full sun (the first shadow starts at t ~ 1578 s,
      # needs_run below), where the array carries every load without the battery.
      power_kept: skip
criteria:
  - name: nadir_mode
    check: mode_reached
    mode: NadirPointing
    after_s: 0.0
    within_s: 300.0
    until_s: 16110.0                  # ... and kept until the ground commands ground tracking
  - name: pointing_error
    check: nadir_pointing_error       # body x along track, z to zenith (hexsat_attitude)
    from_s: 300.0
    to_s: 16000.0
    max_deg: 5.0
  - name: drag_compensation
    check: drag_compensated           # the DuPS' along-track impulse against the drag's
    from_s: 300.0
    to_s: 16000.0
    min: 0.7
    max: 1.3
  - name: altitude_held
    check: altitude_band              # geodetic altitude: the orbit plus the Earth's flattening
    min_km: 235.0
    max_km: 275.0
  - name: dups_energy
    check: dups_energy_vs_equations   # Eqs. 33-35 against what the pixels burned
    from_s: 300.0
    rel_tolerance: 0.3
  - name: propellant_book_agrees
    check: telemetry_at_most          # fsw's propellant book held against the DupsStatus reports
    signal: HkDups.mismatches         # (firmware/fsw/propellant_account): no report off the book
    max: 0
  - name: power_kept
    check: total_at_most              # the battery never left a load unpowered (a brown-out)
    column: power_unmet_j
    max: 0.0
    unit: J
    needs_run:                        # the battery is tested only across a night
      s: 1578.0
      why: >-
        in full sun the array carries every load; the first shadow starts at argument of
        latitude 180 - asin(R_E / a) = 105.8 deg (Sun at the ascending node at the equinox
        noon epoch, cylindrical shadow), t = 1578 s of the 5370 s orbit
  - name: ground_tracking
    check: mode_reached
    mode: GroundTracking
    after_s: 16110.0
    within_s: 10.0
