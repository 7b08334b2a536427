"""Where HexSat's ground targets are as the truth flies past them: the Earth's orientation
(the plant's: IAU-1982 GMST and Lieske precession, sim_bridge/plant/earth), the angle of the
satellite past each target in the orbit plane (as fsw's dups_pointing measures it), and how
far body -z (the plate's nadir face, which active ground tracking points at the target)
looks from it. Also the targets a scenario schedules along its predicted ground track.

Angles follow docs/physics.md section 2 (active ground tracking, Eqs. 24-30): theta the
true anomaly past the target, positive once the satellite has passed it."""
import math
from datetime import datetime, timezone

import numpy as np

DEG = math.pi / 180.0
ARCSEC = DEG / 3600.0
MU = 3.986004418e14             # as the plant's two-body term
J2 = 1.08262668e-3
R_EQUATOR = 6378137.0
_J2000 = datetime(2000, 1, 1, 12, 0, 0, tzinfo=timezone.utc)


def days_since_j2000(epoch_utc):
    """Days of UTC since 2000-01-01T12:00:00 of an ISO time 'YYYY-MM-DDThh:mm:ssZ'."""
    t = datetime.strptime(str(epoch_utc), "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=timezone.utc)
    return (t - _J2000).total_seconds() / 86400.0


def _rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def _rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def gmst_rad(days_ut1):
    """IAU-1982 Greenwich mean sidereal time (the plant's earth::gmst_rad)."""
    t = days_ut1 / 36525.0
    whole = math.floor(days_ut1)
    deg = 280.46061837 + 360.0 * (days_ut1 - whole) + 0.98564736629 * days_ut1 + t * t * (0.000387933 - t / 38710000.0)
    return (deg % 360.0) * DEG           # Python's % is never negative (C's fmod can be)


def precession(days_tt):
    """ECI (J2000) -> mean of date, Lieske et al. (1977) (the plant's earth::precession)."""
    t = days_tt / 36525.0
    zeta = ((0.017998 * t + 0.30188) * t + 2306.2181) * t * ARCSEC
    theta = ((-0.041833 * t - 0.42665) * t + 2004.3109) * t * ARCSEC
    z = ((0.018203 * t + 1.09468) * t + 2306.2181) * t * ARCSEC
    return _rot_z(-z) @ _rot_y(theta) @ _rot_z(-zeta)


def eci_to_ecef(days_utc, tt_minus_utc_s):
    """The plant's Earth orientation: R3(GMST) P, the precession taken at the UTC day's start."""
    day_start = math.floor(days_utc + 0.5) - 0.5
    return _rot_z(gmst_rad(days_utc)) @ precession(day_start + tt_minus_utc_s / 86400.0)


def target_ecef(latitude_deg, longitude_deg):
    """Unit vector of a target at geocentric latitude and east longitude."""
    la, lo = latitude_deg * DEG, longitude_deg * DEG
    return np.array([math.cos(la) * math.cos(lo), math.cos(la) * math.sin(lo), math.sin(la)])


def target_in_eci(target, t_s, epoch_days, tt_minus_utc_s):
    """The target's unit vector in ECI at each time (3 x N)."""
    e = target_ecef(target["latitude_deg"], target["longitude_deg"])
    return np.column_stack([eci_to_ecef(epoch_days + t / 86400.0, tt_minus_utc_s).T @ e for t in t_s])


def pass_geometry(r, v, target_eci):
    """(theta, cross-track angle) [rad] of the satellite at r, v (3 x N) against a target's
    unit vectors (3 x N): theta the signed angle past the target's projection on the orbit
    plane, the cross-track angle the target's angle from that plane (fsw's
    DupsPointingController::target_anomaly_rad)."""
    h = np.cross(r.T, v.T).T
    h /= np.linalg.norm(h, axis=0)
    cross = np.arcsin(np.clip((target_eci * h).sum(axis=0), -1, 1))
    t_p = target_eci - (target_eci * h).sum(axis=0) * h
    theta = np.arctan2((np.cross(t_p.T, r.T).T * h).sum(axis=0), (t_p * r).sum(axis=0))
    return theta, cross


def line_of_sight_error_rad(r, v, target_eci, nadir_face_eci, radius_m):
    """Angle between the plate's nadir face (body -z in ECI, 3 x N) and the line from the
    satellite to the target's point on the ground track (its projection on the orbit plane at
    the Earth's radius): what active ground tracking points at (Eqs. 24-30 take the target on
    the ground track; a target off it is tracked at its along-track position)."""
    h = np.cross(r.T, v.T).T
    h /= np.linalg.norm(h, axis=0)
    t_p = target_eci - (target_eci * h).sum(axis=0) * h
    t_p /= np.linalg.norm(t_p, axis=0)
    los = radius_m * t_p - r
    los /= np.linalg.norm(los, axis=0)
    return np.arccos(np.clip((los * nadir_face_eci).sum(axis=0), -1, 1))


def passes(theta, cross, half_window_rad, max_cross_track_rad):
    """Index ranges [(i0, i1)] (i1 exclusive) of the rows where the satellite is within the
    tracking window of a target on this pass."""
    inside = (np.abs(theta) <= half_window_rad) & (np.abs(cross) <= max_cross_track_rad)
    edges = np.diff(np.concatenate([[0], inside.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def _j2_rates(a, inclination_rad):
    """Secular J2 rates of a circular orbit: (RAAN rate, argument-of-latitude rate) [rad/s]."""
    n = math.sqrt(MU / a ** 3)
    k = 1.5 * J2 * (R_EQUATOR / a) ** 2
    c2 = math.cos(inclination_rad) ** 2
    return -k * n * math.cos(inclination_rad), n * (1.0 + 0.5 * k * (5 * c2 - 1) + 0.5 * k * (3 * c2 - 1))


def predicted_sub_points(altitude_km, inclination_deg, raan_deg, u0_deg, times_s, epoch_utc, tt_minus_utc_s):
    """Geocentric (latitude, longitude) [deg] under a circular orbit at the given times, J2's
    secular drift included: where a scenario puts the targets it schedules. The truth decides
    whether they are passed; this only has to land them near the ground track."""
    a = R_EQUATOR + altitude_km * 1e3
    i = inclination_deg * DEG
    raan_rate, u_rate = _j2_rates(a, i)
    epoch = days_since_j2000(epoch_utc)
    out = []
    for t in times_s:
        raan, u = raan_deg * DEG + raan_rate * t, u0_deg * DEG + u_rate * t
        r_eci = np.array([math.cos(raan) * math.cos(u) - math.sin(raan) * math.sin(u) * math.cos(i),
                          math.sin(raan) * math.cos(u) + math.cos(raan) * math.sin(u) * math.cos(i),
                          math.sin(u) * math.sin(i)])
        e = eci_to_ecef(epoch + t / 86400.0, tt_minus_utc_s) @ r_eci
        out.append((math.degrees(math.asin(e[2])), math.degrees(math.atan2(e[1], e[0]))))
    return out


def scheduled_times(start_s, end_s, orbit_period_s, half_window_deg, duty_cycle):
    """Evenly spaced target passes at docs/physics.md's n_cycles = floor(T zeta / (2 dt_tracking))
    per orbit (dt_tracking: the 2 half windows of true anomaly at the orbit's rate)."""
    dt_tracking = 2 * half_window_deg / 360.0 * orbit_period_s
    n_cycles = math.floor(orbit_period_s * duty_cycle / (2 * dt_tracking) + 1e-9)
    if n_cycles < 1:
        return []
    spacing = orbit_period_s / n_cycles
    return list(np.arange(start_s + spacing / 2, end_s, spacing))


def main(argv=None):
    """Print the YAML targets of a scenario's ground-tracking phase (scheduled_times at the
    duty cycle, placed by predicted_sub_points): `python -m pixelrig_campaign.ground_track
    --altitude-km 400 --inclination-deg 51.6 --u0-deg 90 --from-s 16661 --to-s 33322
    --duty 0.2 --epoch 2025-03-20T12:00:00Z`."""
    import argparse
    p = argparse.ArgumentParser(prog="ground_track", description=main.__doc__)
    p.add_argument("--altitude-km", type=float, required=True)
    p.add_argument("--inclination-deg", type=float, required=True)
    p.add_argument("--raan-deg", type=float, default=0.0)
    p.add_argument("--u0-deg", type=float, default=0.0, help="argument of latitude at t = 0")
    p.add_argument("--from-s", type=float, required=True)
    p.add_argument("--to-s", type=float, required=True)
    p.add_argument("--duty", type=float, required=True, help="zeta of n_cycles")
    p.add_argument("--half-window-deg", type=float, default=2.0)
    p.add_argument("--epoch", required=True)
    p.add_argument("--tt-minus-utc-s", type=float, default=69.184)
    a = p.parse_args(argv)
    period = 2 * math.pi * math.sqrt((R_EQUATOR + a.altitude_km * 1e3) ** 3 / MU)
    times = scheduled_times(a.from_s, a.to_s, period, a.half_window_deg, a.duty)
    points = predicted_sub_points(a.altitude_km, a.inclination_deg, a.raan_deg, a.u0_deg, times, a.epoch,
                                  a.tt_minus_utc_s)
    for k, (t, (la, lo)) in enumerate(zip(times, points)):
        print(f"- {{name: t{k + 1:02d}, latitude_deg: {la:.3f}, longitude_deg: {lo:.3f}}}   # pass near t = {t:.0f} s")


if __name__ == "__main__":
    main()
