"""A campaign scenario is checked whole when it is loaded, before the rig starts (issue 7): a
criterion's check and parameters, every number finite and in range, the telecommands as the
ground would build them, the faults as the plant would read them. Found after the flight,
a bad criterion cost the run and threw away the other verdicts; nan, inf or text where a
number belongs gave tracebacks; a --duration under one step was rounded to an empty run."""
import ast
import inspect
import math

import pytest
import yaml

from pixelrig_campaign import cli, criteria, scenario

BASE = "cubedealps_fault_response"   # telecommands (one forged), faults and many checks


def write(tmp_path, change, base=BASE):
    data = yaml.safe_load((scenario.SCENARIO_DIR / f"{base}.yaml").read_text())
    change(data)
    path = tmp_path / "x.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def criterion(data, name):
    return next(c for c in data["criteria"] if c["name"] == name)


def refused(tmp_path, change, match, **load):
    path = write(tmp_path, change)
    with pytest.raises(scenario.ScenarioError, match=match):
        scenario.load(path, **load)


def setter(key, value):
    return lambda d: d.__setitem__(key, value)


# --- criteria ---------------------------------------------------------------------------

def test_an_unknown_check_is_refused_on_loading(tmp_path):
    refused(tmp_path, lambda d: criterion(d, "garbage_counted").__setitem__("check", "telemetry_atleast"),
            r"criteria 'garbage_counted': check: 'telemetry_atleast' unknown \(known: rate_below")


def test_a_criterion_missing_a_parameter_is_refused_on_loading(tmp_path):
    refused(tmp_path, lambda d: criterion(d, "garbage_ignored").pop("within_s"),
            r"criteria 'garbage_ignored': within_s: missing \(check mode_reached needs mode, within_s\)")


def test_a_misspelt_parameter_is_refused_not_defaulted(tmp_path):
    # max_silence (no _s) would have judged with the default 5 s
    refused(tmp_path, lambda d: criterion(d, "garbage_ignored").__setitem__("max_silence", 2.0),
            r"'garbage_ignored': max_silence: check mode_reached has no such parameter")


@pytest.mark.parametrize("value, match", [
    (float("nan"), r"min: must be a finite number .* got nan"),
    (float("inf"), r"min: must be a finite number .* got inf"),
    ("abc", r"min: must be a number, got 'abc'"),
    (True, r"min: must be a number, got True"),
])
def test_a_parameter_that_is_not_a_finite_number_is_refused(tmp_path, value, match):
    refused(tmp_path, lambda d: criterion(d, "garbage_counted").__setitem__("min", value), match)


def test_a_negative_time_is_refused(tmp_path):
    refused(tmp_path, lambda d: criterion(d, "garbage_ignored").__setitem__("within_s", -2.0),
            r"within_s: must be a finite number in \[0, inf\], got -2.0")


def test_an_unknown_mode_or_result_is_refused(tmp_path):
    refused(tmp_path, lambda d: criterion(d, "garbage_ignored").__setitem__("mode", "VatDeorbt"),
            r"mode: 'VatDeorbt' is not one of .*VatDeorbit")
    def bad_result(d):
        next(c for c in d["criteria"] if c["check"] == "telecommand_refused")["result"] = "BadMAC"
    refused(tmp_path, bad_result, r"result: 'BadMAC' is not one of .*BadMac")


@pytest.mark.parametrize("signal, match", [
    ("HkCounters", r"signal: must be Frame.signal, got 'HkCounters'"),
    ("HkCounter.unknown_id", r"signal: no frame 'HkCounter' in msgs/pixelrig.dbc"),
    ("HkCounters.unknown_ids", r"signal: HkCounters has no signal 'unknown_ids' \(it has .*unknown_id"),
])
def test_a_signal_the_bus_does_not_carry_is_refused(tmp_path, signal, match):
    # judged after the flight it was "nothing to judge: no HkCounter in the ground store"
    refused(tmp_path, lambda d: criterion(d, "garbage_counted").__setitem__("signal", signal), match)


def test_a_criterion_on_a_telecommand_the_scenario_never_sends_is_refused(tmp_path):
    def genuine(d):   # the forged Safe made genuine: telecommand_refused has nothing to judge
        d["campaign"]["telecommands"][-1]["forged"] = False
    refused(tmp_path, genuine, r"command: the scenario sends no forged or replayed 'set-mode' at or after")


