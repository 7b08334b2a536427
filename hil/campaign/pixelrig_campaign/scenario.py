"""A campaign scenario: a plant scenario file (config/scenarios/README.md) with the campaign's
own keys, and the files one run is made of.

Campaign keys (the plant ignores them; the runner strips them from the run's copy):
  mission_overrides: {dotted.path: value}   applied to the mission file for this scenario
                                            (both fsw and the plant read the result)
  campaign:
    telecommands: [{at_s, command, argument?, parameter?, value?, forged?, replay?}]   sent through the
                      ground link; replay: true sends again, byte for byte, the frames of the last
                      genuine telecommand of that command and argument before it (a recorded uplink)
    rig_faults: [{at_s, restart: fsw|ground_recorder|ground_link|cage_node, down_s}]   the part is
                      killed (SIGKILL) when the simulated time reaches at_s and started again down_s
                      of wall time later; cage_node only against the bench (cage_backend: bench)
    cage_calibration: optional calibration file for cage_node (else cage_node calibrates)
    cage_backend: model (default: the cage model inside cage_node) | bench (cage_bench, the lab
                      as a process of its own: supplies over SCPI with their I/O watchdogs)
    short: {duration_s, criteria: {name: {key: value}}}   --short: CI's version of the run
    blocked: why the scenario cannot pass yet (a known defect); it still runs, CI leaves it out
  criteria: [{name, check, ...}]            pass criteria (pixelrig_campaign/criteria.py); one
                                            this run cannot fail (a window past its end, a
                                            `needs_run: {s, why}` longer than it) is refused
"""
import copy
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from pixelrig_ground.yaml_file import DuplicateKeyError, load_yaml, load_yaml_text

ROOT = Path(__file__).resolve().parents[3]
SCENARIO_DIR = ROOT / "config" / "scenarios"
MISSION_DIR = ROOT / "config" / "missions"


SENSORS = ("faraday_cup", "gyro", "sun_sensor", "solar_array", "gnss", "magnetometer")


class ScenarioError(ValueError):
    """A scenario that cannot be run; the message names the file and the field."""


@dataclass
class Telecommand:
    at_s: float
    command: str
    argument: object = None
    parameter: str = None
    value: float = None
    forged: bool = False             # signed with a key that is not the mission's (an attacker's)
    replay: bool = False             # the recorded frames of an earlier genuine one, sent again

    @property
    def hostile(self):
        """Not the ground's own new command: forged or replayed (fsw must refuse it)."""
        return self.forged or self.replay

    def same_command(self, other):
        return (self.command, self.argument, self.parameter, self.value) == \
            (other.command, other.argument, other.parameter, other.value)

    def describe(self):
        what = ("forged " if self.forged else "replayed " if self.replay else "") + self.command
        if self.argument is not None:
            what += f" {self.argument}"
        if self.parameter is not None:
            what += f" {self.parameter}={self.value}"
        return f"t={self.at_s:g} s: {what}"


@dataclass
class CampaignScenario:
    path: Path
    name: str
    mission: str
    data: dict                       # the whole file, as read (plant keys and campaign keys)
    duration_s: float
    step_s: float
    seed: int
    cage: bool
    telecommands: list = field(default_factory=list)
    criteria: list = field(default_factory=list)
    mission_overrides: dict = field(default_factory=dict)
    description: str = ""
    blocked: str = ""       # this version (full or short) cannot pass yet: why
    faults_left_out: list = field(default_factory=list)
    criteria_left_out: list = field(default_factory=list)   # a cut run (--duration) cannot judge them: why
    rig_faults: list = field(default_factory=list)          # [RigFault], by at_s
    cage_backend: str = "model"      # campaign.cage_backend: model | bench

    def sequence_of(self, index):
        return sequence_of(self.telecommands, index)

    @property
    def orbit_period_s(self):
        alt = (self.data.get("initial_orbit") or {}).get("altitude_km", 500.0)
        a = 6378137.0 + float(alt) * 1e3
        return 2 * 3.141592653589793 * (a ** 3 / 3.986004418e14) ** 0.5


_FAST_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def shipped():
    """The shipped campaign scenarios (those with criteria), by name."""
    out = {}
    for p in sorted(SCENARIO_DIR.glob("*.yaml")):
        try:
            # libyaml's loader: the pure-Python one took 5 s for the shipped files in the VM.
            data = yaml.load(p.read_text(), Loader=_FAST_LOADER) or {}
        except yaml.YAMLError:
            continue
        if isinstance(data, dict) and isinstance(data.get("criteria"), list) and data["criteria"]:
            out[data.get("name", p.stem)] = p
    return out


