"""The report of one run: its folder, summary.json and report.html.

  RUN/
    scenario.yaml, mission.yaml   what was flown (the scenario as run, the mission with overrides)
    store/                        the ground store (ground_recorder, over the ground link)
    truth.bag                     rosbag of /plant/truth (/plant/state every output.interval_s)
    cage.bag                      rosbag of /cage/status (the cage in the loop)
    truth.csv                     the plant's time series with the run totals (sim_bridge)
    bus.log                       every frame on the bus (bus_log, candump -L's format)
    clock.csv                     wall time -> simulated time (StepTick)
    plant_summary.json            sim_bridge's final summary
    summary.json                  each criterion: measured, expected, pass/fail; the run's facts
    report.html                   plots and the criteria table (self-contained)
    logs/                         every process's output
"""
import base64
import html
import io
import json
import time
from pathlib import Path

import numpy as np

DEG = np.pi / 180.0


class RunFolder:
    def __init__(self, path):
        self.path = Path(path)
        self.path.mkdir(parents=True, exist_ok=True)

    store = property(lambda self: self.path / "store")
    truth_bag = property(lambda self: self.path / "truth.bag")
    cage_bag = property(lambda self: self.path / "cage.bag")
    truth_csv = property(lambda self: self.path / "truth.csv")
    bus_log = property(lambda self: self.path / "bus.log")
    clock = property(lambda self: self.path / "clock.csv")
    plant_summary = property(lambda self: self.path / "plant_summary.json")
    summary = property(lambda self: self.path / "summary.json")
    html = property(lambda self: self.path / "report.html")


def write_summary(run, facts, verdicts):
    doc = dict(facts)
    doc["criteria"] = [v.as_dict() for v in verdicts]
    doc["passed"] = all(v.passed for v in verdicts) and facts.get("rig_ok", True) and not facts.get("cut_short")
    run.summary.write_text(json.dumps(doc, indent=2) + "\n")
    return doc


def _png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    import matplotlib.pyplot as plt
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


def _plots(ctx):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    tr = ctx.truth
    t_h = tr["time_s"] / 3600.0
    unit = "h" if tr["time_s"][-1] > 7200 else "s"
    tx = t_h if unit == "h" else tr["time_s"]
    out = []

    def panel(title, ylabel, series, log=False):
        fig, ax = plt.subplots(figsize=(7.5, 2.6))
        for x, y, label in series:
            ax.plot(x, y, label=label, lw=1)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(f"simulated time [{unit}]")
        ax.set_ylabel(ylabel)
        if log:
            ax.set_yscale("log")
        ax.grid(alpha=0.3)
        if len(series) > 1:
            ax.legend(fontsize=8)
        out.append((title, _png(fig)))

    panel("Altitude (truth)", "km", [(tx, tr["altitude_m"] / 1e3, "altitude")])
    w = np.vstack([tr[f"omega_body_{a}_rad_s"] for a in "xyz"]) / DEG
    panel("Angular rate (truth)", "deg/s", [(tx, w[i], f"omega_{a}") for i, a in enumerate("xyz")]
          + [(tx, np.linalg.norm(w, axis=0), "|omega|")])
    panel("Firing (truth): time fired so far", "s", [(tx, tr["firing_time_s"], "firing time")]
          + ([(tx, tr["firing_outside_cone_s"], "outside the cone")] if tr["firing_outside_cone_s"].any() else [])
          + ([(tx, tr["firing_not_full_sun_s"], "not in full sun")] if tr["firing_not_full_sun_s"].any() else []))
    panel("Power (truth)", "W", [(tx, tr["solar_array_power_w"], "solar array"),
                                  (tx, tr["shadow_fraction"] * max(1.0, tr["solar_array_power_w"].max()),
                                   "sigma (scaled)")]
          + ([(tx, tr["battery_power_w"], "into the battery")] if "battery_power_w" in tr else []))
    if "battery_state_of_charge" in tr:
        panel("Battery (truth)", "%", [(tx, 100.0 * tr["battery_state_of_charge"], "state of charge")]
              + ([(tx, tr["dups_power_limited_s"] / max(1.0, tr["time_s"][-1]) * 100.0,
                   "DuPS power-limited, % of time so far")] if tr["dups_power_limited_s"].any() else []))
    panel("Propellant (truth)", "kg", [(tx, tr["propellant_remaining_kg"], "remaining")])
    hp = ctx.telemetry.get("HkPropulsion")
    if hp and hp.t_s:
        tt = np.asarray(hp.t_s) / (3600.0 if unit == "h" else 1.0)
        panel("Propellant as fsw reports it (HkPropulsion, ground store)", "%", [(tt, hp.array("fuel_pct"), "fuel")])
    hw = ctx.telemetry.get("HkPower")
    if hw and hw.t_s:
        tt = np.asarray(hw.t_s) / (3600.0 if unit == "h" else 1.0)
        panel("Power as fsw reports it (HkPower, ground store)", "W or %",
              [(tt, hw.array("array_power_w"), "array [W]"), (tt, hw.array("propulsion_power_w"), "DuPS given [W]"),
               (tt, hw.array("battery_soc_pct"), "battery [%]")])
    t_m, modes = ctx.modes()
    if t_m.size:
        from .monitor import MODE_NAMES
        fig, ax = plt.subplots(figsize=(7.5, 2.2))
        ax.step(t_m / (3600.0 if unit == "h" else 1.0), modes, where="post")
        ax.set_yticks(sorted(set(int(m) for m in modes)))
        ax.set_yticklabels([MODE_NAMES.get(int(m), str(m)) for m in sorted(set(int(m) for m in modes))])
        ax.set_title("fsw mode (HkMode, ground store)", fontsize=10)
        ax.set_xlabel(f"simulated time [{unit}]")
        ax.grid(alpha=0.3)
        out.append(("fsw mode", _png(fig)))
    if ctx.cage is not None and len(ctx.cage["time_s"]):
        e = np.vstack([ctx.cage[f"error_{a}_t"] for a in "xyz"]) * 1e9
        ct = ctx.cage["time_s"] / (3600.0 if unit == "h" else 1.0)
        panel("Helmholtz cage tracking error (/cage/status)", "nT",
              [(ct, e[i], f"error_{a}") for i, a in enumerate("xyz")])
    return out


