# HexSat (s = 0.8 m) at 250 km (docs/physics.md section 2, "Propellant endurance": the case
# flown to exhaustion), flown by fsw over CAN: Nadir pointing (body z to zenith, an edge into
# the flow) with the DuPS compensating the drag until the edge pixels' along-track impulse is
# spent, then 30 minutes in drag_comp_exhausted (Nadir held with the facesheet pixels, no drag
# compensation). A pixel holds T_p m_pixel / mdot_f = 7.6 mN s; the 528 edge pixels 4.0 N s
# against ~3.7 N s of drag an orbit edge-on, so the plate holds about one orbit of drag, and
# only if wear levelling (fsw/wear_levelling) turns each side aft in turn. fsw's pixel
# scheduler works within the power of the array and the battery; its drag estimate is
# Sentman on the plate's eight sides in a Harris-Priester atmosphere (hexsat.yaml fsw.drag).
name: hexsat_250km_to_exhaustion
description: >-
  HexSat s = 0.8 m at 250 km flown until 30 min after along-track exhaustion: drag
  compensated while the edge pixels last, wear-levelling turns, the exhaustion event and
  mode, Nadir held before and after.
mission: hexsat
mission_overrides:
  spacecraft.side_length_m: 0.8       # the issue's design point
  fsw.bdot.min_inertia_kg_m2: 2.259   # Eq. 2 at s = 0.8 m: (sqrt(3)/8) s^2 t rho (5/2 s^2 + t^2)
epoch_utc: "2025-03-20T12:00:00Z"     # *assumed*: equinox noon: the Sun near ECI +x, over the start point
duration_s: 9000.0                    # exhaustion measured at t = 7006 s (seed 808), and 30 min more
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
  short:
    # The first 10 min: Nadir, drag compensation and the propellant book, sunlit, with
    # propellant to spare (the exhaustion is the full length's).
    duration_s: 600.0
    criteria:
      nadir_mode: {until_s: 600.0}
      pointing_before: {to_s: 600.0}
      pointing_after: skip
      drag_while_authority: {to_s: 600.0}
      wear_levelling_turned: skip
      wear_levelling_events: skip
      exhaustion_vs_truth: skip
      exhaustion_forecast: skip
      plate_impulse: skip
      exhausted_mode: skip
      dups_energy: {to_s: 600.0}
      power_kept: skip
criteria:
  - name: nadir_mode
    check: mode_reached
    mode: NadirPointing
    after_s: 0.0
    within_s: 300.0
    until_s: 6500.0                   # ... and kept while the edge pixels last (exhausted at 7006 s measured)
  - name: pointing_before
    check: nadir_pointing_error       # any side aft; the tilt only while fsw turns the plate
    from_s: 300.0
    to_s: 6900.0
    p95_deg: 1.0                      # measured p95 0.41, max 0.43 deg (0.24 over the short version's [300, 600] s)
    max_deg: 2.0
  - name: pointing_after
    check: nadir_pointing_error       # in drag_comp_exhausted: the facesheet pixels hold Nadir
    from_s: 7300.0
    to_s: 9000.0
    # Measured p95 3.03, max 3.22 deg: the facesheet pixels hold the tilt (p95 0.33 deg); the
    # yaw, with no edge pixel left to turn it, drifts at ~0.003 deg/s.
    p95_deg: 4.0
    max_deg: 5.0
  - name: drag_while_authority
    check: drag_compensated           # the DuPS' along-track impulse against the drag's
    from_s: 300.0
    to_s: 5000.0                      # the aft sides hold propellant (measured: 0.92 over [300, 5000] s, 0.53 over [4000, 6000] s)
    min: 0.9
    max: 1.1
  - name: wear_levelling_turned
    check: telemetry_at_least         # HkDups.turns: the turns fsw has flown
    signal: HkDups.turns
    min: 1
  - name: wear_levelling_events
    check: event_reported
    event: WearLevelTurn
    min: 1
  - name: exhaustion_vs_truth
    check: exhaustion_vs_truth        # fsw's DragCompExhausted against the plant's edge impulse left
    max_s: 60.0
  - name: exhaustion_forecast
    check: exhaustion_forecast        # HkDups.endurance_orbits as downlinked 30 min before the truth's exhaustion
    lead_s: 1800.0
    rel_tolerance: 0.1
  - name: plate_impulse
    check: impulse_vs_plate_maximum   # along-track impulse against every edge burn at its cosine + what is left
    min: 0.85
  - name: exhausted_mode
    check: mode_reached
    mode: DragCompExhausted
    after_s: 6000.0
    within_s: 2000.0                  # ... and kept to the end
  - name: dups_energy
    check: dups_energy_vs_equations   # Eqs. 33-35 against what the pixels burned
    from_s: 300.0
    to_s: 5000.0
    rel_tolerance: 0.15               # measured +4.9 % (-6.2 % over the short version's [300, 600] s)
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
