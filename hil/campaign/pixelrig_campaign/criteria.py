"""Pass criteria: checks over the recorded telemetry and the plant's truth. A scenario lists
them (`criteria:` in config/scenarios/*.yaml), each `{name, check, ...parameters}`; every
check returns what it measured, what was expected, and pass or fail. The checks and their
parameters are documented in hil/campaign/README.md ("Criteria")."""
import math
import subprocess
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

DEG = math.pi / 180.0
G0 = 9.80665


class CriterionError(ValueError):
    """A criterion that cannot be evaluated as written (names the criterion and field)."""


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


def _window(ctx, c):
    t = ctx.t
    lo = _p(c, "from_s", float(t[0]))
    hi = _p(c, "to_s", float(t[-1]))
    return (t >= lo - 1e-9) & (t <= hi + 1e-9)


# --- checks ---------------------------------------------------------------------------

def rate_below(ctx, c):
    """|omega| (truth) below threshold_deg_s by by_s, and kept there to the end."""
    thr = _p(c, "threshold_deg_s")
    by = _p(c, "by_s", float(ctx.t[-1]))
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
    """Mean |omega| over the last window_s lower than over the first by at least min_drop_deg_s."""
    w = _p(c, "window_s", 60.0)
    rate = ctx.rate_deg_s()
    t = ctx.t
    first = rate[t <= t[0] + w].mean()
    last = rate[t >= t[-1] - w].mean()
    need = _p(c, "min_drop_deg_s")
    drop = first - last
    return drop, f">= {need:g}", "deg/s", drop >= need, f"mean rate {first:.3f} deg/s in the first {w:g} s, {last:.3f} in the last"


def total_at_most(ctx, c):
    """A run total of the truth (a *_s / *_kg column) at its end is at most max."""
    col = _p(c, "column", kind=str)
    mx = _p(c, "max")
    v = float(ctx.column(col)[-1])
    return v, f"<= {mx:g}", c.get("unit", ""), v <= mx, f"{col} at the end of the run"


def total_at_least(ctx, c):
    col = _p(c, "column", kind=str)
    mn = _p(c, "min")
    v = float(ctx.column(col)[-1])
    return v, f">= {mn:g}", c.get("unit", ""), v >= mn, f"{col} at the end of the run"


def truth_min_at_most(ctx, c):
    """The smallest value of a truth column is at most max: the run went where the check
    means something (e.g. shadow_fraction < 1: a shadow was crossed)."""
    col = _p(c, "column", kind=str)
    mx = _p(c, "max")
    v = float(np.nanmin(ctx.column(col)))
    return v, f"<= {mx:g}", c.get("unit", ""), v <= mx, f"lowest {col} of the run"


def fraction_at_most(ctx, c):
    """column / of_column at the end of the run is at most max (0/0 counts as 0)."""
    a = float(ctx.column(_p(c, "column", kind=str))[-1])
    b = float(ctx.column(_p(c, "of", kind=str))[-1])
    mx = _p(c, "max")
    v = a / b if b > 0 else 0.0
    return v, f"<= {mx:g}", "", v <= mx, f"{c['column']} {a:.1f} of {c['of']} {b:.1f}"


def firing_fraction_vs_averaged(ctx, c):
    """Fraction of time firing (truth) against the averaged model's tau_t(alpha(h)) at the
    run's altitude (physics.md section 1), within rel_tolerance."""
    tol = _p(c, "rel_tolerance")
    pred, _ = ctx.averaged_model()
    m = _window(ctx, c)
    t = ctx.t[m]
    fired = ctx.column("firing_time_s")[m]
    measured = (fired[-1] - fired[0]) / (t[-1] - t[0])
    err = measured / pred - 1.0
    return measured, f"{pred:.4f} +- {tol * 100:g} %", "", abs(err) <= tol, \
        f"averaged model tau_t = {pred:.4f}; measured/predicted - 1 = {err * 100:+.1f} %"


