# HexSat: flat hexagonal nanosatellite with a distributed micro-propulsion system (DuPS) of
# printed pixels. Every figure comes from docs/physics.md section 2 ("§2") unless
# marked:
#   *assumed*            the source gives none: a configurable guess, say so where you use it;
#   not docs/physics.md  a standard constant that docs/physics.md does not list.
# Units are in the keys. Sections: spacecraft and earth (facts shared by every part), one
# section per flight module (pixel_scheduler, hexsat_attitude). Loaded and range-checked by
# each module's <module>_config library (firmware/algorithms/<module>/).

spacecraft:
  side_length_m: 0.55                 # §2 s, design variable 0.3..1.2 m; 0.55 m has the area of a 1 m DiskSat
  thickness_m: 0.025                  # §2 t = 2.5 cm
  plate_density_kg_m3: 407.44         # §2 rho; mass = rho (3 sqrt(3)/2) s^2 t, inertia Eq. 2
  solar_array_efficiency: 0.15        # §2 eta = 15 %
  solar_flux_w_m2: 1400.0             # §2 S; P_peak = eta S (3 sqrt(3)/2) s^2 (Eq. 4)
  pixel_mass_kg: 0.912e-6             # §2 m_pixel = 0.912 mg
  pixel_radius_m: 4.5e-3              # §2 R_pixel = 4.5 mm; a line of length L holds floor(L/(2 R)) pixels
  thrust_to_power_n_w: 11.65e-6       # §2 T_p = 11.65 uN/W (copper)
  mass_flow_per_power_kg_s_w: 1.4e-9  # §2 mdot_f = 1.4 ug/s at 1 W, linear in power
  orbit_perigee_altitude_km: 250.0    # *assumed*: the altitude at which §2 quotes the AGT window (about 1 min)
  orbit_eccentricity: 0.0             # *assumed*: circular (the references handle e > 0, Eqs. 19-30)

earth:
  gravitational_parameter_m3_s2: 3.986004418e14  # not docs/physics.md: WGS-84 GM
  radius_m: 6378137.0                            # not docs/physics.md: WGS-84 equatorial radius (R_E of Eqs. 24-30)

pixel_scheduler:
  max_simultaneous_pixels: 8          # *assumed*: pixels the power unit can fire at once
  pixel_power_max_w: 1000.0           # *assumed*: Eqs. 16-17 let one pixel take all of P_peak (165 W at 0.55 m, 786 W at 1.2 m)
  in_plane_mode: two_side_exact       # two_side_exact (direction exact) | single_side (nearest side at T_u/cos(delta), Eq. 1)
  delivery_tolerance: 1.0e-6          # relative error on (F, tau/s) under which a demand counts as met
  in_plane_force_slack_n: 1.0e-4      # *assumed*: in-plane force accepted off the demand to hold yaw when only adjacent sides have propellant (a seventh of the edge-on drag at 250 km); 0 = never

hexsat_attitude:
  controller_natural_frequency_rad_s: 0.05  # *assumed*: PD bandwidth; 20 deg errors stay within Eq. 17's torque at 0.55 m
  controller_damping_ratio: 0.9             # *assumed*
  # Noise is not to be fired at (attitude_controller.hpp, rate_filter.hpp): at 400 km the
  # DuPS burnt 14 W where the drag needed 2 W, the PD answering the gyro's and the sun
  # sensors' noise with force-free pixel couples (measured on the rig).
  controller_attitude_deadband_deg: 0.3     # *assumed*: twice the estimate's ~0.15 deg noise; the pointing need is 5 deg
  controller_rate_filter_s: 3.0             # *assumed*: noise std / 3.9 at 10 Hz; ~9 deg of phase at omega_n
  tracking_half_window_deg: 2.0             # §2 AGT: tracking window +-2 deg of true anomaly about the target (theta = 0)
  duty_cycle: 0.5                           # *assumed*: zeta, share of the orbit open to AGT cycles (n_cycles, §2)
  energy_integration_steps: 2000            # numerical: samples of the E_op integral over the window (Eqs. 34-35, 38)

