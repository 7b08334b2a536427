"""Host and target make the same decisions: a campaign's recorded bus input replayed, step by
step, into the host build of fsw and into a release bundle's aarch64 fsw (under
qemu-aarch64), and every frame each of them sends compared.

The recording is the run's bus log (candump -L: every frame on the bus, in the order fsw saw
them). Its input is every frame fsw did not send: the plant's sensor and status frames and
ticks, the cage's magnetometer, telecommands from the ground link, injected garbage and error
frames. The replayer sends them in their recorded order and, at each StepTick, waits for
fsw's StepAck of that step before going on (stepped, as the plant does), so neither build
ever sees an input earlier or later than in the run. A stale tick (a step_tick fault) is
sent and not waited for: fsw answers nothing to it. fsw starts fresh (an empty parameter file) with the
run's mission file and the bundle's fsw configuration for both builds: only the binary
differs.

What is compared: the sequence of frames fsw sent, byte for byte, except what measures the
machine rather than decides anything, wall-clock facts that differ between any two runs of
the same binary (TIMING_SIGNALS, TIMING_EVENTS, TIMING_BITS: cycle times, overruns, the
CycleOverrun event and the overrun fault bit, and so the events' running number), and
BuildInfo, which names the build and so differs by design. The first difference is named by step, simulated
time, frame and signal.
"""
import os
import re
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import can

import pixelrig_msgs

from .rig import ROOT, RigError, wait_log, Child

TIMING_SIGNALS = {"StepAck": {"cycle_time_us", "overrun"},
                  "HkCycle": {"cycle_median_us", "cycle_max_us", "overruns"},
                  # events are numbered in the order raised, timing events included
                  "Event": {"sequence"}}
# Events that report the machine's speed: a cycle that overran its period (qemu's first
# pass through new code is slow); and the fault bit it latches, which decides nothing.
TIMING_EVENTS = {"CycleOverrun"}
TIMING_BITS = {("HkMode", "faults"): 1 << 2}   # modes.hpp Fault::kOverrun
IDENTITY_FRAMES = {"BuildInfo"}
FSW_PARTICIPANT = 1
EVENTS_DEF = ROOT / "firmware" / "fsw" / "telemetry" / "events.def"


def event_ids(names):
    """Identifiers of the named events, from fsw's one event table."""
    found = dict((n, int(i)) for i, n in re.findall(r"PIXELRIG_FSW_EVENT\((\d+),\s*(\w+)", EVENTS_DEF.read_text()))
    missing = set(names) - set(found)
    if missing:
        raise RigError(f"{EVENTS_DEF}: no event {', '.join(sorted(missing))}")
    return {found[n] for n in names}


def _db():
    return pixelrig_msgs.database()


def fsw_frame_ids(db):
    """Identifiers fsw sends (the DBC's senders)."""
    return {m.frame_id for m in db.messages if "Fsw" in m.senders}


@dataclass
class Recording:
    inputs: list          # [(arbitration_id, data bytes, error frame)] in bus order, StepTicks included
    recorded_output: list  # what fsw sent in the run [(id, data)]
    error_frames_left_out: int = 0   # see verify_run

    def without_error_frames(self):
        kept = [f for f in self.inputs if not f[2]]
        return Recording(kept, self.recorded_output, len(self.inputs) - len(kept))


CAN_ERR_FLAG, CAN_ERR_MASK = 0x20000000, 0x1FFFFFFF   # linux/can.h


def bus_log_frames(path):
    """(id, data, error) of each frame line of a candump -L log, in order. An error frame
    (CAN_ERR_FLAG in its identifier: the rig's error_frames faults) keeps its class bits as
    id; python-can's reader would take it for an extended data frame. RigError names a line
    that is not a frame line."""
    with open(path, errors="replace") as f:
        for number, line in enumerate(f, 1):
            parts = line.split()
            if not parts:
                continue
            ident, sep, data = parts[2].partition("#") if len(parts) >= 3 else ("", "", "")
            try:
                if not sep:
                    raise ValueError("no '#'")
                can_id = int(ident, 16)
                payload = b"" if data.startswith("R") else bytes.fromhex(data)
            except ValueError as e:
                raise RigError(f"{path} line {number}: malformed bus log line ({e}): {line.strip()[:80]!r}") from None
            error = bool(can_id & CAN_ERR_FLAG)
            yield can_id & CAN_ERR_MASK, payload, error