SLOT_NAMES = {0: "none", 1: "a", 2: "b"}


def _reported_builds(telemetry):
    """The distinct BuildInfo contents fsw sent (one, unless it restarted with another
    build), each with the simulated time it was first heard and how often."""
    s = telemetry.get("BuildInfo") if telemetry else None
    if not s or not s.t_s:
        return []
    out = {}
    v = s.values
    for i, t in enumerate(s.t_s):
        key = tuple(int(v[k][i]) for k in ("version_major", "version_minor", "version_patch", "commit_prefix",
                                           "build_id_prefix", "dirty", "slot", "boot_count"))
        first, count = out.get(key, (t, 0))
        out[key] = (first, count + 1)
    return [dict(zip(("major", "minor", "patch", "commit_prefix", "build_id_prefix", "dirty", "slot", "boot_count"),
                     key), first_t_s=first, frames=count) for key, (first, count) in out.items()]


def _hex_prefix(text, digits):
    if not isinstance(text, str) or len(text) < digits:
        return None
    try:
        return int(text[:digits], 16)
    except ValueError:
        return None


def build_header(doc, telemetry):
    """The report's build section: what the runner says flew (summary fsw_build) beside what
    fsw itself reported (BuildInfo in the ground store); a build-id prefix that differs is
    marked MISMATCH. Older summaries have no fsw_build: said so, never an error."""
    e = html.escape
    fb = doc.get("fsw_build")
    if isinstance(fb, dict):
        declared = (f"<tr><th>flown build</th><td>{e(str(fb.get('kind') or '-'))}"
                    + (f" <code>{e(str(fb['bundle']))}</code>" if fb.get("bundle") else "") + "</td></tr>"
                    f"<tr><th>version</th><td>{e(str(fb.get('version') or '-'))}</td></tr>"
                    f"<tr><th>commit</th><td><code>{e(str(fb.get('commit') or '-'))}</code></td></tr>"
                    f"<tr><th>build-id</th><td><code>{e(str(fb.get('build_id') or '-'))}</code></td></tr>")
    else:
        fb = {}
        declared = "<tr><th>flown build</th><td>not recorded (a summary from before fsw_build)</td></tr>"
    want_id = _hex_prefix(fb.get("build_id"), 6)
    want_commit = _hex_prefix(fb.get("commit"), 4)
    reported = _reported_builds(telemetry)
    rows = []
    for r in reported:
        if want_id is None:
            marks = ["build-id not compared: the flown build names none"]
        elif r["build_id_prefix"] != want_id:
            marks = [f"MISMATCH: build-id prefix {r['build_id_prefix']:06x} reported, {want_id:06x} flown"]
        else:
            marks = ["build-id prefix matches"]
        if want_commit is not None and r["commit_prefix"] != want_commit:
            marks.append(f"MISMATCH: commit prefix {r['commit_prefix']:04x} reported, {want_commit:04x} flown")
        cls = "mismatch" if any(m.startswith("MISMATCH") for m in marks) else "match"
        rows.append(f"<tr class='{cls}'><td>{r['major']}.{r['minor']}.{r['patch']}</td>"
                    f"<td><code>{r['commit_prefix']:04x}</code></td><td><code>{r['build_id_prefix']:06x}</code></td>"
                    f"<td>{'yes' if r['dirty'] else 'no'}</td><td>{SLOT_NAMES.get(r['slot'], r['slot'])}</td>"
                    f"<td>{r['boot_count']}</td><td>{r['first_t_s']:.1f} s, {r['frames']} frames</td>"
                    f"<td>{e('; '.join(marks))}</td></tr>")
    if rows:
        told = ("<table class='build'><tr><th>version</th><th>commit</th><th>build-id</th><th>dirty</th><th>slot</th>"
                "<th>boot count</th><th>first heard</th><th>check</th></tr>" + "".join(rows) + "</table>")
    else:
        told = "<p>fsw reported no BuildInfo (no frame in the ground store).</p>"
    return (f"<h2>Build</h2><table>{declared}</table>"
            f"<p>As fsw reported it (BuildInfo, ground store; prefixes of the commit and build-id):</p>{told}")


