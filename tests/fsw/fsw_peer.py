"""A scripted peer for fsw process tests: it plays the plant (sensor frames and StepTicks,
collecting fsw's frames until its StepAck) and the ground link (signed telecommands), with
python-can on a SocketCAN interface and cantools through pixelrig_msgs.codec (the DBC).

    with FswProcess(binary, "cubedealps", tmp_path) as fsw, Peer("vcan0") as peer:
        got = peer.step(0, plant_frames("cubedealps", 0))      # fsw's frames of step 0
        peer.telecommand(seq, "SetMode", 3)                    # TcHeader, TcArgument, TcAuth

The MAC is the spec shared with the ground segment (ground/pixelrig_ground/telecommand.py):
HMAC-SHA256(key, TcHeader payload || TcArgument payload)[:8] as TcAuth's 8 bytes.
"""
import hashlib
import hmac
import math
import os
import signal
import subprocess
import threading
import time
from pathlib import Path

import can

from pixelrig_msgs import codec, database

ROOT = Path(__file__).resolve().parents[2]
DEVELOPMENT_KEY = ROOT / "config" / "fsw" / "development.key"
MISSION_IDS = {"cubedealps": 0, "hexsat": 1, "pogsat": 2}
OPCODES = {"NoOp": 0, "SetMode": 1, "SetParameter": 2, "Arm": 3, "FireEnable": 4, "Disarm": 5,
           "ResetCounters": 6, "ClearFaults": 7}
MODES = {"boot": 0, "safe": 1, "detumble": 2, "vat_deorbit": 3, "nadir_pointing": 4, "ground_tracking": 5,
         "orbit_lowering": 6, "station_keeping": 7, "hall_deorbit": 8, "drag_comp_exhausted": 9}
PARAMETERS = {"sn_firing": 1, "vat_command_duration_s": 2, "detumble_exit_rate_rad_s": 3,
              "detumble_exit_confirm_s": 4, "replay_input": 65535}
RE_M = 6378137.0


def key_of(path=DEVELOPMENT_KEY):
    digits = "".join(line.split("#", 1)[0].strip() for line in Path(path).read_text().splitlines())
    return bytes.fromhex(digits)


def telecommand_frames(sequence, opcode, value=0.0, argument_id=0, key=None, key_id=0):
    """[(frame_id, payload)] x 3, signed as the ground segment signs them."""
    key = key if key is not None else key_of()
    header = codec.encode("TcHeader", {"sequence": sequence, "opcode": OPCODES.get(opcode, opcode),
                                       "argument_id": argument_id, "key_id": key_id})
    argument = codec.encode("TcArgument", {"sequence_low": sequence & 0xFFFF, "value": float(value)})
    mac = hmac.new(key, bytes(header) + bytes(argument), hashlib.sha256).digest()[:8]
    ids = {m: database().get_message_by_name(m).frame_id for m in ("TcHeader", "TcArgument", "TcAuth")}
    return [(ids["TcHeader"], bytes(header)), (ids["TcArgument"], bytes(argument)), (ids["TcAuth"], mac)]


def frame(name, values):
    return database().get_message_by_name(name).frame_id, bytes(codec.encode(name, values))


def plant_frames(mission, k, omega=(0.01, -0.02, 0.005), cup_na=20.0, cup_counter=None, sun_fraction=1.0,
                 array_power_w=150.0, altitude_m=500e3, gyro=True, cup=True):
    """The frames the plant sends in step k (at 10 Hz; GNSS at 1 Hz), before its tick."""
    t = 0.1 * k
    out = []
    if gyro:
        out.append(frame("GyroRates", {"rate_x_rad_s": omega[0], "rate_y_rad_s": omega[1], "rate_z_rad_s": omega[2],
                                       "counter": k % 16}))
    out.append(frame("Magnetometer", {"field_x_nt": 30000 * math.cos(0.01 * t), "field_y_nt": 30000 * math.sin(0.01 * t),
                                      "field_z_nt": 12000.0, "counter": k % 16}))
    out.append(frame("SunSensor", {"sun_x": 0.8, "sun_y": 0.6, "sun_z": 0.0, "visible_fraction": sun_fraction,
                                   "valid": 1 if sun_fraction > 0.01 else 0, "counter": k % 16}))
    if k % 10 == 0:
        r = RE_M + altitude_m
        out.append(frame("GnssPosition", {"pos_x_ecef_m": r, "pos_y_ecef_m": 0.0, "pos_z_ecef_m": 0.0, "fix_valid": 1}))
        out.append(frame("GnssVelocity", {"vel_x_ecef_m_s": 0.0, "vel_y_ecef_m_s": -470.0, "vel_z_ecef_m_s": 7600.0,
                                          "fix_valid": 1}))
    if mission == "cubedealps" and cup:
        out.append(frame("FaradayCup", {"current_face1_na": cup_na, "current_face2_na": 0.0,
                                        "counter": (k if cup_counter is None else cup_counter) % 256, "faces": 1}))
    if mission in ("hexsat", "pogsat"):
        out.append(frame("SolarArray", {"power_w": array_power_w, "voltage_v": 28.0,
                                        "current_a": array_power_w / 28.0, "counter": k % 256}))
    return out


