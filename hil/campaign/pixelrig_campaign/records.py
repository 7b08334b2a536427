"""What a finished run recorded, loaded for judging and plotting:
- truth: the plant's time series (sim_bridge ~truth_csv; columns as sim_bridge/standalone/
  time_series.hpp, the run's totals included);
- telemetry: fsw's frames as the ground store holds them (received over the ground link),
  decoded from msgs/pixelrig.dbc and placed on the simulated clock (clock.csv);
- cage: /cage/status from the rosbag (Debian's rosbag module, run by Debian's python);
- plant_summary: sim_bridge's final JSON summary.
Damage in any of them is an error naming the file; nothing is repaired or dropped silently."""
import json
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pixelrig_msgs import codec

HERE = Path(__file__).resolve().parent
SYSTEM_PYTHON = "/usr/bin/python3"


class RecordError(RuntimeError):
    pass


def load_truth(path):
    path = Path(path)
    if not path.exists() or path.stat().st_size == 0:
        raise RecordError(f"{path}: the plant's truth was not written")
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    if len(lines) < 3:
        raise RecordError(f"{path}: fewer than two rows")
    names = lines[0].strip().split(",")
    try:
        # Empty fields (a sensor not sampled at that row) read as NaN.
        data = np.genfromtxt(lines[1:], delimiter=",", dtype=float, invalid_raise=True)
    except ValueError as e:
        raise RecordError(f"{path}: malformed truth series: {e}") from None
    data = np.atleast_2d(data)
    if data.shape[1] != len(names):
        raise RecordError(f"{path}: {data.shape[1]} values per row for {len(names)} columns")
    return {name: data[:, i] for i, name in enumerate(names)}


def load_clock(path):
    rows = np.loadtxt(path, delimiter=",", skiprows=2, ndmin=2) if Path(path).exists() else np.zeros((0, 2))
    return rows[:, 0], rows[:, 1]


@dataclass
class Series:
    """One frame's decoded signals over simulated time."""
    t_s: list = field(default_factory=list)
    values: dict = field(default_factory=dict)

    def array(self, signal):
        return np.asarray(self.values.get(signal, []), dtype=float)


def load_telemetry(store, clock_path):
    """{frame name: Series} of the downlink frames in the store, on the simulated clock."""
    from pixelrig_ground.store import StoreReader, StoreError
    wall, sim = load_clock(clock_path)
    out = {}
    damage = []
    try:
        reader = StoreReader(str(store))
    except StoreError as e:
        raise RecordError(f"{store}: {e}") from None
    try:
        for f in reader:
            try:
                name, values = codec.decode(f.can_id, f.data)
            except codec.FrameError as e:
                damage.append(f"frame {f.id} of {f.part}: {e}")
                continue
            name = getattr(name, "name", name)
            s = out.setdefault(name, Series())
            t = float(np.interp(f.t_ns, wall, sim)) if len(wall) else 0.0
            s.t_s.append(t)
            for k, v in values.items():
                s.values.setdefault(k, []).append(float(v))
        damage += [str(d) for d in getattr(reader, "damage", [])]
    finally:
        reader.close()
    return out, damage


def load_cage(bag):
    """/cage/status as arrays (time_s, error_t[3]), or None without a cage in the bag."""
    bag = Path(bag)
    if not bag.exists():
        return None
    out = bag.with_suffix(".cage.csv")
    r = subprocess.run([SYSTEM_PYTHON, str(HERE / "bag_to_csv.py"), str(bag), "/cage/status", str(out)],
                       capture_output=True, text=True, env={"PATH": "/usr/bin:/bin"})
    if r.returncode != 0:
        raise RecordError(f"{bag}: cannot be read: {r.stderr.strip()[-400:]}")
    if not out.exists() or out.stat().st_size == 0:
        return None
    data = np.atleast_1d(np.genfromtxt(out, names=True, delimiter=",", dtype=float))
    if data.size == 0:
        return None
    return {name: data[name] for name in data.dtype.names}


def load_json(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise RecordError(f"{path}: {e}") from None
