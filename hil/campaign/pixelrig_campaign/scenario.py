"""A campaign scenario: a plant scenario file (config/scenarios/README.md) with the campaign's
own keys, and the files one run is made of.

Campaign keys (the plant ignores them; the runner strips them from the run's copy):
  mission_overrides: {dotted.path: value}   applied to the mission file for this scenario
                                            (both fsw and the plant read the result)
  campaign:
    telecommands: [{at_s, command, argument?, parameter?, value?}]   sent through the ground link
    cage_calibration: optional calibration file for cage_node (else cage_node calibrates)
    short: {duration_s, criteria: {name: {key: value}}}   --short: CI's version of the run
    blocked: why the scenario cannot pass yet (a known defect); it still runs, CI leaves it out
    full_blocked: why its full length cannot pass (the short version can: CI runs that one)
  criteria: [{name, check, ...}]            pass criteria (pixelrig_campaign/criteria.py)
"""
import copy
import os
from dataclasses import dataclass, field
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[3]
SCENARIO_DIR = ROOT / "config" / "scenarios"
MISSION_DIR = ROOT / "config" / "missions"


class ScenarioError(ValueError):
    """A scenario that cannot be run; the message names the file and the field."""


@dataclass
class Telecommand:
    at_s: float
    command: str
    argument: object = None
    parameter: str = None
    value: float = None

    def describe(self):
        what = self.command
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
    full_blocked: str = ""  # the full length cannot pass: why (campaign.full_blocked)
    faults_left_out: list = field(default_factory=list)

    @property
    def orbit_period_s(self):
        alt = (self.data.get("initial_orbit") or {}).get("altitude_km", 500.0)
        a = 6378137.0 + float(alt) * 1e3
        return 2 * 3.141592653589793 * (a ** 3 / 3.986004418e14) ** 0.5


def shipped():
    """The shipped campaign scenarios (those with criteria), by name."""
    out = {}
    for p in sorted(SCENARIO_DIR.glob("*.yaml")):
        try:
            data = yaml.safe_load(p.read_text()) or {}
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
        return p.resolve()
    known = shipped()
    if name_or_path in known:
        return known[name_or_path]
    raise ScenarioError(f"unknown scenario '{name_or_path}' (shipped: {', '.join(known)}; or give a file)")


def _require(where, data, key, kind):
    if key not in data:
        raise ScenarioError(f"{where}: {key}: missing")
    v = data[key]
    if kind is float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ScenarioError(f"{where}: {key}: must be a number, got {v!r}")
        return float(v)
    if not isinstance(v, kind):
        raise ScenarioError(f"{where}: {key}: must be a {kind.__name__}, got {v!r}")
    return v


def load(name_or_path, short=False, duration_s=None, seed=None):
    """Reads a campaign scenario; short applies its `campaign.short` block (CI's version)."""
    path = resolve(name_or_path)
    where = str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise ScenarioError(f"{where}: not valid YAML: {e}") from None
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
        by_name = {c.get("name"): c for c in criteria}
        for cname, change in changes.items():
            if cname not in by_name:
                raise ScenarioError(f"{where}: campaign.short.criteria.{cname}: no criterion of that name")
            if change == "skip":
                criteria.remove(by_name[cname])
            elif isinstance(change, dict):
                by_name[cname].update(change)
            else:
                raise ScenarioError(f"{where}: campaign.short.criteria.{cname}: a mapping of changes or 'skip'")
    if duration_s is not None:
        data["duration_s"] = float(duration_s)
    if seed is not None:
        data["seed"] = int(seed)
    mission = _require(where, data, "mission", str)
    if not (MISSION_DIR / f"{mission}.yaml").exists():
        raise ScenarioError(f"{where}: mission: no config/missions/{mission}.yaml")
    step_s = _require(where, data, "step_s", float)
    duration = _require(where, data, "duration_s", float)
    if step_s <= 0 or duration <= 0:
        raise ScenarioError(f"{where}: step_s and duration_s must be > 0")
    # A whole number of steps (the plant's rule), rounded down for --duration.
    data["duration_s"] = duration = round(int(duration / step_s + 1e-9) * step_s, 9)
    # A run cut short (--short, --duration) leaves out the faults it ends before (the plant
    # refuses a fault that starts after the end); they are named in the run's facts.
    faults = data.get("faults") or []
    data["faults"] = [f for f in faults if not isinstance(f, dict) or float(f.get("start_s", 0.0)) < duration]
    left_out = [f"{f.get('type')} on {f.get('target')} at {f.get('start_s')} s" for f in faults
                if isinstance(f, dict) and f not in data["faults"]]
    tcs = []
    for i, t in enumerate(campaign.get("telecommands") or []):
        if not isinstance(t, dict) or "at_s" not in t or "command" not in t:
            raise ScenarioError(f"{where}: campaign.telecommands[{i}]: needs at_s and command")
        tcs.append(Telecommand(float(t["at_s"]), str(t["command"]), t.get("argument"), t.get("parameter"),
                               t.get("value")))
    names = set()
    for i, c in enumerate(criteria):
        if not isinstance(c, dict) or "name" not in c or "check" not in c:
            raise ScenarioError(f"{where}: criteria[{i}]: needs name and check")
        if c["name"] in names:
            raise ScenarioError(f"{where}: criteria[{i}]: name '{c['name']}' used twice")
        names.add(c["name"])
    full_blocked = str(campaign.get("full_blocked") or "").strip()
    blocked = str(campaign.get("blocked") or "").strip() or ("" if short else full_blocked)
    overrides = data.get("mission_overrides") or {}
    if not isinstance(overrides, dict):
        raise ScenarioError(f"{where}: mission_overrides: must map dotted paths to values")
    return CampaignScenario(path=path, name=str(data.get("name", path.stem)), mission=mission, data=data,
                            duration_s=duration, step_s=step_s, seed=int(data.get("seed", 1)),
                            cage=bool((data.get("loop") or {}).get("cage", False)),
                            telecommands=sorted(tcs, key=lambda t: t.at_s), criteria=criteria,
                            mission_overrides=overrides, description=str(data.get("description", "")).strip(),
                            blocked=blocked, full_blocked=full_blocked, faults_left_out=left_out)


def mission_config(scenario):
    """The mission file's contents with the scenario's overrides applied (ScenarioError
    names a path that does not exist in the mission file)."""
    path = MISSION_DIR / f"{scenario.mission}.yaml"
    mission = yaml.safe_load(path.read_text())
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