def test_a_window_that_ends_before_it_starts_is_refused(tmp_path):
    def backwards(d):
        d["criteria"].append({"name": "band", "check": "altitude_band", "min_km": 600, "max_km": 640,
                              "from_s": 100.0, "to_s": 50.0})
    refused(tmp_path, backwards, r"'band': from_s 100 s must be before to_s 50 s")


def test_a_short_version_that_breaks_a_criterion_is_refused(tmp_path):
    def short_change(d):
        d["campaign"]["short"]["criteria"] = {"garbage_counted": {"min": float("nan")}}
    refused(tmp_path, short_change, r"garbage_counted': min: must be a finite number", short=True)
    refused(tmp_path, lambda d: d["campaign"]["short"].__setitem__("criteria", ["skip"]),
            r"campaign.short.criteria: must map criterion names", short=True)


def test_needs_run_of_nan_is_refused(tmp_path):
    refused(tmp_path, lambda d: criterion(d, "garbage_counted").__setitem__(
        "needs_run", {"s": float("nan"), "why": "x"}), r"needs_run: must be")


# --- the run's numbers --------------------------------------------------------------------

@pytest.mark.parametrize("key, value, match", [
    ("step_s", float("inf"), r"step_s: must be a finite number in \(0, 60\], got inf"),
    ("step_s", float("nan"), r"step_s: must be a finite number in \(0, 60\], got nan"),
    ("step_s", 0.0, r"step_s: must be a finite number in \(0, 60\], got 0.0"),
    ("step_s", -0.1, r"step_s: must be a finite number"),
    ("step_s", 1e-300, r"step_s: 1e-300 s makes 2.4e\+302 steps of 240 s \(at most 1e\+12\)"),
    ("duration_s", float("nan"), r"duration_s: must be a finite number"),
    ("duration_s", "abc", r"duration_s: must be a number, got 'abc'"),
    ("seed", "abc", r"seed: must be a whole number in \[0, 2\^53\], got 'abc'"),
    ("seed", -1, r"seed: must be a whole number"),
    ("seed", 2.5, r"seed: must be a whole number"),
    ("loop", {"cage": "yes"}, r"loop: must be \{cage: true or false\}"),
    ("initial_orbit", {"altitude_km": float("nan"), "inclination_deg": 97.8}, r"altitude_km: must be a finite"),
])
def test_a_number_of_the_run_that_is_not_finite_and_in_range_is_refused(tmp_path, key, value, match):
    refused(tmp_path, setter(key, value), match)


@pytest.mark.parametrize("duration, match", [
    (0.05, r"--duration: 0.05 s is shorter than one step of .* \(0.1 s\)"),
    (float("nan"), r"--duration: must be a finite number in \(0, 1e\+10\], got nan"),
    (float("inf"), r"--duration: must be a finite number"),
    (0.0, r"--duration: must be a finite number"),
    (-5.0, r"--duration: must be a finite number"),
])
def test_a_duration_option_under_one_step_or_not_finite_is_refused(duration, match):
    with pytest.raises(scenario.ScenarioError, match=match):
        scenario.load(BASE, duration_s=duration)


def test_a_seed_option_that_is_not_a_whole_number_is_refused():
    for seed in (-1, 2 ** 60, "abc", 1.5):
        with pytest.raises(scenario.ScenarioError, match=r"--seed: must be a whole number"):
            scenario.load(BASE, seed=seed)
    assert scenario.load(BASE, seed=0).seed == 0


# --- telecommands and faults ------------------------------------------------------------------

@pytest.mark.parametrize("tc, match", [
    ({"at_s": 2.0, "command": "set-mood", "argument": "Safe"}, r"telecommands\[0\]: unknown telecommand 'set-mood'"),
    ({"at_s": 2.0, "command": "set-mode", "argument": "Sleep"}, r"telecommands\[0\]: set-mode: 'Sleep' is not one of"),
    ({"at_s": float("nan"), "command": "arm"}, r"telecommands\[0\]: at_s: must be a finite number"),
    ({"at_s": -1.0, "command": "arm"}, r"telecommands\[0\]: at_s: must be a finite number"),
    ({"at_s": 2.0, "command": "arm", "forgd": True}, r"telecommands\[0\]: forgd: no such key"),
])
def test_a_telecommand_the_ground_would_refuse_is_refused_on_loading(tmp_path, tc, match):
    refused(tmp_path, lambda d: d["campaign"]["telecommands"].__setitem__(0, tc), match)


