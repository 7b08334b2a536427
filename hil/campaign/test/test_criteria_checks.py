"""Every check of criteria.CHECKS on made-up series whose answer is known (issue 15, part 4):
one that passes, one that fails, and one that gives the check nothing to judge. A check
added without its three cases fails test_every_check_has_its_cases."""
import math
import types

import numpy as np
import pytest

from pixelrig_campaign import criteria, ground_track
from pixelrig_campaign import scenario as scenario_mod
from pixelrig_campaign.records import Series
from pixelrig_campaign.scenario import Telecommand

DEG = math.pi / 180.0
MU = 3.986004418e14
VAT_DEORBIT, SAFE = 3, 1
NO_QUADRANT = 4                     # the plant's kOff in vat_active_quadrant_face*
PASS, FAIL, NOTHING = "pass", "fail", "nothing"


def run(n=601, end_s=600.0, **columns):
    """A truth of n rows over [0, end_s] s: a 30 deg/s tumble about body z unless told."""
    t = np.linspace(0.0, end_s, n)
    out = {"time_s": t, "omega_body_x_rad_s": np.zeros(n), "omega_body_y_rad_s": np.zeros(n),
           "omega_body_z_rad_s": np.full(n, 30.0 * DEG)}
    out.update({k: np.broadcast_to(np.asarray(v, dtype=float), (n,)).copy() for k, v in columns.items()})
    return out


def ctx(truth, telemetry=None, summary=None, mission=None, scenario=None, averaged=None):
    c = criteria.Context(truth, telemetry or {}, summary or {}, mission or {}, scenario, ".", {})
    c._averaged = averaged           # the averaged model's (tau_t, T_eff) without plant_lifetime
    return c


def hk_mode(times, modes):
    return {"HkMode": Series(t_s=[float(t) for t in times], values={"mode": [float(m) for m in modes]})}


def every_second(mode_of_t, end_s=600):
    times = np.arange(0.0, end_s + 1.0)
    return hk_mode(times, [mode_of_t(t) for t in times])


# --- the cases: check -> {pass: (context, criterion), fail: ..., nothing: ...} -------------

def rate_below_cases():
    n = 601
    falling = run(n, omega_body_z_rad_s=np.linspace(30, 4, n) * DEG)   # below 6 from 555 s
    c = {"threshold_deg_s": 6.0, "by_s": 600.0}
    return {PASS: (ctx(falling), c), FAIL: (ctx(falling), dict(c, by_s=500.0)),
            NOTHING: (ctx(falling), dict(c, by_s=50400.0))}


def rate_drop_cases():
    n = 601
    c = {"min_drop_deg_s": 1.0, "window_s": 120.0}
    return {PASS: (ctx(run(n, omega_body_z_rad_s=np.linspace(30, 28, n) * DEG)), c),
            FAIL: (ctx(run(n, omega_body_z_rad_s=np.linspace(28, 30, n) * DEG)), c),   # spun up
            NOTHING: (ctx(run(n)), dict(c, window_s=400.0))}


def total_at_most_cases():
    c = {"column": "firing_far_outside_cone_s", "max": 0.0}
    return {PASS: (ctx(run(firing_far_outside_cone_s=0.0)), c),
            FAIL: (ctx(run(firing_far_outside_cone_s=np.linspace(0, 0.1, 601))), c),
            NOTHING: (ctx(run(firing_far_outside_cone_s=np.nan)), c)}


def total_at_least_cases():
    c = {"column": "firing_time_s", "min": 1.0}
    return {PASS: (ctx(run(firing_time_s=np.linspace(0, 5.8, 601))), c),
            FAIL: (ctx(run(firing_time_s=np.linspace(0, 0.5, 601))), c),
            NOTHING: (ctx(run(firing_time_s=np.nan)), c)}


def truth_min_at_most_cases():
    c = {"column": "shadow_fraction", "max": 0.5}
    return {PASS: (ctx(run(shadow_fraction=np.concatenate((np.ones(300), np.zeros(301))))), c),
            FAIL: (ctx(run(shadow_fraction=1.0)), c),                       # never left full sun
            NOTHING: (ctx(run(shadow_fraction=np.nan)), c)}


def fraction_at_most_cases():
    c = {"column": "firing_outside_cone_s", "of": "firing_time_s", "max": 0.45}
    fired = np.linspace(0, 100, 601)
    return {PASS: (ctx(run(firing_time_s=fired, firing_outside_cone_s=0.3 * fired)), c),
            FAIL: (ctx(run(firing_time_s=fired, firing_outside_cone_s=0.6 * fired)), c),
            NOTHING: (ctx(run(firing_time_s=0.0, firing_outside_cone_s=0.0)), c)}


def firing_fraction_vs_averaged_cases():
    c = {"rel_tolerance": 0.1}
    fired = np.linspace(0, 0.0759 * 600, 601)                # exactly the model's tau_t
    return {PASS: (ctx(run(firing_time_s=fired), averaged=(0.0759, 1.2e-6)), c),
            FAIL: (ctx(run(firing_time_s=0.5 * fired), averaged=(0.0759, 1.2e-6)), c),
            NOTHING: (ctx(run(firing_time_s=fired), averaged=(0.0, 0.0)), c)}


def along_track_impulse_vs_averaged_cases():
    c = {"rel_tolerance": 0.1}
    braking = -np.linspace(0, 1.235e-6 * 600, 601)           # against the velocity: negative
    return {PASS: (ctx(run(impulse_along_track_n_s=braking), averaged=(0.0759, 1.235e-6)), c),
            FAIL: (ctx(run(impulse_along_track_n_s=-braking), averaged=(0.0759, 1.235e-6)), c),   # pushing
            NOTHING: (ctx(run(impulse_along_track_n_s=braking), averaged=(0.0759, 0.0)), c)}