def along_track_impulse_vs_averaged(ctx, c):
    """Impulse against the velocity (truth) against T_eff * t of the averaged model."""
    tol = _p(c, "rel_tolerance")
    _, t_eff = ctx.averaged_model()
    m = _window(ctx, c)
    t = ctx.t[m]
    imp = ctx.column("impulse_along_track_n_s")[m]
    braking = -(imp[-1] - imp[0])
    pred = t_eff * (t[-1] - t[0])
    err = braking / pred - 1.0 if pred > 0 else math.inf
    return braking, f"{pred:.4g} N s +- {tol * 100:g} %", "N s", abs(err) <= tol, \
        f"T_eff = {t_eff * 1e6:.3f} uN over {t[-1] - t[0]:.0f} s; measured/predicted - 1 = {err * 100:+.1f} %"


def _telecommand_accepted_s(ctx, c):
    """Simulated time of fsw's TcAck accepting the scenario's first telecommand named
    after_telecommand scheduled at or after after_s (the runner numbers them 1, 2, ... in
    the order they are sent, which is the scenario's), or None if it never was. Uplink latency is wall-clock time (DDS,
    the ground link): at 25x real time 0.4 s of it is 10 simulated seconds, so a reaction
    judged from the command's scheduled at_s would judge the host's load, not fsw."""
    name = _p(c, "after_telecommand", kind=str)
    tcs = ctx.scenario.telecommands if ctx.scenario else []
    not_before = _p(c, "after_s", 0.0)
    index = next((i for i, t in enumerate(tcs) if t.command == name and t.at_s >= not_before - 1e-9), None)
    if index is None:
        raise CriterionError(f"criterion '{c['name']}': after_telecommand: the scenario sends no '{name}' "
                             f"at or after {not_before:g} s (it sends: "
                             f"{', '.join(f'{t.command} at {t.at_s:g} s' for t in tcs) or 'nothing'})")
    acks = ctx.telemetry.get("TcAck")
    if acks is None or not acks.t_s:
        return None
    for t, seq, result in zip(acks.t_s, acks.array("sequence"), acks.array("result")):
        if int(seq) == index + 1 and int(result) == 0:
            return float(t)
    return None


def mode_reached(ctx, c):
    """fsw reports mode (HkMode) within within_s after after_s (or after fsw accepted the
    telecommand after_telecommand); optionally stays until until_s."""
    mode = _p(c, "mode", kind=str)
    after = _p(c, "after_s", 0.0)
    within = _p(c, "within_s")
    if "after_telecommand" in c:
        accepted = _telecommand_accepted_s(ctx, c)
        if accepted is None:
            return math.inf, f"{mode} within {within:g} s of accepting {c['after_telecommand']}", "s", False, \
                f"fsw never accepted the {c['after_telecommand']} telecommand (no TcAck for it)"
        after = accepted
    from .monitor import MODE_NAMES
    number = {v: k for k, v in MODE_NAMES.items()}.get(mode)
    if number is None:
        raise CriterionError(f"criterion '{c['name']}': mode: '{mode}' is not one of {', '.join(MODE_NAMES.values())}")
    t, modes = ctx.modes()
    hit = np.nonzero((t >= after) & (modes == number))[0]
    if hit.size == 0:
        seen = sorted({MODE_NAMES.get(int(x), str(x)) for x in modes[t >= after]})
        return math.inf, f"{mode} within {within:g} s after {after:g} s", "s", False, \
            f"never reported after {after:g} s (modes seen: {', '.join(seen) or 'no HkMode at all'})"
    delay = float(t[hit[0]] - after)
    ok = delay <= within
    detail = f"{mode} reported at t = {t[hit[0]]:.1f} s"
    if "after_telecommand" in c:
        detail += f", {c['after_telecommand']} accepted at t = {after:.1f} s"
    if "until_s" in c:
        until = _p(c, "until_s")
        stay = (t >= t[hit[0]]) & (t <= until)
        left = stay & (modes != number)
        if left.any():
            ok = False
            detail += f", but left at t = {t[np.nonzero(left)[0][0]]:.1f} s"
    return delay, f"<= {within:g}", "s", ok, detail


