# POGSat detumbling with the Helmholtz cage in the loop on the bench backend (cage_bench: the
# cage's lab as a process of its own, its supplies over SCPI with their I/O watchdogs armed),
# and the cage's controller failing: cage_node killed with SIGKILL and started again, as a
# watchdog would restart it. While it is down the plant holds its step; each supply it was
# driving must ramp itself to zero and open its output (0.5 s of silence, then 2 A/s:
# config/cage/cage.yaml, bench); the new cage_node takes the pending step, drives the
# supplies again and the field follows the target as before. fsw's B-dot flies on the
# magnetometer frames through it all.
name: pogsat_cage_restart
description: >-
  POGSat B-dot detumbling with the cage on the bench backend; cage_node killed and restarted
  mid-flight: the supplies made safe by their own watchdogs while it is down, the field
  tracked again once it is back, and the loop goes on without a step lost.
mission: pogsat
epoch_utc: "2026-03-20T00:00:00Z"     # *assumed*, as pogsat_detumble
duration_s: 300.0
step_s: 0.1
seed: 93
initial_orbit:
  altitude_km: 500.0                  # §3 deployment
  inclination_deg: 91.0
initial_attitude:
  q_ib_wxyz: [1.0, 0.0, 0.0, 0.0]
  rate_deg_s: 6.0                     # *assumed*: deployment tumble
  rate_axis_body: [0.2, 1.0, 0.4]
loop:
  cage: true
output:
  interval_s: 1.0
faults: []
campaign:
  cage_backend: bench
  rig_faults:
    - {at_s: 20.0, restart: cage_node, down_s: 3.0}
    - {at_s: 150.0, restart: cage_node, down_s: 3.0}
  short:                              # CI: the first kill (10 steps/s in the VM: a minute)
    duration_s: 60.0
    criteria:
      field_tracked_after_the_restart: {to_s: 59.0}
      field_tracked_after_the_second_restart: skip
      in_detumble: {until_s: 60.0}
      rate_removed: skip
criteria:
  # Recovery: the new cage_node was back and the plant stepped on 5.2 s of wall time after
  # the kill (3 s down, 2 s to start in the VM; short run, seed 93, at 31681d9): 60 s is the
  # plant's step timeout for it less the start-up. Safe: 0.5 s of watchdog delay plus
  # 2.5 A (safety.max_current_a) ramped at 2 A/s is 1.75 s for the largest current the
  # loop may command, +0.25 s for the bench's 20 ms poll and the log; measured 1.01 s
  # (1.0 A on z).
  - name: cage_node_restarts_survived
    check: rig_faults_survived
    max_recover_s: 60.0
    max_safe_s: 2.0
  # |measured - target| at the 99th percentile: the magnetometer's 10 nT RMS per axis alone
  # gives 34 nT there (chi-squared, 3 degrees of freedom); measured 36-38 nT before and after
  # the restart (same run). 60 nT leaves the turning field's tracking lag; a loop that does
  # not track (coils off, a stale calibration) is microteslas off.
  - name: field_tracked_before_the_restart
    check: cage_error_at_most
    max_nt: 60.0
    percentile: 99.0
    from_s: 5.0
    to_s: 19.0
  - name: field_tracked_after_the_restart
    check: cage_error_at_most
    max_nt: 60.0
    percentile: 99.0
    from_s: 21.0
    to_s: 149.0
  - name: field_tracked_after_the_second_restart
    check: cage_error_at_most
    max_nt: 60.0
    percentile: 99.0
    from_s: 151.0
    to_s: 299.0
  - name: in_detumble
    check: mode_reached
    mode: Detumble
    after_s: 0.0
    within_s: 5.0
    until_s: 299.0
  - name: rate_removed
    check: rate_drop
    min_drop_deg_s: 0.2
    window_s: 30.0