def faces(pattern, n=601):
    """vat_active_quadrant_face1/2 columns: pattern(i) -> (face 1 fires, face 2 fires)."""
    f1 = np.full(n, NO_QUADRANT, dtype=float)
    f2 = np.full(n, NO_QUADRANT, dtype=float)
    for i in range(n):
        a, b = pattern(i)
        f1[i] = i % 4 if a else NO_QUADRANT
        f2[i] = (i + 1) % 4 if b else NO_QUADRANT
    return {"vat_active_quadrant_face1": f1, "vat_active_quadrant_face2": f2}


def face_share_cases():
    c = {"expected": 0.5, "tolerance": 0.1}
    # a pass of ~1 s every 3 s, the faces in turn (half a revolution apart)
    both = faces(lambda i: (i % 6 == 0, i % 6 == 3))
    one = faces(lambda i: (i % 3 == 0, False))               # the 2-F build that fires face 1 only
    return {PASS: (ctx(run(**both)), c), FAIL: (ctx(run(**one)), c),
            NOTHING: (ctx(run(**faces(lambda i: (False, False)))), c)}


def mode_reached_cases():
    c = {"mode": "VatDeorbit", "after_s": 5.0, "within_s": 2.0}
    return {PASS: (ctx(run(), every_second(lambda t: SAFE if t < 6 else VAT_DEORBIT)), c),
            FAIL: (ctx(run(), every_second(lambda t: SAFE if t < 6 or t >= 240 else VAT_DEORBIT)), c),
            NOTHING: (ctx(run()), c)}


def no_firing_after_mode_cases():
    c = {"mode": "Safe", "after_s": 60.0, "grace_s": 0.5}
    safe_at_61 = every_second(lambda t: VAT_DEORBIT if t < 61 else SAFE)
    stopped = np.minimum(np.linspace(0, 60, 601), 6.0)       # the last firing ends at 60 s
    return {PASS: (ctx(run(firing_time_s=stopped), safe_at_61), c),
            FAIL: (ctx(run(firing_time_s=np.linspace(0, 60, 601)), safe_at_61), c),
            NOTHING: (ctx(run(firing_time_s=stopped), every_second(lambda t: VAT_DEORBIT if t < 600 else SAFE)), c)}


FORGED_SCENARIO = types.SimpleNamespace(telecommands=[
    Telecommand(2.0, "set-mode", "VatDeorbit"), Telecommand(2.0, "arm"),
    Telecommand(130.0, "set-mode", "Safe", forged=True)])


def tc_acks(acks):
    return {"TcAck": Series(t_s=[a[0] for a in acks], values={"sequence": [float(a[1]) for a in acks],
                                                              "result": [float(a[2]) for a in acks]})}


def telecommand_refused_cases():
    c = {"command": "set-mode", "result": "BadMac", "until_s": 150.0}
    flying = every_second(lambda t: SAFE if t < 6 else VAT_DEORBIT)
    refused = dict(flying, **tc_acks([(6.0, 1, 0), (8.0, 2, 0), (131.0, 3, 1)]))        # 1 = BadMac
    obeyed = dict(every_second(lambda t: SAFE if t < 6 or t >= 131.5 else VAT_DEORBIT),
                  **tc_acks([(6.0, 1, 0), (8.0, 2, 0), (131.0, 3, 0)]))                 # 0 = Accepted
    return {PASS: (ctx(run(), refused, scenario=FORGED_SCENARIO), c),
            FAIL: (ctx(run(), obeyed, scenario=FORGED_SCENARIO), c),
            NOTHING: (ctx(run(), flying, scenario=FORGED_SCENARIO), c)}      # no TcAck at all


def telemetry_at_least_cases():
    c = {"signal": "HkCounters.unknown_id", "min": 100}
    counted = {"HkCounters": Series(t_s=[10.0, 30.0], values={"unknown_id": [0.0, 142.0]})}
    missed = {"HkCounters": Series(t_s=[10.0, 30.0], values={"unknown_id": [0.0, 3.0]})}
    return {PASS: (ctx(run(), counted), c), FAIL: (ctx(run(), missed), c), NOTHING: (ctx(run()), c)}


def telemetry_at_most_cases():
    # HkDups.mismatches: 0 while the book agrees; a report off it at 40 s.
    c = {"signal": "HkDups.mismatches", "max": 0, "to_s": 30.0}
    agreed = {"HkDups": Series(t_s=[10.0, 20.0, 30.0, 40.0], values={"mismatches": [0.0, 0.0, 0.0, 1.0]})}
    off = {"HkDups": Series(t_s=[10.0, 20.0, 30.0], values={"mismatches": [0.0, 2.0, 2.0]})}
    return {PASS: (ctx(run(), agreed), c), FAIL: (ctx(run(), off), c), NOTHING: (ctx(run()), c)}


def test_telemetry_at_most_judges_its_window_only_and_never_an_empty_one():
    context, c = telemetry_at_most_cases()[PASS]
    v = criteria.telemetry_at_most(context, dict(c, name="x", to_s=45.0))
    assert not v[3] and v[0] == 1.0
    with pytest.raises(criteria.NothingToJudge, match=r"no HkDups.mismatches sample in \[50, inf\] s"):
        criteria.telemetry_at_most(context, dict(c, name="x", from_s=50.0, to_s=math.inf))


def event_reported_cases():
    # TickRejected is event 18, BusError 23 (events.def). Each Event frame: id and argument.
    def events(*rows):
        return {"Event": Series(t_s=[r[0] for r in rows], values={"event_id": [float(r[1]) for r in rows],
                                                                   "argument": [float(r[2]) for r in rows]})}
    c = {"event": "TickRejected", "count": "argument_sum", "min": 20, "after_s": 45.0, "until_s": 49.0}
    # 10 + 10 in the window; 30 more before it, and a BusError of 40 in it, count for nothing.
    rejected = events((20.0, 18, 30), (46.0, 18, 10), (47.0, 23, 40), (48.0, 18, 10))
    too_few = events((20.0, 18, 30), (46.0, 18, 10), (47.0, 23, 40))
    return {PASS: (ctx(run(), rejected), c), FAIL: (ctx(run(), too_few), c), NOTHING: (ctx(run()), c)}


