"""One run of a scenario on the rig: bring up, fly, stop, judge, report."""
import os
import signal
import sys
import time
from pathlib import Path

from pixelrig_ground.yaml_file import load_yaml

from . import criteria as criteria_mod
from . import flight_build, records, report, scenario as scenario_mod
from .early_stop import TotalsWatch
from .monitor import BusMonitor, Commander
from .rig_faults import RigFaults
from .rig import ROOT, Rig, RigError, programs, tail

KEY_FILE = ROOT / "config" / "fsw" / "development.key"
# [s] of wall time a restarted part that does not hold the plant (the ground link, the
# recorder) is given after the flight ended to be back (RigFaults.settle): the criterion
# rig_faults_survived allows 30 s in the shipped scenarios.
RIG_FAULT_SETTLE_S = 30.0


class Interrupted(Exception):
    pass


def _progress_line(sc, mon, wall_s):
    t = mon.sim_time_s if mon.step >= 0 else 0.0
    speed = t / wall_s if wall_s > 0 else 0.0
    pct = 100.0 * t / sc.duration_s
    eta = (sc.duration_s - t) / speed if speed > 0 else float("nan")
    arm = " armed" if mon.armed else ""
    fire = "+fire-enabled" if mon.fire_enabled else ""
    eta_text = f", about {eta / 60:.1f} min to go" if speed > 0 else ""
    return (f"campaign: {sc.name}: t = {t:.0f} of {sc.duration_s:.0f} s ({pct:.0f} %), "
            f"{speed:.1f}x real time, {mon.step + 1} steps, mode {mon.mode}{arm}{fire}{eta_text}")


