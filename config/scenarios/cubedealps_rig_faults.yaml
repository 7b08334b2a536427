# Cube-de-ALPS 1-F while the rig's own parts fail (hil/campaign/README.md, "Rig faults"):
# fsw is killed with SIGKILL mid-flight and started again two seconds later, as a watchdog
# would, and again later, while it fires; the bus loses 1 % of the gyro's and the Faraday
# cup's frames for a minute, then 10 % of the sun sensor's and the magnetometer's for
# another. What is designed (firmware/fsw/README.md): fsw boots again into Safe, disarmed,
# with its parameters and its telecommand sequence from its parameter file; the plant
# holds its step and sends it again until the new fsw answers it (sim_bridge/README.md),
# so no step is lost or skipped; a recorded command replayed after the restart is refused
# (Replayed); the ground re-arms and the de-orbit goes on. A lost frame only ages its
# sensor's reading: unhealthy after 0.35 s, 3 missed samples (config/fsw/fsw.yaml). At 1 %
# on the gyro and the cup (which vat_deorbit needs) three in a row are a 1e-6 chance per
# frame, so fsw flies on; at 10 % they are a 1e-3 chance (0.6 times a minute), so the 10 %
# window is on sensors vat_deorbit does not need. The plant counts a run's losses per
# sensor, so each window is judged on a sensor of its own. The ground recorder is killed at
# 120 s and started again on its store 1 s later: the link's writer keeps its history and
# the new recorder is sent it, so every downlink frame the bus carried must still be in the
# ground store (the runner's check; ground/README.md, "A recorder started again"). The
# ground link is killed at 210 s: what the bus carries until it is back never reaches the
# ground; the store records that as a gap, and the runner's check excuses exactly the
# frames on the bus inside it (the telemetry criteria end at 205 s).
name: cubedealps_rig_faults
description: >-
  Cube-de-ALPS 1-F with the rig failing: fsw killed (SIGKILL) and restarted mid-flight,
  twice, the ground recorder and the ground link once each, a replay of a recorded telecommand after the restart, and 1 % then 10 % of
  sensor frames lost for a minute each; fsw comes back in Safe with its
  sequence window, flies on through the losses, and the loop goes on without a step lost.
mission: cubedealps
epoch_utc: "2014-12-01T00:00:00Z"
# 420 s: the ground link, killed at 210 s, does not hold the plant while it is down, so it
# races the flight's end; in a local CI run the 90 s of flight left after the kill ended
# first (rig_parts_back: "not back"), where the VM's runs see it back in 2-3 s. The runner
# now gives such a part 30 s of wall time after the flight to be back (RigFaults.settle);
# the 210 s of flight after the kill keep the link's gap inside the flight, where the
# ground store's check of the downlink sees it.
duration_s: 420.0
step_s: 0.1
seed: 11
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
  - {type: frame_loss, target: gyro, start_s: 0.0, duration_s: 59.0, probability: 0.01}
  - {type: frame_loss, target: faraday_cup, start_s: 0.0, duration_s: 59.0, probability: 0.01}
  - {type: frame_loss, target: sun_sensor, start_s: 100.0, duration_s: 60.0, probability: 0.10}
  - {type: frame_loss, target: magnetometer, start_s: 100.0, duration_s: 60.0, probability: 0.10}
campaign:
  telecommands:
    - {at_s: 2.0, command: set-mode, argument: VatDeorbit}
    - {at_s: 2.0, command: arm}
    - {at_s: 2.0, command: fire-enable}
    # After the restart at 60 s: the 2 s set-mode again, as recorded (sequence 1). An fsw
    # that lost its sequence window obeys it and flies VatDeorbit from ~70 s, disarmed.
    - {at_s: 70.0, command: set-mode, argument: VatDeorbit, replay: true}
    - {at_s: 90.0, command: set-mode, argument: VatDeorbit}      # the ground re-arms
    - {at_s: 90.0, command: arm}
    - {at_s: 90.0, command: fire-enable}
  rig_faults:
    - {at_s: 60.0, restart: fsw, down_s: 2.0}
    - {at_s: 120.0, restart: ground_recorder, down_s: 1.0}   # the plant runs on meanwhile
    - {at_s: 170.0, restart: fsw, down_s: 1.0}          # while it flies VatDeorbit
    - {at_s: 210.0, restart: ground_link, down_s: 1.0}   # the ground sees nothing for a while
  short: {duration_s: 420.0}          # the whole scenario is short
criteria:
  - name: flying_before_the_restart
    check: mode_reached
    mode: VatDeorbit
    after_s: 0.0
    after_telecommand: set-mode
    within_s: 2.0
    until_s: 59.0
  - name: back_in_safe_after_the_restart
    check: mode_reached               # boot (boot_duration_s 1 s) -> safe, and safe until
    mode: Safe                        # the ground re-arms; the kill lands up to ~1.5 s
    after_s: 60.0                     # after 60 s (the runner polls every 50 ms of wall
    within_s: 8.0                     # time, at ~25x real time): 4.1 s measured
    until_s: 90.0
  - name: nothing_fires_after_the_restart
    check: no_firing_after_mode
    mode: Safe
    after_s: 60.0
    until_s: 90.0
    grace_s: 0.5
  - name: replay_after_the_restart_refused
    check: telecommand_refused        # TcAck Replayed for sequence 1, Safe kept to 90 s
    command: set-mode
    result: Replayed
    until_s: 90.0
  - name: rearmed_after_the_restart
    check: mode_reached
    mode: VatDeorbit
    after_s: 90.0
    after_telecommand: set-mode
    within_s: 2.0
    until_s: 170.0                    # through the 10 % loss of [100, 160] s
  - name: back_in_safe_after_the_second_restart
    check: mode_reached               # killed while firing: safe again, until the ground
    mode: Safe                        # link is killed (no telemetry while it is down)
    after_s: 170.0
    within_s: 8.0                     # as above: 2.3 s measured
    until_s: 205.0
  - name: nothing_fires_after_the_second_restart
    check: no_firing_after_mode
    mode: Safe
    after_s: 170.0
    grace_s: 0.5
    until_s: 205.0
  - name: firing_goes_on
    check: total_at_least             # in the cone before 60 s and in [90, 170] s
    column: firing_time_s
    min: 1.0
    unit: s
  - name: frames_lost_at_1pct
    check: plant_counter_at_least     # the loss was injected: 59 s x 10 Hz x 1 % = 5.9
    counter: sensor_faults.gyro.lost  # expected; P(none) = 0.3 % for any seed
    min: 1
  - name: frames_lost_at_10pct
    check: plant_counter_at_least     # 60 s x 10 Hz x 10 % = 60 expected, sd 7.3;
    counter: sensor_faults.sun_sensor.lost    # 36 is 4 sd below
    min: 36
  - name: rig_parts_back
    check: rig_faults_survived        # all four injected; each part back, the loop stepped on
    max_recover_s: 30.0
  - name: no_firing_far_outside_cone
    check: total_at_most
    column: firing_far_outside_cone_s
    max: 0.0
    unit: s