@pytest.mark.parametrize("fault, match", [
    ({"type": "sensor_stuk", "target": "gyro", "start_s": 1.0}, r"faults\[0\]: type: unknown fault 'sensor_stuk'"),
    ({"type": "sensor_stuck", "target": "gyroscope", "start_s": 1.0}, r"faults\[0\]: target: 'gyroscope' is not"),
    ({"type": "sensor_stuck", "target": "gyro", "start_s": "abc"}, r"faults\[0\]: start_s: must be a number"),
    ({"type": "sensor_stuck", "target": "gyro", "start_s": 500.0}, r"start_s: must be a finite number in \[0, 240\]"),
    ({"type": "sensor_stuck", "target": "gyro"}, r"faults\[0\]: start_s: missing"),
    ({"type": "sensor_stuck", "target": "gyro", "start_s": 1.0, "duration_s": float("inf")}, r"duration_s: must be"),
    ({"type": "pixel_failure", "target": "vat_grid", "pixel": 5000, "start_s": 0.0}, r"pixel: must be a whole"),
    ("gyro", r"faults\[0\]: must be a mapping"),
    ({"type": "frame_loss", "target": "gyro", "start_s": 1.0}, r"faults\[0\]: probability: missing"),
    ({"type": "frame_loss", "target": "gyro", "start_s": 1.0, "probability": 0.0}, r"probability: must be a finite number in \(0, 1\]"),
    ({"type": "frame_loss", "target": "gyro", "start_s": 1.0, "probability": 1.5}, r"probability: must be a finite number in \(0, 1\]"),
    ({"type": "frame_loss", "target": "bus", "start_s": 1.0, "probability": 0.1}, r"target: 'bus' is not one of faraday_cup"),
])
def test_a_fault_the_plant_would_refuse_is_refused_on_loading(tmp_path, fault, match):
    refused(tmp_path, lambda d: d["faults"].__setitem__(0, fault), match)


def test_a_cut_run_still_leaves_out_the_faults_after_its_end():
    sc = scenario.load(BASE, duration_s=70.0)
    assert [f["type"] for f in sc.data["faults"]] == ["pixel_failure", "bus_garbage", "error_frames", "error_frames",
                                                      "step_tick", "step_tick", "sensor_dropout"]
    assert sc.faults_left_out == ["sensor_stuck on faraday_cup at 150.0 s"]


@pytest.mark.parametrize("tc, match", [
    ({"at_s": 1.0, "command": "arm", "replay": True}, r"the replay t=1 s: replayed arm has no genuine arm"),
    ({"at_s": 9.0, "command": "set-mode", "argument": "Safe", "replay": True},
     r"no genuine set-mode with the same argument before it"),
    ({"at_s": 9.0, "command": "arm", "replay": True, "forged": True}, r"forged and replay"),
    ({"at_s": 9.0, "command": "arm", "replay": "yes"}, r"replay must be true or false"),
])
def test_a_replay_of_nothing_sent_before_is_refused(tmp_path, tc, match):
    refused(tmp_path, lambda d: d["campaign"]["telecommands"].append(tc), match)


def test_a_replay_carries_the_sequence_of_the_command_it_replays(tmp_path):
    path = write(tmp_path, lambda d: d["campaign"]["telecommands"].append(
        {"at_s": 110.0, "command": "set-mode", "argument": "VatDeorbit", "replay": True}))
    sc = scenario.load(path)
    i = next(i for i, t in enumerate(sc.telecommands) if t.replay)
    assert sc.telecommands[i].hostile and sc.telecommands[i].describe() == "t=110 s: replayed set-mode VatDeorbit"
    assert sc.sequence_of(i) == 4          # the 100 s set-mode VatDeorbit, not the 2 s one
    assert sc.sequence_of(i + 1) == i + 2  # the others keep their place