def no_firing_after_mode(ctx, c):
    """Once fsw reports mode (after after_s), the truth's firing time does not grow (grace_s
    for the commands already in flight and the thrusters' dead-man)."""
    mode = _p(c, "mode", kind=str)
    after = _p(c, "after_s", 0.0)
    grace = _p(c, "grace_s", 1.0)
    from .monitor import MODE_NAMES
    number = {v: k for k, v in MODE_NAMES.items()}[mode]
    t, modes = ctx.modes()
    hit = np.nonzero((t >= after) & (modes == number))[0]
    if hit.size == 0:
        return math.inf, f"no firing once {mode}", "s", False, f"fsw never reported {mode} after {after:g} s"
    t0 = float(t[hit[0]]) + grace
    t1 = _p(c, "until_s", float(ctx.t[-1]))
    ft = ctx.column("firing_time_s")
    m = (ctx.t >= t0) & (ctx.t <= t1)
    grew = float(ft[m][-1] - ft[m][0]) if m.any() else 0.0
    return grew, "0", "s", grew <= 0.0, \
        f"{mode} from t = {t[hit[0]]:.1f} s; time fired in [{t0:.1f}, {t1:.1f}] s: {grew:.2f} s"


def telemetry_at_least(ctx, c):
    """The largest value of a telemetry signal (Frame.signal) is at least min."""
    frame, signal = _p(c, "signal", kind=str).split(".")
    s = ctx.telemetry.get(frame)
    v = float(s.array(signal).max()) if s and s.t_s else 0.0
    mn = _p(c, "min")
    return v, f">= {mn:g}", "", v >= mn, f"{frame}.{signal} (ground store, downlink)"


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
    T/(g0 Isp) and the cathode's xenon (physics.md section 3), within rel_tolerance."""
    hall = ctx.mission["actuators"]["hall_thruster"]
    thrust = float(_resolve(ctx.mission, hall["thrust_mn"])) * 1e-3
    isp = float(_resolve(ctx.mission, hall["specific_impulse_s"]))
    g0 = float(_resolve(ctx.mission, hall.get("standard_gravity_m_s2", G0)))
    cathode = float(_resolve(ctx.mission, hall["cathode_flow_kg_s"]))
    tol = _p(c, "rel_tolerance")
    burn = float(ctx.column("firing_time_s")[-1])
    used = float(ctx.column("propellant_used_kg")[-1])
    pred = burn * (thrust / (g0 * isp) + cathode)
    if burn <= 0:
        return used, "a burn to check", "kg", False, "the thruster never fired"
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


def semi_major_axis_change_vs_burn(ctx, c):
    """Orbit lowering: the osculating semi-major axis falls by what the along-track impulse
    gives (Gauss: da = 2 a^2 dv_t / sqrt(mu a)), within rel_tolerance; drag's part is in
    the truth too and is subtracted through the drag impulse."""
    mu = 3.986004418e14
    tol = _p(c, "rel_tolerance")
    r = np.vstack([ctx.truth[f"position_eci_{a}_m"] for a in "xyz"])
    v = np.vstack([ctx.truth[f"velocity_eci_{a}_m_s"] for a in "xyz"])
    a = 1.0 / (2.0 / np.linalg.norm(r, axis=0) - (np.linalg.norm(v, axis=0) ** 2) / mu)
    mass = ctx.column("mass_kg")
    dv_thrust = float(ctx.column("impulse_along_track_n_s")[-1]) / float(mass.mean())
    dv_drag = -float(ctx.column("drag_impulse_n_s")[-1]) / float(mass.mean())
    a0 = float(a[:10].mean())
    pred = 2 * a0 ** 2 * (dv_thrust + dv_drag) / math.sqrt(mu * a0)
    # Osculating a swings with J2 over the orbit: compare means over the first and last minute.
    t = ctx.t
    meas = float(a[t >= t[-1] - 60].mean() - a[t <= t[0] + 60].mean())
    if abs(pred) < 1.0:
        return meas, "a burn to check", "m", False, "no significant along-track impulse"
    err = meas / pred - 1.0
    return meas, f"{pred:.1f} m +- {tol * 100:g} %", "m", abs(err) <= tol, \
        f"dv thrust {dv_thrust:.3f} m/s, drag {dv_drag:.4f} m/s; error {err * 100:+.1f} %"


