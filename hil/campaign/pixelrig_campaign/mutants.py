"""`campaign mutants`: the shipped scenarios' short versions flown by fsw broken on purpose
(firmware/fsw/mutants), and the kill table: which criterion of which scenario rejected
which mutant. A mutant no scenario kills is a hole in the campaigns: they would pass
flight software broken that way.

Each mutant is relevant to the missions whose code it breaks (one_face only to 2-F
layouts). The full table flies every relevant (mutant, scenario) pair. --first-kill (what CI
runs) flies a mutant's scenarios until one kills it, starting with the one written down
below as meant to catch it, then the others in the shipped order; the cells not flown say
so. Either way a mutant that survives every relevant scenario is reported as surviving.

A mutant's flight ends at its first decided failure (early_stop.py: a truth total above
its max, which no later sample can undo); that criterion is the kill, and the criteria the
cut flight could not reach are not judged. A run that fails for the rig (it could not
start, fsw died, the records could not be read) is no kill: it is an error, and the table
says so."""
import json
import time
from dataclasses import dataclass
from pathlib import Path

from . import flight_build, scenario as scenario_mod


@dataclass(frozen=True)
class MutantSpec:
    missions: tuple          # the missions whose flight code it breaks
    meant_for: str           # the scenario that is meant to catch it (tried first)
    layout: str = None       # Cube-de-ALPS thruster layout it needs (one_face: 2F)


# The names and their order are fsw's (fsw --list-mutants); test_mutants checks they agree.
MUTANTS = {
    "fire_always": MutantSpec(("cubedealps",), "cubedealps_1f"),
    "one_face": MutantSpec(("cubedealps",), "cubedealps_2f", layout="2F"),
    "safe_at_40pct": MutantSpec(("cubedealps", "hexsat", "pogsat"), "cubedealps_1f"),
    "worst_quadrant": MutantSpec(("cubedealps",), "cubedealps_1f"),
    "no_sun_gate": MutantSpec(("pogsat",), "pogsat_orbit_lowering"),
    "no_drag_comp": MutantSpec(("hexsat",), "hexsat_250km_to_exhaustion"),
    "stale_cup_ok": MutantSpec(("cubedealps",), "cubedealps_fault_response"),
    "accept_any_mac": MutantSpec(("cubedealps", "hexsat", "pogsat"), "cubedealps_fault_response"),
    "bdot_sign": MutantSpec(("pogsat",), "pogsat_detumble"),
    "sequence_lost_at_restart": MutantSpec(("cubedealps",), "cubedealps_rig_faults"),
}

KILLED, SURVIVED, ERROR, NOT_FLOWN, NOT_RELEVANT = "killed", "survived", "error", "not flown", "n/a"


def _layout(sc):
    overrides = sc.data.get("mission_overrides") or {}
    return str(overrides.get("thruster.layout", "1F"))


def runnable_scenarios():
    """{name: short CampaignScenario} of the shipped scenarios CI flies (not blocked)."""
    out = {}
    for name in sorted(scenario_mod.shipped()):
        sc = scenario_mod.load(name, short=True)
        if not sc.blocked and sc.criteria:
            out[name] = sc
    return out


def relevant(mutant, sc):
    spec = MUTANTS[mutant]
    return sc.mission in spec.missions and (spec.layout is None or _layout(sc) == spec.layout)


def flight_order(mutant, names):
    """The scenarios a mutant is flown in, the one meant to catch it first."""
    meant = MUTANTS[mutant].meant_for
    return ([meant] if meant in names else []) + [n for n in names if n != meant]


def verdict_of(doc):
    """(cell state, the failed criteria's names or the error) of one mutant run's summary."""
    if doc.get("cut_short"):
        return KILLED, [f"{doc['cut_short']['criterion']} (flight cut at t = {doc['cut_short']['at_s']:.0f} s)"]
    if not doc.get("rig_ok", False):
        return ERROR, doc.get("rig_error") or doc.get("judge_error") or "the rig failed"
    failed = [v["name"] for v in doc.get("criteria", []) if not v["passed"]]
    return (KILLED, failed) if failed else (SURVIVED, [])


def run_table(out_dir, mutants=None, scenarios=None, first_kill=False, fly=None, progress=print):
    """Flies the table; returns {"mutants": [...], "scenarios": [...], "cells": {m: {s: cell}}}
    (cell: {"state", "killed_by" | "error", "run"}), also written to out_dir/kill_table.json.
    fly(scenario, out, fsw) -> summary doc (default: run.run_one, short version)."""
    if fly is None:
        from .run import run_one

        def fly(name, out, fsw):
            # No report.html: the table is what a mutant run is for, and the plots take longer
            # than judging (summary.json and every record stay in the run folder).
            return run_one(name, out, short=True, progress=False, fsw=fsw, stop_at_decided_failure=True,
                           html=False)
    out_dir = Path(out_dir)
    scs = runnable_scenarios()
    names = [n for n in scs if scenarios is None or n in scenarios]
    chosen = [m for m in MUTANTS if mutants is None or m in mutants]
    cells = {m: {n: {"state": NOT_RELEVANT if not relevant(m, scs[n]) else NOT_FLOWN} for n in names}
             for m in chosen}
    started = time.monotonic()
    for m in chosen:
        for n in flight_order(m, [n for n in names if relevant(m, scs[n])]):
            if first_kill and any(c["state"] == KILLED for c in cells[m].values()):
                break
            run_dir = out_dir / m / n
            t0 = time.monotonic()
            doc = fly(n, run_dir, f"mutant:{m}")
            state, what = verdict_of(doc)
            cell = {"state": state, "run": str(run_dir)}
            cell["killed_by" if state == KILLED else "error"] = what
            cells[m][n] = cell
            progress(f"campaign mutants: {m} in {n}: {describe(cell)} ({time.monotonic() - t0:.0f} s; "
                     f"{(time.monotonic() - started) / 60:.1f} min in all)")
    table = {"mutants": chosen, "scenarios": names, "first_kill": first_kill, "cells": cells,
             "fsw_mutants": str(flight_build.MUTANTS_FSW)}
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "kill_table.json").write_text(json.dumps(table, indent=1) + "\n")
    (out_dir / "kill_table.txt").write_text(format_table(table))
    return table


def describe(cell):
    if cell["state"] == KILLED:
        return "killed by " + ", ".join(cell["killed_by"])
    if cell["state"] == ERROR:
        return f"error: {cell['error']}"
    return cell["state"]


def survivors(table):
    """Mutants no flown scenario killed."""
    return [m for m in table["mutants"] if not any(c["state"] == KILLED for c in table["cells"][m].values())]


def errors(table):
    return [(m, n, c["error"]) for m in table["mutants"] for n, c in table["cells"][m].items() if c["state"] == ERROR]


def format_table(table):
    """The kill table as text: one line per (mutant, scenario) flown or not, then the verdict."""
    lines = ["kill table (mutant x scenario, short versions"
             + (", each mutant flown until its first kill)" if table["first_kill"] else ")")]
    width = max(len(m) for m in table["mutants"]) if table["mutants"] else 0
    for m in table["mutants"]:
        for n in table["scenarios"]:
            cell = table["cells"][m][n]
            if cell["state"] == NOT_RELEVANT:
                continue
            lines.append(f"  {m:{width}s}  {n:28s}  {describe(cell)}")
    left = survivors(table)
    lines.append(f"mutants killed: {len(table['mutants']) - len(left)} of {len(table['mutants'])}"
                 + (f"; SURVIVED: {', '.join(left)}" if left else ""))
    return "\n".join(lines) + "\n"
