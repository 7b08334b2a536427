"""Scenario loading and the criteria, without a bus: each check on a made-up truth where the
answer is known, so that a wrong check fails here."""
import math
import types

import numpy as np
import pytest
import yaml

from pixelrig_campaign import criteria, scenario
from pixelrig_campaign.records import Series, load_truth, RecordError


def ctx_with(truth, modes=None, summary=None):
    tel = {}
    if modes is not None:
        tel["HkMode"] = Series(t_s=[t for t, _ in modes], values={"mode": [m for _, m in modes]})
    return criteria.Context(truth, tel, summary or {}, {}, None, ".", {})


def spin_down(n=101, start=30.0, end=4.0):
    t = np.linspace(0, 1000, n)
    rate = np.linspace(start, end, n) * math.pi / 180
    z = np.zeros(n)
    return {"time_s": t, "omega_body_x_rad_s": rate, "omega_body_y_rad_s": z, "omega_body_z_rad_s": z,
            "firing_time_s": np.linspace(0, 50, n)}


def test_every_shipped_scenario_loads_full_and_short():
    names = scenario.shipped()
    assert {"cubedealps_1f", "cubedealps_2f", "cubedealps_fault_response", "pogsat_detumble",
            "pogsat_orbit_lowering"} <= set(names)
    for name in names:
        full, short = scenario.load(name), scenario.load(name, short=True)
        assert short.duration_s <= full.duration_s
        for c in full.criteria:
            assert c["check"] in criteria.CHECKS, (name, c)


def test_overrides_reach_the_mission_file(tmp_path):
    sc = scenario.load("cubedealps_2f")
    mission_path, scenario_path = scenario.write_run_files(sc, tmp_path)
    import yaml
    assert yaml.safe_load(mission_path.read_text())["thruster"]["layout"] == "2F"
    plant = yaml.safe_load(scenario_path.read_text())
    assert "criteria" not in plant and "campaign" not in plant and plant["mission_file"] == "mission.yaml"


def test_fsw_and_the_plant_share_the_scenario_epoch(tmp_path):
    import yaml
    sc = scenario.load("hexsat_nadir_tracking_400km")
    mission_path, _ = scenario.write_run_files(sc, tmp_path)
    assert yaml.safe_load(mission_path.read_text())["orbit"]["epoch_utc"] == sc.data["epoch_utc"]
    assert sc.data["epoch_utc"] != yaml.safe_load((scenario.MISSION_DIR / "hexsat.yaml").read_text())["orbit"]["epoch_utc"]


def test_the_retired_full_blocked_key_is_refused(tmp_path):
    data = yaml.safe_load((scenario.SCENARIO_DIR / "pogsat_detumble.yaml").read_text())
    data["campaign"]["full_blocked"] = "the propellant runs out"
    path = tmp_path / "x.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(scenario.ScenarioError, match="campaign.full_blocked: no longer read"):
        scenario.load(path)


def test_a_bad_override_names_the_path(tmp_path):
    sc = scenario.load("cubedealps_1f")
    sc.mission_overrides = {"thruster.no_such_key": 1}
    with pytest.raises(scenario.ScenarioError, match="thruster.no_such_key"):
        scenario.write_run_files(sc, tmp_path)


def test_unknown_scenario_lists_the_shipped_ones():
    with pytest.raises(scenario.ScenarioError, match="cubedealps_1f"):
        scenario.load("no_such_scenario")


def test_rate_below_finds_the_time_it_stays_below():
    ctx = ctx_with(spin_down())
    measured, _, _, ok, detail = criteria.rate_below(ctx, {"name": "x", "threshold_deg_s": 6.0, "by_s": 1000})
    assert ok and measured < 6.0
    # 30 -> 4 deg/s linearly crosses 6 at 923 s; the first 10-s sample below is 930 s
    assert "t = 930 s" in detail
    _, _, _, ok, _ = criteria.rate_below(ctx, {"name": "x", "threshold_deg_s": 6.0, "by_s": 900})
    assert not ok


def test_rate_below_fails_a_rate_that_comes_back():
    tr = spin_down()
    tr["omega_body_x_rad_s"][-1] = 10 * math.pi / 180
    _, _, _, ok, _ = criteria.rate_below(ctx_with(tr), {"name": "x", "threshold_deg_s": 6.0})
    assert not ok


def test_rate_drop_sign():
    assert criteria.rate_drop(ctx_with(spin_down()), {"name": "x", "min_drop_deg_s": 20})[3]
    assert not criteria.rate_drop(ctx_with(spin_down(start=4, end=30)), {"name": "x", "min_drop_deg_s": 0.1})[3]


def test_mode_reached_and_no_firing_after_it():
    tr = spin_down()
    # VatDeorbit, then Safe from 500 s, reported every second to the end of the run
    modes = [(float(s), 3 if s < 500 else 1) for s in range(0, 1001)]
    c = {"name": "x", "mode": "Safe", "after_s": 400.0, "within_s": 150.0}
    delay = criteria.mode_reached(ctx_with(tr, modes), c)
    assert delay[3] and delay[0] == pytest.approx(100.0)
    assert not criteria.mode_reached(ctx_with(tr, modes), dict(c, within_s=50.0))[3]
    # firing_time grows all along in spin_down(): after Safe that is a failure
    assert not criteria.no_firing_after_mode(ctx_with(tr, modes), {"name": "x", "mode": "Safe", "after_s": 400})[3]
    tr["firing_time_s"] = np.minimum(tr["firing_time_s"], 10.0)  # stopped at t = 200 s
    assert criteria.no_firing_after_mode(ctx_with(tr, modes), {"name": "x", "mode": "Safe", "after_s": 400})[3]


