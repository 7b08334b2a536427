"""./pixelrig campaign VERB: run | list | verify-target | mutants.

  campaign list
  campaign run SCENARIO | --all [--short | --full] [--duration S] [--seed N] [--realtime] [--out DIR]
                        [--fsw host|bundle:FILE|ssh://user@host[:port][/root]]
                        [--runs N [--workers W] [--engine local|dask] [--scheduler ADDRESS]]
  campaign verify-target [SCENARIO... | --run DIR...] [--bundle FILE] [--out DIR]
  campaign mutants [--first-kill] [--mutant NAME]... [--scenario NAME]... [--out DIR] [--list]

  campaign --preflight VERB ...   checks VERB's options, names and scenarios; starts nothing
                                  (./pixelrig runs it before building: a typo costs no build)

Exit status: 0 every criterion passed, 1 a criterion failed or the rig failed (the report
says which), 2 a wrong option or scenario, 130 interrupted. mutants: 0 every mutant was
killed, 1 one survived or a run failed for the rig."""
import argparse
import json
import math
import os
import shlex
import sys
import time
from pathlib import Path

from pixelrig_ground.one_line_parser import OneLineParser

from . import flight_build, scenario as scenario_mod
from .rig import ROOT, RigError


def _seconds(text):
    """--duration: a finite number of simulated seconds, above zero."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number of seconds") from None
    if not math.isfinite(v) or v <= 0:
        raise argparse.ArgumentTypeError(f"'{text}': must be a finite number of seconds above 0")
    return v


def _whole(lo, what):
    def parse(text):
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
        if v < lo:
            raise argparse.ArgumentTypeError(f"'{text}': {what} is at least {lo}")
        return v
    return parse


def _refuse_out(args):
    """--out naming a file (not a folder): the runs could not write there, after the flight."""
    if args.out and Path(args.out).exists() and not Path(args.out).is_dir():
        return f"--out {args.out}: exists and is not a folder"
    return None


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
    return 0


def cmd_run_all(args, argv):
    """Every shipped scenario that is not blocked at this length, one after another (each with
    --runs N if given); a table of the verdicts at the end, also in OUT/verdicts.txt."""
    # Every scenario checked before the first flight: one refused after hours of the others
    # would be a campaign that never finishes.
    try:
        for name in scenario_mod.shipped():
            scenario_mod.mission_config(scenario_mod.load(name, short=args.short))
    except scenario_mod.ScenarioError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    if args.preflight:
        return 0
    from .pool import run_many
    from .run import run_one
    _on_bus_or_reexec(args, argv, ["vcan0"])
    out = Path(args.out) if args.out else ROOT / "runs" / f"all-{'short' if args.short else 'full'}-{time.strftime('%Y%m%d-%H%M%S')}"
    rows = []
    for name in sorted(scenario_mod.shipped()):
        sc = scenario_mod.load(name, short=args.short)
        blocked = sc.blocked
        if not sc.criteria or blocked:
            rows.append((name, "not flown", blocked or "no criteria"))
            continue
        print(f"campaign: --all: {name} ({sc.duration_s:g} s simulated, {args.runs} run(s))", file=sys.stderr, flush=True)
        t0 = time.monotonic()
        try:
            if args.runs > 1:
                doc = run_many(name, out / name, runs=args.runs, workers=args.workers, engine=args.engine,
                               scheduler=args.scheduler, short=args.short, base_seed=sc.seed,
                               clock="realtime" if args.realtime else "stepped")
                failed = [r["name"] for r in doc["criteria"] if r["passed_runs"] < doc["runs"]]
            else:
                doc = run_one(name, out / name, short=args.short, clock="realtime" if args.realtime else "stepped")
                failed = [v["name"] for v in doc["criteria"] if not v["passed"]]
                if not doc.get("rig_ok"):
                    failed.append(f"rig: {doc.get('rig_error') or doc.get('judge_error')}")
        except KeyboardInterrupt:
            print(f"campaign: interrupted; what was flown is in {out}", file=sys.stderr)
            return 130
        except (scenario_mod.ScenarioError, RigError) as e:
            doc, failed = {"passed": False}, [str(e)]
        verdict = "PASSED" if doc.get("passed") and not failed else "FAILED"
        rows.append((name, verdict, f"{(time.monotonic() - t0) / 60:.1f} min" + (f"; failed: {', '.join(failed)}" if failed else "")))
        print(f"campaign: --all: {name}: {verdict}", file=sys.stderr, flush=True)
    text = "".join(f"  {n:28s} {v:9s} {d}\n" for n, v, d in rows)
    out.mkdir(parents=True, exist_ok=True)
    (out / "verdicts.txt").write_text(text)
    print(text, end="")
    print(f"campaign: reports under {out}")
    return 0 if all(v != "FAILED" for _, v, _ in rows) else 1


def _refuse_fsw(spec):
    """A --fsw value's error (flight_build.check_spec), and a mutant the campaign does not know."""
    err = flight_build.check_spec(spec)
    if err is None and spec.startswith("mutant:"):
        from .mutants import MUTANTS
        if spec[len("mutant:"):] not in MUTANTS:
            err = f"--fsw {spec}: no such mutant (known: {', '.join(MUTANTS)})"
    return err


