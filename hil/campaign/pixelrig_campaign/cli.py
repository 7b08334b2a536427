"""./pixelrig campaign VERB: run | list.

  campaign list
  campaign run SCENARIO [--short] [--duration S] [--seed N] [--realtime] [--out DIR]
                        [--runs N [--workers W] [--engine local|dask] [--scheduler ADDRESS]]

Exit status: 0 every criterion passed, 1 a criterion failed or the rig failed (the report
says which), 2 a wrong option or scenario, 130 interrupted."""
import argparse
import json
import os
import shlex
import sys
import time
from pathlib import Path

from . import scenario as scenario_mod
from .rig import ROOT, RigError


def _has_interface(name):
    return Path(f"/sys/class/net/{name}").exists()


def _on_bus_or_reexec(args, argv, needed):
    """Runs the command under bus/vcan-run (native vcan or the VM) unless the interfaces are up."""
    if all(_has_interface(i) for i in needed) or os.environ.get("PIXELRIG_BUS_ROUTE_USED"):
        return
    out = Path(args.out).resolve() if args.out else ROOT / "runs"
    out.mkdir(parents=True, exist_ok=True)
    cmd = [str(ROOT / "bus" / "vcan-run"), "--rwdir", str(out), "--", sys.executable, "-m", "pixelrig_campaign"] + argv
    print(f"campaign: no {needed[0]} here: bringing up the bus ({shlex.join(cmd[:3])} ...)", file=sys.stderr)
    sys.stderr.flush()
    os.execv(cmd[0], cmd)


def cmd_list(_args):
    for name, path in scenario_mod.shipped().items():
        sc = scenario_mod.load(path)
        short = scenario_mod.load(path, short=True)
        print(f"{name:28s} {sc.mission:11s} {sc.duration_s / 3600:7.2f} h (short {short.duration_s:6.0f} s)  "
              f"cage {'in ' if sc.cage else 'out'}  {len(sc.criteria)} criteria  "
              f"{sc.description.splitlines()[0] if sc.description else ''}")
        if short.blocked:
            print(f"{'':28s} BLOCKED (CI leaves it out): {short.blocked}")
        elif sc.full_blocked:
            print(f"{'':28s} FULL LENGTH BLOCKED (CI runs the short version): {sc.full_blocked}")
    return 0


def cmd_run(args, argv):
    try:
        sc = scenario_mod.load(args.scenario, short=args.short, seed=args.seed, duration_s=args.duration)
    except scenario_mod.ScenarioError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    stamp = time.strftime("%Y%m%d-%H%M%S")
    out = Path(args.out) if args.out else ROOT / "runs" / f"{sc.name}{'-short' if args.short else ''}-{stamp}"
    if args.runs > 1:
        from .pool import run_many
        _on_bus_or_reexec(args, argv, ["vcan0"])
        doc = run_many(args.scenario, out, runs=args.runs, workers=args.workers, engine=args.engine,
                       scheduler=args.scheduler, short=args.short, duration_s=args.duration, base_seed=sc.seed,
                       clock="realtime" if args.realtime else "stepped")
        print(f"campaign: {args.runs} runs of {sc.name}: {'PASSED' if doc['passed'] else 'FAILED'}; "
              f"report: {out / 'campaign.html'}")
        return 0 if doc["passed"] else 1
    _on_bus_or_reexec(args, argv, [args.interface])
    from .run import run_one
    print(f"campaign: {sc.name}: {sc.mission}, {sc.duration_s:g} s simulated in steps of {sc.step_s:g} s, seed {sc.seed}, "
          f"cage {'in' if sc.cage else 'out of'} the loop, {len(sc.criteria)} criteria; report folder {out}",
          file=sys.stderr)
    try:
        doc = run_one(args.scenario, out, short=args.short, seed=args.seed, duration_s=args.duration,
                      interface=args.interface, clock="realtime" if args.realtime else "stepped")
    except KeyboardInterrupt:
        print(f"campaign: interrupted; what was recorded is in {out}", file=sys.stderr)
        return 130
    except (scenario_mod.ScenarioError, RigError) as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    print_verdict(doc)
    if sc.blocked:
        print(f"campaign: {sc.name} is marked blocked: {sc.blocked}", file=sys.stderr)
    print(f"campaign: report: {out / 'report.html'}  (summary: {out / 'summary.json'})")
    return 0 if doc["passed"] else 1


def print_verdict(doc):
    if doc.get("rig_error"):
        print(f"campaign: the rig failed: {doc['rig_error']}", file=sys.stderr)
    if doc.get("judge_error"):
        print(f"campaign: could not judge: {doc['judge_error']}", file=sys.stderr)
    if doc.get("steps_per_s"):
        print(f"campaign: {doc['steps']} steps in {doc['wall_s']:.1f} s: {doc['steps_per_s']:.0f} steps/s, "
              f"{doc['speed_vs_real_time']:.1f}x real time ({doc['bus_route']} bus, kernel {doc['bus_kernel']})")
    for v in doc["criteria"]:
        m = v["measured"]
        ms = "-" if m is None else f"{m:.4g}"
        print(f"  {'PASS' if v['passed'] else 'FAIL'}  {v['name']}: {ms} {v['unit']} (expected {v['expected']}); {v['detail']}")
    print(f"campaign: {doc['scenario']}: {'PASSED' if doc['passed'] else 'FAILED'}")


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    p = argparse.ArgumentParser(prog="pixelrig campaign", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="verb", required=True)
    sub.add_parser("list", help="the shipped scenarios")
    r = sub.add_parser("run", help="run a scenario on the rig, judge it, write its report")
    r.add_argument("scenario", help="a shipped scenario's name (campaign list) or a scenario file")
    r.add_argument("--short", action="store_true", help="the scenario's short version (what CI runs)")
    r.add_argument("--duration", type=float, help="simulated seconds instead of the scenario's")
    r.add_argument("--seed", type=int, help="seed instead of the scenario's")
    r.add_argument("--realtime", action="store_true", help="real-time clocks instead of stepped")
    r.add_argument("--out", help="report folder (default runs/<scenario>-<time>)")
    r.add_argument("--interface", default="vcan0", help="CAN interface (default vcan0)")
    r.add_argument("--runs", type=int, default=1, help="realisations with seeds seed, seed+1, ... (default 1)")
    r.add_argument("--workers", type=int, default=0, help="parallel runs (default: the CPU count, at most --runs)")
    r.add_argument("--engine", choices=("local", "dask"), default="local",
                   help="local: a process pool here; dask: Dask's scheduler (a LocalCluster on 127.0.0.1, "
                        "or --scheduler)")
    r.add_argument("--scheduler", help="a running Dask scheduler (tcp://127.0.0.1:8786); see hil/campaign/README.md")
    args = p.parse_args(argv)
    if args.verb == "list":
        return cmd_list(args)
    if args.runs < 1:
        p.error("--runs must be at least 1")
    return cmd_run(args, argv)