sensors:
  # The plant's simulated sensors (sim_bridge/plant/sensors/, loaded by its sensor_suite).
  # What the simulated hardware measures, not what fsw assumes. Each sensor listed here is
  # simulated; rate_hz is its frame's rate on the bus (as msgs/pixelrig.dbc's PixelrigRate).
  gyro:
    # Aerospace-grade MEMS: Safran Sensonor STIM300 datasheet figures (not docs/physics.md).
    rate_hz: 10.0                        # GyroRates frame, 10 Hz
    angle_random_walk_deg_sqrt_h: 0.15   # STIM300: ARW 0.15 deg/sqrt(h)
    bias_instability_deg_h: 0.3          # STIM300: bias instability 0.3 deg/h
    bias_correlation_time_s: 300.0       # *assumed*: Gauss-Markov time of the bias
    bias_deg_s: [0.0, 0.0, 0.0]          # *assumed*: calibrated, no constant residual
    range_rad_s: 2.5                     # GyroRates frame range (STIM300 itself: 400 deg/s)
  sun_sensor:
    rate_hz: 10.0                  # SunSensor frame, 10 Hz
    noise_angle_deg: 0.5           # *assumed*: coarse sun sensors, 1-sigma per axis
    visible_fraction_noise: 0.005  # *assumed*: 1-sigma on sigma
    min_visible_fraction: 0.01     # *assumed*: below, the sensor reports no direction
  solar_array:
    # §2 Eqs. 3-4: P = sigma eta S A max(0, s_hat . n); efficiency, flux and the hexagon's
    # area (3 sqrt(3)/2) s^2 come from the spacecraft section (one value of each).
    rate_hz: 10.0                  # SolarArray frame, 10 Hz
    normal_body: [0.0, 0.0, 1.0]   # §2: the top facesheet (+z) faces zenith in nadir pointing
    bus_voltage_v: 28.0            # *assumed*: regulated bus
    power_noise_w: 0.1             # *assumed*: 1-sigma telemetry noise
  gnss:
    rate_hz: 1.0                   # GnssPosition/GnssVelocity frames, 1 Hz
    position_noise_m: 5.0          # *assumed*: 1-sigma per ECEF axis
    velocity_noise_m_s: 0.05       # *assumed*: 1-sigma per ECEF axis
  magnetometer:
    # Used only when no Helmholtz cage is in the loop (the cage sends its own reading).
    rate_hz: 10.0                  # Magnetometer frame, 10 Hz
    noise_nt: 10.0                 # §4 lab magnetometer noise 10 nT RMS, *assumed*
    bias_nt: [0.0, 0.0, 0.0]       # *assumed*
    range_nt: 131000.0             # Magnetometer frame range

actuators:
  # The plant's simulated actuators (sim_bridge/plant/actuators/). The DuPS pixels (layout,
  # T_p, mdot_f, m_pixel) are the spacecraft section's, laid out by pixel_scheduler as fsw's.
  dups_grid:
    max_pixel_power_w: 1000.0      # *assumed*: as pixel_scheduler.pixel_power_max_w; above: rejected
    max_simultaneous_pixels: 16    # *assumed*: hardware slots (DBC: 160 DupsFireCommand/s at 10 Hz)
    rotating_status_per_step: 1    # DupsStatus: fired pixels + 1 rotating (DBC: 170/s)
  magnetorquer:
    max_dipole_am2: [1.0, 1.0, 1.0]  # *assumed*: per body axis, saturation

power:
  # The plant's electrical power system (sim_bridge/plant/power/): the DuPS draws from the
  # bus, which the array (Eq. 3) and this battery feed; a firing the bus cannot power runs
  # at the fraction it can. docs/physics.md budgets power as an orbit average (Eqs. 31-32), which
  # needs a store, but sizes none: every figure here is *assumed*. Sizing for the largest
  # plate flown (s = 0.8 m at 250 km, config/scenarios/hexsat_250km_to_exhaustion.yaml): the
  # night (eclipse ~2,150 s plus the arcs where the zenith-facing array gives little) is
  # ~2,700 s; the DuPS then needs ~60 W for the drag (0.7 mN / T_p, measured on the rig)
  # and a few W of attitude control, the avionics 10 W: ~55 Wh a night, a third of this
  # battery, at under 80 W out of it.
  battery:
    capacity_wh: 150.0             # *assumed*: twelve 18650 Li-ion cells (~13 Wh each)
    initial_state_of_charge: 0.8   # *assumed*
    max_charge_w: 150.0            # *assumed*: charge regulator, ~C/1
    max_discharge_w: 120.0         # *assumed*
    charge_efficiency: 0.95        # *assumed*
    discharge_efficiency: 0.95     # *assumed*
    base_load_w: 10.0              # *assumed*: avionics, always on
    bus_voltage_v: 28.0            # as sensors.solar_array.bus_voltage_v
    status_rate_hz: 1.0            # BatteryStatus, 1 Hz