def resolve(name_or_path):
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if not p.exists():
            raise ScenarioError(f"{p}: no such scenario file")
        if not p.is_file():
            raise ScenarioError(f"{p}: not a scenario file (a directory?)")
        return p.resolve()
    known = shipped()
    if name_or_path in known:
        return known[name_or_path]
    raise ScenarioError(f"unknown scenario '{name_or_path}' (shipped: {', '.join(known)}; or give a file)")


def _as_float(v):
    """float(v), an int too large for a double (YAML has no limit) as +-inf: the range checks
    then refuse it, where float() raised OverflowError."""
    try:
        return float(v)
    except OverflowError:
        return math.inf if v > 0 else -math.inf


def _require(where, data, key, kind):
    if key not in data:
        raise ScenarioError(f"{where}: {key}: missing")
    v = data[key]
    if kind is float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ScenarioError(f"{where}: {key}: must be a number, got {v!r}")
        return _as_float(v)
    if not isinstance(v, kind):
        raise ScenarioError(f"{where}: {key}: must be a {kind.__name__}, got {v!r}")
    return v


def _finite(where, key, v, lo=None, hi=None, lo_open=False):
    """v as a float: a number (not a bool), finite, in [lo, hi] ((lo, hi] with lo_open).
    The error names where and key (where alone for a command-line option: key None)."""
    what = f"{where}: {key}" if key else where
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ScenarioError(f"{what}: must be a number, got {v!r}")
    v = _as_float(v)
    low_bad = lo is not None and (v <= lo if lo_open else v < lo)
    if not math.isfinite(v) or low_bad or (hi is not None and v > hi):
        span = f"{'(' if lo_open else '['}{'-inf' if lo is None else f'{lo:g}'}, {'inf' if hi is None else f'{hi:g}'}]"
        raise ScenarioError(f"{what}: must be a finite number in {span}, got {v!r}")
    return v


# The plant's limits (sim_bridge/plant/plant/scenario.cpp): step in (0, 60] s, run in
# (0, 1e10] s and at most MAX_STEPS steps, seed a whole number in [0, 2^53].
MAX_STEP_S = 60.0
MAX_DURATION_S = 1e10
MAX_STEPS = 1e12
MAX_SEED = 2 ** 53


def _seed(what, v):
    if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= MAX_SEED:
        raise ScenarioError(f"{what}: must be a whole number in [0, 2^53], got {v!r}")
    return v


# What each check of criteria.py reads from its criterion: (required keys, optional keys).
# Keys in TEXT_KEYS are text, every other one a finite number (TIME_KEYS at least 0). A key
# no check reads is refused: a misspelt optional key would silently judge with its default.
# test_scenario_validation.py holds this table to criteria.py's code.
CRITERION_KEYS = {
    "rate_below": (("threshold_deg_s",), ("by_s",)),
    "rate_drop": (("min_drop_deg_s",), ("window_s",)),
    "total_at_most": (("column", "max"), ()),
    "total_at_least": (("column", "min"), ()),
    "truth_min_at_most": (("column", "max"), ()),
    "truth_min_at_least": (("column", "min"), ("from_s", "to_s")),
    "fraction_at_most": (("column", "of", "max"), ()),
    "firing_fraction_vs_averaged": (("rel_tolerance",), ("expected_error", "from_s", "to_s")),
    "along_track_impulse_vs_averaged": (("rel_tolerance",), ("expected_error", "from_s", "to_s")),
    "face_share": (("tolerance",), ("expected", "from_s", "to_s")),
    "mode_reached": (("mode", "within_s"), ("after_s", "until_s", "max_silence_s", "after_telecommand")),
    "no_firing_after_mode": (("mode",), ("after_s", "grace_s", "until_s")),
    "telecommand_refused": (("command",), ("result", "after_s", "until_s", "max_silence_s")),
    "telemetry_at_least": (("signal", "min"), ()),
    "telemetry_at_most": (("signal", "max"), ("from_s", "to_s")),
    "event_reported": (("event", "min"), ("count", "after_s", "until_s")),
    "rig_faults_survived": (("max_recover_s",), ("max_safe_s",)),
    "cage_error_at_most": (("max_nt",), ("percentile", "from_s", "to_s")),
    "plant_counter_at_least": (("counter", "min"), ()),
    "propellant_vs_burn": (("rel_tolerance",), ()),
    "altitude_band": (("min_km", "max_km"), ("from_s", "to_s")),
    "mean_altitude_held": (("max_change_km",), ("from_s", "to_s")),
    "nadir_pointing_error": (("p95_deg",), ("max_deg", "from_s", "to_s")),
    "targets_tracked": (("p95_deg",), ("from_s", "to_s")),
    "exhaustion_vs_truth": (("max_s",), ()),
    "exhaustion_forecast": (("lead_s", "rel_tolerance"), ()),
    "impulse_vs_plate_maximum": (("min",), ()),
    "drag_compensated": (("min", "max"), ("from_s", "to_s")),
    "dups_energy_vs_equations": (("rel_tolerance",), ("from_s", "to_s")),
}
COMMON_CRITERION_KEYS = ("name", "check", "unit", "needs_run", "needs_input", "description")
# What a criterion may need fsw to receive beyond its frames (needs_input): a flight build
# that cannot receive it has the criterion left out, saying why (flight_build.py).
INPUTS = {"error_frames": "the CAN controllers' error frames (protocol errors, bus-off)"}
TEXT_KEYS = ("column", "of", "mode", "after_telecommand", "command", "result", "signal", "counter", "unit",
             "description", "event", "count")
