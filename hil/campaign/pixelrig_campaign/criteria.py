"""Pass criteria: checks over the recorded telemetry and the plant's truth. A scenario lists
them (`criteria:` in config/scenarios/*.yaml), each `{name, check, ...parameters}`; every
check returns what it measured, what was expected, and pass or fail. The checks and their
parameters are documented in hil/campaign/README.md ("Criteria")."""
import json
import math
import subprocess
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from . import ground_track

DEG = math.pi / 180.0
G0 = 9.80665


class CriterionError(ValueError):
    """A criterion that cannot be evaluated as written (names the criterion and field)."""


class NothingToJudge(Exception):
    """The run gave a check nothing to decide on (an empty window, a 0/0 fraction, a series
    the ground never received). judge() turns it into a failure whose detail starts
    "nothing to judge: ": silence must never pass as "nothing went wrong"."""


@dataclass
class Verdict:
    name: str
    check: str
    measured: float
    expected: str
    unit: str
    passed: bool
    detail: str = ""

    def as_dict(self):
        d = asdict(self)
        if isinstance(d["measured"], float) and not math.isfinite(d["measured"]):
            d["measured"] = None
        return d


class Context:
    """What the checks read: truth columns, telemetry series, the plant's summary, the mission."""

    def __init__(self, truth, telemetry, plant_summary, mission, scenario, run_path, programs, cage=None):
        self.truth = truth
        self.telemetry = telemetry
        self.plant_summary = plant_summary
        self.mission = mission
        self.scenario = scenario
        self.run_path = Path(run_path)
        self.programs = programs
        self.cage = cage
        self._averaged = None

    def column(self, name):
        if name not in self.truth:
            raise CriterionError(f"the truth has no column '{name}' (columns: {', '.join(self.truth)})")
        return self.truth[name]

    @property
    def t(self):
        return self.truth["time_s"]

    def rate_deg_s(self):
        w = np.vstack([self.truth[f"omega_body_{a}_rad_s"] for a in "xyz"])
        return np.linalg.norm(w, axis=0) / DEG

    def modes(self):
        """(times, mode numbers) from HkMode."""
        s = self.telemetry.get("HkMode")
        if s is None or not s.t_s:
            return np.zeros(0), np.zeros(0)
        return np.asarray(s.t_s), s.array("mode")

    def averaged_model(self):
        """The averaged (semi-analytical) model at the run's start: plant_lifetime over a few
        hours on this run's mission file -> (firing fraction, mean effective thrust [N])."""
        if self._averaged is None:
            csv = self.run_path / "averaged_model.csv"
            r = subprocess.run([str(self.programs["plant_lifetime"]), "--mission", str(self.run_path / "mission.yaml"),
                                "--years", "0.001", "--csv", str(csv), "--quiet"], capture_output=True, text=True)
            if r.returncode != 0:
                raise CriterionError(f"plant_lifetime failed: {r.stderr.strip()[-300:]}")
            rows = np.genfromtxt(csv, names=True, delimiter=",")
            first = np.atleast_1d(rows)[0]
            self._averaged = (float(first["firing_fraction"]), float(first["mean_effective_thrust_un"]) * 1e-6)
        return self._averaged


def _p(c, key, default=None, kind=float):
    if key not in c:
        if default is None:
            raise CriterionError(f"criterion '{c.get('name')}': {key}: missing")
        return default
    try:
        return kind(c[key])
    except (TypeError, ValueError):
        raise CriterionError(f"criterion '{c.get('name')}': {key}: {c[key]!r} is not a {kind.__name__}") from None


def _sample_spacing_s(t):
    """The truth's row spacing (output.interval_s): how far a window's edge may lie from a row."""
    return float(np.median(np.diff(t))) if len(t) > 1 else 0.0


def _window(ctx, c):
    """The truth rows of the criterion's [from_s, to_s] (default: the whole run). A window the
    run does not cover, or one with fewer than two rows, leaves nothing to judge."""
    t = ctx.t
    if len(t) < 2:
        raise NothingToJudge(f"the truth has {len(t)} row(s)")
    lo = _p(c, "from_s", float(t[0]))
    hi = _p(c, "to_s", float(t[-1]))
    slack = _sample_spacing_s(t) + 1e-9
    if lo < t[0] - slack or hi > t[-1] + slack:
        raise NothingToJudge(f"the run's truth covers [{t[0]:g}, {t[-1]:g}] s, not the window [{lo:g}, {hi:g}] s")
    m = (t >= lo - 1e-9) & (t <= hi + 1e-9)
    if m.sum() < 2:
        raise NothingToJudge(f"fewer than two truth rows in [{lo:g}, {hi:g}] s")
    return m


def _final(ctx, column):
    """A run total's value at the end of the run (a total that was never written is nothing)."""
    v = ctx.column(column)
    if len(v) == 0 or not np.isfinite(v[-1]):
        raise NothingToJudge(f"{column} has no value at the end of the run")
    return float(v[-1])


def _series(ctx, frame, signal=None):
    """A telemetry series as the ground received it; a frame (or signal) never received is
    nothing to judge, never a zero."""
    s = ctx.telemetry.get(frame)
    if s is None or not s.t_s:
        raise NothingToJudge(f"no {frame} in the ground store")
    if signal is not None and len(s.array(signal)) == 0:
        raise NothingToJudge(f"{frame} in the ground store has no signal '{signal}'")
    return s


def _mode_number(c, mode):
    from .monitor import MODE_NAMES
    number = {v: k for k, v in MODE_NAMES.items()}.get(mode)
    if number is None:
        raise CriterionError(f"criterion '{c['name']}': mode: '{mode}' is not one of {', '.join(MODE_NAMES.values())}")
    return number


def _mode_name(number):
    from .monitor import MODE_NAMES
    return MODE_NAMES.get(int(number), str(number))


def _modes(ctx):
    """(times, mode numbers) of fsw's HkMode reports, as the ground received them."""
    s = _series(ctx, "HkMode", "mode")
    return np.asarray(s.t_s, dtype=float), s.array("mode")