def test_mode_reached_after_a_telecommand_counts_from_its_acceptance():
    from pixelrig_campaign.scenario import Telecommand
    sc = types.SimpleNamespace(telecommands=[Telecommand(2.0, "set-mode", "VatDeorbit"), Telecommand(2.0, "arm"),
                                             Telecommand(100.0, "set-mode", "VatDeorbit")])
    tel = {"HkMode": Series(t_s=[5.0, 9.0, 10.0, 11.0, 104.0, 105.0], values={"mode": [1, 1, 1, 3, 1, 3]}),
           # set-mode (sequence 1) accepted at 10.2 s after 8 s of uplink latency; a rejected
           # (result 2) copy of the third earlier, then accepted at 104.5 s
           "TcAck": Series(t_s=[10.2, 10.4, 103.0, 104.5],
                           values={"sequence": [1, 2, 3, 3], "result": [0, 0, 2, 0]})}
    ctx = criteria.Context(spin_down(), tel, {}, {}, sc, ".", {})
    # the reaction only: the stay is judged elsewhere (these reports are sparse on purpose)
    c = {"name": "x", "mode": "VatDeorbit", "after_telecommand": "set-mode", "within_s": 2.0, "until_s": 0.0}
    r = criteria.mode_reached(ctx, c)
    assert r[3] and r[0] == pytest.approx(0.8)              # reported at 11.0 s, accepted at 10.2 s
    # judged from the scheduled time instead, the same run fails on the uplink's latency
    assert not criteria.mode_reached(ctx, {"name": "x", "mode": "VatDeorbit", "after_s": 0.0, "within_s": 2.0,
                                           "until_s": 0.0})[3]
    r = criteria.mode_reached(ctx, dict(c, after_s=50.0))   # the second set-mode, accepted at 104.5 s
    assert r[3] and r[0] == pytest.approx(0.5)
    tel["TcAck"] = Series(t_s=[10.4], values={"sequence": [2], "result": [0]})  # set-mode never accepted
    assert not criteria.mode_reached(ctx, c)[3]
    with pytest.raises(criteria.CriterionError, match="sends no .*'fire-enable'"):
        criteria.mode_reached(ctx, dict(c, after_telecommand="fire-enable"))


def test_propellant_vs_burn_uses_anode_and_cathode_flows():
    mission = {"actuators": {"hall_thruster": {"thrust_mn": 7.0, "specific_impulse_s": 1000.0,
                                               "standard_gravity_m_s2": 9.80665, "cathode_flow_kg_s": 1e-7}}}
    burn = 1000.0
    used = burn * (7e-3 / (9.80665 * 1000.0) + 1e-7)
    tr = {"time_s": np.array([0.0, 2000.0]), "firing_time_s": np.array([0.0, burn]),
          "propellant_used_kg": np.array([0.0, used])}
    ctx = criteria.Context(tr, {}, {}, mission, None, ".", {})
    assert criteria.propellant_vs_burn(ctx, {"name": "x", "rel_tolerance": 1e-6})[3]
    tr["propellant_used_kg"] = np.array([0.0, used * 1.02])
    assert not criteria.propellant_vs_burn(ctx, {"name": "x", "rel_tolerance": 0.01})[3]


def test_unknown_check_is_an_error_naming_it():
    with pytest.raises(criteria.CriterionError, match="no_such_check"):
        criteria.judge(ctx_with(spin_down()), [{"name": "a", "check": "no_such_check"}])


def test_truncated_truth_is_an_error_naming_the_file(tmp_path):
    p = tmp_path / "truth.csv"
    p.write_text("# c\n# c\ntime_s,a\n0,1\n1,2,3\n")
    with pytest.raises(RecordError, match="truth.csv"):
        load_truth(p)


def test_interval95_of_known_samples():
    from pixelrig_campaign.pool import interval95
    mean, half = interval95([1.0, 2.0, 3.0])
    assert mean == pytest.approx(2.0)
    assert half == pytest.approx(4.303 * 1.0 / math.sqrt(3))   # s = 1, t(0.975, 2) = 4.303
    assert math.isnan(interval95([5.0])[1])


def test_a_cut_run_leaves_out_the_faults_after_its_end():
    sc = scenario.load("cubedealps_fault_response", duration_s=70.0)
    assert [f["target"] for f in sc.data["faults"]] == ["vat_grid", "bus", "bus", "bus", "bus", "bus", "gyro"]
    assert sc.faults_left_out == ["sensor_stuck on faraday_cup at 150.0 s"]
    # ... and the criteria it cannot judge, each with why
    assert "gyro_dropout_goes_safe" not in [c["name"] for c in sc.criteria]
    assert any(w.startswith("criteria 'gyro_dropout_goes_safe': until_s: 100 s is not inside the run (70 s)")
               for w in sc.criteria_left_out)
    assert "garbage_ignored" in [c["name"] for c in sc.criteria]      # until 59 s: inside