def cmd_run(args, argv):
    try:
        sc = scenario_mod.load(args.scenario, short=args.short, seed=args.seed, duration_s=args.duration)
        scenario_mod.mission_config(sc)   # its mission_overrides name fields that exist
    except scenario_mod.ScenarioError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    err = _refuse_fsw(args.fsw) or _refuse_out(args)
    if err:
        print(f"campaign: {err}", file=sys.stderr)
        return 2
    if args.fsw != "host" and args.runs > 1:
        print("campaign: --fsw other than host flies one run at a time (drop --runs)", file=sys.stderr)
        return 2
    if args.preflight:
        return 0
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
                      interface=args.interface, clock="realtime" if args.realtime else "stepped", fsw=args.fsw,
                      known_hosts=args.known_hosts, identity=args.identity)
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


def cmd_mutants(args, argv):
    """Every relevant mutant in the shipped scenarios' short versions: the kill table."""
    from . import mutants
    unknown = [m for m in args.mutant if m not in mutants.MUTANTS]
    try:
        runnable = mutants.runnable_scenarios() if args.scenario else {}
    except scenario_mod.ScenarioError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    unknown += [s for s in args.scenario if s not in runnable]
    if unknown:
        print(f"campaign: mutants: not a mutant or a runnable scenario: {', '.join(unknown)} "
              f"(campaign mutants --list; campaign list)", file=sys.stderr)
        return 2
    err = _refuse_out(args)
    if err:
        print(f"campaign: {err}", file=sys.stderr)
        return 2
    if args.preflight:   # before the mutants build is asked: ./pixelrig builds it after this
        return 0
    built = flight_build.mutant_names()
    if args.list:
        for m, spec in mutants.MUTANTS.items():
            print(f"{m:16s} missions {', '.join(spec.missions):28s} meant for {spec.meant_for}")
        if not built:
            print(f"campaign: the mutants build is missing ({flight_build.MUTANTS_FSW}): ./pixelrig build mutants")
        return 0
    if not built:
        print(f"campaign: the mutants build is missing ({flight_build.MUTANTS_FSW}): ./pixelrig build mutants",
              file=sys.stderr)
        return 2
    _on_bus_or_reexec(args, argv, ["vcan0"])
    out = Path(args.out) if args.out else ROOT / "runs" / f"mutants-{time.strftime('%Y%m%d-%H%M%S')}"
    try:
        table = mutants.run_table(out, mutants=args.mutant or None, scenarios=args.scenario or None,
                                  first_kill=args.first_kill,
                                  progress=lambda line: print(line, file=sys.stderr, flush=True))
    except KeyboardInterrupt:
        print(f"campaign: interrupted; what was flown is in {out}", file=sys.stderr)
        return 130
    print(mutants.format_table(table), end="")
    print(f"campaign: kill table: {out / 'kill_table.txt'} (runs and reports under {out})")
    return 0 if not mutants.survivors(table) and not mutants.errors(table) else 1


