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
import warnings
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
    """(wall ns, simulated s) of the run's StepTicks: the map that puts the store's frames on
    the run's clock. Fewer than two rows is no map at all (every frame would land at one
    instant, t = 0), so it is an error naming the file, as is a wall time that goes back."""
    path = Path(path)
    if not path.exists():
        raise RecordError(f"{path}: the run's clock (wall time -> simulated time) was not written")
    try:
        with warnings.catch_warnings():       # an empty file is reported below, by name
            warnings.simplefilter("ignore", UserWarning)
            rows = np.loadtxt(path, delimiter=",", skiprows=2, ndmin=2)
    except ValueError as e:
        raise RecordError(f"{path}: malformed clock: {e}") from None
    if rows.shape[0] < 2 or rows.shape[1] != 2:
        raise RecordError(f"{path}: {rows.shape[0]} row(s) of wall time -> simulated time; "
                          f"at least two are needed to place the telemetry on the run's clock")
    if np.any(np.diff(rows[:, 0]) < 0):
        raise RecordError(f"{path}: wall time goes back (rows out of order)")
    return rows[:, 0], rows[:, 1]


def clock_short_of_plant(clock_path, plant_summary, step_s):
    """Why the run's clock does not reach the plant's last StepTick, or None if it does. A
    clock that ends early places every frame received after its end at that end: telemetry
    that looks silent to the run's end, blamed on fsw (CI: 'no HkMode for 7.9 s')."""
    _, sim = load_clock(clock_path)
    last_tick = float(plant_summary.get("sim_time_s", 0.0)) - step_s
    if sim[-1] < last_tick - 0.5 * step_s:
        return (f"{clock_path}: the bus monitor's clock ends at t = {sim[-1]:.2f} s, the plant's "
                f"last StepTick was at t = {last_tick:.2f} s")
    return None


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
            t = float(np.interp(f.t_ns, wall, sim))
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


def downlink_names():
    """The frames fsw sends to the ground (the DBC's Fsw -> GroundLink), by CAN id."""
    from pixelrig_msgs import database
    return {m.frame_id: m.name for m in database().messages
            if "Fsw" in m.senders and "GroundLink" in {r for s in m.signals for r in s.receivers}}


def _inside(stamp, windows):
    """Whether a candump -L time '(1798098755.278079)' is strictly inside one of the windows."""
    try:
        sec, _, usec = stamp.strip("()").partition(".")
        t_us = int(sec) * 1_000_000 + int(usec.ljust(6, "0")[:6])
    except ValueError:
        return False
    return any(lo < t_us < hi for lo, hi in windows)


def link_down_windows(store):
    """[(after_us, before_us)] bus times (us since 1970) between which the ground link was not
    carrying the bus: each gap the store recorded on dds:downlink (a ground link started
    again, a link sequence that jumped), from the bus time of the last frame stored before
    it to that of the first frame after it (ground/README.md, "A recorder started again")."""
    from pixelrig_ground.store import StoreReader, StoreError
    try:
        reader = StoreReader(str(store), sources=["dds:downlink"])
    except StoreError:
        return []
    def bus_time_at(t_ns, pick):
        reader.start_ns = reader.stop_ns = t_ns  # the one reader, narrowed to that instant
        frames = [f.origin_ns for f in reader if f.origin_ns]
        return pick(frames) // 1000 if frames else None

    windows = []
    try:
        for gap in reader.gaps(["dds:downlink"]):
            after = bus_time_at(gap.start_ns, max) if gap.start_ns else None
            before = bus_time_at(gap.end_ns, min)
            windows.append((after if after is not None else -1, before if before is not None else 1 << 62))
    finally:
        reader.close()
    return windows


def downlink_shortfall(bus_log, telemetry, link_down=(), not_carried=None):
    """[(frame name, frames on the bus, frames in the store)] of every downlink frame the
    ground store holds fewer of than the bus log (candump -L) shows fsw sent. The rig's link
    is lossless, so any shortfall is frames the ground segment lost: a run judged on it is
    judged on less than fsw said. Frames on the bus while the ground link was down
    (link_down: link_down_windows(), bus times in us) never reached the ground and are not
    expected; not_carried, a dict if given, gets their count by frame name."""
    names = downlink_names()
    on_bus = dict.fromkeys(names.values(), 0)
    not_carried = {} if not_carried is None else not_carried
    try:
        with open(bus_log, errors="replace") as f:
            for line in f:
                parts = line.split()
                if len(parts) < 3:
                    continue
                try:
                    can_id = int(parts[2].split("#", 1)[0], 16)
                except ValueError:
                    continue
                name = names.get(can_id)
                if not name:
                    continue
                if link_down and _inside(parts[0], link_down):
                    not_carried[name] = not_carried.get(name, 0) + 1
                    continue
                on_bus[name] += 1
    except OSError as e:
        raise RecordError(f"{bus_log}: {e}") from None
    stored = {name: len(telemetry[name].t_s) if name in telemetry else 0 for name in on_bus}
    return [(name, n, stored[name]) for name, n in on_bus.items() if n > stored[name]]