def _rotation_matrices(q):
    """Body -> ECI rotation matrices of unit quaternions q (4 x N, scalar first)."""
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def nadir_attitude_error_deg(truth):
    """Angle between the body and HexSat's Nadir attitude (firmware/algorithms/hexsat_attitude:
    body x along track, z to zenith, y along the orbit normal), from the truth's r, v, q."""
    r = np.vstack([truth[f"position_eci_{a}_m"] for a in "xyz"])
    v = np.vstack([truth[f"velocity_eci_{a}_m_s"] for a in "xyz"])
    q = np.vstack([truth[f"q_ib_{c}"] for c in "wxyz"])
    z = r / np.linalg.norm(r, axis=0)
    x = v - (v * z).sum(axis=0) * z
    x /= np.linalg.norm(x, axis=0)
    y = np.cross(z.T, x.T).T
    rb = _rotation_matrices(q)                       # 3 x 3 x N
    # trace(R_ref^T R_body) = sum over the columns of the reference's axes . the body's
    tr = (x * rb[:, 0, :]).sum(axis=0) + (y * rb[:, 1, :]).sum(axis=0) + (z * rb[:, 2, :]).sum(axis=0)
    return np.degrees(np.arccos(np.clip((tr - 1) / 2, -1, 1)))


def nadir_pointing_error(ctx, c):
    """The 95th percentile (and the largest) of the attitude error against the Nadir
    attitude over the window, at most max_deg."""
    m = _window(ctx, c)
    err = nadir_attitude_error_deg(ctx.truth)[m]
    mx = _p(c, "max_deg")
    p95 = float(np.percentile(err, 95))
    return p95, f"p95 <= {mx:g}", "deg", p95 <= mx, \
        f"attitude error against Nadir over [{ctx.t[m][0]:.0f}, {ctx.t[m][-1]:.0f}] s: median {np.median(err):.2f}, " \
        f"p95 {p95:.2f}, max {err.max():.2f} deg"


def drag_compensated(ctx, c):
    """The thrust's impulse along the velocity against the drag's impulse over the window
    (the DuPS compensating the drag): ratio within [min, max]."""
    m = _window(ctx, c)
    along = ctx.column("impulse_along_track_n_s")[m]
    drag = ctx.column("drag_impulse_n_s")[m]
    d = float(drag[-1] - drag[0])
    ratio = float(along[-1] - along[0]) / d if d > 0 else math.nan
    lo, hi = _p(c, "min"), _p(c, "max")
    return ratio, f"[{lo:g}, {hi:g}]", "", lo <= ratio <= hi, \
        f"along-track thrust impulse {along[-1] - along[0]:.4g} N s against drag {d:.4g} N s"


def dups_energy_vs_equations(ctx, c):
    """DuPS energy used (propellant / mdot_f per watt) against E_drag + E_op of physics.md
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
    tol = _p(c, "rel_tolerance")
    err = used / pred - 1.0 if pred > 0 else math.inf
    per_orbit = ctx.scenario.orbit_period_s / (ctx.t[m][-1] - ctx.t[m][0]) if ctx.scenario else 1.0
    return used, f"{pred:.4g} J +- {tol * 100:g} %", "J", abs(err) <= tol, \
        f"per orbit: used {used * per_orbit:.0f} J, E_drag {e_drag * per_orbit:.0f} J + E_op {e_op * per_orbit:.0f} J; " \
        f"error {err * 100:+.1f} %"


def _resolve(mission, value):
    """A mission value may be the dotted path of another field."""
    if isinstance(value, str):
        node = mission
        for k in value.split("."):
            node = node[k]
        return node
    return value


CHECKS = {f.__name__: f for f in (rate_below, rate_drop, total_at_most, total_at_least, truth_min_at_most, fraction_at_most,
                                   firing_fraction_vs_averaged, along_track_impulse_vs_averaged, mode_reached,
                                   no_firing_after_mode, telemetry_at_least, plant_counter_at_least,
                                   propellant_vs_burn, altitude_band, semi_major_axis_change_vs_burn,
                                   nadir_pointing_error, drag_compensated, dups_energy_vs_equations)}


def judge(ctx, criteria):
    out = []
    for c in criteria:
        fn = CHECKS.get(c["check"])
        if fn is None:
            raise CriterionError(f"criterion '{c['name']}': check '{c['check']}' unknown (known: {', '.join(CHECKS)})")
        try:
            measured, expected, unit, passed, detail = fn(ctx, c)
        except CriterionError:  # a ValueError too, but a scenario error: not "could not be evaluated"
            raise
        except (KeyError, IndexError, ValueError, ZeroDivisionError) as e:
            measured, expected, unit, passed, detail = math.nan, "-", "", False, f"could not be evaluated: {e!r}"
        out.append(Verdict(c["name"], c["check"], float(measured), str(expected), str(unit), bool(passed), detail))
    return out