TIME_KEYS = ("by_s", "window_s", "from_s", "to_s", "after_s", "until_s", "within_s", "max_silence_s", "grace_s",
             "max_recover_s", "max_safe_s", "max_s", "lead_s")


def _check_criterion(where, c, telecommands):
    """ScenarioError for a criterion criteria.judge() would refuse, or judge with a value it
    does not mean, after the whole flight: its check, its keys and their values."""
    from .criteria import CHECKS
    from .monitor import MODE_NAMES, TC_RESULTS
    here = f"{where}: criteria '{c['name']}'"
    if c["check"] not in CHECKS:
        raise ScenarioError(f"{here}: check: '{c['check']}' unknown (known: {', '.join(CHECKS)})")
    required, optional = CRITERION_KEYS[c["check"]]
    for key in required:
        if key not in c:
            raise ScenarioError(f"{here}: {key}: missing (check {c['check']} needs {', '.join(required)})")
    allowed = set(required) | set(optional) | set(COMMON_CRITERION_KEYS)
    for key, v in c.items():
        if key not in allowed:
            raise ScenarioError(f"{here}: {key}: check {c['check']} has no such parameter "
                                f"(it reads {', '.join(required + optional)})")
        if key in ("name", "check", "needs_run"):
            continue
        if key == "needs_input":
            if v not in INPUTS:
                raise ScenarioError(f"{here}: needs_input: {v!r} is not one of {', '.join(INPUTS)}")
            continue
        if key in TEXT_KEYS:
            if not isinstance(v, str) or not v:
                raise ScenarioError(f"{here}: {key}: must be text, got {v!r}")
        else:
            _finite(here, key, v, lo=0.0 if key in TIME_KEYS else None)
    if "percentile" in c:
        _finite(here, "percentile", c["percentile"], 0.0, 100.0, lo_open=True)
    if "from_s" in c and "to_s" in c and not c["from_s"] < c["to_s"]:
        raise ScenarioError(f"{here}: from_s {c['from_s']:g} s must be before to_s {c['to_s']:g} s")
    if "mode" in c and c["mode"] not in MODE_NAMES.values():
        raise ScenarioError(f"{here}: mode: '{c['mode']}' is not one of {', '.join(MODE_NAMES.values())}")
    if "result" in c and c["result"] not in TC_RESULTS.values():
        raise ScenarioError(f"{here}: result: '{c['result']}' is not one of {', '.join(TC_RESULTS.values())}")
    if "signal" in c:   # judged "nothing to judge" after the flight if the bus has no such signal
        _check_signal(here, c["signal"])
    if "event" in c:    # fsw's one event table
        from .verify_target import event_ids
        from .rig import RigError
        try:
            event_ids([c["event"]])
        except RigError as e:
            raise ScenarioError(f"{here}: event: {e}") from None
    if c.get("count", "events") not in ("events", "argument_sum"):
        raise ScenarioError(f"{here}: count: must be events or argument_sum, got {c['count']!r}")
    # The telecommand a criterion judges must be one the scenario sends (criteria.py's
    # _telecommand_index, with the same rule: the first of that name at or after after_s).
    for key, hostile in (("after_telecommand", False), ("command", True)):
        if key in c:
            after = float(c.get("after_s", 0.0))
            if not any(t.command == c[key] and t.at_s >= after - 1e-9 and t.hostile == hostile for t in telecommands):
                kind = "forged or replayed" if hostile else "genuine"
                raise ScenarioError(f"{here}: {key}: the scenario sends no {kind} '{c[key]}' at or after "
                                    f"{after:g} s (campaign.telecommands)")