def read_bus_log(path):
    """The run's bus log split into fsw's input and fsw's output (RigError if unreadable)."""
    db = _db()
    fsw_ids = fsw_frame_ids(db)
    step_ack = db.get_message_by_name("StepAck").frame_id
    inputs, outputs = [], []
    path = Path(path)
    if not path.exists() or path.stat().st_size == 0:
        raise RigError(f"{path}: no bus log to replay")
    for can_id, data, error in bus_log_frames(path):
        if error:
            inputs.append((can_id, data, True))      # what the controllers reported: fsw's input
            continue
        if can_id == step_ack:
            # fsw's and the cage's acks share the identifier; only fsw's are its output
            try:
                participant = db.decode_message(step_ack, data, decode_choices=False).get("participant")
            except Exception as e:
                raise RigError(f"{path}: a StepAck that does not decode ({e})") from None
            if participant == FSW_PARTICIPANT:
                outputs.append((can_id, data))
            continue
        if can_id in fsw_ids:
            outputs.append((can_id, data))
        else:
            inputs.append((can_id, data, False))
    return Recording(inputs, outputs)


@dataclass
class Replay:
    frames: list = field(default_factory=list)   # [(step, id, data)] fsw's output in order
    steps: int = 0
    wall_s: float = 0.0
    log: str = ""


def replay_into_fsw(recording, fsw_argv, interface, work, timeout_s=30.0, progress=None):
    """Starts fsw (argv without --interface/--params-file/--clock), feeds it the recording
    stepped, returns what it sent."""
    db = _db()
    tick_id = db.get_message_by_name("StepTick").frame_id
    ack_id = db.get_message_by_name("StepAck").frame_id
    fsw_ids = fsw_frame_ids(db)
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    argv = list(fsw_argv) + ["--interface", interface, "--clock", "stepped",
                             "--params-file", str(work / "parameters.bin")]
    bus = can.Bus(interface="socketcan", channel=interface, receive_own_messages=False)
    child = Child("fsw", argv, work / "fsw.log", dict(os.environ), work)
    out = Replay(log=str(work / "fsw.log"))
    t0 = time.monotonic()
    try:
        wait_log(child, "fsw: ready", 180)
        step = acked = -1
        for n, (fid, data, error) in enumerate(recording.inputs):
            bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=fid > 0x7FF and not error,
                                 is_error_frame=error))
            if fid != tick_id or error:
                continue
            tick_step = int(db.decode_message(tick_id, data)["step"])
            if tick_step < acked:
                continue     # a tick from before (a step_tick fault): fsw rejects it and answers nothing
            step = tick_step   # a repeated tick (the same step) is answered with the same ack again
            deadline = time.monotonic() + timeout_s
            while True:
                msg = bus.recv(timeout=max(0.0, deadline - time.monotonic()))
                if msg is None:
                    if child.poll() is not None:
                        raise child.failure(f"exited at step {step}")
                    raise RigError(f"fsw did not answer step {step} within {timeout_s:g} s (log {out.log})")
                if msg.arbitration_id not in fsw_ids:
                    continue
                item = (step, msg.arbitration_id, bytes(msg.data))
                out.frames.append(item)
                if msg.arbitration_id == ack_id and db.decode_message(ack_id, item[2], decode_choices=False)["step"] == step:
                    acked = step
                    break
            out.steps += 1
            if progress and out.steps % 500 == 0:
                progress(f"  step {step}: {n + 1} of {len(recording.inputs)} input frames")
        # what fsw sends after its last ack (background work of the last cycle)
        end = time.monotonic() + 0.5
        while (msg := bus.recv(timeout=max(0.0, end - time.monotonic()))) is not None:
            if msg.arbitration_id in fsw_ids:
                out.frames.append((step, msg.arbitration_id, bytes(msg.data)))
    finally:
        out.wall_s = time.monotonic() - t0
        child.stop(signal.SIGINT)
        bus.shutdown()
    return out


def _comparable(db, fid, data, timing_events):
    """(frame name, what is compared): the bytes, or the decoded signals less the timing
    ones; None for what is not compared at all (identity, timing events)."""
    try:
        msg = db.get_message_by_frame_id(fid)
    except KeyError:
        return f"0x{fid:03X}", data
    if msg.name in IDENTITY_FRAMES:
        return msg.name, None
    skip = TIMING_SIGNALS.get(msg.name, set())
    masks = {s: m for (f, s), m in TIMING_BITS.items() if f == msg.name}
    if not skip and not masks:
        return msg.name, data
    values = db.decode_message(fid, data, decode_choices=False, scaling=False)
    if msg.name == "Event" and values.get("event_id") in timing_events:
        return msg.name, None
    for s, m in masks.items():
        values[s] = int(values[s]) & ~m
    return msg.name, {k: v for k, v in values.items() if k not in skip}