def _sent_times(ctx):
    """When fsw sent each HkMode, on the run's clock: its own uptime_s (whole seconds of the
    stepped clock) shifted by the smallest receive delay. Receive times carry the downlink's
    latency, which bunches reports under load (a 6.6 s gap at 5x real time, every report
    there, seed 20141208 of cubedealps_1f); uptime_s shows a report that never came. Receive
    times where the reports carry no uptime. Each boot of fsw (uptime going back: a restart,
    campaign.rig_faults) has its own shift: its uptime counts from its own start."""
    s = _series(ctx, "HkMode", "mode")
    received = np.asarray(s.t_s, dtype=float)
    uptime = s.array("uptime_s")
    if len(uptime) != len(received):
        return received
    boot = np.concatenate(([0], np.cumsum(np.diff(uptime) < 0)))
    sent = np.empty_like(received)
    for b in np.unique(boot):
        mine = boot == b
        sent[mine] = uptime[mine] + float(np.min(received[mine] - uptime[mine]))
    return sent


def _kept(ctx, number, since_s, until_s, max_silence_s):
    """Why fsw did not keep mode `number` over [since_s, until_s] by its HkMode reports, or
    None if it did. Silence counts against it: a report that never came (fsw stopped, the
    downlink died) cannot show the mode was kept."""
    t, modes = _modes(ctx)
    span = (t >= since_s - 1e-9) & (t <= until_s + 1e-9)
    left = span & (modes != number)
    if left.any():
        i = np.nonzero(left)[0][0]
        return f"left for {_mode_name(modes[i])} at t = {t[i]:.1f} s"
    sent = np.sort(_sent_times(ctx))
    inside = sent[(sent > since_s) & (sent < until_s)]
    reports = np.concatenate(([since_s], inside, [until_s]))
    gaps = np.diff(reports)
    if gaps.size and gaps.max() > max_silence_s:
        i = int(np.argmax(gaps))
        return f"no HkMode for {gaps[i]:.1f} s from t = {reports[i]:.1f} s (more than {max_silence_s:g} s of silence)"
    return None


# --- checks ---------------------------------------------------------------------------

def rate_below(ctx, c):
    """|omega| (truth) below threshold_deg_s by by_s, and kept there to the end."""
    thr = _p(c, "threshold_deg_s")
    m = _window(ctx, {"name": c.get("name")})
    t = ctx.t[m]
    by = _p(c, "by_s", float(t[-1]))
    if by > t[-1] + _sample_spacing_s(t):
        raise NothingToJudge(f"the run ends at {t[-1]:g} s, before by_s = {by:g} s")
    rate = ctx.rate_deg_s()
    below = np.nonzero(rate < thr)[0]
    if below.size == 0:
        return rate.min(), f"< {thr:g} by {by:g} s and kept", "deg/s", False, \
            f"never below {thr:g} deg/s (lowest {rate.min():.2f} deg/s)"
    # the first instant after which it stays below
    above = np.nonzero(rate >= thr)[0]
    settle = 0 if above.size == 0 else above[-1] + 1
    if settle >= rate.size:
        return rate[-1], f"< {thr:g} by {by:g} s and kept", "deg/s", False, \
            f"first below at {ctx.t[below[0]]:.0f} s but above again at the end ({rate[-1]:.2f} deg/s)"
    t_settle = float(ctx.t[settle])
    worst = float(rate[settle:].max())
    ok = t_settle <= by
    return worst, f"< {thr:g} from {by:g} s on", "deg/s", ok, \
        f"below {thr:g} deg/s for good from t = {t_settle:.0f} s ({t_settle / 3600:.1f} h); max after that {worst:.2f} deg/s"


def rate_drop(ctx, c):
    """Mean |omega| over the last window_s lower than over the first by at least min_drop_deg_s
    (two windows that overlap would compare the run with itself)."""
    w = _p(c, "window_s", 60.0)
    m = _window(ctx, {"name": c.get("name")})
    t = ctx.t[m]
    if t[-1] - t[0] < 2 * w:
        raise NothingToJudge(f"the run's {t[-1] - t[0]:g} s is shorter than two windows of {w:g} s")
    rate = ctx.rate_deg_s()
    first = rate[t <= t[0] + w].mean()
    last = rate[t >= t[-1] - w].mean()
    need = _p(c, "min_drop_deg_s")
    drop = first - last
    return drop, f">= {need:g}", "deg/s", drop >= need, f"mean rate {first:.3f} deg/s in the first {w:g} s, {last:.3f} in the last"


def total_at_most(ctx, c):
    """A run total of the truth (a *_s / *_kg column) at its end is at most max."""
    col = _p(c, "column", kind=str)
    mx = _p(c, "max")
    v = _final(ctx, col)
    return v, f"<= {mx:g}", c.get("unit", ""), v <= mx, f"{col} at the end of the run"


def total_at_least(ctx, c):
    col = _p(c, "column", kind=str)
    mn = _p(c, "min")
    v = _final(ctx, col)
    return v, f">= {mn:g}", c.get("unit", ""), v >= mn, f"{col} at the end of the run"


def truth_min_at_most(ctx, c):
    """The smallest value of a truth column is at most max: the run went where the check
    means something (e.g. shadow_fraction < 1: a shadow was crossed)."""
    col = _p(c, "column", kind=str)
    mx = _p(c, "max")
    values = ctx.column(col)
    if not np.isfinite(values).any():
        raise NothingToJudge(f"{col} was never sampled")
    v = float(np.nanmin(values))
    return v, f"<= {mx:g}", c.get("unit", ""), v <= mx, f"lowest {col} of the run"


def truth_min_at_least(ctx, c):
    """The smallest value of a truth column over the window is at least min (e.g. the
    battery's state of charge never below the reserve)."""
    col = _p(c, "column", kind=str)
    mn = _p(c, "min")
    m = _window(ctx, c)
    values = ctx.column(col)[m]
    if not np.isfinite(values).any():
        raise NothingToJudge(f"{col} was never sampled")
    i = int(np.nanargmin(values))
    v = float(values[i])
    return v, f">= {mn:g}", c.get("unit", ""), v >= mn, f"lowest {col} at t = {ctx.t[m][i]:.0f} s"


def fraction_at_most(ctx, c):
    """column / of_column at the end of the run is at most max; with no `of` at all (0/0)
    there is nothing to judge (e.g. no firing outside the cone because nothing fired)."""
    col, of = _p(c, "column", kind=str), _p(c, "of", kind=str)
    a, b = _final(ctx, col), _final(ctx, of)
    mx = _p(c, "max")
    if b <= 0:
        raise NothingToJudge(f"{of} is {b:g} at the end of the run ({col} {a:g} of it: 0/0)")
    v = a / b
    return v, f"<= {mx:g}", "", v <= mx, f"{col} {a:.1f} of {of} {b:.1f}"