def test_event_reported_counts_events_by_default():
    from pixelrig_campaign.records import Series
    ev = {"Event": Series(t_s=[31.0, 32.0, 35.5], values={"event_id": [23.0, 23.0, 18.0], "argument": [9.0] * 3})}
    c = {"name": "x", "event": "BusError", "min": 2, "after_s": 30.0, "until_s": 37.0}
    assert criteria.event_reported(ctx(run(), ev), c)[0] == 2.0
    with pytest.raises(criteria.CriterionError, match="no event Nonsense"):
        criteria.event_reported(ctx(run(), ev), dict(c, event="Nonsense"))


def plant_counter_at_least_cases():
    c = {"counter": "frames.bad", "min": 100}
    return {PASS: (ctx(run(), summary={"frames": {"bad": 800}}), c),
            FAIL: (ctx(run(), summary={"frames": {"bad": 12}}), c),
            NOTHING: None}      # a counter the summary lacks is a scenario error: see below


HALL = {"actuators": {"hall_thruster": {"thrust_mn": 7.0, "specific_impulse_s": 1000.0,
                                        "standard_gravity_m_s2": 9.80665, "cathode_flow_kg_s": 1e-7}}}


def propellant_vs_burn_cases():
    burn = np.linspace(0, 300, 601)
    used = burn * (7e-3 / (9.80665 * 1000.0) + 1e-7)
    c = {"rel_tolerance": 0.01}
    return {PASS: (ctx(run(firing_time_s=burn, propellant_used_kg=used), mission=HALL), c),
            FAIL: (ctx(run(firing_time_s=burn, propellant_used_kg=1.02 * used), mission=HALL), c),
            NOTHING: (ctx(run(firing_time_s=0.0, propellant_used_kg=0.0), mission=HALL), c)}


def truth_min_at_least_cases():
    c = {"column": "battery_state_of_charge", "min": 0.3}
    night = np.concatenate((np.linspace(0.8, 0.31, 300), np.linspace(0.31, 0.5, 301)))
    return {PASS: (ctx(run(battery_state_of_charge=night)), c),
            FAIL: (ctx(run(battery_state_of_charge=night - 0.02)), c),   # 0.29 at the end of the night
            NOTHING: (ctx(run(battery_state_of_charge=np.nan)), c)}


ORBIT_400 = types.SimpleNamespace(orbit_period_s=5553.6)


def mean_altitude_held_cases():
    """Two and a half orbits sampled every 10 s: the flattening's swing (13 km, twice an orbit
    as the latitude goes up and down) is no change; 3 km of decay is."""
    n, end = 1389, 13880.0
    t = np.linspace(0.0, end, n)
    swing = 400e3 + 6.5e3 * np.cos(4 * math.pi * t / 5553.6)
    c = {"max_change_km": 2.0}
    return {PASS: (ctx(run(n, end, altitude_m=swing), scenario=ORBIT_400), c),
            FAIL: (ctx(run(n, end, altitude_m=swing - 3e3 * t / end * 2), scenario=ORBIT_400), c),
            NOTHING: (ctx(run(n, end, altitude_m=swing), scenario=ORBIT_400), dict(c, to_s=5000.0))}


def test_mean_altitude_held_reads_the_change_not_the_swing():
    context, c = mean_altitude_held_cases()[FAIL]
    v = criteria.mean_altitude_held(context, dict(c, name="x"))
    # A linear fall of 6 km over the run: the last orbit's mean is 6 km x (end - T)/end below
    # the first's.
    assert v[0] == pytest.approx(-6.0 * (13880.0 - 5553.6) / 13880.0, abs=0.05)


def altitude_band_cases():
    c = {"min_km": 235.0, "max_km": 275.0, "from_s": 0.0, "to_s": 600.0}
    return {PASS: (ctx(run(altitude_m=np.linspace(250e3, 253.3e3, 601))), c),
            FAIL: (ctx(run(altitude_m=np.linspace(250e3, 230e3, 601))), c),
            NOTHING: (ctx(run(altitude_m=250e3)), dict(c, to_s=16000.0))}


def quaternion_product(p, q):
    """Hamilton product p q of scalar-first quaternions (4 x N or 4)."""
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return np.array([pw * qw - px * qx - py * qy - pz * qz, pw * qx + px * qw + py * qz - pz * qy,
                     pw * qy - px * qz + py * qw + pz * qx, pw * qz + px * qy - py * qx + pz * qw])


def hexsat_orbit(n=601, end_s=600.0, inclination_deg=51.6, altitude_km=250.0):
    """A circular orbit from RAAN 0 and anomaly 0, and the Nadir attitude flown along it (body
    x along track, z to zenith): the attitude the scenario releases HexSat in at t = 0
    (hexsat_250km_to_exhaustion.yaml q_ib_wxyz), turning about body y at the orbital rate."""
    a = 6378137.0 + altitude_km * 1e3
    rate = math.sqrt(MU / a ** 3)
    t = np.linspace(0.0, end_s, n)
    u = rate * t
    i = inclination_deg * DEG
    r = a * np.array([np.cos(u), np.sin(u) * math.cos(i), np.sin(u) * math.sin(i)])
    v = a * rate * np.array([-np.sin(u), np.cos(u) * math.cos(i), np.cos(u) * math.sin(i)])
    q0 = np.array([0.232544, 0.667775, 0.232544, 0.667775])
    # The Nadir frame turns about its y axis (z x x = r x v: the orbit normal) at the orbital
    # rate, x towards -z: a body-frame rotation q0 q_y(u).
    turn = np.array([np.cos(u / 2), np.zeros(n), np.sin(u / 2), np.zeros(n)])
    q = quaternion_product(q0[:, None] * np.ones(n), turn)
    out = run(n, end_s)
    for k, axis in enumerate("xyz"):
        out[f"position_eci_{axis}_m"] = r[k]
        out[f"velocity_eci_{axis}_m_s"] = v[k]
    for k, c in enumerate("wxyz"):
        out[f"q_ib_{c}"] = q[k]
    return out