@pytest.mark.parametrize("fault, match", [
    ({"at_s": 50.0, "restart": "cage"}, r"rig_faults\[0\]: must be \{at_s, restart, down_s\}"),
    ({"at_s": 50.0, "restart": "bus_log", "down_s": 1.0}, r"restart: 'bus_log' is not a part the rig can restart"),
    ({"at_s": 0.0, "restart": "fsw", "down_s": 1.0}, r"at_s: must be a finite number in \(0"),
    ({"at_s": 300.0, "restart": "fsw", "down_s": 1.0}, r"at_s: 300 s is not before the end of the run \(240 s\)"),
    ({"at_s": 50.0, "restart": "fsw", "down_s": float("nan")}, r"down_s: must be a finite number"),
    ({"at_s": 50.0, "restart": "fsw", "down_s": 1000.0}, r"down_s: must be a finite number in \[0, 600\]"),
])
def test_a_rig_fault_the_rig_cannot_inject_is_refused(tmp_path, fault, match):
    refused(tmp_path, lambda d: d["campaign"].__setitem__("rig_faults", [fault]), match)


@pytest.mark.parametrize("change, match", [
    (lambda d: d["campaign"].__setitem__("rig_faults", [{"at_s": 50.0, "restart": "cage_node", "down_s": 1.0}]),
     r"restart: cage_node needs the cage in the loop on the bench"),
    (lambda d: d["campaign"].__setitem__("cage_backend", "lab"), r"campaign.cage_backend: must be one of model, bench"),
    (lambda d: d["campaign"].__setitem__("cage_backend", "bench"), r"cage_backend: bench needs the cage in the loop"),
    (lambda d: d["criteria"].append({"name": "c", "check": "cage_error_at_most", "max_nt": 500.0}),
     r"criteria 'c': the cage is not in the loop"),
])
def test_a_cage_fault_or_criterion_without_the_cage_it_needs_is_refused(tmp_path, change, match):
    refused(tmp_path, change, match)


@pytest.mark.parametrize("change, match", [
    (lambda d: criterion(d, "field_tracked_before_the_restart").__setitem__("percentile", 0.0),
     r"percentile: must be a finite number in \(0, 100\]"),
    (lambda d: criterion(d, "field_tracked_before_the_restart").__setitem__("percentile", 101.0),
     r"percentile: must be a finite number in \(0, 100\]"),
    (lambda d: d["campaign"].__setitem__("rig_faults", [{"at_s": 50.0, "restart": "fsw", "down_s": 1.0}]),
     r"max_safe_s: this run kills no cage_node"),
    (lambda d: d["loop"].__setitem__("cage", False), r"cage_backend: bench needs the cage in the loop"),
])
def test_the_cage_restart_scenario_refuses_what_it_cannot_judge(tmp_path, change, match):
    path = write(tmp_path, change, base="pogsat_cage_restart")
    with pytest.raises(scenario.ScenarioError, match=match):
        scenario.load(path)


def test_a_criterion_needs_an_input_the_runner_knows(tmp_path):
    refused(tmp_path, lambda d: d["criteria"][0].__setitem__("needs_input", "telepathy"),
            r"needs_input: 'telepathy' is not one of error_frames")


def test_only_fsw_under_qemu_user_cannot_receive_error_frames(tmp_path):
    from pixelrig_campaign.flight_build import FlightBuild
    assert "CAN_RAW_ERR_FILTER" in FlightBuild("bundle", "bundle:x").cannot_receive["error_frames"]
    for kind in ("host", "mutant", "ssh"):
        assert FlightBuild(kind, kind).cannot_receive == {}
    emulated = FlightBuild("ssh", "ssh://board", board_exec_wrapper="/usr/bin/qemu-aarch64-static")
    assert "qemu-aarch64-static on the board" in emulated.cannot_receive["error_frames"]
    sc = scenario.load("cubedealps_fault_response", short=True)
    assert [c["name"] for c in sc.criteria if c.get("needs_input") == "error_frames"] == ["bus_errors_reported"]


def test_a_cut_run_leaves_out_the_rig_faults_after_its_end(tmp_path):
    path = write(tmp_path, lambda d: d["campaign"].__setitem__("rig_faults", [
        {"at_s": 50.0, "restart": "fsw", "down_s": 1.0}, {"at_s": 200.0, "restart": "fsw", "down_s": 0.5}]))
    sc = scenario.load(path, duration_s=100.0)
    assert [(f.at_s, f.restart) for f in sc.rig_faults] == [(50.0, "fsw")]
    assert "t=200 s: fsw killed, started again 0.5 s later" in sc.faults_left_out


# --- the files themselves -----------------------------------------------------------------------