def _relative_error(measured, predicted, c):
    """measured/predicted - 1 against the scenario's tolerance: |error - expected_error| <=
    rel_tolerance. expected_error is the mean error the scenario's own seeds measured (its
    geometry is one tumble, the averaged model's is every orientation), stated in the file."""
    tol = _p(c, "rel_tolerance")
    centre = _p(c, "expected_error", 0.0)
    err = measured / predicted - 1.0
    expected = f"error {centre * 100:+.1f} +- {tol * 100:g} %" if centre else f"+- {tol * 100:g} %"
    return err, expected, abs(err - centre) <= tol


def firing_fraction_vs_averaged(ctx, c):
    """Fraction of time firing (truth) against the averaged model's tau_t(alpha(h)) at the
    run's altitude (docs/physics.md section 1), within rel_tolerance of expected_error."""
    pred, _ = ctx.averaged_model()
    if pred <= 0:
        raise NothingToJudge(f"the averaged model predicts no firing (tau_t = {pred:g})")
    m = _window(ctx, c)
    t = ctx.t[m]
    fired = ctx.column("firing_time_s")[m]
    measured = (fired[-1] - fired[0]) / (t[-1] - t[0])
    err, expected, ok = _relative_error(measured, pred, c)
    return measured, f"{pred:.4f}: {expected}", "", ok, \
        f"averaged model tau_t = {pred:.4f}; measured/predicted - 1 = {err * 100:+.1f} %"


def along_track_impulse_vs_averaged(ctx, c):
    """Impulse against the velocity (truth) against T_eff * t of the averaged model, within
    rel_tolerance of expected_error."""
    _, t_eff = ctx.averaged_model()
    m = _window(ctx, c)
    t = ctx.t[m]
    imp = ctx.column("impulse_along_track_n_s")[m]
    braking = -(imp[-1] - imp[0])
    pred = t_eff * (t[-1] - t[0])
    if pred <= 0:
        raise NothingToJudge(f"the averaged model predicts no thrust (T_eff = {t_eff:g} N)")
    err, expected, ok = _relative_error(braking, pred, c)
    return braking, f"{pred:.4g} N s: {expected}", "N s", ok, \
        f"T_eff = {t_eff * 1e6:.3f} uN over {t[-1] - t[0]:.0f} s; measured/predicted - 1 = {err * 100:+.1f} %"


def face_share(ctx, c):
    """2-F: face 1's share of the firing (truth: the quadrant each face fired in the sampled
    step, vat_active_quadrant_face1/2; 0..3 a quadrant, anything else none) within
    tolerance of expected. Sampled instants estimate time shares without bias: both faces
    are sampled at the same instants, and in 2-F they never fire together (their cups face
    opposite ways), so a build that fires one face only gives 1 or 0."""
    expected = _p(c, "expected", 0.5)
    tol = _p(c, "tolerance")
    m = _window(ctx, c)
    fired = [np.isin(ctx.column(f"vat_active_quadrant_face{k}")[m], (0, 1, 2, 3)) for k in (1, 2)]
    n1, n2 = int(fired[0].sum()), int(fired[1].sum())
    if n1 + n2 == 0:
        raise NothingToJudge("neither face fired at any sampled instant")
    share = n1 / (n1 + n2)
    return share, f"{expected:g} +- {tol:g}", "", abs(share - expected) <= tol, \
        f"face 1 fired at {n1}, face 2 at {n2} of {int(m.sum())} sampled instants"


def _telecommand_index(ctx, c, name, hostile=None):
    """Index (0, 1, ...) in the scenario's order, which is the order the runner numbers them
    1, 2, ..., of the first telecommand named `name` scheduled at or after after_s (and
    hostile -- forged or replayed -- or genuine, when asked); CriterionError when the
    scenario sends none."""
    tcs = ctx.scenario.telecommands if ctx.scenario else []
    not_before = _p(c, "after_s", 0.0)
    index = next((i for i, t in enumerate(tcs) if t.command == name and t.at_s >= not_before - 1e-9
                  and (hostile is None or t.hostile == hostile)), None)
    if index is None:
        kind = {None: "", True: "forged or replayed ", False: "genuine "}[hostile]
        raise CriterionError(f"criterion '{c['name']}': the scenario sends no {kind}'{name}' "
                             f"at or after {not_before:g} s (it sends: "
                             f"{', '.join(t.describe() for t in tcs) or 'nothing'})")
    return index


def _acks_of(ctx, sequence):
    """[(time, result number)] of fsw's TcAcks for one telecommand sequence."""
    acks = _series(ctx, "TcAck", "result")
    return [(float(t), int(r)) for t, seq, r in zip(acks.t_s, acks.array("sequence"), acks.array("result"))
            if int(seq) == sequence]


def _telecommand_accepted_s(ctx, c):
    """Simulated time of fsw's TcAck accepting the scenario's first genuine (not forged)
    telecommand named after_telecommand scheduled at or after after_s, or None. Uplink
    latency is wall-clock time (DDS, the ground link): at 25x real time 0.4 s of it is 10
    simulated seconds, so a reaction judged from the command's scheduled at_s would judge
    the host's load, not fsw."""
    index = _telecommand_index(ctx, c, _p(c, "after_telecommand", kind=str), hostile=False)
    return next((t for t, result in _acks_of(ctx, index + 1) if result == 0), None)


def mode_reached(ctx, c):
    """fsw reports mode (HkMode) within within_s after after_s (or after fsw accepted the
    telecommand after_telecommand), and keeps it, reporting at least every max_silence_s,
    until until_s: by default the end of the run."""
    mode = _p(c, "mode", kind=str)
    number = _mode_number(c, mode)
    after = _p(c, "after_s", 0.0)
    within = _p(c, "within_s")
    until = _p(c, "until_s", float(ctx.t[-1]))
    silence = _p(c, "max_silence_s", 5.0)
    expected = f"<= {within:g}, then {mode} to {until:g} s"
    if "after_telecommand" in c:
        accepted = _telecommand_accepted_s(ctx, c)
        if accepted is None:
            return math.inf, expected, "s", False, \
                f"fsw never accepted the {c['after_telecommand']} telecommand (no TcAck for it)"
        after = accepted
    t, modes = _modes(ctx)
    hit = np.nonzero((t >= after) & (modes == number))[0]
    if hit.size == 0:
        seen = sorted({_mode_name(x) for x in modes[t >= after]})
        return math.inf, expected, "s", False, \
            f"never reported after {after:g} s (modes seen: {', '.join(seen) or 'no HkMode after it'})"
    reached = float(t[hit[0]])
    delay = reached - after
    detail = f"{mode} reported at t = {reached:.1f} s"
    if "after_telecommand" in c:
        detail += f", {c['after_telecommand']} accepted at t = {after:.1f} s"
    why_not = _kept(ctx, number, reached, until, silence)
    detail += f", but {why_not}" if why_not else f", kept to t = {until:.1f} s"
    return delay, expected, "s", delay <= within and why_not is None, detail