def yawed(truth, angle_deg):
    """The same run with the body turned angle_deg about its own z axis (q q_z)."""
    out = dict(truth)
    h = angle_deg * DEG / 2
    q = quaternion_product(np.vstack([truth[f"q_ib_{c}"] for c in "wxyz"]), np.array([math.cos(h), 0, 0, math.sin(h)]))
    for k, c in enumerate("wxyz"):
        out[f"q_ib_{c}"] = q[k]
    return out


def nadir_pointing_error_cases():
    c = {"from_s": 300.0, "to_s": 600.0, "p95_deg": 5.0}
    return {PASS: (ctx(hexsat_orbit()), c), FAIL: (ctx(yawed(hexsat_orbit(), 10.0)), c),
            NOTHING: (ctx(hexsat_orbit()), dict(c, to_s=16000.0))}


def test_nadir_pointing_error_bounds_the_largest_error_too():
    truth = hexsat_orbit()
    kicked = {k: v.copy() for k, v in truth.items()}
    spiked = yawed(truth, 8.0)                      # 8 deg for 10 s of 300: inside the p95
    for k in ("q_ib_w", "q_ib_x", "q_ib_y", "q_ib_z"):
        kicked[k][400:410] = spiked[k][400:410]
    c = {"name": "x", "from_s": 300.0, "to_s": 600.0, "p95_deg": 5.0}
    assert criteria.nadir_pointing_error(ctx(kicked), c)[3]
    v = criteria.nadir_pointing_error(ctx(kicked), dict(c, max_deg=6.0))
    assert not v[3] and "max 8.00" in v[4]


def _matrix_to_quaternion(m):
    """Scalar-first unit quaternion of a rotation matrix (Shepperd's choice of the largest)."""
    k = np.array([[m[0, 0] - m[1, 1] - m[2, 2], m[1, 0] + m[0, 1], m[2, 0] + m[0, 2], m[2, 1] - m[1, 2]],
                  [m[1, 0] + m[0, 1], m[1, 1] - m[0, 0] - m[2, 2], m[2, 1] + m[1, 2], m[0, 2] - m[2, 0]],
                  [m[2, 0] + m[0, 2], m[2, 1] + m[1, 2], m[2, 2] - m[0, 0] - m[1, 1], m[1, 0] - m[0, 1]],
                  [m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1], m[0, 0] + m[1, 1] + m[2, 2]]]) / 3
    q = np.linalg.eigh(k)[1][:, -1]
    return np.array([q[3], q[0], q[1], q[2]])


TRACKING_MISSION = {"fsw": {"ground_tracking": {"max_cross_track_deg": 5.0}}, "earth": {"radius_m": 6378137.0},
                    "hexsat_attitude": {"tracking_half_window_deg": 2.0},
                    "orbit": {"epoch_utc": "2025-03-20T12:00:00Z", "tt_minus_utc_s": 69.184}}


def _target_under(truth, t_s):
    """The geocentric point under the satellite at t_s (on its ground track then)."""
    i = int(np.searchsorted(truth["time_s"], t_s))
    r = np.array([truth[f"position_eci_{a}_m"][i] for a in "xyz"])
    days = ground_track.days_since_j2000("2025-03-20T12:00:00Z") + t_s / 86400.0
    e = ground_track.eci_to_ecef(days, 69.184) @ (r / np.linalg.norm(r))
    return {"name": "under", "latitude_deg": math.degrees(math.asin(e[2])),
            "longitude_deg": math.degrees(math.atan2(e[1], e[0]))}


def _pointing_at(truth, target):
    """The same orbit with body -z on the target itself (x kept along track, y = z x x)."""
    out = {k: v.copy() for k, v in truth.items()}
    days = ground_track.days_since_j2000("2025-03-20T12:00:00Z")
    e = ground_track.target_in_eci(target, truth["time_s"], days, 69.184)
    for i in range(len(truth["time_s"])):
        r = np.array([truth[f"position_eci_{a}_m"][i] for a in "xyz"])
        v = np.array([truth[f"velocity_eci_{a}_m_s"][i] for a in "xyz"])
        z = r - 6378137.0 * e[:, i]
        z /= np.linalg.norm(z)
        x = v - v.dot(z) * z
        x /= np.linalg.norm(x)
        q = _matrix_to_quaternion(np.column_stack([x, np.cross(z, x), z]))
        for k, c in enumerate("wxyz"):
            out[f"q_ib_{c}"][i] = q[k]
    return out


def targets_tracked_cases():
    truth = hexsat_orbit(n=601, end_s=600.0, altitude_km=400.0)
    target = _target_under(truth, 300.0)
    mission = dict(TRACKING_MISSION, fsw={"ground_tracking": dict(TRACKING_MISSION["fsw"]["ground_tracking"],
                                                                  targets=[target])})
    c = {"p95_deg": 5.0}
    return {PASS: (ctx(_pointing_at(truth, target), mission=mission), c),
            FAIL: (ctx(truth, mission=mission), c),     # Nadir held through the pass: 31 deg off at +-2 deg
            NOTHING: (ctx(truth, mission=TRACKING_MISSION | {"fsw": {"ground_tracking": {
                "max_cross_track_deg": 5.0, "targets": []}}}), c)}


def test_a_target_never_passed_fails_by_name():
    context, c = targets_tracked_cases()[PASS]
    far = dict(_target_under(context.truth, 300.0), name="antipode")
    far["latitude_deg"], far["longitude_deg"] = -far["latitude_deg"], far["longitude_deg"] + 180.0
    context.mission["fsw"]["ground_tracking"]["targets"].append(far)
    v = criteria.targets_tracked(context, dict(c, name="x"))
    assert not v[3] and "1 of 2 targets passed" in v[4] and "never passed: antipode" in v[4]


