coils:
  side_m: 1.0
  turns: 40
  spacing_m: 0.5445
  resistance_ohm: 4.0
  inductance_h: 0.020
  coupling: [[1.0, 0.012, -0.008], [0.006, 1.0, 0.010], [-0.004, 0.009, 1.0]]
  heat_capacity_j_per_k: 2000.0
  thermal_resistance_k_per_w: 1.0
  room_temperature_c: 22.0
ambient_t: [20.0e-6, 0.0, 45.0e-6]
supply:
  max_voltage_v: 30.0
  max_current_a: 3.0
  current_resolution_a: 1.0e-4
  voltage_resolution_v: 1.0e-3
  regulator_bandwidth_hz: 200.0
  polarity_switch_time_s: 0.005
magnetometer:
  noise_rms_t: 10.0e-9
  bias_t: [50.0e-9, -30.0e-9, 20.0e-9]
  misalignment: [[0.0, 0.002, 0.0], [-0.001, 0.0, 0.001], [0.0, 0.0, 0.0]]
  rate_hz: 1000.0
  seed: 1
model_substep_s: 1.0e-4
controller:
  kp: 0.3
  ki_per_s: 40.0
  rate_hz: 1000.0
  ambient_estimate_s: 0.2
safety:
  max_current_a: 2.5
  max_voltage_v: 24.0
  stale_target_s: 0.5
  supply_timeout_s: 0.2
  derate_start_c: 60.0
  shutdown_c: 80.0
calibration:
  step_current_a: 1.0
  settle_s: 0.05
  average_s: 0.2
node:
  can_interface: vcan0
  magnetometer_frame_hz: 10.0
  status_hz: 50.0
bench:
  rate_hz: 100.0
  watchdog_delay_s: 0.5
  watchdog_ramp_a_per_s: 2.0