# ---- plant dynamics and environment (sim_bridge/plant; loaded by plant_config) --------
# A value written as a field path (e.g. spacecraft.mass_kg) is read from that field.
orbit:
  epoch_utc: "2026-01-01T00:00:00Z"              # *assumed*: the source gives no epoch
  tt_minus_utc_s: 69.184                         # not docs/physics.md: TT - UTC = 32.184 s + 37 leap s (2017-)
  altitude_km: spacecraft.orbit_perigee_altitude_km  # §2: 250 km, *assumed* there
  eccentricity: spacecraft.orbit_eccentricity    # §2: circular, *assumed* there
  inclination_deg: 97.0                          # *assumed*: near Sun-synchronous at 250 km
  raan_deg: 0.0                                  # *assumed*
  argument_of_perigee_deg: 0.0                   # *assumed*
  true_anomaly_deg: 0.0                          # *assumed*
initial_attitude:
  q_ib_wxyz: [1.0, 0.0, 0.0, 0.0]                # *assumed*
  rate_deg_s: 0.0                                # *assumed*: starts at rest
  rate_axis_body: [0.0, 0.0, 1.0]                # *assumed*
geometry:
  shape: hexagonal_plate                         # §2: flat hexagon; a flat side faces +x
  side_m: spacecraft.side_length_m               # §2 s
  thickness_m: spacecraft.thickness_m            # §2 t
  plate_density_kg_m3: spacecraft.plate_density_kg_m3  # §2 rho: mass rho A t, inertia Eq. 2
  centre_of_mass_offset_m: [0.0, 0.0, 0.0]       # *assumed*
  drag_coefficient: 2.2                          # flat_plate only; sentman computes C_D (§2)
  specular_reflectivity: 0.05                    # *assumed*: solar-array facesheets
  diffuse_reflectivity: 0.1                      # *assumed*
integrator:
  # Boost.Odeint: rk4 (fixed step) or dopri5 (controlled, inside each plant step).
  method: rk4
  step_s: 0.1                               # the plant step (10 Hz, the sensors' rate)
  absolute_tolerance: 1.0e-9                # dopri5 only
  relative_tolerance: 1.0e-9                # dopri5 only
