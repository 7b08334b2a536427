"""Nothing to judge is a failure (issue 15, part 3): a check given an empty window, a 0/0
fraction or a series the ground never received fails with "nothing to judge: ...", a clock
that cannot place the telemetry is an error naming its file, "stays" means to the end of
the run, and a scenario carrying a criterion its run cannot fail is refused on loading."""
import numpy as np
import pytest
import yaml

from pixelrig_campaign import criteria, scenario
from pixelrig_campaign.records import RecordError, Series, load_clock

VAT_DEORBIT, SAFE = 3, 1


def truth(n=601, end_s=600.0):
    t = np.linspace(0.0, end_s, n)
    z = np.zeros(n)
    return {"time_s": t, "omega_body_x_rad_s": z + 0.5, "omega_body_y_rad_s": z, "omega_body_z_rad_s": z,
            "firing_time_s": z.copy(), "firing_outside_cone_s": z.copy(), "altitude_m": z + 250e3}


def ctx_with(tr, telemetry=None):
    return criteria.Context(tr, telemetry or {}, {}, {}, None, ".", {})


def hk_mode(times, modes):
    return {"HkMode": Series(t_s=list(times), values={"mode": list(modes)})}


def verdict(ctx, c):
    (v,) = criteria.judge(ctx, [dict(c, name="x")])
    return v


def assert_nothing_to_judge(ctx, c, why):
    v = verdict(ctx, c)
    assert not v.passed
    assert v.detail.startswith("nothing to judge: "), v.detail
    assert why in v.detail, v.detail


def test_fraction_of_nothing_fails():
    # nothing fired, so nothing fired outside the cone: 0/0, which used to count as 0, a pass
    assert_nothing_to_judge(ctx_with(truth()), {"check": "fraction_at_most", "column": "firing_outside_cone_s",
                                                "of": "firing_time_s", "max": 0.45}, "0/0")


def test_a_window_with_no_rows_fails():
    assert_nothing_to_judge(ctx_with(truth()), {"check": "altitude_band", "from_s": 300.4, "to_s": 300.6,
                                                "min_km": 200, "max_km": 300}, "fewer than two truth rows")


def test_a_window_past_the_end_of_the_run_fails():
    # [300, 16000] s judged on a 600 s run would judge 300 s and say 15700
    assert_nothing_to_judge(ctx_with(truth()), {"check": "altitude_band", "from_s": 300.0, "to_s": 16000.0,
                                                "min_km": 200, "max_km": 300}, "not the window [300, 16000] s")


def test_an_empty_truth_fails():
    assert_nothing_to_judge(ctx_with(truth(n=1)), {"check": "altitude_band", "min_km": 200, "max_km": 300},
                            "1 row")


def test_a_signal_never_received_fails():
    # used to read as 0, which passes any min <= 0
    assert_nothing_to_judge(ctx_with(truth()), {"check": "telemetry_at_least", "signal": "HkCounters.unknown_id",
                                                "min": 0}, "no HkCounters in the ground store")


def test_no_mode_reports_fail():
    c = {"check": "mode_reached", "mode": "VatDeorbit", "after_s": 0.0, "within_s": 2.0}
    assert_nothing_to_judge(ctx_with(truth()), c, "no HkMode in the ground store")
    assert_nothing_to_judge(ctx_with(truth()), {"check": "no_firing_after_mode", "mode": "Safe"},
                            "no HkMode in the ground store")


def test_no_firing_after_a_mode_reported_at_the_very_end_fails():
    # Safe reported in the last second: no truth left to see whether anything fired
    tel = hk_mode([0.0, 599.5], [VAT_DEORBIT, SAFE])
    assert_nothing_to_judge(ctx_with(truth(), tel), {"check": "no_firing_after_mode", "mode": "Safe", "grace_s": 1.0},
                            "fewer than two truth rows")


def test_a_rate_drop_over_overlapping_windows_fails():
    assert_nothing_to_judge(ctx_with(truth()), {"check": "rate_drop", "min_drop_deg_s": -1.0, "window_s": 400.0},
                            "shorter than two windows")


def test_a_rate_below_by_after_the_end_fails():
    assert_nothing_to_judge(ctx_with(truth()), {"check": "rate_below", "threshold_deg_s": 60.0, "by_s": 50400.0},
                            "before by_s = 50400 s")


def test_stays_means_to_the_end_of_the_run():
    """fsw that drops to Safe after 40 % of the run used to pass a criterion without until_s."""
    c = {"check": "mode_reached", "mode": "VatDeorbit", "after_s": 0.0, "within_s": 2.0}
    times = np.arange(0.0, 601.0)
    kept = hk_mode(times, [VAT_DEORBIT] * len(times))
    assert verdict(ctx_with(truth(), kept), c).passed
    dropped = hk_mode(times, [VAT_DEORBIT if t < 240 else SAFE for t in times])
    v = verdict(ctx_with(truth(), dropped), c)
    assert not v.passed and "left for Safe at t = 240.0 s" in v.detail
    # with until_s the stay ends there
    assert verdict(ctx_with(truth(), dropped), dict(c, until_s=239.0)).passed


def test_silence_is_not_staying():
    """fsw that stops reporting (dead, or its downlink) cannot show it kept the mode."""
    c = {"check": "mode_reached", "mode": "VatDeorbit", "after_s": 0.0, "within_s": 2.0}
    times = np.arange(0.0, 241.0)           # reports stop at 40 % of the run
    v = verdict(ctx_with(truth(), hk_mode(times, [VAT_DEORBIT] * len(times))), c)
    assert not v.passed and "no HkMode for 360.0 s from t = 240.0 s" in v.detail
    gap = np.concatenate((np.arange(0.0, 100.0), np.arange(110.0, 601.0)))   # 11 s of silence
    assert not verdict(ctx_with(truth(), hk_mode(gap, [VAT_DEORBIT] * len(gap))), c).passed
    assert verdict(ctx_with(truth(), hk_mode(gap, [VAT_DEORBIT] * len(gap))), dict(c, max_silence_s=12.0)).passed