def _check_signal(here, text):
    """Frame.signal of the bus definition (msgs/pixelrig.dbc)."""
    from pixelrig_msgs import database
    frame, _, signal = text.partition(".")
    messages = {m.name: m for m in database().messages}
    if not signal or "." in signal:
        raise ScenarioError(f"{here}: signal: must be Frame.signal, got '{text}'")
    if frame not in messages:
        raise ScenarioError(f"{here}: signal: no frame '{frame}' in msgs/pixelrig.dbc")
    names = [x.name for x in messages[frame].signals]
    if signal not in names:
        raise ScenarioError(f"{here}: signal: {frame} has no signal '{signal}' (it has {', '.join(names)})")


FAULT_TARGETS = {"sensor_stuck": SENSORS, "sensor_dropout": SENSORS, "noise_burst": SENSORS,
                 "pixel_failure": ("vat_grid", "dups_grid"), "thruster_failure": ("hall_thruster",),
                 "bus_garbage": ("bus",), "frame_loss": SENSORS, "error_frames": ("bus",), "step_tick": ("bus",)}
BUS_FAULTS = ("bus_garbage", "error_frames", "step_tick")   # their target defaults to the bus
FAULT_CHOICES = {"error_frames": ("error", ("protocol", "controller", "bus_off"), "protocol"),
                 "step_tick": ("tick", ("duplicate", "stale"), None)}   # kind: (key, values, default)


def _check_fault(where, f, duration_s):
    """ScenarioError for a fault the plant would refuse (scenario.cpp's read_fault) once the
    whole rig is up, it being the last process to start."""
    if not isinstance(f, dict):
        raise ScenarioError(f"{where}: must be a mapping {{type, target, start_s, duration_s}}")
    kind = f.get("type")
    if kind not in FAULT_TARGETS:
        raise ScenarioError(f"{where}: type: unknown fault {kind!r} ({', '.join(FAULT_TARGETS)})")
    target = f.get("target", "bus" if kind in BUS_FAULTS else None)
    if target not in FAULT_TARGETS[kind]:
        raise ScenarioError(f"{where}: target: {target!r} is not one of {', '.join(FAULT_TARGETS[kind])}")
    if "start_s" not in f:
        raise ScenarioError(f"{where}: start_s: missing")
    _finite(where, "start_s", f["start_s"], 0.0, duration_s)
    if "duration_s" in f:
        _finite(where, "duration_s", f["duration_s"], 0.0, MAX_DURATION_S, lo_open=True)
    if "noise_scale" in f:
        _finite(where, "noise_scale", f["noise_scale"], 0.0, 1e6)
    if kind in FAULT_CHOICES:
        key, values, default = FAULT_CHOICES[kind]
        if key not in f and default is None:
            raise ScenarioError(f"{where}: {key}: missing ({kind} needs one of {', '.join(values)})")
        if f.get(key, default) not in values:
            raise ScenarioError(f"{where}: {key}: must be one of {', '.join(values)}, got {f[key]!r}")
    if kind == "frame_loss":
        if "probability" not in f:
            raise ScenarioError(f"{where}: probability: missing (frame_loss loses each frame with it)")
        _finite(where, "probability", f["probability"], 0.0, 1.0, lo_open=True)
    for key, hi in (("face", 1), ("frames_per_step", 1000), ("pixel", 4095)):
        v = f.get(key)
        if key in f and not (key == "pixel" and v == "random"):
            if isinstance(v, bool) or not isinstance(v, int) or not (1 if key == "frames_per_step" else 0) <= v <= hi:
                raise ScenarioError(f"{where}: {key}: must be a whole number up to {hi}, got {v!r}")