def no_firing_after_mode(ctx, c):
    """Once fsw reports mode (after after_s), the truth's firing time does not grow (grace_s
    for the commands already in flight and the thrusters' dead-man)."""
    mode = _p(c, "mode", kind=str)
    number = _mode_number(c, mode)
    after = _p(c, "after_s", 0.0)
    grace = _p(c, "grace_s", 1.0)
    t, modes = _modes(ctx)
    hit = np.nonzero((t >= after) & (modes == number))[0]
    if hit.size == 0:
        return math.inf, f"no firing once {mode}", "s", False, f"fsw never reported {mode} after {after:g} s"
    t0 = float(t[hit[0]]) + grace
    t1 = _p(c, "until_s", float(ctx.t[-1]))
    m = (ctx.t >= t0) & (ctx.t <= t1)
    if m.sum() < 2:
        raise NothingToJudge(f"fewer than two truth rows in [{t0:.1f}, {t1:.1f}] s, after {mode} was reported")
    ft = ctx.column("firing_time_s")[m]
    grew = float(ft[-1] - ft[0])
    return grew, "0", "s", grew <= 0.0, \
        f"{mode} from t = {t[hit[0]]:.1f} s; time fired in [{t0:.1f}, {t1:.1f}] s: {grew:.2f} s"


def telecommand_refused(ctx, c):
    """fsw refuses the scenario's forged or replayed telecommand `command` (the first at or
    after after_s): its TcAck has result (default BadMac; a replay's is Replayed) and none
    accepts it, and fsw keeps the mode it reported before the command, reporting at least
    every max_silence_s, until until_s (default: the end of the run). A replay carries the
    sequence of the command it replays: only the answers from its own time on are its."""
    from .monitor import TC_RESULTS
    name = _p(c, "command", kind=str)
    index = _telecommand_index(ctx, c, name, hostile=True)
    spec = ctx.scenario.telecommands[index]
    want = _p(c, "result", "Replayed" if spec.replay else "BadMac", kind=str)
    number = {v: k for k, v in TC_RESULTS.items()}.get(want)
    if number is None:
        raise CriterionError(f"criterion '{c['name']}': result: '{want}' is not one of {', '.join(TC_RESULTS.values())}")
    from .scenario import sequence_of
    sequence = sequence_of(ctx.scenario.telecommands, index)
    what = f"the {'replayed' if spec.replay else 'forged'} {name} (sequence {sequence})"
    sent_at = spec.at_s
    until = _p(c, "until_s", float(ctx.t[-1]))
    expected = f"{want}, mode kept to {until:g} s"
    acks = [(t, r) for t, r in _acks_of(ctx, sequence) if t >= sent_at]
    if not acks:
        return math.inf, expected, "s", False, f"no TcAck for {what}"
    results = sorted({TC_RESULTS.get(r, str(r)) for _, r in acks})
    answered = acks[0][0]
    if any(r == 0 for _, r in acks) or not any(r == number for _, r in acks):
        return answered - sent_at, expected, "s", False, f"{what} was answered {', '.join(results)}"
    t, modes = _modes(ctx)
    before = np.nonzero(t <= sent_at)[0]
    if before.size == 0:
        raise NothingToJudge(f"no HkMode before {what} at {sent_at:g} s")
    held = modes[before[-1]]
    why_not = _kept(ctx, held, sent_at, until, _p(c, "max_silence_s", 5.0))
    detail = f"{what} answered {', '.join(results)} at t = {answered:.1f} s; " \
             f"{_mode_name(held)} " + (why_not if why_not else f"kept to t = {until:.1f} s")
    return answered - sent_at, expected, "s", why_not is None, detail


def rig_faults_survived(ctx, c):
    """Every rig fault of the scenario (campaign.rig_faults) was injected, its part came back,
    and the loop went on: the plant stepped past the step it was killed in, within
    max_recover_s of wall time of the kill. With max_safe_s (a cage_node fault, against the
    bench): every supply cage_node was driving was at zero with its output open, by its own
    watchdog, within max_safe_s of the kill. The value is the slowest recovery [s of wall
    time]; the runner's record of them is rig_faults.json in the run folder."""
    planned = getattr(ctx.scenario, "rig_faults", None) or []
    if not planned:
        raise CriterionError(f"criterion '{c['name']}': the scenario has no campaign.rig_faults to judge")
    path = ctx.run_path / "rig_faults.json"
    done = json.loads(path.read_text()) if path.exists() else []
    limit = _p(c, "max_recover_s")
    safe_limit = _p(c, "max_safe_s", math.nan)
    expected = f"{len(planned)} of {len(planned)}, each <= {limit:g}" + (
        f", cage safe <= {safe_limit:g} s" if math.isfinite(safe_limit) else "")
    missing = [f.describe() for f in planned[len(done):]]
    failed = [d for d in done if d.get("recovered_wall_s") is None]
    slowest = max((d["recovered_wall_s"] for d in done if d.get("recovered_wall_s") is not None), default=math.inf)

    def safe_text(d):
        if d["part"] != "cage_node":
            return ""
        if d.get("safe_wall_s") is None:
            return f", supplies not seen safe ({d.get('safe_why', 'no record')})"
        return f", {d['supplies_made_safe']} supplies safe in {d['safe_wall_s']:.2f} s"
    figures = "; ".join(f"{d['part']} at t = {d['killed_at_s']:.1f} s (step {d['killed_at_step']}): "
                        + (f"back in {d['recovered_wall_s']:.2f} s" if d.get("recovered_wall_s") is not None
                           else f"not back ({d.get('why', 'no recovery seen')})") + safe_text(d) for d in done)
    if missing:
        return math.inf, expected, "s", False, f"not injected: {', '.join(missing)}" + (f"; {figures}" if figures else "")
    if failed or not done:
        return math.inf, expected, "s", False, figures or "nothing injected"
    unsafe = []
    if math.isfinite(safe_limit):
        cage = [d for d in done if d["part"] == "cage_node"]
        if not cage:
            raise CriterionError(f"criterion '{c['name']}': max_safe_s: the scenario kills no cage_node")
        unsafe = [d for d in cage if d.get("safe_wall_s") is None or d["safe_wall_s"] > safe_limit]
    return slowest, expected, "s", slowest <= limit and not unsafe, figures


