"""The rig's own parts failing mid-flight (a scenario's campaign.rig_faults): when the
simulated time reaches a fault's at_s, its part is killed with SIGKILL, as a crash or a
watchdog would end it, and started again down_s of wall time later with the same command
line, as a watchdog would restart it.

What is recorded, per fault, in the run folder's rig_faults.json (judged by the
rig_faults_survived criterion, shown in the report):
  killed_at_s, killed_at_step   the simulated time and step the plant was in at the kill
  down_wall_s                   wall time between the kill and the start again
  ready_wall_s                  from the kill until the part was up again (its ready line:
                                fsw 'fsw: ready', the recorder 'ready part=')
  recovered_wall_s              from the kill until it was up again and the plant had stepped
                                past the step it was killed in (the loop goes on), None if
                                that never happened
  exit_status                   what the kill returned (-9)

While fsw is down the plant holds its step and sends it again every step_resend_s
(sim_bridge's README): simulated time does not pass, no step is skipped.
"""
import json
import time


class _Active:
    """One injected fault until its part is back: down, starting, then recovering."""

    def __init__(self, fault, record, killed):
        self.fault, self.record, self.killed = fault, record, killed
        self.child = None
        self.phase = "down"


class RigFaults:
    """Injects the scenario's rig faults into a running Rig from the run loop, which it never
    holds up for a part that does not hold the plant: the plant runs on while the recorder
    starts again (seconds of wall time, a minute of flight at the VM's 25x), so faults of
    different parts overlap; faults of one part are injected in order, each once the part
    is back from the one before."""

    def __init__(self, faults, rig, monitor, path, progress=None):
        self.pending = list(faults)          # [scenario.RigFault], by at_s
        self.rig = rig
        self.monitor = monitor               # monitor.BusMonitor: the plant's step and time
        self.path = path
        self.progress = progress or (lambda text: None)
        self.records = []
        self._active = []                    # [_Active]: parts not yet back

    def poll(self):
        """Called from the run loop: kills, restarts, and watches the recoveries."""
        now = time.monotonic()
        for active in list(self._active):
            self._advance(active, now)
        while self.pending and self.monitor.sim_time_s >= self.pending[0].at_s:
            if any(a.fault.restart == self.pending[0].restart for a in self._active):
                break                        # that part is not back yet: in order
            self._inject(self.pending.pop(0), now)

    def _inject(self, fault, now):
        record = {"part": fault.restart, "at_s": fault.at_s, "killed_at_s": self.monitor.sim_time_s,
                  "killed_at_step": self.monitor.step, "down_wall_s": fault.down_s,
                  "ready_wall_s": None, "recovered_wall_s": None}
        record["exit_status"] = self.rig.kill(fault.restart)
        self.records.append(record)
        self.progress(f"{fault.describe()}: killed at t = {record['killed_at_s']:.1f} s, step {record['killed_at_step']}")
        self._active.append(_Active(fault, record, now))
        self._write()

    def _advance(self, a, now):
        record = a.record
        if a.phase == "down":
            if now - a.killed < a.fault.down_s:
                return
            # fsw holds the plant while it is down: waiting for it holds nothing else up.
            a.child = self.rig.restart(a.fault.restart, wait=a.fault.restart == "fsw")
            a.phase = "starting"
            self.progress(f"{a.fault.restart} started again ({time.monotonic() - a.killed:.2f} s after the kill)")
        if a.phase == "starting":
            if not self.rig.ready(a.child):
                return
            record["ready_wall_s"] = round(time.monotonic() - a.killed, 3)
            a.phase = "recovering"
            self._write()
        if a.phase == "recovering" and self.monitor.step > record["killed_at_step"]:
            record["recovered_wall_s"] = round(time.monotonic() - a.killed, 3)
            self.progress(f"{record['part']} killed at t = {record['killed_at_s']:.1f} s: back and the loop goes on, "
                          f"{record['recovered_wall_s']:.2f} s of wall time after the kill")
            self._active.remove(a)
            self._write()

    def finish(self, why):
        """At the end of the flight: a part still down or not recovered says why."""
        for record in self.records:
            if record["recovered_wall_s"] is None:
                record["why"] = why
        self._write()

    def _write(self):
        self.path.write_text(json.dumps(self.records, indent=1) + "\n")