def write_html(run, ctx, doc):
    rows = []
    for v in doc["criteria"]:
        m = v["measured"]
        ms = "-" if m is None else (f"{m:.4g}" if isinstance(m, float) else str(m))
        rows.append(f"<tr class='{'pass' if v['passed'] else 'fail'}'><td>{html.escape(v['name'])}</td>"
                    f"<td>{ms} {html.escape(v['unit'])}</td><td>{html.escape(v['expected'])}</td>"
                    f"<td>{'PASS' if v['passed'] else 'FAIL'}</td><td>{html.escape(v['detail'])}</td></tr>")
    plots = "".join(f"<figure><img src='data:image/png;base64,{b}' alt='{html.escape(t)}'>"
                    f"<figcaption>{html.escape(t)}</figcaption></figure>" for t, b in _plots(ctx))
    facts = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>"
                    for k, v in doc.items() if k not in ("criteria",) and not isinstance(v, (dict, list)))
    verdict = "PASSED" if doc["passed"] else "FAILED"
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>{html.escape(doc['scenario'])}: {verdict}</title>
<style>body{{font-family:sans-serif;max-width:1000px;margin:2em auto}} table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:3px 8px;text-align:left;font-size:13px}} tr.pass td:nth-child(4){{color:#080;font-weight:bold}}
tr.fail td:nth-child(4){{color:#c00;font-weight:bold}} table.build tr.mismatch td:last-child{{color:#c00;font-weight:bold}} figure{{margin:1em 0}} h1 span.PASSED{{color:#080}} h1 span.FAILED{{color:#c00}}</style>
</head><body><h1>{html.escape(doc['scenario'])}: <span class="{verdict}">{verdict}</span></h1>
<p>{html.escape(doc.get('description', ''))}</p>
{build_header(doc, ctx.telemetry)}
<h2>Criteria</h2><table><tr><th>criterion</th><th>measured</th><th>expected</th><th>result</th><th>detail</th></tr>{''.join(rows)}</table>
<h2>Plots</h2>{plots}
<h2>Run</h2><table>{facts}</table>
<p>Files: store/ (ground store), truth.bag (rosbag), cage.bag (with the cage), truth.csv, bus.log (every frame, candump -L format), summary.json, logs/.
Written {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}.</p></body></html>"""
    run.html.write_text(page)