environment:
  # Plant environment models (sim_bridge/plant/README.md). Earth's mass and radius: the
  # earth section.
  earth_flattening: 3.3528106647474805e-3   # not docs/physics.md: WGS-84 f = 1/298.257223563
  earth_rotation_rate_rad_s: 7.292115e-5    # not docs/physics.md: WGS-84 omega_E
  geopotential:
    reference_radius_m: 6378136.3           # not docs/physics.md: EGM-96 reference radius
    # J2, J3, J4 (unnormalised), not docs/physics.md: EGM-96. docs/physics.md §1 asks for J2+; the
    # issue for J4 at least. Up to 7 values (J2..J8) are accepted.
    zonal_coefficients: [1.08262668355e-3, -2.53265648533e-6, -1.61962159137e-6]
  third_body:
    sun: true                               # §1 averaged model: Sun and Moon third body
    moon: true
    sun_gravitational_parameter_m3_s2: 1.32712440018e20   # not docs/physics.md: IAU/JPL DE
    moon_gravitational_parameter_m3_s2: 4.902800066e12    # not docs/physics.md: JPL DE
  atmosphere:
    # Jacchia-77 (§1: "interpolated Jacchia-77 with exospheric temperature"), T_inf from
    # F10.7 and ap (Jacchia 1971), co-rotating with the Earth.
    drag: true
    drag_model: sentman                      # §2 Eq. 18: Sentman per plate
    diurnal_amplitude: 0.3                  # not docs/physics.md: Jacchia 1971 R (0 = no bulge)
    wall_temperature_k: 300.0               # §2 Sentman T_w, *assumed* (sentman only)
    accommodation_coefficient: 1.0          # §2 full accommodation, *assumed* (sentman only)
  solar_activity:
    model: constant                         # constant | cycle; *assumed* (the source gives none)
    f107_sfu: 150.0                         # *assumed*: moderate activity
    f107_mean_sfu: 150.0                    # *assumed*
    ap: 15.0                                # *assumed*
    cycle_min_f107_sfu: 70.0                # cycle model only, *assumed*
    cycle_max_f107_sfu: 180.0               # cycle model only, *assumed*
    cycle_period_years: 11.0                # not docs/physics.md: mean solar-cycle length
    cycle_max_epoch_utc: "2025-01-01T00:00:00Z"  # *assumed*: cycle 25 maximum around 2024-2025
  solar_radiation:
    enabled: true
    pressure_at_1au_n_m2: 4.56e-6           # not docs/physics.md: 1361 W/m^2 / c
    shadow_radius_m: earth.radius_m         # conical shadow of the equatorial-radius sphere
  geomagnetic:
    enabled: true
    model: igrf                             # §4: IGRF-14 (dipole: documented fallback only)
    coefficient_file: IGRF14.shc            # in sim_bridge/data/ (see its README)
    max_degree: 13
    dipole_nt: [-29350.0, -1410.3, 4545.5]  # fallback: IGRF-14 g10, g11, h11 at 2025.0
  gravity_gradient: true
  ionosphere: none