def test_a_clock_of_fewer_than_two_rows_is_an_error_naming_it(tmp_path):
    clock = tmp_path / "clock.csv"
    head = "# wall time (ns since 1970, kernel receive time of StepTick) -> simulated time\nwall_ns,sim_time_s\n"
    clock.write_text(head)
    with pytest.raises(RecordError, match="clock.csv: 0 row"):
        load_clock(clock)
    clock.write_text(head + "1000,0.0\n")
    with pytest.raises(RecordError, match="clock.csv: 1 row"):
        load_clock(clock)
    with pytest.raises(RecordError, match="nothere.csv: the run's clock"):
        load_clock(tmp_path / "nothere.csv")
    clock.write_text(head + "1000,0.0\n2000,0.1\n")
    wall, sim = load_clock(clock)
    assert list(wall) == [1000, 2000] and list(sim) == [0.0, 0.1]


def write_scenario(tmp_path, change):
    data = yaml.safe_load((scenario.SCENARIO_DIR / "hexsat_250km_to_exhaustion.yaml").read_text())
    change(data)
    path = tmp_path / "x.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_criterion_the_run_cannot_fail_is_refused_on_loading(tmp_path):
    # power_kept over the short version's 10 sunlit minutes: refused, with its reason
    path = write_scenario(tmp_path, lambda d: d["campaign"]["short"]["criteria"].pop("power_kept"))
    with pytest.raises(scenario.ScenarioError, match="power_kept': cannot fail in a run of 600 s .*first shadow"):
        scenario.load(path, short=True)
    # a window past the end of the version's run
    path = write_scenario(tmp_path, lambda d: d["campaign"]["short"]["criteria"].pop("pointing_before"))
    with pytest.raises(scenario.ScenarioError, match="pointing_before': to_s: 6900 s is not inside the run"):
        scenario.load(path, short=True)
    # the shipped file loads, and the full length keeps the criterion
    assert "power_kept" in [c["name"] for c in scenario.load("hexsat_250km_to_exhaustion").criteria]
    assert "power_kept" not in [c["name"] for c in scenario.load("hexsat_250km_to_exhaustion", short=True).criteria]


def test_needs_run_must_say_why(tmp_path):
    def no_why(d):
        next(c for c in d["criteria"] if c["name"] == "power_kept")["needs_run"] = {"s": 1578.0}
    with pytest.raises(scenario.ScenarioError, match="needs_run: must be"):
        scenario.load(write_scenario(tmp_path, no_why))


def test_every_shipped_version_loads():
    for name in scenario.shipped():
        for short in (False, True):
            sc = scenario.load(name, short=short)
            assert sc.criteria and not sc.criteria_left_out, (name, short)


def test_silence_is_judged_by_fsw_uptime_not_by_the_downlink_latency():
    """Reports delayed by the downlink and delivered in a burst are not silence: fsw's own
    uptime_s shows each one was sent; a report that never came leaves a gap in it."""
    c = {"check": "mode_reached", "mode": "VatDeorbit", "after_s": 0.0, "within_s": 2.0}
    uptime = np.arange(0.0, 601.0)
    received = uptime + 0.2
    received[300:307] = 306.3 + 0.01 * np.arange(7)       # 300..306 s held up, then a burst
    delayed = {"HkMode": Series(t_s=list(received), values={"mode": [VAT_DEORBIT] * 601, "uptime_s": list(uptime)})}
    assert verdict(ctx_with(truth(), delayed), c).passed
    keep = np.r_[0:300, 307:601]                          # 300..306 s never came
    lost = {"HkMode": Series(t_s=list(received[keep]), values={"mode": [VAT_DEORBIT] * len(keep),
                                                               "uptime_s": list(uptime[keep])})}
    v = verdict(ctx_with(truth(), lost), c)
    assert not v.passed and "no HkMode for 8.0 s from t = 299.2 s" in v.detail


def test_a_restarted_fsw_counts_its_uptime_from_its_own_boot():
    """fsw killed at 61 s and booted again at 64 s (campaign.rig_faults): its uptime_s starts
    again from 0. One shift for the whole run put the second boot's reports 63 s early (a
    silence of 63 s at the end, cubedealps_rig_faults); each boot has its own."""
    c = {"check": "mode_reached", "mode": "VatDeorbit", "after_s": 0.0, "within_s": 2.0}
    first = np.arange(0.0, 62.0)                          # sent at 0..61 s, received 0.2 s later
    second = np.arange(0.0, 537.0)                        # booted at 64 s
    uptime = np.r_[first, second]
    received = np.r_[first + 0.2, second + 64.2]
    reports = {"HkMode": Series(t_s=list(received), values={"mode": [VAT_DEORBIT] * len(uptime),
                                                            "uptime_s": list(uptime)})}
    assert verdict(ctx_with(truth(), reports), c).passed
    keep = np.r_[0:62, 62:300, 310:len(uptime)]           # the second boot's 238..247 s never came
    lost = {"HkMode": Series(t_s=list(received[keep]), values={"mode": [VAT_DEORBIT] * len(keep),
                                                               "uptime_s": list(uptime[keep])})}
    v = verdict(ctx_with(truth(), lost), c)
    assert not v.passed and "no HkMode for 11.0 s from t = 301.2 s" in v.detail