def run_one(scenario_name, out_dir, short=False, seed=None, duration_s=None, interface="vcan0", ros_port=11311,
            dds_domain=None, clock="stepped", progress=True, build=None, fsw="host", known_hosts=None,
            identity=None, stop_at_decided_failure=False, html=True):
    """Runs one realisation; returns its summary (also in out_dir/summary.json). fsw: the
    flight build to fly (flight_build.py: host, bundle:FILE, ssh://..., mutant:NAME).
    stop_at_decided_failure: end the flight once a criterion has failed for good
    (early_stop.py); the summary's cut_short says which and when. html=False: no
    report.html (its plots cost a mutant run more than a short flight's judging)."""
    sc = scenario_mod.load(scenario_name, short=short, seed=seed, duration_s=duration_s)
    run = report.RunFolder(Path(out_dir).resolve())
    mission_path, scenario_path = scenario_mod.write_run_files(sc, run.path)
    mission = load_yaml(mission_path)  # as flown (epoch included)
    prog = programs(build)
    flight = flight_build.prepare(fsw, run.path, prog["fsw"], mission=sc.mission, mission_path=mission_path,
                                  known_hosts=known_hosts, identity=identity, run_s=sc.duration_s)
    if dds_domain is None:
        dds_domain = 40 + (os.getpid() % 150)
    facts = {"scenario": sc.name, "description": sc.description, "mission": sc.mission, "seed": sc.seed,
             "short": short, "duration_s": sc.duration_s, "step_s": sc.step_s, "clock": clock,
             "cage_in_loop": sc.cage, "interface": interface, "bus_kernel": os.uname().release,
             "bus_route": os.environ.get("PIXELRIG_BUS_ROUTE_USED", "native"), "run_folder": str(run.path),
             "fsw_build": flight.describe()}
    for c in [c for c in sc.criteria if c.get("needs_input") in flight.cannot_receive]:
        sc.criteria.remove(c)
        sc.criteria_left_out.append(f"criteria '{c['name']}': needs {c['needs_input']}: "
                                    f"{flight.cannot_receive[c['needs_input']]}")
    if sc.faults_left_out:
        facts["faults_left_out"] = sc.faults_left_out
    if sc.criteria_left_out:
        facts["criteria_left_out"] = sc.criteria_left_out
    # While a killed fsw or cage_node is down and starting again the plant holds its step:
    # its timeout must cover that (the rig's default is for parts that are there).
    down = [f.down_s for f in sc.rig_faults if f.restart in ("fsw", "cage_node")]
    rig = Rig(run, interface, ros_port, dds_domain, clock=clock, build=build,
              **({"step_timeout_s": 20.0 + max(down) + 60.0} if down else {}))
    rig_faults = None
    mon = None
    commander = None
    interrupted = []
    old = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

    def on_signal(signum, _frame):
        interrupted.append(signum)
        raise Interrupted()

    if threading_main():
        for s in old:
            signal.signal(s, on_signal)
    wall0 = time.monotonic()
    # Where a run's wall time goes, besides the flight: start-up, stop, judging, the report
    # (the summary's wall_phases_s; under the VM the fixed costs can exceed a short flight).
    phases, phase_t = {}, [time.monotonic()]

    def phase(name):
        now = time.monotonic()
        phases[name] = round(phases.get(name, 0.0) + now - phase_t[0], 2)
        phase_t[0] = now

    rig_error = None
    try:
        calibration = run.path / "cage_calibration.yaml"

        # Before the plant starts: the Commander's DDS uplink can take seconds to match the
        # ground link on a loaded VM, and a flight of 26 s wall was once over before it had
        # (no telecommand sent during the flight, every criterion on one failed).
        def monitor_and_uplink():
            nonlocal mon, commander
            mon = BusMonitor(interface)
            commander = Commander(sc.telecommands, KEY_FILE, dds_domain, mon.acks)
            commander.check()

        rig.start(scenario_path, mission_path, sc.mission, sc.cage, sc.step_s, calibration, flight,
                  before_plant=monitor_and_uplink, cage_backend=sc.cage_backend)
        watch = TotalsWatch(run.truth_csv, sc.criteria) if stop_at_decided_failure else None
        phase("start")
        if sc.rig_faults:
            rig_faults = RigFaults(sc.rig_faults, rig, mon, run.path / "rig_faults.json",
                                   progress=(lambda text: print(f"campaign: {sc.name}: {text}", file=sys.stderr,
                                                                flush=True)) if progress else None)
        next_watch = 0.0
        next_cpu = 0.0
        wall0 = time.monotonic()
        next_line = wall0 + (2.0 if sys.stderr.isatty() else 10.0)
        while True:
            if rig_faults:
                rig_faults.poll()
            rc = rig.check()
            for spec, seq in commander.due(mon.sim_time_s):
                if progress:
                    print(f"campaign: {sc.name}: telecommand {seq}: {spec.describe()} (at t = {mon.sim_time_s:.1f} s)",
                          file=sys.stderr)
            if rc is not None:
                break
            now = time.monotonic()
            if now >= next_cpu:
                # CPU per part over the steady 80 % of the run: what limits the step rate.
                next_cpu = now + 1.0
                rig.sample_cpu(mon.sim_time_s, 0.2 * sc.duration_s)
            if watch and now >= next_watch:
                next_watch = now + 2.0
                hit = watch.poll()
                if hit:
                    name, column, value, mx, t = hit
                    facts["cut_short"] = {"criterion": name, "at_s": t,
                                          "detail": f"{column} = {value:.4g} > {mx:g} at t = {t:.1f} s"}
                    if progress:
                        print(f"campaign: {sc.name}: {name} failed for good ({facts['cut_short']['detail']}): "
                              f"the flight ends here", file=sys.stderr)
                    break
            if progress and now >= next_line:
                print(_progress_line(sc, mon, now - wall0), file=sys.stderr, flush=True)
                next_line = now + (2.0 if sys.stderr.isatty() else 10.0)
            time.sleep(0.05)
    except Interrupted:
        rig_error = "interrupted (Ctrl-C): every process stopped, what was recorded is kept"
    except (RigError, OSError) as e:
        rig_error = str(e)
    except Exception as e:  # a telecommand refused by the ground segment, a DDS pipe that failed
        rig_error = f"{type(e).__name__}: {e}"
    finally:
        wall = time.monotonic() - wall0
        phase("flight" if "start" in phases else "start")
        if rig_faults:
            if rig_error is None:        # the flight ended: a part still starting may come back
                rig_faults.settle(RIG_FAULT_SETTLE_S)
            rig_faults.finish(rig_error or f"not back {RIG_FAULT_SETTLE_S:g} s of wall time after the flight ended")
            facts["rig_faults"] = rig_faults.records
        if commander:
            commander.close()
        if mon:
            mon.close()
            mon.write_clock(run.clock)
        statuses = rig.stop()
        phase("stop")
        if threading_main():
            for s, h in old.items():
                signal.signal(s, h)
    facts["wall_s"] = round(wall, 2)
    facts["exit_statuses"] = statuses
    if statuses.get("bus_log") not in (0, None) and rig_error is None:
        # The bus log is the run's witness of what fsw sent (downlink_shortfall, verify-target):
        # one that lacks frames the kernel dropped cannot vouch for the run.
        rig_error = f"bus_log failed (exit status {statuses['bus_log']}): {tail(rig.logs / 'bus_log.log', 3)}"
    facts["cpu_ms_per_step"] = {n: round(1e3 * v * sc.step_s, 3) for n, v in rig.cpu_per_sim_s().items()}
    facts["telecommands_sent"] = [
        f"{seq}: {spec.describe()} -> " + ((result or "no TcAck seen") if seq else "never sent")
        + (f" ({n} transmissions)" if n > 1 else "")
        for spec, seq, n, result in ((commander.sent + commander.unsent()) if commander else [])]
    facts["rig_ok"] = rig_error is None
    if rig_error:
        facts["rig_error"] = rig_error
    verdicts = []
    try:
        plant_summary = records.load_json(run.plant_summary)
        facts["steps"] = plant_summary.get("steps")
        facts["sim_time_s"] = plant_summary.get("sim_time_s")
        if facts["steps"] and wall > 0:
            facts["steps_per_s"] = round(facts["steps"] / wall, 1)
            facts["speed_vs_real_time"] = round(float(facts["sim_time_s"]) / wall, 2)
        truth = records.load_truth(run.truth_csv)
        if clock == "stepped" and plant_summary.get("exit_code") == 0 and "cut_short" not in facts:
            # The plant ran to its end before the monitor stopped: the clock must reach it.
            short_clock = records.clock_short_of_plant(run.clock, plant_summary, sc.step_s)
            if short_clock:
                rig_error = rig_error or short_clock
                facts["rig_ok"] = False
                facts["rig_error"] = rig_error
        telemetry, damage = records.load_telemetry(rig.store_path, run.clock)
        if damage:
            facts["store_damage"] = damage
        # Frames on the bus while the ground link was down (a rig fault) never reached the
        # ground: the store records that as a gap, and they are counted apart, not expected.
        not_carried = {}
        short = records.downlink_shortfall(rig.bus_log_path, telemetry, records.link_down_windows(rig.store_path),
                                           not_carried)
        if not_carried:
            facts["downlink_not_carried"] = not_carried
        if short:
            facts["downlink_lost"] = {name: {"bus": n, "store": m} for name, n, m in short}
            lost = ", ".join(f"{name} {n - m} of {n}" for name, n, m in short)
            rig_error = rig_error or f"the ground store lacks downlink frames the bus carried ({lost})"
            facts["rig_ok"] = False
            facts["rig_error"] = rig_error
        cage = records.load_cage(rig.cage_bag_path) if sc.cage else None
        ctx = criteria_mod.Context(truth, telemetry, plant_summary, mission, sc, run.path, prog, cage)
        verdicts = criteria_mod.judge(ctx, sc.criteria)
        phase("judge")
        doc = report.write_summary(run, facts, verdicts)
        if html:
            report.write_html(run, ctx, doc)
            phase("report")
    except (records.RecordError, criteria_mod.CriterionError) as e:
        facts["judge_error"] = str(e)
        facts["rig_ok"] = False
        doc = report.write_summary(run, facts, verdicts)
    try:
        rig.finish()
    except OSError as e:
        facts["store_error"] = f"the recordings could not be moved into {run.path}: {e}; they are in {rig.scratch}"
    phase("move")
    facts["wall_phases_s"] = phases
    doc = report.write_summary(run, facts, verdicts)
    if interrupted:
        raise KeyboardInterrupt
    return doc


def threading_main():
    import threading
    return threading.current_thread() is threading.main_thread()