def cage_error_at_most(ctx, c):
    """The cage's field error |measured - target| (/cage/status, cage.bag) over [from_s,
    to_s] of the run: its percentile-th percentile (default 100: the largest) is at most
    max_nt [nT]."""
    if ctx.cage is None or len(ctx.cage["time_s"]) < 2:
        raise NothingToJudge("no /cage/status in cage.bag")
    t = np.asarray(ctx.cage["time_s"], dtype=float)
    lo, hi = _p(c, "from_s", float(t[0])), _p(c, "to_s", float(t[-1]))
    m = (t >= lo - 1e-9) & (t <= hi + 1e-9)
    if m.sum() < 2:
        raise NothingToJudge(f"fewer than two /cage/status samples in [{lo:g}, {hi:g}] s "
                             f"(the bag covers [{t[0]:g}, {t[-1]:g}] s)")
    if hi > t[-1] + 1.0:   # the end of the window the bag never reached cannot fail it
        raise NothingToJudge(f"the cage's status ends at {t[-1]:g} s, before the window's end {hi:g} s")
    e = np.linalg.norm(np.vstack([ctx.cage[f"error_{a}_t"][m] for a in "xyz"]), axis=0) * 1e9
    q = _p(c, "percentile", 100.0)
    v = float(np.percentile(e, q))
    mx = _p(c, "max_nt")
    return v, f"<= {mx:g}", "nT", v <= mx, (f"p{q:g} of |error| over {int(m.sum())} status samples in "
                                             f"[{lo:g}, {hi:g}] s; largest {e.max():.0f} nT at t = "
                                             f"{t[m][int(np.argmax(e))]:.1f} s")


def telemetry_at_least(ctx, c):
    """The largest value of a telemetry signal (Frame.signal) is at least min."""
    frame, signal = _p(c, "signal", kind=str).split(".")
    v = float(_series(ctx, frame, signal).array(signal).max())
    mn = _p(c, "min")
    return v, f">= {mn:g}", "", v >= mn, f"{frame}.{signal} (ground store, downlink)"


def telemetry_at_most(ctx, c):
    """The largest value of a telemetry signal (Frame.signal) over [from_s, to_s] (the whole
    store by default) is at most max: a counter that must stay 0, a limit never crossed. A
    window without a sample of the signal is nothing to judge, never a pass."""
    frame, signal = _p(c, "signal", kind=str).split(".")
    s = _series(ctx, frame, signal)
    t, v = np.asarray(s.t_s), s.array(signal)
    lo, hi = _p(c, "from_s", -math.inf), _p(c, "to_s", math.inf)
    inside = (t >= lo) & (t <= hi)
    if not inside.any():
        raise NothingToJudge(f"no {frame}.{signal} sample in [{lo:g}, {hi:g}] s ({len(t)} outside it)")
    worst = float(v[inside].max())
    mx = _p(c, "max")
    window = f" in [{lo:g}, {hi:g}] s" if (math.isfinite(lo) or math.isfinite(hi)) else ""
    return worst, f"<= {mx:g}", "", worst <= mx, f"{frame}.{signal}{window}, {int(inside.sum())} samples (ground store, downlink)"


def event_reported(ctx, c):
    """fsw reported the named event (firmware/fsw/telemetry/events.def) in [after_s, until_s]:
    at least min times (count: events), or with arguments summing to at least min (count:
    argument_sum, for the events that report a count since the last one, as TickRejected)."""
    from .rig import RigError
    from .verify_target import event_ids
    name = _p(c, "event", kind=str)
    try:
        (event_id,) = event_ids([name])
    except RigError as e:
        raise CriterionError(f"criterion '{c['name']}': event: {e}") from None
    count = _p(c, "count", "events", kind=str)
    if count not in ("events", "argument_sum"):
        raise CriterionError(f"criterion '{c['name']}': count: must be events or argument_sum, got {count!r}")
    after, until = _p(c, "after_s", 0.0), _p(c, "until_s", math.inf)
    s = _series(ctx, "Event", "event_id")
    t, ids, args = np.asarray(s.t_s), s.array("event_id"), s.array("argument")
    mine = (ids == event_id) & (t >= after) & (t <= until)
    v = float(mine.sum()) if count == "events" else float(args[mine].sum())
    mn = _p(c, "min")
    what = "events" if count == "events" else "summed arguments"
    window = f" in [{after:g}, {until:g}] s" if (after > 0 or math.isfinite(until)) else ""
    return v, f">= {mn:g}", "", v >= mn, f"{name} {what}{window} (ground store, Event frames)"


def plant_counter_at_least(ctx, c):
    """A count of sim_bridge's final summary (frames.sent, sensor_faults.gyro.dropped, ...)."""
    path = _p(c, "counter", kind=str)
    v = ctx.plant_summary
    for k in path.split("."):
        if not isinstance(v, dict) or k not in v:
            raise CriterionError(f"criterion '{c['name']}': counter: sim_bridge's summary has no '{path}'")
        v = v[k]
    mn = _p(c, "min")
    return float(v), f">= {mn:g}", "", float(v) >= mn, f"sim_bridge summary {path}"


def propellant_vs_burn(ctx, c):
    """Propellant used (truth) against the firing time at the thruster's flows: anode
    T/(g0 Isp) and the cathode's xenon (docs/physics.md section 3), within rel_tolerance."""
    hall = ctx.mission["actuators"]["hall_thruster"]
    thrust = float(_resolve(ctx.mission, hall["thrust_mn"])) * 1e-3
    isp = float(_resolve(ctx.mission, hall["specific_impulse_s"]))
    g0 = float(_resolve(ctx.mission, hall.get("standard_gravity_m_s2", G0)))
    cathode = float(_resolve(ctx.mission, hall["cathode_flow_kg_s"]))
    tol = _p(c, "rel_tolerance")
    burn = _final(ctx, "firing_time_s")
    used = _final(ctx, "propellant_used_kg")
    if burn <= 0:
        raise NothingToJudge("the thruster never fired: no burn to check the propellant against")
    pred = burn * (thrust / (g0 * isp) + cathode)
    err = used / pred - 1.0
    return used, f"{pred:.6g} kg +- {tol * 100:g} %", "kg", abs(err) <= tol, \
        f"{burn:.0f} s of burn at {thrust * 1e3:g} mN, Isp {isp:g} s, cathode {cathode:g} kg/s; error {err * 100:+.3f} %"