# Times a criterion judges at or up to; one beyond the end of the run is judged over less
# than it says (the part the run lacks can never fail it).
WINDOW_KEYS = ("from_s", "to_s", "until_s", "by_s")


def _refuse_if_it_cannot_fail(where, c, duration_s):
    """ScenarioError for a criterion this run cannot fail: a window past the run's end, a
    start at or after it, or a run shorter than the criterion's own `needs_run: {s, why}`
    (e.g. a battery criterion needs a night)."""
    here = f"{where}: criteria '{c['name']}'"
    for key in WINDOW_KEYS + ("after_s",):
        v = c.get(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            continue
        if v > duration_s + 1e-9 or (key == "after_s" and v >= duration_s):
            raise ScenarioError(f"{here}: {key}: {v:g} s is not inside the run ({duration_s:g} s): it would be "
                                f"judged over less than it says; give a window inside the run, or skip it "
                                f"(campaign.short.criteria)")
    needs = c.get("needs_run")
    if needs is None:
        return
    s = needs.get("s") if isinstance(needs, dict) else None
    if isinstance(s, bool) or not isinstance(s, (int, float)) or not math.isfinite(_as_float(s)) or s <= 0 \
            or not needs.get("why"):
        raise ScenarioError(f"{here}: needs_run: must be {{s: shortest run that can fail it, why: ...}}")
    if duration_s < float(needs["s"]):
        raise ScenarioError(f"{here}: cannot fail in a run of {duration_s:g} s (needs {float(needs['s']):g} s: "
                            f"{str(needs['why']).strip()}); skip it (campaign.short.criteria) or fly longer")


@dataclass
class RigFault:
    at_s: float          # simulated time of the kill
    restart: str         # the part: a process of the rig (rig.py)
    down_s: float        # wall time between the kill and the start again

    def describe(self):
        return f"t={self.at_s:g} s: {self.restart} killed, started again {self.down_s:g} s later"


# The parts the runner can kill and start again (rig.Rig.restart). cage_node only against
# the bench: with the model backend the supplies and coils live inside cage_node and die
# with it, so there is nothing left to be made safe or to take over.
RESTARTABLE = ("fsw", "ground_recorder", "ground_link", "cage_node")
CAGE_BACKENDS = ("model", "bench")


def _rig_faults(where, specs, duration_s, left_out=None, cage_backend=None):
    """The checked rig faults; one at or after the end is an error, or, in a run cut short
    (left_out a list), left out and named there."""
    if not isinstance(specs, list):
        raise ScenarioError(f"{where}: campaign.rig_faults: must be a list")
    out = []
    for i, f in enumerate(specs):
        here = f"{where}: campaign.rig_faults[{i}]"
        if not isinstance(f, dict) or set(f) != {"at_s", "restart", "down_s"}:
            raise ScenarioError(f"{here}: must be {{at_s, restart, down_s}}, got {f!r}")
        if f["restart"] not in RESTARTABLE:
            raise ScenarioError(f"{here}: restart: {f['restart']!r} is not a part the rig can restart "
                                f"({', '.join(RESTARTABLE)})")
        if f["restart"] == "cage_node" and cage_backend != "bench":
            raise ScenarioError(f"{here}: restart: cage_node needs the cage in the loop on the bench "
                                f"(loop.cage: true, campaign.cage_backend: bench): with the model backend "
                                f"the supplies die with cage_node")
        at_s = _finite(here, "at_s", f["at_s"], 0.0, MAX_DURATION_S, lo_open=True)
        fault = RigFault(at_s, f["restart"], _finite(here, "down_s", f["down_s"], 0.0, 600.0))
        if at_s >= duration_s:
            if left_out is None:
                raise ScenarioError(f"{here}: at_s: {at_s:g} s is not before the end of the run ({duration_s:g} s)")
            left_out.append(fault.describe())
            continue
        out.append(fault)
    return sorted(out, key=lambda f: f.at_s)


def sequence_of(telecommands, index):
    """The sequence number telecommand `index` carries on the bus: index + 1 (the runner
    numbers them in order), a replay the one of the command it replays."""
    if not telecommands[index].replay:
        return index + 1
    return replayed_index(telecommands, index) + 1


def replayed_index(telecommands, index):
    """Index of the genuine telecommand a replay at `index` sends again: the last one of the
    same command and argument scheduled before it; None if there is none."""
    t = telecommands[index]
    earlier = [i for i in range(index) if not telecommands[i].hostile and telecommands[i].same_command(t)]
    return earlier[-1] if earlier else None


def _telecommands(where, specs):
    """The campaign's telecommands, each built as the ground segment would build it (its
    name, argument and range: config/ground/telecommands.yaml)."""
    from pixelrig_ground.telecommand import CommandRefused, Telecommand as GroundTelecommand, definitions
    if not isinstance(specs, list):
        raise ScenarioError(f"{where}: campaign.telecommands: must be a list")
    defs = definitions() if specs else None
    tcs = []
    for i, t in enumerate(specs):
        here = f"{where}: campaign.telecommands[{i}]"
        if not isinstance(t, dict) or "at_s" not in t or "command" not in t:
            raise ScenarioError(f"{here}: needs at_s and command")
        unknown = set(t) - {"at_s", "command", "argument", "parameter", "value", "forged", "replay"}
        if unknown:
            raise ScenarioError(f"{here}: {', '.join(sorted(unknown))}: no such key "
                                f"(at_s, command, argument, parameter, value, forged, replay)")
        for flag in ("forged", "replay"):
            if not isinstance(t.get(flag, False), bool):
                raise ScenarioError(f"{here}: {flag} must be true or false")
        if t.get("forged") and t.get("replay"):
            raise ScenarioError(f"{here}: forged and replay: a replay sends a genuine command's frames again")
        at_s = _finite(here, "at_s", t["at_s"], 0.0, MAX_DURATION_S)   # one after the end is never sent
        spec = Telecommand(at_s, str(t["command"]), t.get("argument"), t.get("parameter"), t.get("value"),
                           bool(t.get("forged", False)), bool(t.get("replay", False)))
        try:
            GroundTelecommand.build(spec.command, argument=spec.parameter if spec.parameter is not None
                                    else spec.argument, value=spec.value, sequence=i + 1, defs=defs)
        except CommandRefused as e:
            raise ScenarioError(f"{here}: {e}") from None
        tcs.append(spec)
    tcs.sort(key=lambda t: t.at_s)
    for i, t in enumerate(tcs):
        if t.replay and replayed_index(tcs, i) is None:
            raise ScenarioError(f"{where}: campaign.telecommands: the replay {t.describe()} has no genuine "
                                f"{t.command} with the same argument before it to replay")
    return tcs


def load(name_or_path, short=False, duration_s=None, seed=None):
    """Reads a campaign scenario; short applies its `campaign.short` block (CI's version)."""
    path = resolve(name_or_path)
    where = str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)
    try:
        data = load_yaml_text(path.read_text(), where)
    except DuplicateKeyError as e:
        raise ScenarioError(str(e)) from None
    except OSError as e:
        raise ScenarioError(f"{where}: cannot be read: {e.strerror}") from None
    except UnicodeDecodeError:
        raise ScenarioError(f"{where}: not a text file (not UTF-8)") from None
    except yaml.YAMLError as e:
        raise ScenarioError(f"{where}: not valid YAML: {' '.join(str(e).split())}") from None
    if not isinstance(data, dict):
        raise ScenarioError(f"{where}: must be a mapping of keys (config/scenarios/README.md)")
    data = copy.deepcopy(data)
    campaign = data.get("campaign") or {}
    if not isinstance(campaign, dict):
        raise ScenarioError(f"{where}: campaign: must be a mapping")
    criteria = data.get("criteria") or []
    if not isinstance(criteria, list):
        raise ScenarioError(f"{where}: criteria: must be a list of checks (hil/campaign/README.md)")
    criteria = copy.deepcopy(criteria)
    if short:
        block = campaign.get("short")
        if not isinstance(block, dict):
            raise ScenarioError(f"{where}: campaign.short: missing (the short version CI runs)")
        if "duration_s" in block:
            data["duration_s"] = _require(f"{where}: campaign.short", block, "duration_s", float)
        changes = block.get("criteria") or {}
        if not isinstance(changes, dict):
            raise ScenarioError(f"{where}: campaign.short.criteria: must map criterion names to changes or 'skip'")
        # Only the criteria that can have a name: the others are refused below, by index (an
        # item that is no mapping, or a name that is a list, raised AttributeError/TypeError
        # here: found by tests/fuzz/python/fuzz_scenario.py).
        by_name = {c["name"]: c for c in criteria if isinstance(c, dict) and isinstance(c.get("name"), str)}
        for cname, change in changes.items():
            if cname not in by_name:
                raise ScenarioError(f"{where}: campaign.short.criteria.{cname}: no criterion of that name")
            if change == "skip":
                criteria.remove(by_name[cname])
            elif isinstance(change, dict):
                by_name[cname].update(change)
            else:
                raise ScenarioError(f"{where}: campaign.short.criteria.{cname}: a mapping of changes or 'skip'")
    mission = _require(where, data, "mission", str)
    if not (MISSION_DIR / f"{mission}.yaml").exists():
        raise ScenarioError(f"{where}: mission: no config/missions/{mission}.yaml")
    step_s = _finite(where, "step_s", _require(where, data, "step_s", float), 0.0, MAX_STEP_S, lo_open=True)
    file_duration = _finite(where, "duration_s", _require(where, data, "duration_s", float), 0.0, MAX_DURATION_S,
                            lo_open=True)
    duration = file_duration
    if duration_s is not None:
        duration = _finite("--duration", None, duration_s, 0.0, MAX_DURATION_S, lo_open=True)
        if duration < step_s:
            raise ScenarioError(f"--duration: {duration:g} s is shorter than one step of {where} ({step_s:g} s)")
    if duration / step_s > MAX_STEPS:
        raise ScenarioError(f"{where}: step_s: {step_s:g} s makes {duration / step_s:.3g} steps of "
                            f"{duration:g} s (at most {MAX_STEPS:g})")
    # A whole number of steps (the plant's rule), rounded down for --duration.
    data["duration_s"] = duration = round(int(duration / step_s + 1e-9) * step_s, 9)
    if seed is not None:
        data["seed"] = _seed("--seed", seed)
    seed_value = _seed(f"{where}: seed", data.get("seed", 1))
    faults = data.get("faults") or []
    if not isinstance(faults, list):
        raise ScenarioError(f"{where}: faults: must be a list")
    for i, f in enumerate(faults):
        _check_fault(f"{where}: faults[{i}]", f, file_duration)
    # A run cut short (--short, --duration) leaves out the faults it ends before (the plant
    # refuses a fault that starts after the end); they are named in the run's facts.
    data["faults"] = [f for f in faults if float(f["start_s"]) < duration]
    left_out = [f"{f.get('type')} on {f.get('target')} at {f.get('start_s')} s" for f in faults
                if f not in data["faults"]]
    tcs = _telecommands(where, campaign.get("telecommands") or [])
    names = set()
    for i, c in enumerate(criteria):
        if not isinstance(c, dict) or "name" not in c or "check" not in c:
            raise ScenarioError(f"{where}: criteria[{i}]: needs name and check")
        if not isinstance(c["name"], str) or not c["name"] or not isinstance(c["check"], str):
            raise ScenarioError(f"{where}: criteria[{i}]: name and check must be text")
        if c["name"] in names:
            raise ScenarioError(f"{where}: criteria[{i}]: name '{c['name']}' used twice")
        names.add(c["name"])
        _check_criterion(where, c, tcs)
    # The file's own versions (full, short) must not carry a criterion they cannot fail; a
    # run cut shorter still (--duration) leaves such criteria out, by name, as its faults.
    criteria_left_out = []
    for c in list(criteria):
        try:
            _refuse_if_it_cannot_fail(where, c, duration)
        except ScenarioError as e:
            if duration_s is None:
                raise
            criteria.remove(c)
            criteria_left_out.append(str(e).removeprefix(f"{where}: "))
    loop = data.get("loop") or {}
    if not isinstance(loop, dict) or not isinstance(loop.get("cage", False), bool):
        raise ScenarioError(f"{where}: loop: must be {{cage: true or false}}")
    cage_backend = campaign.get("cage_backend", "model")
    if cage_backend not in CAGE_BACKENDS:
        raise ScenarioError(f"{where}: campaign.cage_backend: must be one of {', '.join(CAGE_BACKENDS)}, "
                            f"got {cage_backend!r}")
    if cage_backend == "bench" and not loop.get("cage", False):
        raise ScenarioError(f"{where}: campaign.cage_backend: bench needs the cage in the loop (loop.cage: true)")
    for c in criteria:
        if c["check"] == "cage_error_at_most" and not loop.get("cage", False):
            raise ScenarioError(f"{where}: criteria '{c['name']}': the cage is not in the loop (loop.cage: false)")
    rig_faults = _rig_faults(where, campaign.get("rig_faults") or [], duration,
                             left_out if (short or duration_s is not None) else None,
                             cage_backend if loop.get("cage", False) else None)
    for c in criteria:
        if "max_safe_s" in c and not any(f.restart == "cage_node" for f in rig_faults):
            raise ScenarioError(f"{where}: criteria '{c['name']}': max_safe_s: this run kills no cage_node "
                                f"(campaign.rig_faults)")
    if not rig_faults:
        for c in criteria:
            if c["check"] == "rig_faults_survived":
                raise ScenarioError(f"{where}: criteria '{c['name']}': this run injects no rig fault "
                                    f"(campaign.rig_faults) for it to judge")
    if "full_blocked" in campaign:
        raise ScenarioError(f"{where}: campaign.full_blocked: no longer read: a full length that cannot pass "
                            "is `campaign.blocked`")
    blocked = str(campaign.get("blocked") or "").strip()
    overrides = data.get("mission_overrides") or {}
    if not isinstance(overrides, dict):
        raise ScenarioError(f"{where}: mission_overrides: must map dotted paths to values")
    orbit = data.get("initial_orbit") or {}
    if not isinstance(orbit, dict):
        raise ScenarioError(f"{where}: initial_orbit: must be a mapping")
    if "altitude_km" in orbit:   # the plant's range; the report's orbit period is made of it
        _finite(f"{where}: initial_orbit", "altitude_km", orbit["altitude_km"], 100.0, 40000.0)
    return CampaignScenario(path=path, name=str(data.get("name", path.stem)), mission=mission, data=data,
                            duration_s=duration, step_s=step_s, seed=seed_value,
                            cage=loop.get("cage", False),
                            telecommands=sorted(tcs, key=lambda t: t.at_s), criteria=criteria,
                            mission_overrides=overrides, description=str(data.get("description", "")).strip(),
                            blocked=blocked, faults_left_out=left_out,
                            criteria_left_out=criteria_left_out,
                            rig_faults=rig_faults, cage_backend=cage_backend)