class Decoded:
    """A received frame: name and values (None for what the DBC cannot decode)."""

    def __init__(self, msg):
        self.id = msg.arbitration_id
        self.data = bytes(msg.data)
        try:
            m, self.values = codec.decode(self.id, self.data)
            self.name = m.name
        except codec.FrameError:
            self.name, self.values = None, None

    def __getitem__(self, key):
        return self.values[key]

    def __repr__(self):
        return f"{self.name or hex(self.id)}{self.values or self.data.hex()}"


class Peer:
    def __init__(self, channel="vcan0"):
        self.bus = can.Bus(interface="socketcan", channel=channel, receive_own_messages=False)
        self.frames = []  # everything fsw sent, in order

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.bus.shutdown()

    def send(self, frame_id, data, extended=False):
        self.bus.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=extended), timeout=1.0)

    def send_all(self, frames):
        for fid, data in frames:
            self.send(fid, data)

    def telecommand(self, sequence, opcode, value=0.0, argument_id=0, key=None, key_id=0, tamper=None):
        frames = telecommand_frames(sequence, opcode, value, argument_id, key, key_id)
        if tamper:
            frames = tamper(frames)
        self.send_all(frames)
        return frames

    def receive(self, until, timeout=10.0):
        """fsw's frames until one satisfies until(Decoded) (included); [] on a timeout."""
        got, end = [], time.monotonic() + timeout
        while time.monotonic() < end:
            msg = self.bus.recv(timeout=max(0.0, end - time.monotonic()))
            if msg is None:
                break
            d = Decoded(msg)
            got.append(d)
            self.frames.append(d)
            if until(d):
                return got
        raise TimeoutError(f"fsw did not answer within {timeout} s; got {got[-5:]}")

    def step(self, k, frames=(), timeout=10.0):
        """Sends frames, then StepTick(k); returns fsw's frames up to its StepAck(k)."""
        self.send_all(frames)
        self.send(*frame("StepTick", {"step": k, "sim_time_s": round(0.1 * k, 3)}))
        return self.receive(lambda d: d.name == "StepAck" and d["step"] == k and d["participant"] == 1, timeout)

    def drain(self, seconds):
        """Everything fsw sends for `seconds` (real-time runs)."""
        got, end = [], time.monotonic() + seconds
        while time.monotonic() < end:
            msg = self.bus.recv(timeout=max(0.0, end - time.monotonic()))
            if msg is not None:
                d = Decoded(msg)
                got.append(d)
                self.frames.append(d)
        return got


def named(frames, name):
    return [f for f in frames if f.name == name]


class FswProcess:
    """fsw as a child process; stderr is collected (lines) and kept for the assertion
    messages. stop() sends SIGTERM and returns the exit status."""

    def __init__(self, binary, mission, workdir, clock="stepped", params_file=None, key_file=None, interface="vcan0",
                 extra=()):
        self.workdir = Path(workdir)
        self.params_file = Path(params_file) if params_file else self.workdir / f"{mission}.params"
        if key_file is None:
            key_file = self.workdir / "mission.key"
            key_file.write_text(DEVELOPMENT_KEY.read_text())
            os.chmod(key_file, 0o600)
        self.args = [str(binary), "--mission", mission, "--config", str(ROOT / "config" / "missions" / f"{mission}.yaml"),
                     "--interface", interface, "--clock", clock, "--params-file", str(self.params_file),
                     "--key-file", str(key_file), *extra]
        self.lines, self.proc, self._reader = [], None, None
        self._ready = threading.Event()

    def _read(self):
        for line in self.proc.stderr:
            self.lines.append(line.rstrip("\n"))
            if line.startswith("fsw: ready"):
                self._ready.set()

    def start(self, timeout=60.0):
        self.proc = subprocess.Popen(self.args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        if not self._ready.wait(timeout):
            self.stop()
            raise RuntimeError("fsw did not start:\n" + self.log())
        return self

    def stop(self, timeout=20.0):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if self._reader:
            self._reader.join(5)
        return self.proc.returncode if self.proc else None

    def log(self):
        return "\n".join(self.lines[-80:])

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