def altitude_band(ctx, c):
    """The altitude (truth) stays within [min_km, max_km] over the window."""
    m = _window(ctx, c)
    h = ctx.column("altitude_m")[m] / 1e3
    lo, hi = _p(c, "min_km"), _p(c, "max_km")
    ok = h.min() >= lo and h.max() <= hi
    worst = h.min() if abs(h.min() - lo) < abs(hi - h.max()) else h.max()
    return float(worst), f"[{lo:g}, {hi:g}]", "km", bool(ok), f"altitude {h.min():.2f} .. {h.max():.2f} km"


def mean_altitude_held(ctx, c):
    """The orbit-mean altitude (truth: the mean over each whole orbit period, sliding by a
    row) stays within max_change_km of the first orbit's. Averaging over an orbit removes
    the geodetic altitude's swing with latitude (the Earth's flattening: ~13 km at 51.6 deg)
    and J2's twice-an-orbit ripple, which are no change of the orbit; drag is."""
    m = _window(ctx, c)
    t, h = ctx.t[m], ctx.column("altitude_m")[m] / 1e3
    period = ctx.scenario.orbit_period_s      # of the scenario's initial orbit
    rows = int(round(period / _sample_spacing_s(t)))
    if len(t) <= rows:
        raise NothingToJudge(f"the window is {t[-1] - t[0]:.0f} s: not one whole orbit of {period:.0f} s "
                             "to average over")
    cum = np.concatenate([[0.0], np.cumsum(h)])
    means = (cum[rows:] - cum[:-rows]) / rows
    change = means - means[0]
    worst = float(change[np.argmax(np.abs(change))])
    mx = _p(c, "max_change_km")
    return worst, f"|change| <= {mx:g}", "km", abs(worst) <= mx, \
        f"orbit-mean altitude {means[0]:.2f} km over the first orbit, {means.min():.2f} .. {means.max():.2f} km " \
        f"over the {len(means)} orbit windows; last {means[-1]:.2f} km"


def _rotation_matrices(q):
    """Body -> ECI rotation matrices of unit quaternions q (4 x N, scalar first)."""
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _nadir_axes(truth):
    """HexSat's Nadir frame (x along track, z to zenith, y = z x x; ECI, 3 x N each) and the
    body -> ECI matrices (3 x 3 x N), from the truth's r, v, q."""
    r = np.vstack([truth[f"position_eci_{a}_m"] for a in "xyz"])
    v = np.vstack([truth[f"velocity_eci_{a}_m_s"] for a in "xyz"])
    q = np.vstack([truth[f"q_ib_{c}"] for c in "wxyz"])
    z = r / np.linalg.norm(r, axis=0)
    x = v - (v * z).sum(axis=0) * z
    x /= np.linalg.norm(x, axis=0)
    y = np.cross(z.T, x.T).T
    return x, y, z, _rotation_matrices(q)


def _angle_of_trace_deg(tr):
    return np.degrees(np.arccos(np.clip((tr - 1) / 2, -1, 1)))


def nadir_attitude_error_deg(truth):
    """Angle between the body and HexSat's Nadir attitude (firmware/algorithms/hexsat_attitude:
    body x along track, z to zenith, y along the orbit normal), from the truth's r, v, q."""
    x, y, z, rb = _nadir_axes(truth)
    # trace(R_ref^T R_body) = sum over the columns of the reference's axes . the body's
    tr = (x * rb[:, 0, :]).sum(axis=0) + (y * rb[:, 1, :]).sum(axis=0) + (z * rb[:, 2, :]).sum(axis=0)
    return _angle_of_trace_deg(tr)


def nadir_error_any_side_aft_deg(truth):
    """The attitude error against the nearest of the six Nadir attitudes that differ by a
    60 deg yaw about body z: the hexagon is the same plate with another side aft, and wear
    levelling (firmware/fsw/wear_levelling) flies each of them in turn."""
    x, y, z, rb = _nadir_axes(truth)
    # M = R_ref^T R_body; trace(Rz(psi)^T M) = cos psi (M00 + M11) + sin psi (M10 - M01) + M22
    dot = lambda a, col: (a * rb[:, col, :]).sum(axis=0)  # noqa: E731
    m00, m11, m22 = dot(x, 0), dot(y, 1), dot(z, 2)
    m10, m01 = dot(y, 0), dot(x, 1)
    best = np.full(m00.shape, -np.inf)
    for k in range(6):
        psi = math.radians(60.0 * k)
        best = np.maximum(best, math.cos(psi) * (m00 + m11) + math.sin(psi) * (m10 - m01) + m22)
    return _angle_of_trace_deg(best)


def nadir_tilt_deg(truth):
    """Angle of body z (the plate's normal) from the zenith: the part of the Nadir error a
    yaw turn leaves alone."""
    _, _, z, rb = _nadir_axes(truth)
    return np.degrees(np.arccos(np.clip((z * rb[:, 2, :]).sum(axis=0), -1, 1)))


def _held_at(ctx, frame, signal, t):
    """A telemetry signal sample-and-held at the times t (0 before its first sample, and
    where the ground never received the frame)."""
    s = ctx.telemetry.get(frame)
    if s is None or not s.t_s or len(s.array(signal)) == 0:
        return np.zeros(len(t))
    ts, v = np.asarray(s.t_s), s.array(signal)
    i = np.searchsorted(ts, t, side="right") - 1
    return np.where(i >= 0, v[np.clip(i, 0, len(v) - 1)], 0.0)


def nadir_pointing_error(ctx, c):
    """The 95th percentile of the attitude error against the Nadir attitude over the window
    at most p95_deg, and (with max_deg) the largest at most max_deg. Nadir is any of the six attitudes with a side
    aft (nadir_error_any_side_aft_deg); while fsw reports a wear-levelling turn
    (HkDups.turning, held between its 1 Hz samples) only the tilt of the plate is judged:
    the yaw is then meant to move. How many turns fsw may fly is another criterion's."""
    m = _window(ctx, c)
    err = nadir_error_any_side_aft_deg(ctx.truth)[m]
    turning = _held_at(ctx, "HkDups", "turning", ctx.t[m]) > 0.5
    err = np.where(turning, nadir_tilt_deg(ctx.truth)[m], err)
    bound = _p(c, "p95_deg")
    mx = _p(c, "max_deg", math.inf)
    p95 = float(np.percentile(err, 95))
    spacing = _sample_spacing_s(ctx.t)
    turns = f"; {turning.sum() * spacing:.0f} s turning (tilt judged)" if turning.any() else ""
    ok = p95 <= bound and err.max() <= mx
    expected = f"p95 <= {bound:g}" + ("" if math.isinf(mx) else f", max <= {mx:g}")
    return p95, expected, "deg", bool(ok), \
        f"attitude error against Nadir over [{ctx.t[m][0]:.0f}, {ctx.t[m][-1]:.0f}] s: median {np.median(err):.2f}, " \
        f"p95 {p95:.2f}, max {err.max():.2f} deg{turns}"