def test_a_directory_an_empty_or_a_garbage_file_is_refused(tmp_path):
    with pytest.raises(scenario.ScenarioError, match="not a scenario file"):
        scenario.load(tmp_path)
    (tmp_path / "empty.yaml").write_text("")
    with pytest.raises(scenario.ScenarioError, match="empty.yaml: must be a mapping"):
        scenario.load(tmp_path / "empty.yaml")
    (tmp_path / "binary.yaml").write_bytes(b"\x00\xff\xfe garbage")
    with pytest.raises(scenario.ScenarioError, match="binary.yaml: not a text file"):
        scenario.load(tmp_path / "binary.yaml")
    (tmp_path / "broken.yaml").write_text("name: [unclosed\n  mission: {\n")
    with pytest.raises(scenario.ScenarioError, match=r"broken.yaml: not valid YAML: [^\n]*$"):
        scenario.load(tmp_path / "broken.yaml")


def test_a_bad_scenario_is_refused_before_the_rig_starts(tmp_path, monkeypatch, capsys):
    """campaign run: the refusal comes from the loader; neither the bus nor the rig starts."""
    import os
    import subprocess
    from pixelrig_campaign import run

    def started(*_a, **_k):
        raise AssertionError("a process was started")
    for module, name in ((run, "run_one"), (cli, "_on_bus_or_reexec"), (os, "execv"), (subprocess, "Popen")):
        monkeypatch.setattr(module, name, started)
    path = write(tmp_path, lambda d: criterion(d, "garbage_ignored").pop("within_s"))
    assert cli.main(["run", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "within_s: missing" in err[0], err


# --- the table of parameters and criteria.py --------------------------------------------------

def _keys_read(fn, seen=None):
    """(keys read through _p without a default, every key read) by a check of criteria.py and
    the module's helpers it passes its criterion to, from its code."""
    seen = seen if seen is not None else set()
    seen.add(fn.__name__)
    required, every = set(), set()
    tree = ast.parse(inspect.getsource(fn))
    guarded = set()   # keys tested with `"k" in c`: what is read under them is optional
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare) and isinstance(node.left, ast.Constant) and \
                any(isinstance(op, ast.In) for op in node.ops):
            guarded.add(node.left.value)
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        name = getattr(node.func, "id", None)
        args = node.args
        if name == "_p" and len(args) >= 2 and isinstance(args[1], ast.Constant):
            key = args[1].value
            every.add(key)
            if len(args) == 2 and not any(k.arg == "default" for k in node.keywords) and key not in guarded:
                required.add(key)
        elif isinstance(node.func, ast.Attribute) and node.func.attr == "get" and \
                getattr(node.func.value, "id", None) == "c" and args and isinstance(args[0], ast.Constant):
            every.add(args[0].value)
        elif name and name not in seen and hasattr(criteria, name) and \
                any(getattr(a, "id", None) == "c" for a in args):
            r, e = _keys_read(getattr(criteria, name), seen)
            every |= e
            # a helper called only under `if "k" in c` (after_telecommand) reads optional keys
            required |= {k for k in r if k not in guarded}
    return required, every


def test_the_table_of_parameters_is_criteria_pys():
    assert set(scenario.CRITERION_KEYS) == set(criteria.CHECKS)
    for check, fn in criteria.CHECKS.items():
        required, optional = scenario.CRITERION_KEYS[check]
        read_required, read = _keys_read(fn)
        read -= {"name"}
        assert read_required == set(required), (check, read_required, required)
        assert read - set(scenario.COMMON_CRITERION_KEYS) <= set(required) | set(optional), (check, read)
        assert set(optional) <= read, (check, set(optional) - read)


def test_every_shipped_version_passes_the_checks():
    for name in scenario.shipped():
        for short in (False, True):
            sc = scenario.load(name, short=short)
            assert sc.criteria and math.isfinite(sc.duration_s), (name, short)


def test_a_key_given_twice_is_refused_naming_both_lines(tmp_path):
    """PyYAML would keep the second, fsw's reader the first: refused, not read two ways."""
    text = (scenario.SCENARIO_DIR / f"{BASE}.yaml").read_text()
    path = tmp_path / "twice.yaml"
    path.write_text(text + "\nseed: 7\nseed: 8\n")
    with pytest.raises(scenario.ScenarioError, match=r"twice.yaml:\d+: duplicate key 'seed' \(first at line \d+\)"):
        scenario.load(path)