def mission_config(scenario):
    """The mission file's contents with the scenario's overrides applied (ScenarioError
    names a path that does not exist in the mission file)."""
    path = MISSION_DIR / f"{scenario.mission}.yaml"
    try:
        mission = load_yaml(path)
    except DuplicateKeyError as e:  # fsw refuses it too: the run would never start
        raise ScenarioError(str(e)) from None
    for dotted, value in scenario.mission_overrides.items():
        node = mission
        keys = str(dotted).split(".")
        for k in keys[:-1]:
            if not isinstance(node, dict) or k not in node:
                raise ScenarioError(f"{scenario.path.name}: mission_overrides: {dotted}: "
                                    f"config/missions/{scenario.mission}.yaml has no '{k}'")
            node = node[k]
        if not isinstance(node, dict) or keys[-1] not in node:
            raise ScenarioError(f"{scenario.path.name}: mission_overrides: {dotted}: "
                                f"config/missions/{scenario.mission}.yaml has no '{keys[-1]}'")
        node[keys[-1]] = value
    return mission


def write_run_files(scenario, folder):
    """mission.yaml and scenario.yaml of one run, in folder: what fsw and the plant read.
    Returns (mission_path, scenario_path)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    mission = mission_config(scenario)
    # The scenario's epoch is the plant's t = 0; fsw must count from the same instant (its
    # navigation reads orbit.epoch_utc: Earth rotation, Sun, IGRF). A mission epoch left
    # behind would put fsw's Earth and Sun months away from the plant's.
    if scenario.data.get("epoch_utc"):
        mission.setdefault("orbit", {})["epoch_utc"] = str(scenario.data["epoch_utc"])
    mission_path = folder / "mission.yaml"
    mission_path.write_text(f"# config/missions/{scenario.mission}.yaml with the overrides of "
                            f"{scenario.path.name}\n" + yaml.safe_dump(mission, sort_keys=False))
    plant = {k: v for k, v in scenario.data.items() if k not in ("campaign", "criteria", "mission_overrides",
                                                                   "description")}
    plant["mission_file"] = os.path.relpath(mission_path, folder)
    scenario_path = folder / "scenario.yaml"
    scenario_path.write_text(f"# {scenario.path.name} as run (duration, seed and mission file of this run)\n"
                             + yaml.safe_dump(plant, sort_keys=False))
    return mission_path, scenario_path
