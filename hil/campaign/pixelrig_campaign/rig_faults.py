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
  supplies_tripped, supplies_made_safe, safe_wall_s   cage_node only (against cage_bench): the
                                supplies whose I/O watchdog tripped while it was down, those that
                                then reached zero and opened, and when the last did [s after the
                                kill]; None, with safe_why, unless every tripped one was made safe
                                before cage_node was started again

While fsw is down the plant holds its step and sends it again every step_resend_s
(sim_bridge's README): simulated time does not pass, no step is skipped. While cage_node is
down the plant waits for its ack the same way; the new one is sent the pending step as it
subscribes (/plant/state is latched).
"""
import json
import re
import time

# cage_bench's line for a supply's watchdog (hil/cage/node/cage_bench_main.cpp).
_BENCH_LINE = re.compile(r"^cage_bench: t=(?P<t>[0-9.]+) supply (?P<axis>[xyz]): (?P<what>.*)$")
# The parts that hold the plant while they are down: the restart waits for their ready line.
HOLD_THE_PLANT = ("fsw", "cage_node")


def cage_made_safe(bench_log, killed_s, until_s):
    """What the supplies' watchdogs did between a cage_node kill (killed_s, CLOCK_MONOTONIC)
    and its restart (until_s), from cage_bench's log text: (tripped axes, axes at zero and
    open, seconds from the kill to the last of them or None, why None)."""
    tripped, safe, last = set(), set(), None
    for line in bench_log.splitlines():
        m = _BENCH_LINE.match(line.strip())
        if not m or not killed_s <= float(m["t"]) <= until_s:
            continue
        if "watchdog tripped" in m["what"]:
            tripped.add(m["axis"])
        if "output open" in m["what"]:
            safe.add(m["axis"])
            last = float(m["t"]) - killed_s
    if not tripped:
        return [], [], None, "no supply's watchdog tripped while cage_node was down"
    if tripped - safe:
        return sorted(tripped), sorted(safe), None, (f"supplies {', '.join(sorted(tripped - safe))} tripped but were "
                                                     f"not at zero and open before cage_node was started again")
    return sorted(tripped), sorted(safe), round(last, 3), None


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
        self._advance_all(now)
        while self.pending and self.monitor.sim_time_s >= self.pending[0].at_s:
            if any(a.fault.restart == self.pending[0].restart for a in self._active):
                break                        # that part is not back yet: in order
            self._inject(self.pending.pop(0), now)

    def _advance_all(self, now):
        for active in list(self._active):
            self._advance(active, now)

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
            # fsw and cage_node hold the plant while they are down: waiting for them holds
            # nothing else up.
            if a.fault.restart == "cage_node":
                self._record_cage_safety(a)
            a.child = self.rig.restart(a.fault.restart, wait=a.fault.restart in HOLD_THE_PLANT)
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

    def _record_cage_safety(self, a):
        """Just before cage_node starts again: what the bench's supplies did meanwhile."""
        text = self.rig.bench.log_path.read_text(errors="replace") if self.rig.bench else ""
        tripped, safe, safe_s, why = cage_made_safe(text, a.killed, time.monotonic())
        a.record.update(supplies_tripped=tripped, supplies_made_safe=len(safe), safe_wall_s=safe_s)
        if why:
            a.record["safe_why"] = why
        self.progress(f"cage_node down: supplies {', '.join(safe) or 'none'} made safe by their watchdogs"
                      + (f" {safe_s:.2f} s after the kill" if safe_s is not None else f" ({why})"))
        self._write()

    def settle(self, timeout_s, sleep=time.sleep):
        """After the flight, before finish(): gives a restarted part that does not hold the
        plant (the ground recorder, the ground link) up to timeout_s of wall time to be back.
        The flight runs on while such a part starts again, so a kill late in a run raced the
        flight's end: at 10-15x real time the link's few seconds of start-up are a minute of
        flight, and on CI the end came first ('not back (the flight ended first)'). The
        plant has stepped past the kill by then, so back is its ready line. Pending faults
        are not injected: the flight is over."""
        end = time.monotonic() + timeout_s
        while self._active:
            now = time.monotonic()
            self._advance_all(now)
            if not self._active or now >= end:
                return
            sleep(0.05)

    def finish(self, why):
        """At the end of the flight: a part still down or not recovered says why."""
        for record in self.records:
            if record["recovered_wall_s"] is None:
                record["why"] = why
        self._write()

    def _write(self):
        self.path.write_text(json.dumps(self.records, indent=1) + "\n")