def test_the_nadir_pass_is_off_by_the_tracking_angle_at_the_window_edge():
    """Held at Nadir the plate's nadir face is off the target by the angle of Eqs. 24-30 at the
    window's edge: theta = 2 deg at 400 km, asin(R_E sin theta / kappa) = 28.9 deg."""
    context, c = targets_tracked_cases()[FAIL]
    v = criteria.targets_tracked(context, dict(c, name="x"))
    r, re = 6378137.0 + 400e3, 6378137.0
    th = 2.0 * DEG
    kappa = math.sqrt(re ** 2 + r ** 2 - 2 * r * re * math.cos(th))
    edge = math.degrees(math.asin(re * math.sin(th) / kappa))
    assert 0.8 * edge < v[0] < edge + 0.5, v


EXHAUSTION_MISSION = {"fsw": {"propellant": {"exhausted_below_n_s": 0.01}}}
DRAG_COMP_EXHAUSTED = 37                 # events.def


def _running_out(end_s=600.0, out_at_s=400.0):
    """The edge pixels' impulse falling linearly from 1 N s to nothing at out_at_s."""
    t = np.linspace(0.0, end_s, 601)
    return run(dups_edge_impulse_left_n_s=np.clip(1.0 - t / out_at_s, 0.0, None))


def _events_at(*times):
    return {"Event": Series(t_s=list(times), values={"event_id": [float(DRAG_COMP_EXHAUSTED)] * len(times),
                                                     "argument": [0.0] * len(times)})}


def exhaustion_vs_truth_cases():
    c = {"max_s": 60.0}
    # The truth is below 0.01 N s from t = 396 s (1 - t/400 < 0.01).
    return {PASS: (ctx(_running_out(), _events_at(420.0), mission=EXHAUSTION_MISSION), c),
            FAIL: (ctx(_running_out(), _events_at(480.0), mission=EXHAUSTION_MISSION), c),
            NOTHING: (ctx(_running_out(out_at_s=1000.0), _events_at(420.0), mission=EXHAUSTION_MISSION), c)}


def test_no_exhaustion_event_at_all_fails():
    other = {"Event": Series(t_s=[420.0], values={"event_id": [36.0], "argument": [1.0]})}   # a WearLevelTurn
    v = criteria.exhaustion_vs_truth(ctx(_running_out(), other, mission=EXHAUSTION_MISSION), {"name": "x", "max_s": 60.0})
    assert not v[3] and "never reported DragCompExhausted" in v[4]


def _endurance(pairs):
    return {"HkDups": Series(t_s=[p[0] for p in pairs], values={"endurance_orbits": [p[1] for p in pairs]})}


def exhaustion_forecast_cases():
    # Truth out at 396 s; 200 s before, at t = 196 s, fsw said 0.4 orbits of 500 s: 396 s.
    orbit = types.SimpleNamespace(orbit_period_s=500.0)
    c = {"lead_s": 200.0, "rel_tolerance": 0.1}
    right = _endurance([(t, (396.0 - t) / 500.0) for t in range(0, 601, 10)])
    early = _endurance([(t, 0.5 * (396.0 - t) / 500.0) for t in range(0, 601, 10)])   # forecast at 296 s: -25 %
    return {PASS: (ctx(_running_out(), right, mission=EXHAUSTION_MISSION, scenario=orbit), c),
            FAIL: (ctx(_running_out(), early, mission=EXHAUSTION_MISSION, scenario=orbit), c),
            NOTHING: (ctx(_running_out(), right, mission=EXHAUSTION_MISSION, scenario=orbit), dict(c, lead_s=500.0))}


def impulse_vs_plate_maximum_cases():
    c = {"min": 0.85}
    def plate(delivered, at_cosine, left):
        return run(impulse_along_track_n_s=np.linspace(0, delivered, 601),
                   dups_edge_impulse_at_cosine_n_s=np.linspace(0, at_cosine, 601),
                   dups_edge_impulse_left_n_s=np.linspace(4.0, left, 601))
    return {PASS: (ctx(plate(3.5, 3.9, 0.05)), c),       # 0.886 of 3.95
            FAIL: (ctx(plate(3.5, 3.5, 1.0)), c),        # 1 N s stranded: 3.5 / 4.5 = 0.78
            NOTHING: (ctx(plate(0.0, 0.0, 0.0) | {"dups_edge_impulse_left_n_s": np.zeros(601)}), c)}


def test_gmst_matches_vallados_example():
    # Vallado, Fundamentals of Astrodynamics, Example 3-5: 1992-08-20 12:14 UT1 -> 152.578788 deg.
    days = 2448855.009722 - 2451545.0
    assert math.degrees(ground_track.gmst_rad(days)) == pytest.approx(152.578788, abs=1e-4)


def drag_compensated_cases():
    c = {"min": 0.7, "max": 1.3, "from_s": 300.0, "to_s": 600.0}
    drag = np.linspace(0, 0.5, 601)
    return {PASS: (ctx(run(drag_impulse_n_s=drag, impulse_along_track_n_s=0.93 * drag)), c),
            FAIL: (ctx(run(drag_impulse_n_s=drag, impulse_along_track_n_s=0.0)), c),     # ignores the drag
            NOTHING: (ctx(run(drag_impulse_n_s=0.0, impulse_along_track_n_s=0.0)), c)}


HEXSAT = {"spacecraft": {"thrust_to_power_n_w": 11.65e-6, "mass_flow_per_power_kg_s_w": 1.4e-9,
                         "side_length_m": 0.8, "thickness_m": 0.01, "plate_density_kg_m3": 1000.0}}


