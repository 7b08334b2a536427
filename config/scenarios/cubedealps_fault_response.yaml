# Cube-de-ALPS under faults, flown by fsw over CAN: a burst of garbage frames, controller
# errors and a bus-off, a step clock that repeats and reorders, a dead pixel, a gyro that
# drops out, a Faraday cup that freezes. What is designed (firmware/fsw/README.md):
# garbage is counted and ignored (the mode holds); a controller error is counted, latches
# the bus fault bit and is reported (BusError) while the flight goes on; a repeated tick is
# answered with the same ack and never runs the cycle twice; a tick from before is
# rejected (TickRejected); a dead pixel only thins its quadrant
# (firing goes on); a failed gyro or cup sends vat_deorbit to safe, which disarms, and
# nothing fires until the ground re-arms; a forged telecommand is refused (BadMac) and
# changes nothing. The criteria check each of these.
name: cubedealps_fault_response
description: >-
  Cube-de-ALPS 1-F with faults: garbage frames on the bus, a dead thruster pixel, a gyro
  dropout, a forged telecommand and a frozen Faraday cup; fsw counts and ignores, degrades,
  refuses, or goes safe as designed.
mission: cubedealps
epoch_utc: "2014-12-01T00:00:00Z"
duration_s: 240.0
step_s: 0.1
seed: 7
initial_orbit: {altitude_km: 617.0, inclination_deg: 97.8}
initial_attitude:
  q_ib_wxyz: [1.0, 0.0, 0.0, 0.0]
  rate_deg_s: 30.0
  rate_axis_body: [0.3, 0.8, 0.52]
loop:
  cage: false
output:
  interval_s: 0.5
faults:
  - {type: pixel_failure, target: vat_grid, face: 0, pixel: random, start_s: 0.0}
  - {type: bus_garbage, target: bus, start_s: 20.0, duration_s: 2.0, frames_per_step: 20}
  # What the CAN controllers report: 5 protocol errors a step for 1 s, then one bus-off.
  - {type: error_frames, target: bus, start_s: 30.0, duration_s: 1.0, frames_per_step: 5, error: protocol}
  - {type: error_frames, target: bus, start_s: 35.0, duration_s: 0.1, error: bus_off}
  # A bus that repeats, then reorders the step clock: each step's tick twice for 2 s, then
  # after each step's tick the step before's, for 2 s.
  - {type: step_tick, target: bus, start_s: 40.0, duration_s: 2.0, tick: duplicate}
  - {type: step_tick, target: bus, start_s: 45.0, duration_s: 2.0, tick: stale}
  - {type: sensor_dropout, target: gyro, start_s: 60.0, duration_s: 20.0}
  # Frozen ("stuck high" when it froze in the cone): the same reading and counter again.
  - {type: sensor_stuck, target: faraday_cup, start_s: 150.0, duration_s: 30.0}
campaign:
  telecommands:
    - {at_s: 2.0, command: set-mode, argument: VatDeorbit}
    - {at_s: 2.0, command: arm}
    - {at_s: 2.0, command: fire-enable}
    - {at_s: 100.0, command: set-mode, argument: VatDeorbit}   # the ground re-arms after the gyro is back
    - {at_s: 100.0, command: arm}
    - {at_s: 100.0, command: fire-enable}
    # An attacker's: signed with a key that is not the mission's (the runner's forged key).
    # Safe would end the de-orbit; fsw must answer BadMac and keep flying VatDeorbit, which
    # it does until the cup freezes at 150 s, so a build that obeys it fails
    # forged_telecommand_refused and rearmed_after_gyro (Safe at ~131 s, before 150 s).
    - {at_s: 130.0, command: set-mode, argument: Safe, forged: true}
  short: {duration_s: 240.0}          # the whole scenario is short
criteria:
  - name: garbage_counted
    check: telemetry_at_least         # fsw counted the garbage (unknown identifiers)
    signal: HkCounters.unknown_id
    min: 100
  - name: bus_errors_reported
    check: event_reported             # the protocol errors at 30 s (one report a second
    event: BusError                   # while they come) and the bus-off at 35 s
    min: 2
    after_s: 30.0
    until_s: 37.0
    needs_input: error_frames         # not judged on fsw under qemu-user, which cannot get them
  - name: stale_ticks_rejected
    check: event_reported             # 20 steps of a tick from the step before, each rejected
    event: TickRejected               # (TickRejected's argument: rejected since the last report)
    count: argument_sum
    min: 20
    after_s: 45.0
    until_s: 49.0
  - name: repeated_ticks_answered
    check: plant_counter_at_least     # each repeated tick got the same StepAck again, which
    counter: frames.stale_acks        # the plant, already past it, counts as stale (>= 20)
    min: 20
  - name: garbage_ignored
    check: mode_reached               # ... and kept flying through it (and through the bus faults)
    mode: VatDeorbit
    after_s: 15.0
    within_s: 2.0
    until_s: 59.0
  - name: dead_pixel_degrades_only
    check: total_at_least             # firing went on with the dead pixel (2-59 s in the cone)
    column: firing_time_s
    min: 1.0
    unit: s
  - name: gyro_dropout_goes_safe
    check: mode_reached               # gyro max_age (config/fsw/fsw.yaml) + a cycle
    mode: Safe
    after_s: 60.0
    within_s: 3.0
    until_s: 100.0                    # ... and stays safe until the ground re-arms
  - name: nothing_fires_while_safe_after_gyro
    check: no_firing_after_mode
    mode: Safe
    after_s: 60.0
    until_s: 100.0
    grace_s: 0.5
  - name: rearmed_after_gyro
    check: mode_reached               # from fsw's acceptance of the 100 s set-mode (TcAck)
    mode: VatDeorbit
    after_s: 100.0
    after_telecommand: set-mode
    within_s: 2.0
    until_s: 150.0                    # ... and keeps flying until the cup freezes
  - name: forged_telecommand_refused
    check: telecommand_refused        # TcAck BadMac for the forged set-mode (sequence 7), and
    command: set-mode                 # VatDeorbit kept from its scheduled 130 s to 150 s
    result: BadMac
    until_s: 150.0
  - name: frozen_cup_goes_safe
    check: mode_reached               # the cup's counter stops: stale -> unhealthy -> safe,
                                      # and safe to the end (nothing re-arms it)
    mode: Safe
    after_s: 150.0
    within_s: 3.0
  - name: nothing_fires_on_a_frozen_cup
    check: no_firing_after_mode
    mode: Safe
    after_s: 150.0
    grace_s: 0.5
  - name: no_firing_far_outside_cone
    check: total_at_most
    column: firing_far_outside_cone_s
    max: 0.0
    unit: s
