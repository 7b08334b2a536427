"""./pixelrig bench rig: the stepped loop of the full rig against the raw C++ ping-pong on
the same bus, in the same run (under bus/vcan-run).

For each repetition: the raw ping-pong (rig_pingpong drive/answer: StepTick out, StepAck
back, nothing else), then every shipped scenario on the whole rig (campaign run_one with its
duration capped), each measured over the steady part of its run (the last 80 % of its
clock.csv, so start-up is left out). Prints the medians: steps per second of each, the full
loop's fraction of the raw rate (goal: at least half), each scenario's speed against real
time, and where a step's wall time goes (sim_bridge's step_wall_s: the plant's physics,
sampling and encoding the sensors, sending their frames and the tick, ROS publishing,
waiting for fsw's ack, for the cage's), and each process's CPU time per step (sampled from
/proc over the same steady part): together they say what limits the rate."""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path[:0] = [str(ROOT / "hil" / "campaign"), str(ROOT / "msgs"), str(ROOT / "ground")]

from pixelrig_campaign import scenario  # noqa: E402
from pixelrig_campaign.run import run_one  # noqa: E402


def raw_pingpong(build, steps, interface="vcan0"):
    exe = str(build / "bench" / "rig" / "rig_pingpong")
    answer = subprocess.Popen([exe, "answer", "-i", interface], stderr=subprocess.DEVNULL)
    try:
        time.sleep(0.3)
        out = subprocess.run([exe, "drive", "-i", interface, "--steps", str(steps)], capture_output=True, text=True,
                             check=True, timeout=600)
        return json.loads(out.stdout.strip().splitlines()[-1])
    finally:
        answer.terminate()
        answer.wait(10)


def steady_rate(run_folder, step_s):
    rows = np.loadtxt(Path(run_folder) / "clock.csv", delimiter=",", skiprows=2, ndmin=2)
    if len(rows) < 5:
        return float("nan")
    start = len(rows) // 5
    wall = (rows[-1, 0] - rows[start, 0]) * 1e-9
    sim = rows[-1, 1] - rows[start, 1]
    return sim / step_s / wall if wall > 0 else float("nan")


CPU_PARTS = ("sim_bridge", "fsw", "cage_node", "bus_log", "ground_link", "ground_recorder", "rosbag", "rosmaster")


def cpu_ms_per_step(doc):
    """ms of CPU per step of each process of the rig over the steady part of the run (the
    summary's cpu_ms_per_step, sampled from /proc by the run loop), or None."""
    return doc.get("cpu_ms_per_step") or None


PHASES = ("plant", "sensors", "send", "publish", "wait_fsw", "wait_cage")
PHASE_HEADS = ("plant", "sensors", "send", "ros", "wait fsw", "wait cage")


def step_phases_ms(run_folder):
    """ms per step in each phase of sim_bridge's loop (plant_summary.json), or None."""
    try:
        doc = json.loads((Path(run_folder) / "plant_summary.json").read_text())
        wall, steps = doc["step_wall_s"], int(doc["steps"]) - 1
    except (OSError, ValueError, KeyError):
        return None
    return [1e3 * float(wall[p]) / steps for p in PHASES] if steps > 0 else None


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build-dir", default=str(ROOT / "build" / "release"))
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--duration", type=float, default=120.0, help="simulated seconds per scenario run (default 120)")
    p.add_argument("--raw-steps", type=int, default=20000)
    p.add_argument("--scenarios", nargs="*", help="default: every shipped scenario")
    a = p.parse_args()
    build = Path(a.build_dir)
    names = a.scenarios or sorted(scenario.shipped())
    raw, full = [], {n: [] for n in names}
    phases = {n: [] for n in names}
    cpu = {n: [] for n in names}
    out = Path(tempfile.mkdtemp(prefix="bench-rig-", dir=ROOT / ".pixelrig"))
    for r in range(a.repeats):
        rp = raw_pingpong(build, a.raw_steps)
        raw.append(rp["steps_per_s"])
        print(f"bench rig: repeat {r + 1}/{a.repeats}: raw ping-pong {rp['steps_per_s']:.0f} steps/s "
              f"(round trip median {rp['rtt_median_us']:.0f} us, p99 {rp['rtt_p99_us']:.0f} us)", file=sys.stderr, flush=True)
        for n in names:
            sc = scenario.load(n, short=True)
            doc = run_one(n, out / f"{n}-{r}", short=True, duration_s=min(a.duration, sc.duration_s), progress=False)
            rate = steady_rate(out / f"{n}-{r}", sc.step_s)
            full[n].append((rate, sc.step_s, doc.get("rig_ok")))
            phases[n].append(step_phases_ms(out / f"{n}-{r}"))
            cpu[n].append(cpu_ms_per_step(doc))
            print(f"bench rig: repeat {r + 1}/{a.repeats}: {n}: {rate:.0f} steps/s (rig {'ok' if doc.get('rig_ok') else 'FAILED'})",
                  file=sys.stderr, flush=True)
    raw_med = statistics.median(raw)
    print(f"\nbench rig: bus {Path('/proc/sys/kernel/osrelease').read_text().strip()}, {a.repeats} repeats, "
          f"medians; scenario runs {a.duration:g} s simulated each, rate over their last 80 %")
    print(f"{'loop':34s} {'steps/s':>9s} {'of raw':>8s} {'x real time':>12s}")
    print(f"{'raw C++ ping-pong (rig_pingpong)':34s} {raw_med:9.0f} {'100 %':>8s} {raw_med * 0.1:12.1f}")
    for n in names:
        rates = [x for x, _, ok in full[n] if ok and np.isfinite(x)]
        if not rates:
            print(f"{n:34s} {'failed':>9s}")
            continue
        med = statistics.median(rates)
        step_s = full[n][0][1]
        print(f"{n:34s} {med:9.0f} {100 * med / raw_med:7.1f} % {med * step_s:12.1f}")
    print(f"\nwhere a step's wall time goes (ms per step, medians; sim_bridge's step_wall_s)")
    print(f"{'loop':34s} " + " ".join(f"{h:>9s}" for h in PHASE_HEADS))
    # The raw round trip has no plant: its whole step is a wait for the answer.
    raw_cells = [f"{1e3 / raw_med:9.2f}" if p == "wait_fsw" else f"{'-':>9s}" for p in PHASES]
    print(f"{'raw C++ ping-pong (rig_pingpong)':34s} " + " ".join(raw_cells))
    for n in names:
        rows = [x for x in phases[n] if x]
        if rows:
            print(f"{n:34s} " + " ".join(f"{statistics.median(r[i] for r in rows):9.2f}" for i in range(len(PHASES))))
    print(f"\nCPU time per step of each process (ms, medians; the last 80 % of each run)")
    print(f"{'loop':34s} " + " ".join(f"{h[:9]:>9s}" for h in CPU_PARTS))
    for n in names:
        rows = [x for x in cpu[n] if x]
        if rows:
            cells = []
            for part in CPU_PARTS:
                vals = [r[part] for r in rows if part in r]
                cells.append(f"{statistics.median(vals):9.3f}" if vals else f"{'-':>9s}")
            print(f"{n:34s} " + " ".join(cells))
    print(f"(goal: the full loop at least half the raw rate; run folders in {out})")


if __name__ == "__main__":
    main()