def targets_tracked(ctx, c):
    """Every target of the mission's fsw.ground_tracking.targets is passed in the window (the
    satellite within hexsat_attitude.tracking_half_window_deg of it in true anomaly, and within
    max_cross_track_deg of the orbit plane), and on each pass the plate's nadir face (body
    -z) points at it (ground_track.line_of_sight_error_rad) with a 95th percentile error of at
    most p95_deg. A target never passed fails: it was scheduled and not tracked."""
    gt = ctx.mission["fsw"]["ground_tracking"]
    targets = gt.get("targets") or []
    if not targets:
        raise NothingToJudge("fsw.ground_tracking.targets is empty: no target to track")
    half = float(_resolve(ctx.mission, ctx.mission["hexsat_attitude"]["tracking_half_window_deg"])) * DEG
    cross_max = float(gt["max_cross_track_deg"]) * DEG
    radius = float(_resolve(ctx.mission, ctx.mission["earth"]["radius_m"]))   # R_E of Eqs. 24-30
    orbit = ctx.mission["orbit"]
    epoch = ground_track.days_since_j2000(orbit["epoch_utc"])
    tt = float(_resolve(ctx.mission, orbit["tt_minus_utc_s"]))
    m = _window(ctx, c)
    t = ctx.t[m]
    r = np.vstack([ctx.column(f"position_eci_{a}_m")[m] for a in "xyz"])
    v = np.vstack([ctx.column(f"velocity_eci_{a}_m_s")[m] for a in "xyz"])
    rb = _rotation_matrices(np.vstack([ctx.column(f"q_ib_{k}")[m] for k in "wxyz"]))
    nadir_face = -rb[:, 2, :]
    bound = _p(c, "p95_deg")
    # The Earth's orientation once per minute, interpolated: a 0.25 deg/min turn (the
    # targets move < 30 m between the rows a full evaluation would need).
    coarse = np.arange(t[0], t[-1] + 60.0, 60.0)
    worst, missed, lines = 0.0, [], []
    for tgt in targets:
        name = str(tgt.get("name", "?"))
        e = ground_track.target_in_eci(tgt, coarse, epoch, tt)
        e = np.vstack([np.interp(t, coarse, e[k]) for k in range(3)])
        e /= np.linalg.norm(e, axis=0)
        theta, cross = ground_track.pass_geometry(r, v, e)
        spans = ground_track.passes(theta, cross, half, cross_max)
        if not spans:
            missed.append(name)
            continue
        err = np.degrees(ground_track.line_of_sight_error_rad(r, v, e, nadir_face, radius))
        for i0, i1 in spans:
            p95 = float(np.percentile(err[i0:i1], 95))
            worst = max(worst, p95)
            lines.append(f"{name} at {t[i0]:.0f} s p95 {p95:.2f}")
    detail = f"{len(targets) - len(missed)} of {len(targets)} targets passed; " + ", ".join(lines[:40])
    if missed:
        detail += f"; never passed: {', '.join(missed)}"
    return worst, f"all passed, p95 <= {bound:g} on each", "deg", not missed and worst <= bound, detail


def drag_compensated(ctx, c):
    """The thrust's impulse along the velocity against the drag's impulse over the window
    (the DuPS compensating the drag): ratio within [min, max]."""
    m = _window(ctx, c)
    along = ctx.column("impulse_along_track_n_s")[m]
    drag = ctx.column("drag_impulse_n_s")[m]
    d = float(drag[-1] - drag[0])
    if not d > 0:
        raise NothingToJudge(f"no drag impulse over the window ({d:g} N s): nothing to compensate")
    ratio = float(along[-1] - along[0]) / d
    lo, hi = _p(c, "min"), _p(c, "max")
    return ratio, f"[{lo:g}, {hi:g}]", "", lo <= ratio <= hi, \
        f"along-track thrust impulse {along[-1] - along[0]:.4g} N s against drag {d:.4g} N s"


def dups_energy_vs_equations(ctx, c):
    """DuPS energy used (propellant / mdot_f per watt) against E_drag + E_op of docs/physics.md
    Eqs. 33-35: (1/T_p) integral D dt + (I_xx / (T_p s)) integral |omega dot| dt, each from
    the truth over the window, within rel_tolerance; both per orbit in the detail."""
    sc = ctx.mission["spacecraft"]
    tp = float(_resolve(ctx.mission, sc["thrust_to_power_n_w"]))
    mdot = float(_resolve(ctx.mission, sc["mass_flow_per_power_kg_s_w"]))
    s = float(_resolve(ctx.mission, sc["side_length_m"]))
    t_plate = float(_resolve(ctx.mission, sc["thickness_m"]))
    rho = float(_resolve(ctx.mission, sc["plate_density_kg_m3"]))
    ixx = math.sqrt(3) / 8 * s ** 2 * t_plate * rho * (2.5 * s ** 2 + t_plate ** 2)
    m = _window(ctx, c)
    span = lambda col: float(ctx.column(col)[m][-1] - ctx.column(col)[m][0])  # noqa: E731
    used = span("propellant_used_kg") / mdot
    e_drag = span("drag_impulse_n_s") / tp
    e_op = ixx / (tp * s) * span("abs_omega_change_rad_s")
    pred = e_drag + e_op
    if not pred > 0:
        raise NothingToJudge("Eqs. 33-35 give no energy over the window (no drag, no turning)")
    tol = _p(c, "rel_tolerance")
    err = used / pred - 1.0
    per_orbit = ctx.scenario.orbit_period_s / (ctx.t[m][-1] - ctx.t[m][0]) if ctx.scenario else 1.0
    return used, f"{pred:.4g} J +- {tol * 100:g} %", "J", abs(err) <= tol, \
        f"per orbit: used {used * per_orbit:.0f} J, E_drag {e_drag * per_orbit:.0f} J + E_op {e_op * per_orbit:.0f} J; " \
        f"error {err * 100:+.1f} %"