@dataclass
class Comparison:
    frames: int
    identical: bool
    first_difference: str = ""


def compare(host, target, step_s=0.1):
    """Compares two replays' output frame by frame (the comparable part of each)."""
    db = _db()
    timing = event_ids(TIMING_EVENTS)
    a = [(s, *_comparable(db, f, d, timing), f, d) for s, f, d in host.frames]
    b = [(s, *_comparable(db, f, d, timing), f, d) for s, f, d in target.frames]
    a = [x for x in a if x[2] is not None]
    b = [x for x in b if x[2] is not None]
    for i, (x, y) in enumerate(zip(a, b)):
        if x[1:3] == y[1:3]:
            continue
        where = f"frame {i + 1} (step {x[0]}, t = {x[0] * step_s:.1f} s)"
        if x[1] != y[1]:
            return Comparison(i, False, f"{where}: host sent {x[1]}, target sent {y[1]}")
        if isinstance(x[2], dict):
            sig = next(k for k in x[2] if x[2][k] != y[2].get(k))
        else:
            dx = db.decode_message(x[3], x[4], decode_choices=False) if x[1][:2] != "0x" else {}
            dy = db.decode_message(y[3], y[4], decode_choices=False) if y[1][:2] != "0x" else {}
            sig = next((k for k in dx if dx[k] != dy.get(k)), "raw bytes")
            x, y = (x[0], x[1], dx.get(sig, x[4].hex())), (y[0], y[1], dy.get(sig, y[4].hex()))
        return Comparison(i, False, f"{where}: {x[1]}.{sig}: host {x[2][sig] if isinstance(x[2], dict) else x[2]}, "
                                    f"target {y[2][sig] if isinstance(y[2], dict) else y[2]}")
    if len(a) != len(b):
        return Comparison(min(len(a), len(b)), False,
                          f"host sent {len(a)} comparable frames, target {len(b)} (the rest agree)")
    return Comparison(len(a), True)


def fsw_args(run_folder, mission, config_dir):
    """fsw's arguments for a replay of run_folder: its mission file as flown, the given
    configuration (the bundle's), the development mission key."""
    return ["--mission", mission, "--config", str(Path(run_folder) / "mission.yaml"),
            "--fsw-config", str(Path(config_dir) / "fsw" / "fsw.yaml"),
            "--key-file", str(ROOT / "config" / "fsw" / "development.key")]


def verify_run(run_folder, host_fsw, bundle_path, interface="vcan1", progress=print):
    """Replays run_folder's bus log into the host build and into the bundle; returns
    (Comparison, host Replay, target Replay, recording)."""
    import json
    from .flight_build import prepare
    run_folder = Path(run_folder)
    summary = json.loads((run_folder / "summary.json").read_text())
    # qemu-user refuses the CAN error filter (socketcan.hpp, error_frames_reported), so the
    # target under it cannot receive the controllers' error frames a bus fault put on the
    # bus. Both builds are replayed without them, and the report says how many were left out.
    recording = read_bus_log(run_folder / "bus.log").without_error_frames()
    if recording.error_frames_left_out:
        progress(f"verify-target: {summary['scenario']}: {recording.error_frames_left_out} error frames left out of "
                 f"both replays (the target under qemu-aarch64 cannot receive them)")
    work = Path(tempfile.mkdtemp(prefix="pixelrig-verify-"))
    target_build = prepare(f"bundle:{bundle_path}", work / "target", host_fsw)
    args = fsw_args(run_folder, summary["mission"], target_build.fsw_config.parent.parent)
    progress(f"verify-target: {summary['scenario']}: replaying {len(recording.inputs)} input frames into the host build")
    host = replay_into_fsw(recording, [str(host_fsw)] + args, interface, work / "host", progress=progress)
    progress(f"verify-target: {summary['scenario']}: the same into {Path(bundle_path).name} under qemu-aarch64")
    target = replay_into_fsw(recording, target_build.argv_prefix + args, interface, work / "target" / "replay",
                             progress=progress)
    return compare(host, target, summary.get("step_s", 0.1)), host, target, recording
