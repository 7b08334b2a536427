# HexSat (s = 0.8 m) at 250 km (physics.md section 2), flown by fsw over CAN: detumble, then
# Nadir pointing (body z to zenith, an edge into the flow) with the DuPS compensating the
# drag; later the ground commands active ground tracking of the configured targets. fsw's
# pixel scheduler turns the controller's torque and the drag force into pixel firings
# within the array's power.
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
  # rate n = 0.0670 deg/s. The DuPS' power is the array's (no battery in the model): from a
  # tumble with the array away from the Sun the pixels would have nothing to fire with.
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
  blocked: >-
    Drag compensation falls short on the rig: fsw's along-track thrust is 18 % of the plant's
    drag (short run: 0.045 of 0.244 N s), so the DuPS energy is 27 % of Eqs. 33-35. fsw's
    on-board drag model (fsw.drag: exponential density 6e-11 kg/m^3 at 250 km, C_D 2.2 on the
    edge's area) leaves out the facesheets' free-molecular shear at grazing incidence (Eq. 18's
    A1 C_D1(0), about 3.6 times the edge's term at s = 0.8 m) and the epoch's solar activity
    (the plant's Jacchia-77 near the 2025 maximum). Nadir pointing itself holds (p95 0.42 deg).
    The fix belongs in fsw's drag estimate (Sentman on both facesheets, density from F10.7),
    not in a tuned coefficient here.
  short:
    duration_s: 600.0
    criteria:
      ground_tracking: skip
      pointing_error: {to_s: 600.0}
      drag_compensation: {to_s: 600.0}
criteria:
  - name: nadir_mode
    check: mode_reached
    mode: NadirPointing
    after_s: 0.0
    within_s: 300.0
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
  - name: ground_tracking
    check: mode_reached
    mode: GroundTracking
    after_s: 16110.0
    within_s: 10.0