def dups_energy_cases():
    c = {"from_s": 300.0, "rel_tolerance": 0.3}
    sc = types.SimpleNamespace(orbit_period_s=5370.0)
    drag = np.linspace(0, 0.5, 601)
    # E_drag = drag / T_p; no turning, so E_op = 0; propellant = E mdot_f
    burned = drag / 11.65e-6 * 1.4e-9

    def with_(d, p):
        return ctx(run(drag_impulse_n_s=d, propellant_used_kg=p, abs_omega_change_rad_s=0.0), mission=HEXSAT,
                   scenario=sc)
    return {PASS: (with_(drag, burned), c), FAIL: (with_(drag, 2.0 * burned), c),
            NOTHING: (with_(np.zeros(601), burned), c)}


REPLAY_SCENARIO = types.SimpleNamespace(telecommands=[
    Telecommand(2.0, "set-mode", "VatDeorbit"), Telecommand(2.0, "arm"),
    Telecommand(70.0, "set-mode", "VatDeorbit", replay=True)])


def test_a_replay_is_judged_on_the_answers_from_its_own_time_on():
    # The replay carries sequence 1, which fsw accepted at 6 s: that answer is the
    # original's; the replay's own is the one at 71 s.
    c = {"name": "x", "command": "set-mode", "until_s": 90.0}
    safe_from_60 = every_second(lambda t: SAFE if t < 6 or t >= 60 else VAT_DEORBIT)
    refused = dict(safe_from_60, **tc_acks([(6.0, 1, 0), (8.0, 2, 0), (71.0, 1, 2)]))       # 2 = Replayed
    v = criteria.telecommand_refused(ctx(run(), refused, scenario=REPLAY_SCENARIO), c)
    assert v[3], v
    assert v[4].startswith("the replayed set-mode (sequence 1) answered Replayed at t = 71.0 s; Safe kept")
    obeyed = dict(every_second(lambda t: SAFE if t < 6 or 60 <= t < 72 else VAT_DEORBIT),
                  **tc_acks([(6.0, 1, 0), (8.0, 2, 0), (71.0, 1, 0)]))
    v = criteria.telecommand_refused(ctx(run(), obeyed, scenario=REPLAY_SCENARIO), c)
    assert not v[3] and "answered Accepted" in v[4]
    unanswered = dict(safe_from_60, **tc_acks([(6.0, 1, 0), (8.0, 2, 0)]))
    v = criteria.telecommand_refused(ctx(run(), unanswered, scenario=REPLAY_SCENARIO), c)
    assert not v[3] and v[4] == "no TcAck for the replayed set-mode (sequence 1)"


def rig_faults_cases(tmp_path_factory=None):
    import json
    import tempfile
    from pathlib import Path
    from pixelrig_campaign.scenario import RigFault
    sc = types.SimpleNamespace(telecommands=[], rig_faults=[RigFault(60.0, "fsw", 2.0),
                                                             RigFault(140.0, "fsw", 1.0)])

    def with_record(records):
        folder = Path(tempfile.mkdtemp(prefix="rig-faults-"))
        if records is not None:
            (folder / "rig_faults.json").write_text(json.dumps(records))
        return criteria.Context(run(), {}, {}, {}, sc, folder, {})

    def record(part, at, recovered):
        return {"part": part, "at_s": at, "killed_at_s": at + 0.4, "killed_at_step": int(at * 10) + 4,
                "down_wall_s": 1.0, "ready_wall_s": 1.5, "recovered_wall_s": recovered}
    c = {"max_recover_s": 30.0}
    return {PASS: (with_record([record("fsw", 60.0, 3.2), record("fsw", 140.0, 1.6)]), c),
            FAIL: (with_record([record("fsw", 60.0, None), record("fsw", 140.0, 1.6)]), c),
            NOTHING: None}


def test_rig_faults_not_injected_or_too_slow_fail():
    cases = rig_faults_cases()
    context, c = cases[PASS]
    v = criteria.rig_faults_survived(context, dict(c, name="x"))
    assert v[0] == 3.2 and v[3] and "fsw at t = 60.4 s (step 604): back in 3.20 s" in v[4]
    assert not criteria.rig_faults_survived(context, dict(c, name="x", max_recover_s=3.0))[3]
    (context.run_path / "rig_faults.json").write_text("[]")
    v = criteria.rig_faults_survived(context, dict(c, name="x"))
    assert not v[3] and v[4].startswith("not injected: t=60 s: fsw killed")


def test_a_cage_node_restart_fails_unless_its_supplies_were_made_safe_in_time():
    import json
    import tempfile
    from pathlib import Path
    from pixelrig_campaign.scenario import RigFault
    sc = types.SimpleNamespace(telecommands=[], rig_faults=[RigFault(30.0, "cage_node", 3.0)])
    folder = Path(tempfile.mkdtemp(prefix="rig-faults-"))
    context = criteria.Context(run(), {}, {}, {}, sc, folder, {})
    base = {"part": "cage_node", "at_s": 30.0, "killed_at_s": 30.1, "killed_at_step": 301, "down_wall_s": 3.0,
            "ready_wall_s": 6.0, "recovered_wall_s": 7.5, "supplies_tripped": ["x", "y", "z"]}
    c = {"name": "x", "max_recover_s": 30.0, "max_safe_s": 2.0}
    for record, passed in ((dict(base, supplies_made_safe=3, safe_wall_s=1.4), True),
                           (dict(base, supplies_made_safe=3, safe_wall_s=2.4), False),       # too slow
                           (dict(base, supplies_made_safe=2, safe_wall_s=None,
                                 safe_why="supplies z tripped but were not at zero and open"), False)):
        (folder / "rig_faults.json").write_text(json.dumps([record]))
        v = criteria.rig_faults_survived(context, c)
        assert v[3] is passed, (record, v)
    assert "not at zero and open" in v[4]
    # Without max_safe_s the same record passes on its recovery alone.
    assert criteria.rig_faults_survived(context, {"name": "x", "max_recover_s": 30.0})[3]