fsw:
  # The flight software's part of this mission (firmware/fsw/README.md). fsw reads the
  # spacecraft, earth, pixel_scheduler and hexsat_attitude sections above as the algorithms'
  # own configuration; fsw's executive, input checks and parameter table are config/fsw/.
  mission: hexsat                # must match fsw --mission
  modes:
    # boot -> detumble (B-dot) -> nadir_pointing once detumbled and the attitude is known;
    # ground_tracking by telecommand. Thrusters fire only once armed and fire-enabled.
    after_boot: detumble
    after_detumble: nadir_pointing
    boot_duration_s: 1.0         # *assumed*
  detumble:
    # Defaults of the detumble_* parameters (config/fsw/parameters.yaml).
    exit_rate_rad_s: 0.0087266   # *assumed*: 0.5 deg/s (B-dot settles near 2n ~ 0.13 deg/s)
    exit_confirm_s: 60.0         # *assumed*
    timeout_s: 10740.0           # two orbits at 250 km (2 x 5370 s), as POGSat's requirement
  bdot:
    # B-dot (firmware/algorithms/bdot): k_w = 2 n (1 + sin xi_m) J_min (Avanzini-Giulietti).
    orbit_altitude_km: 250.0     # spacecraft.orbit_perigee_altitude_km (for n)
    geomagnetic_inclination_deg: 60.0  # *assumed*: xi_m, the source gives no inclination
    min_inertia_kg_m2: 0.505     # Eq. 2 at s = 0.55 m: I_xx = (sqrt(3)/8) s^2 t rho (5/2 s^2 + t^2)
    max_dipole_am2: [1.0, 1.0, 1.0]  # as actuators.magnetorquer.max_dipole_am2
    derivative_filter_time_constant_s: 0.2  # *assumed*: 2 samples of the 10 Hz magnetometer
    max_sample_gap_s: 1.0        # *assumed*
    min_field_nt: 1000.0         # *assumed*: below, a dead magnetometer
  navigation:
    # Attitude determination: TRIAD (sun, geomagnetic field) + gyro (firmware/fsw/navigation).
    epoch_utc: orbit.epoch_utc   # UTC of clock time 0: the plant's epoch (a field of this
                                 # file, or a date); fsw --epoch-utc overrides it
    tt_minus_utc_s: orbit.tt_minus_utc_s
    attitude_filter_gain: 0.1    # *assumed*: default of the attitude_filter_gain parameter
    min_vector_angle_deg: 10.0   # *assumed*: sun and field closer than this: no TRIAD fix
    max_unaided_s: 3000.0        # *assumed*: > the longest eclipse at 250 km (~36 min)
  drag:
    # On-board drag estimate the DuPS compensates (fsw/dups_pointing): Sentman on all eight
    # sides of the plate at the estimated attitude (docs/physics.md Eq. 18) in a Harris-Priester
    # atmosphere (Montenbruck & Gill Table 3.8, mean solar activity); the
    # drag_compensation_scale parameter trims it in flight. At 250 km the plant's Jacchia-77
    # (F10.7 150, ap 15) gives 6.3e-11..9.1e-11 kg/m^3 night to day, Harris-Priester
    # 5.7e-11..9.3e-11 (atmosphere_table; harris_priester's tests).
    temperature_k: 1000.0                 # *assumed*: J77 at 250 km gives 920..1100 K (F10.7 150)
    mean_molecular_mass_amu: 19.5         # *assumed*: J77 at 250 km gives 19.2..20.0
    wall_temperature_k: 300.0             # §2 Sentman T_w, *assumed* (as the plant)
    accommodation_coefficient: 1.0        # §2 full accommodation, *assumed* (as the plant)
    bulge_exponent: 4.0                   # Harris-Priester n: 2 low inclination .. 6 polar; 51.6 deg
    # Impulse the DuPS could not deliver (no power: the battery at its reserve at night) is
    # owed and repaid when power returns.
    catch_up_time_s: 1800.0               # *assumed*: a third of an orbit
    max_demand_ratio: 3.0                 # *assumed*: at most 3 D (the eclipse is ~0.4 of the orbit)
    max_owed_n_s: 2.0                     # *assumed*: about a night's drag at 250 km with no power (0.7 mN x 2100 s)
  power:
    # What the DuPS may take from the battery (power.battery above: 120 W out at most, 10 W
    # of it the avionics'); BatteryStatus at 1 Hz (config/fsw/fsw.yaml inputs.max_age_s).
    battery_share_w: 90.0                 # *assumed*: the night's drag and attitude (~65 W at s = 0.8 m) and the owed impulse's repayment
    battery_reserve_pct: 30.0             # *assumed*: below, the store is kept for the avionics
  propellant:
    # fsw's propellant account (fsw/propellant_account): its book of each pixel, from its
    # own firing commands, is held against the DupsStatus reports; the endurance it
    # downlinks is the along-track impulse left over the orbit's mean drag.
    mismatch_pct: 1.0                     # *assumed*: % of a pixel beyond the report's 0.1 % quantum and the last 3 cycles' commands
    exhausted_below_n_s: 0.01             # *assumed*: levelled along-track impulse that counts as none (about 1 pixel in 80 of a side)
    drag_average_s: 5400.0                # *assumed*: about an orbit (edge-on and tracking drag differ tenfold)
  wear_levelling:
    # fsw/wear_levelling: turn the plate in yaw by 60 deg steps so that the side with the
    # most propellant faces aft (docs/physics.md section 2, "Propellant endurance"): never
    # turned, drag compensation reaches only a third of the edge pixels' impulse.
    enabled: true
    check_interval_s: 60.0                # *assumed*: the account's summary is O(pixels)
    min_gain: 0.1                         # *assumed*: the hysteresis: turn to gain 10 % of the levelled impulse left
    min_gain_n_s: 0.02                    # *assumed*: and for at least ~3 pixels' worth (7.6 mN s each)
    max_error_deg: 5.0                    # *assumed*: no turn started mid-slew or unsettled
    max_rate_deg_s: 0.1                   # *assumed*: twice the orbit rate at 250 km; 60 deg in 700 s
    max_accel_deg_s2: 0.001               # *assumed*: well inside the edge pixels' yaw torque
  ground_tracking:
    # Active ground tracking (docs/physics.md section 2): the AGT reference while the nearest
    # target is within the tracking window (hexsat_attitude.tracking_half_window_deg) plus
    # margin_deg either side; nadir (edge-on, minimum drag) between targets.
    margin_deg: 1.0              # *assumed*: preparation and streamlining, half the window each side
    max_cross_track_deg: 5.0     # *assumed*: a target further off the ground track is not on this pass
    targets:                     # *assumed*: geocentric latitude, east longitude
      - {name: toulouse, latitude_deg: 43.6, longitude_deg: 1.44}
      - {name: lausanne, latitude_deg: 46.52, longitude_deg: 6.63}
