# Helmholtz cage (docs/physics.md section 4): geometry, supplies, magnetometer, controller,
# safety, calibration plan. Figures marked (assumed) are that section's typical lab defaults.
# Loaded and range-checked by hil/cage/config/cage_config.cpp; an error names the field.
coils:                       # one pair per axis, x y z (same for all three unless listed)
  side_m: 1.0                # [m] a, full side of each square coil (assumed)
  turns: 40                  # [-] N per coil (assumed)
  spacing_m: 0.5445          # [m] d = gamma a, gamma = 0.5445 is the most uniform spacing
  resistance_ohm: 4.0        # [ohm] R of a pair (assumed)
  inductance_h: 0.020        # [H] L of a pair (assumed)
  # Cross-coupling of the model's axes (non-orthogonal pairs), row-major, [-].
  coupling: [[1.0, 0.012, -0.008], [0.006, 1.0, 0.010], [-0.004, 0.009, 1.0]]
  heat_capacity_j_per_k: 2000.0      # [J/K] (assumed)
  thermal_resistance_k_per_w: 1.0    # [K/W] pair to room (assumed)
  room_temperature_c: 22.0           # [degC]
ambient_t: [20.0e-6, 0.0, 45.0e-6]   # [T] the model's lab field, cage axes (assumed)
supply:
  max_voltage_v: 30.0        # [V] supply rating (assumed 0-30 V)
  max_current_a: 3.0         # [A] supply rating (assumed 0-3 A)
  current_resolution_a: 1.0e-4       # [A] set-point resolution
  voltage_resolution_v: 1.0e-3       # [V]
  regulator_bandwidth_hz: 200.0      # [Hz] supply's constant-current loop
  polarity_switch_time_s: 0.005      # [s] polarity relay
magnetometer:
  noise_rms_t: 10.0e-9       # [T] per axis (assumed 10 nT RMS)
  bias_t: [50.0e-9, -30.0e-9, 20.0e-9]   # [T]
  misalignment: [[0.0, 0.002, 0.0], [-0.001, 0.0, 0.001], [0.0, 0.0, 0.0]]  # [-] + identity
  rate_hz: 1000.0            # [Hz]
  seed: 1
model_substep_s: 1.0e-4      # [s] integration step of the model
controller:
  kp: 0.3                    # [-]
  ki_per_s: 40.0             # [1/s]
  rate_hz: 1000.0            # [Hz] control loop (real time; stepped: sub-steps at this rate)
  ambient_estimate_s: 0.2    # [s] coils off at start-up, magnetometer averaged
safety:
  max_current_a: 2.5         # [A] enforced before any command leaves (<= supply rating)
  max_voltage_v: 24.0        # [V] compliance sent to the supplies (<= supply rating)
  stale_target_s: 0.5        # [s] no /plant/state for this long: outputs to zero, fault
  supply_timeout_s: 0.2      # [s] no answer from a supply for this long: same
  derate_start_c: 60.0       # [degC] current limit falls linearly from here ...
  shutdown_c: 80.0           # [degC] ... to zero here: outputs off, fault
calibration:
  step_current_a: 1.0        # [A]
  settle_s: 0.05             # [s]
  average_s: 0.2             # [s]
node:
  can_interface: vcan0
  magnetometer_frame_hz: 10.0   # [Hz] real-time mode (the DBC's PixelrigRate); stepped: once per step
  status_hz: 50.0               # [Hz] /cage/status
bench:                          # the lab as a process of its own (cage_bench; backend:=bench)
  rate_hz: 100.0                # [Hz] the controller over SCPI: each period costs round trips
                                # to four instruments (lab loops over SCPI: 10-100 Hz)
  watchdog_delay_s: 0.5         # [s] each supply's I/O watchdog: silence that trips it
  watchdog_ramp_a_per_s: 2.0    # [A/s] then its set-point ramps to zero, then the output opens