def cmd_verify_target(args, argv):
    """Host and target make the same decisions (verify_target.py): a table per scenario."""
    try:
        names = args.scenario or ([] if args.run else [n for n in scenario_mod.shipped()
                                                        if not scenario_mod.load(n, short=True).blocked])
        for n in names:
            scenario_mod.load(n, short=True)
    except scenario_mod.ScenarioError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    for r in args.run:
        if not Path(r).is_dir() or not (Path(r) / "summary.json").is_file():
            print(f"campaign: verify-target: --run {r}: not a run folder (no summary.json in it)", file=sys.stderr)
            return 2
    err = _refuse_out(args)
    if err:
        print(f"campaign: {err}", file=sys.stderr)
        return 2
    from pixelrig_release.build import bundle_name, identity
    bundle = Path(args.bundle) if args.bundle else ROOT / "dist" / bundle_name(identity())
    if not bundle.is_file():
        print(f"campaign: verify-target: no bundle {bundle} (./pixelrig release, or --bundle FILE)", file=sys.stderr)
        return 2
    if args.preflight:
        return 0
    _on_bus_or_reexec(args, argv, ["vcan0", "vcan1"])
    from .rig import programs
    from .run import run_one
    from . import verify_target
    out = Path(args.out) if args.out else ROOT / "runs" / f"verify-target-{time.strftime('%Y%m%d-%H%M%S')}"
    runs = [Path(r) for r in args.run]
    for n in names:
        print(f"campaign: verify-target: flying {n} (short, host build) for its recording", file=sys.stderr)
        doc = run_one(n, out / n, short=True, progress=False)
        if not doc.get("rig_ok"):
            print(f"campaign: verify-target: {n}: the rig failed: {doc.get('rig_error') or doc.get('judge_error')}",
                  file=sys.stderr)
            return 1
        runs.append(out / n)
    host_fsw = programs()["fsw"]
    rows = []
    for r in runs:
        try:
            c, host, target, rec = verify_target.verify_run(r, host_fsw, bundle,
                                                            progress=lambda s: print(s, file=sys.stderr))
        except RigError as e:
            rows.append((r.name, "-", "-", "-", "-", f"replay failed: {e}"))
            continue
        left_out = f" ({rec.error_frames_left_out} error frames left out)" if rec.error_frames_left_out else ""
        rows.append((r.name, str(host.steps), str(c.frames), f"{host.wall_s:.0f}/{target.wall_s:.0f}",
                     "identical" if c.identical else "DIFFER", c.first_difference + left_out))
    head = ("run", "steps", "frames", "wall s host/target", "verdict", "first difference")
    widths = [max(len(x[i]) for x in rows + [head]) for i in range(5)]
    print(f"verify-target: {bundle.name} (aarch64 under qemu-aarch64) against the host build {host_fsw}")
    for row in [head] + rows:
        print("  " + "  ".join(c.ljust(w) for c, w in zip(row, widths)) + "  " + row[5])
    return 0 if rows and all(x[4] == "identical" for x in rows) else 1