def _truth_exhaustion_s(ctx):
    """(time, threshold) of the truth's exhaustion: the first row where the edge pixels'
    impulse left (dups_edge_impulse_left_n_s, the plant's) is below the mission's
    fsw.propellant.exhausted_below_n_s, the figure fsw's own exhaustion is defined by."""
    threshold = float(_resolve(ctx.mission, ctx.mission["fsw"]["propellant"]["exhausted_below_n_s"]))
    left = ctx.column("dups_edge_impulse_left_n_s")
    below = np.flatnonzero(left < threshold)
    if len(below) == 0:
        raise NothingToJudge(f"the edge pixels still hold {left[-1]:.4g} N s at the end of the run "
                             f"(exhausted below {threshold:g} N s): the truth never ran out")
    return float(ctx.t[below[0]]), threshold


def _first_event_s(ctx, name):
    from .verify_target import event_ids
    (event_id,) = event_ids([name])
    s = _series(ctx, "Event", "event_id")
    t = np.asarray(s.t_s)[s.array("event_id") == event_id]
    return float(t[0]) if len(t) else None


def exhaustion_vs_truth(ctx, c):
    """fsw's first DragCompExhausted event within max_s of the truth's exhaustion
    (_truth_exhaustion_s): its book of the pixels against the plant's."""
    truth_s, threshold = _truth_exhaustion_s(ctx)
    fsw_s = _first_event_s(ctx, "DragCompExhausted")
    mx = _p(c, "max_s")
    if fsw_s is None:
        return math.inf, f"|fsw - truth| <= {mx:g}", "s", False, \
            f"the truth ran out at t = {truth_s:.0f} s (edge impulse < {threshold:g} N s); fsw never reported DragCompExhausted"
    d = fsw_s - truth_s
    return d, f"|fsw - truth| <= {mx:g}", "s", abs(d) <= mx, \
        f"DragCompExhausted at t = {fsw_s:.0f} s, the truth's edge impulse below {threshold:g} N s at t = {truth_s:.0f} s"


def exhaustion_forecast(ctx, c):
    """fsw's forecast of the exhaustion as downlinked lead_s before the truth's exhaustion:
    the time of the last HkDups at or before then plus its endurance_orbits x the orbit
    period, within rel_tolerance of the truth's exhaustion time (both from t = 0)."""
    truth_s, _ = _truth_exhaustion_s(ctx)
    lead = _p(c, "lead_s")
    at = truth_s - lead
    if at <= 0:
        raise NothingToJudge(f"the truth ran out at t = {truth_s:.0f} s, less than lead_s = {lead:g} s into the run")
    s = _series(ctx, "HkDups", "endurance_orbits")
    t = np.asarray(s.t_s)
    i = int(np.searchsorted(t, at, side="right")) - 1
    if i < 0 or at - t[i] > 60.0:
        raise NothingToJudge(f"no HkDups within 60 s before t = {at:.0f} s")
    period = ctx.scenario.orbit_period_s
    predicted = float(t[i] + s.array("endurance_orbits")[i] * period)
    err = predicted / truth_s - 1.0
    tol = _p(c, "rel_tolerance")
    return err, f"|error| <= {tol:g}", "", abs(err) <= tol, \
        f"at t = {t[i]:.0f} s fsw downlinked {s.array('endurance_orbits')[i]:.2f} orbits of endurance: exhaustion " \
        f"forecast at t = {predicted:.0f} s, the truth's at t = {truth_s:.0f} s"


def impulse_vs_plate_maximum(ctx, c):
    """The along-track impulse the thrust delivered over the run (impulse_along_track_n_s)
    against the most the plate's edge pixels could have given: every burn's impulse at
    max(0, cos) of its thrust to the flight direction when it fired
    (dups_edge_impulse_at_cosine_n_s), and what is left at cos 1 (a turn could bring it aft);
    the fraction at least min."""
    delivered = _final(ctx, "impulse_along_track_n_s")
    at_cos = _final(ctx, "dups_edge_impulse_at_cosine_n_s")
    left = _final(ctx, "dups_edge_impulse_left_n_s")
    most = at_cos + left
    if not most > 0:
        raise NothingToJudge("the plate's edge pixels never held any impulse")
    frac = delivered / most
    mn = _p(c, "min")
    return frac, f">= {mn:g}", "", frac >= mn, \
        f"delivered {delivered:.4g} N s along track of a maximum {most:.4g} N s ({at_cos:.4g} N s burnt at its " \
        f"cosine, {left:.4g} N s left)"


def _resolve(mission, value):
    """A mission value may be the dotted path of another field."""
    if isinstance(value, str):
        node = mission
        for k in value.split("."):
            node = node[k]
        return node
    return value


CHECKS = {f.__name__: f for f in (rate_below, rate_drop, total_at_most, total_at_least, truth_min_at_most,
                                   truth_min_at_least, fraction_at_most,
                                   firing_fraction_vs_averaged, along_track_impulse_vs_averaged, face_share,
                                   mode_reached, no_firing_after_mode, telecommand_refused, telemetry_at_least, telemetry_at_most,
                                   event_reported,
                                   plant_counter_at_least, propellant_vs_burn, altitude_band, mean_altitude_held,
                                   targets_tracked, exhaustion_vs_truth, exhaustion_forecast, impulse_vs_plate_maximum,
                                   nadir_pointing_error, drag_compensated, dups_energy_vs_equations, rig_faults_survived,
                                   cage_error_at_most)}


def judge(ctx, criteria):
    out = []
    for c in criteria:
        fn = CHECKS.get(c["check"])
        if fn is None:
            raise CriterionError(f"criterion '{c['name']}': check '{c['check']}' unknown (known: {', '.join(CHECKS)})")
        try:
            measured, expected, unit, passed, detail = fn(ctx, c)
        except CriterionError as e:
            # A ValueError too, but the scenario's error (a truth column or counter the run
            # does not have: the loader cannot know them): this criterion fails saying so, the
            # others are still judged, a whole flight's verdicts are not thrown away.
            measured, expected, unit, passed, detail = math.nan, "-", "", False, f"scenario error: {e}"
        except NothingToJudge as e:
            measured, expected, unit, passed, detail = math.nan, "-", "", False, f"nothing to judge: {e}"
        except (KeyError, IndexError, ValueError, ZeroDivisionError) as e:
            measured, expected, unit, passed, detail = math.nan, "-", "", False, f"could not be evaluated: {e!r}"
        out.append(Verdict(c["name"], c["check"], float(measured), str(expected), str(unit), bool(passed), detail))
    return out