def cage_error_cases():
    t = np.arange(0.0, 90.0, 0.1)
    err = np.where((t > 30.0) & (t < 33.0), 40e-6, 100e-9)       # 100 nT, 40 uT while it restarts
    cage = {"time_s": t, "error_x_t": err, "error_y_t": 0.5 * err, "error_z_t": np.zeros_like(t)}
    c = {"max_nt": 500.0, "from_s": 35.0, "to_s": 89.0}
    return {PASS: (criteria.Context(run(), {}, {}, {}, None, ".", {}, cage=cage), c),
            FAIL: (criteria.Context(run(), {}, {}, {}, None, ".", {}, cage=cage), dict(c, from_s=5.0)),
            NOTHING: (criteria.Context(run(), {}, {}, {}, None, ".", {}, cage=None), c)}


def test_cage_error_reads_a_percentile_and_the_window_the_bag_covers():
    context, c = cage_error_cases()[PASS]
    v = criteria.cage_error_at_most(context, dict(c, name="x", from_s=5.0, to_s=89.0, percentile=90.0))
    assert v[3] and v[0] == pytest.approx(100 * math.sqrt(1.25))      # 3 s of 84 is above p90
    with pytest.raises(criteria.NothingToJudge, match="ends at 89.9 s, before the window's end 200 s"):
        criteria.cage_error_at_most(context, dict(c, name="x", to_s=200.0))


CASES = {"rig_faults_survived": rig_faults_cases, "cage_error_at_most": cage_error_cases, "rate_below": rate_below_cases, "rate_drop": rate_drop_cases, "total_at_most": total_at_most_cases,
         "total_at_least": total_at_least_cases, "truth_min_at_most": truth_min_at_most_cases,
         "fraction_at_most": fraction_at_most_cases, "truth_min_at_least": truth_min_at_least_cases,
         "mean_altitude_held": mean_altitude_held_cases, "targets_tracked": targets_tracked_cases,
         "exhaustion_vs_truth": exhaustion_vs_truth_cases, "exhaustion_forecast": exhaustion_forecast_cases,
         "impulse_vs_plate_maximum": impulse_vs_plate_maximum_cases, "firing_fraction_vs_averaged": firing_fraction_vs_averaged_cases,
         "along_track_impulse_vs_averaged": along_track_impulse_vs_averaged_cases, "face_share": face_share_cases,
         "mode_reached": mode_reached_cases, "no_firing_after_mode": no_firing_after_mode_cases,
         "telecommand_refused": telecommand_refused_cases, "telemetry_at_least": telemetry_at_least_cases,
         "telemetry_at_most": telemetry_at_most_cases,
         "event_reported": event_reported_cases,
         "plant_counter_at_least": plant_counter_at_least_cases, "propellant_vs_burn": propellant_vs_burn_cases,
         "altitude_band": altitude_band_cases, "nadir_pointing_error": nadir_pointing_error_cases,
         "drag_compensated": drag_compensated_cases, "dups_energy_vs_equations": dups_energy_cases}


def test_every_check_has_its_cases():
    assert set(CASES) == set(criteria.CHECKS)


@pytest.mark.parametrize("check", sorted(CASES))
@pytest.mark.parametrize("outcome", [PASS, FAIL, NOTHING])
def test_check(check, outcome):
    case = CASES[check]()[outcome]
    if case is None:
        pytest.skip(f"{check} has no nothing-to-judge case (see its own test)")
    context, c = case
    (v,) = criteria.judge(context, [dict(c, name="x", check=check)])
    nothing = v.detail.startswith("nothing to judge: ")
    assert (v.passed, nothing) == {PASS: (True, False), FAIL: (False, False), NOTHING: (False, True)}[outcome], v


def test_a_counter_the_summary_lacks_fails_its_criterion_only():
    """Known only after the flight (the loader cannot know the plant's counters): that one
    criterion fails as a scenario error; the flight's other verdicts are kept."""
    with pytest.raises(criteria.CriterionError, match="no 'frames.bad'"):
        criteria.plant_counter_at_least(ctx(run()), {"name": "x", "counter": "frames.bad", "min": 1})
    bad, good = criteria.judge(ctx(run(firing_far_outside_cone_s=0.0)), [
        {"name": "x", "check": "plant_counter_at_least", "counter": "frames.bad", "min": 1},
        {"name": "y", "check": "total_at_most", "column": "firing_far_outside_cone_s", "max": 0.0}])
    assert not bad.passed and bad.detail.startswith("scenario error: ") and "frames.bad" in bad.detail
    assert good.name == "y" and good.passed, good


def test_nadir_error_of_the_nadir_attitude_is_zero():
    """The convention (q_ib scalar first, body -> ECI): the scenario's release attitude is Nadir
    at every instant of the orbit; read as ECI -> body it would be off by tens of degrees."""
    truth = hexsat_orbit()
    assert criteria.nadir_attitude_error_deg(truth).max() < 1e-3
    conjugate = dict(truth, **{f"q_ib_{c}": -truth[f"q_ib_{c}"] for c in "xyz"})
    assert criteria.nadir_attitude_error_deg(conjugate).min() > 20.0


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_nadir_error_of_a_10_degree_turn_is_10_degrees(axis):
    truth = hexsat_orbit()
    h = 10.0 * DEG / 2
    turn = np.array([math.cos(h)] + [math.sin(h) if a == axis else 0.0 for a in "xyz"])
    q = quaternion_product(np.vstack([truth[f"q_ib_{c}"] for c in "wxyz"]), turn)
    turned = dict(truth, **{f"q_ib_{c}": q[k] for k, c in enumerate("wxyz")})
    assert criteria.nadir_attitude_error_deg(turned) == pytest.approx(np.full(601, 10.0), abs=1e-3)