def print_verdict(doc):
    b = doc.get("fsw_build") or {}
    if b.get("kind") == "bundle":
        print(f"campaign: flew {b['bundle']} (build-id {b['build_id']}, {b['arch']} under {b['runs_under']})")
    elif b.get("kind"):
        print(f"campaign: flew the {b['kind']} build {b.get('version')} (build-id {b.get('build_id')}, {b['spec']})")
    if doc.get("rig_error"):
        print(f"campaign: the rig failed: {doc['rig_error']}", file=sys.stderr)
    if doc.get("judge_error"):
        print(f"campaign: could not judge: {doc['judge_error']}", file=sys.stderr)
    if doc.get("steps_per_s"):
        print(f"campaign: {doc['steps']} steps in {doc['wall_s']:.1f} s: {doc['steps_per_s']:.0f} steps/s, "
              f"{doc['speed_vs_real_time']:.1f}x real time ({doc['bus_route']} bus, kernel {doc['bus_kernel']})")
    for why in doc.get("criteria_left_out") or []:
        print(f"  ----  left out: {why}")
    for v in doc["criteria"]:
        m = v["measured"]
        ms = "-" if m is None else f"{m:.4g}"
        print(f"  {'PASS' if v['passed'] else 'FAIL'}  {v['name']}: {ms} {v['unit']} (expected {v['expected']}); {v['detail']}")
    print(f"campaign: {doc['scenario']}: {'PASSED' if doc['passed'] else 'FAILED'}")


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    # --preflight: what ./pixelrig runs before it builds (minutes): the options, names and
    # scenarios checked, nothing built, started or written; 0 if the command would start.
    preflight = bool(argv) and argv[0] == "--preflight"
    if preflight:
        argv = argv[1:]
        if "-h" in argv or "--help" in argv:
            return 0   # the help comes after the build, once
    p = OneLineParser(prog="pixelrig campaign", description=__doc__,
                      formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="verb", required=True)
    sub.add_parser("list", help="the shipped scenarios")
    r = sub.add_parser("run", help="run a scenario on the rig, judge it, write its report")
    r.add_argument("scenario", nargs="?", help="a shipped scenario's name (campaign list) or a scenario file")
    r.add_argument("--all", action="store_true", help="every shipped scenario not blocked at this length, in turn")
    length = r.add_mutually_exclusive_group()
    length.add_argument("--short", action="store_true", help="the scenario's short version (what CI runs)")
    length.add_argument("--full", action="store_true", help="the full length (the default; for clarity with --all)")
    r.add_argument("--duration", type=_seconds, help="simulated seconds instead of the scenario's")
    r.add_argument("--seed", type=_whole(0, "a seed"), help="seed instead of the scenario's")
    r.add_argument("--realtime", action="store_true", help="real-time clocks instead of stepped")
    r.add_argument("--out", help="report folder (default runs/<scenario>-<time>)")
    r.add_argument("--interface", default="vcan0", help="CAN interface (default vcan0)")
    r.add_argument("--fsw", default="host",
                   help="the flight build to fly: host (the rig's native build, default), bundle:FILE (a release "
                        "bundle's aarch64 fsw under qemu-aarch64), ssh://user@host[:port][/root] (a flashed board)")
    r.add_argument("--known-hosts", help="with --fsw ssh://: the known_hosts file that holds the board's host key")
    r.add_argument("--identity", help="with --fsw ssh://: the private key to log in with")
    r.add_argument("--runs", type=_whole(1, "--runs"), default=1, help="realisations with seeds seed, seed+1, ... (default 1)")
    r.add_argument("--workers", type=_whole(0, "--workers"), default=0, help="parallel runs (default: the CPU count, at most --runs)")
    r.add_argument("--engine", choices=("local", "dask"), default="local",
                   help="local: a process pool here; dask: Dask's scheduler (a LocalCluster on 127.0.0.1, "
                        "or --scheduler)")
    r.add_argument("--scheduler", help="a running Dask scheduler (tcp://127.0.0.1:8786); see hil/campaign/README.md")
    v = sub.add_parser("verify-target", help="replay runs into the host build and a bundle; compare every frame")
    v.add_argument("scenario", nargs="*", help="shipped scenarios to fly (short, host) and compare (default: all)")
    v.add_argument("--run", action="append", default=[], help="compare an existing run folder instead (repeatable)")
    v.add_argument("--bundle", help="the release bundle (default: dist/'s of this commit)")
    v.add_argument("--out", help="folder of the recordings (default runs/verify-target-<time>)")
    m = sub.add_parser("mutants", help="fly fsw broken on purpose in every scenario; print the kill table")
    m.add_argument("--first-kill", action="store_true",
                   help="fly each mutant only until a scenario kills it (what CI runs)")
    m.add_argument("--mutant", action="append", default=[], help="only this mutant (repeatable; default all)")
    m.add_argument("--scenario", action="append", default=[], help="only this scenario (repeatable; default all)")
    m.add_argument("--out", help="folder of the runs and the table (default runs/mutants-<time>)")
    m.add_argument("--list", action="store_true", help="the mutants, their missions and the scenario meant for each")
    args = p.parse_args(argv)
    args.preflight = preflight
    if args.verb == "mutants":
        return cmd_mutants(args, argv)
    if args.verb == "verify-target":
        return cmd_verify_target(args, argv)
    if args.verb == "list":
        return 0 if preflight else cmd_list(args)
    if args.runs < 1:
        p.error("--runs must be at least 1")
    if args.all == bool(args.scenario):
        p.error("run: give either one scenario or --all")
    if args.all:
        if args.fsw != "host" or args.duration or args.seed is not None:
            p.error("run --all: flies the host build at each scenario's own length and seed "
                    "(drop --fsw, --duration, --seed)")
        return cmd_run_all(args, argv)
    return cmd_run(args, argv)