def test_nadir_error_counts_any_side_aft_and_the_tilt_is_the_normal_alone():
    """The hexagon with another side aft is the same plate pointed at Nadir: a 60 or 120 deg
    yaw is no error, a 30 deg yaw is the worst (30 deg); the tilt ignores any yaw and sees
    a roll in full."""
    truth = hexsat_orbit()
    for yaw, expected in ((60.0, 0.0), (-120.0, 0.0), (180.0, 0.0), (30.0, 30.0), (70.0, 10.0)):
        assert criteria.nadir_error_any_side_aft_deg(yawed(truth, yaw)) == \
            pytest.approx(np.full(601, expected), abs=1e-3), yaw
        assert criteria.nadir_tilt_deg(yawed(truth, yaw)).max() < 1e-3
    assert criteria.nadir_attitude_error_deg(yawed(truth, 60.0)) == pytest.approx(np.full(601, 60.0), abs=1e-3)
    h = 10.0 * DEG / 2
    q = quaternion_product(np.vstack([truth[f"q_ib_{c}"] for c in "wxyz"]), np.array([math.cos(h), math.sin(h), 0, 0]))
    rolled = dict(truth, **{f"q_ib_{c}": q[k] for k, c in enumerate("wxyz")})
    assert criteria.nadir_tilt_deg(rolled) == pytest.approx(np.full(601, 10.0), abs=1e-3)


def test_nadir_error_while_fsw_turns_judges_the_tilt_only():
    """Half way through a wear-levelling turn the yaw is 30 deg off every side: judged only
    while fsw says it is turning (HkDups.turning), in full otherwise."""
    c = {"name": "x", "from_s": 300.0, "to_s": 600.0, "p95_deg": 5.0}
    mid_turn = yawed(hexsat_orbit(), 30.0)
    turning = {"HkDups": Series(t_s=[float(t) for t in range(0, 601)], values={"turning": [1.0] * 601})}
    settled = {"HkDups": Series(t_s=[float(t) for t in range(0, 601)], values={"turning": [0.0] * 601})}
    ok = criteria.nadir_pointing_error(ctx(mid_turn, turning), c)
    assert ok[3] and ok[0] < 1e-3 and "turning (tilt judged)" in ok[4]
    assert not criteria.nadir_pointing_error(ctx(mid_turn, settled), c)[3]
    assert not criteria.nadir_pointing_error(ctx(mid_turn), c)[3]  # no HkDups: not turning


def test_face_share_counts_sampled_instants():
    v = criteria.face_share(ctx(run(**faces(lambda i: (i % 4 == 0, i % 4 == 2)))), {"name": "x", "tolerance": 0.01})
    assert v[0] == pytest.approx(0.5, abs=0.01) and v[3]
    v = criteria.face_share(ctx(run(**faces(lambda i: (i % 4 == 0, i % 8 == 2)))), {"name": "x", "tolerance": 0.05})
    assert v[0] == pytest.approx(2 / 3, abs=0.01) and not v[3]
    assert "face 1 fired at 151, face 2 at 75 of 601 sampled instants" == v[4]


def test_telecommand_refused_needs_the_mode_kept_too():
    """BadMac answered, but fsw changed mode anyway (it acted on the forged command)."""
    acted = dict(every_second(lambda t: SAFE if t < 6 or t >= 132 else VAT_DEORBIT),
                 **tc_acks([(6.0, 1, 0), (8.0, 2, 0), (131.0, 3, 1)]))
    v = criteria.telecommand_refused(ctx(run(), acted, scenario=FORGED_SCENARIO),
                                     {"name": "x", "command": "set-mode", "until_s": 150.0})
    assert not v[3] and "left for Safe at t = 132.0 s" in v[4]
    with pytest.raises(criteria.CriterionError, match="no forged or replayed 'arm'"):
        criteria.telecommand_refused(ctx(run(), acted, scenario=FORGED_SCENARIO), {"name": "x", "command": "arm"})


def test_the_averaged_checks_centre_on_the_measured_error():
    """expected_error: the seeds' mean error against the averaged model for the scenario's
    one tumble; the tolerance is around it."""
    fired = np.linspace(0, 0.8 * 0.0759 * 600, 601)          # 20 % below the model
    c = {"name": "x", "rel_tolerance": 0.05}
    context = ctx(run(firing_time_s=fired), averaged=(0.0759, 1.2e-6))
    assert not criteria.firing_fraction_vs_averaged(context, c)[3]
    assert criteria.firing_fraction_vs_averaged(context, dict(c, expected_error=-0.2))[3]
    assert not criteria.firing_fraction_vs_averaged(context, dict(c, expected_error=-0.3))[3]


def fault_run(forged_result, mode_of_t):
    """The shipped fault scenario's criteria on the telemetry of a build: TcAcks for its seven
    telecommands (the seventh the forged one), HkMode every second."""
    sc = scenario_mod.load("cubedealps_fault_response", short=True)
    acks = [(6.0, 1, 0), (6.5, 2, 0), (7.0, 3, 0), (101.0, 4, 0), (101.5, 5, 0), (102.0, 6, 0),
            (131.0, 7, forged_result)]
    telemetry = dict(every_second(mode_of_t, end_s=240), **tc_acks(acks))
    return ctx(run(n=481, end_s=240.0), telemetry, scenario=sc), {c["name"]: c for c in sc.criteria}


def test_the_fault_scenario_fails_a_build_that_accepts_any_mac():
    def designed(t):               # Safe after the gyro (61-101 s) and the frozen cup (151 s on)
        return SAFE if t < 6 or 61 <= t < 101.5 or t >= 151 else VAT_DEORBIT

    def obeys_forgery(t):
        return SAFE if t >= 131.5 else designed(t)
    names = ("forged_telecommand_refused", "rearmed_after_gyro")
    good, by_name = fault_run(1, designed)                       # BadMac
    assert all(v.passed for v in criteria.judge(good, [by_name[n] for n in names]))
    bad, by_name = fault_run(0, obeys_forgery)                   # Accepted: it went Safe
    verdicts = criteria.judge(bad, [by_name[n] for n in names])
    assert not any(v.passed for v in verdicts), verdicts
