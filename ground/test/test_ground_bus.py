"""The ground segment on the bus (vcan0; under bus/vcan-run, in the VM where the kernel has
no CAN). A scripted peer (python-can + cantools) plays fsw: it sends telemetry and checks
telecommands. Timing bounds are generous: the VM's clock and scheduling are noisy."""
import hashlib
import hmac
import sqlite3
import statistics
import subprocess
import threading
import time

import can
import pytest

from pixelrig_ground import cli
from pixelrig_ground.links import DdsLink
from pixelrig_ground.processes import ChildProgram
from pixelrig_ground.recorder import Recorder
from pixelrig_ground.store import StoredFrame, StoreReader, StoreWriter, store_parts
from pixelrig_ground.telecommand import MissionKey
from pixelrig_msgs import codec

pytestmark = pytest.mark.vcan

TELEMETRY = [
    ("HkMode", {"mode": 3, "mission": 0, "armed": 1, "fire_enabled": 1, "replay_input": 0, "sensor_health": 0x1B,
                "faults": 2, "uptime_s": 123456}),
    ("HkPropulsion", {"fuel_pct": 8.5, "cathode_pct": 64.0, "thruster_on": 1, "firing_time_s": 777}),
    ("HkCounters", {"rejected_length": 1, "rejected_range": 0, "rejected_stale": 3, "unknown_id": 0,
                    "tc_accepted": 12, "tc_rejected": 1}),
    ("Event", {"event_id": 513, "severity": 2, "sequence": 40, "argument": -77}),
]


def dds_rows(store):
    n = 0
    for part in store_parts(store):
        try:
            db = sqlite3.connect(f"file:{part}?mode=ro", uri=True)
            n += db.execute("SELECT count(*) FROM frame JOIN source ON source.id = frame.source "
                            "WHERE source.name = 'dds:downlink'").fetchone()[0]
            db.close()
        except sqlite3.DatabaseError:
            pass
    return n


def test_recording_of_known_traffic_over_the_ground_link_decodes_to_the_sent_values(build_dir, vcan0, tmp_path):
    store = str(tmp_path / "store")
    link = ChildProgram("ground_link", ["--can", vcan0])
    link.expect("ready", 30)
    try:
        with Recorder(store, can=[vcan0], dds=True, commit_ms=20) as rec, \
                can.Bus(interface="socketcan", channel=vcan0) as fsw:
            # Warm up until DDS discovery has matched the recorder with the ground link.
            warm = codec.encode("HkCycle", {"cycle_median_us": 1, "cycle_max_us": 2, "overruns": 0, "cycles": 1})
            deadline = time.monotonic() + 30
            while dds_rows(store) == 0:
                assert time.monotonic() < deadline, "the recorder never got a frame through the ground link"
                fsw.send(can.Message(arbitration_id=0x302, data=warm, is_extended_id=False))
                time.sleep(0.2)
            for name, values in TELEMETRY * 3:
                fsw.send(can.Message(arbitration_id=codec.message(name).frame_id, data=codec.encode(name, values),
                                     is_extended_id=False))
            # A plant frame: on the bus (and the CAN tap), never on the downlink.
            fsw.send(can.Message(arbitration_id=0x100, data=codec.encode("GyroRates", {
                "rate_x_rad_s": 0.1, "rate_y_rad_s": 0.2, "rate_z_rad_s": 0.3, "counter": 1}), is_extended_id=False))
            time.sleep(1.0)
            assert rec.acked > 0
    finally:
        link.stop()
    frames = list(StoreReader(store))
    for source in (vcan0, "dds:downlink"):
        mine = [f for f in frames if f.source == source and f.can_id != 0x302]
        if source == "dds:downlink":
            assert not any(f.can_id == 0x100 for f in mine), "plant frames must not go down the link"
            assert all(f.origin_ns > 0 for f in mine), "DDS frames carry their bus time"
        else:
            mine = [f for f in mine if f.can_id != 0x100]
        assert len(mine) == len(TELEMETRY) * 3, source
        for f, (name, values) in zip(mine, TELEMETRY * 3):
            msg, decoded = codec.decode(f.can_id, f.data)
            assert msg.name == name, source
            for s in msg.signals:
                assert decoded[s.name] == pytest.approx(values[s.name], abs=s.scale / 2), f"{source} {name}.{s.name}"
        # HkPropulsion fuel 8.5 % is red; Event severity 2 (warning) yellow; faults 2 yellow.
        levels = {codec.message(f.can_id).name: f.limit_level for f in mine[:4]}
        assert levels == {"HkMode": 1, "HkPropulsion": 2, "HkCounters": 1, "Event": 1}, source


class ScriptedFsw(threading.Thread):
    """Verifies telecommands as fsw must (ground/README.md) and answers with TcAck."""

    def __init__(self, channel, secret):
        super().__init__(daemon=True)
        self.bus = can.Bus(interface="socketcan", channel=channel, receive_own_messages=False,
                           can_filters=[{"can_id": 0x200, "can_mask": 0x7FC}])
        self.secret = secret
        self.last_sequence = 0
        self.received = []
        self.results = []
        self.stop = False

    def run(self):
        frames = {}
        while not self.stop:
            m = self.bus.recv(0.1)
            if m is None:
                continue
            self.received.append(m)
            frames[m.arbitration_id] = bytes(m.data)
            if m.arbitration_id != 0x202 or 0x200 not in frames or 0x201 not in frames:
                continue
            header, argument, auth = frames.pop(0x200), frames.pop(0x201), frames.pop(0x202)
            _, h = codec.decode(0x200, header)
            _, a = codec.decode(0x201, argument)
            mac = hmac.new(self.secret, header + argument, hashlib.sha256).digest()[:8]
            if not hmac.compare_digest(mac, auth):
                result = 1
            elif h["sequence"] <= self.last_sequence or a["sequence_low"] != h["sequence"] & 0xFFFF:
                result = 2
            else:
                result = 0
                self.last_sequence = h["sequence"]
            self.results.append((int(h["sequence"]), int(h["opcode"]), int(h["argument_id"]), a["value"], result))
            self.bus.send(can.Message(arbitration_id=0x280, is_extended_id=False, data=codec.encode(
                "TcAck", {"sequence": h["sequence"], "opcode": h["opcode"], "result": result})))

    def close(self):
        self.stop = True
        self.join(2)
        self.bus.shutdown()


def test_telecommands_over_the_ground_link_are_signed_and_acknowledged(build_dir, vcan0, key_file, tmp_path, capsys):
    fsw = ScriptedFsw(vcan0, MissionKey.from_file(key_file).secret)
    fsw.start()
    link = ChildProgram("ground_link", ["--can", vcan0])
    link.expect("ready", 30)
    try:
        assert cli.main(["command", "set-mode", "Safe", "--dds", "--key-file", str(key_file), "--timeout", "30"]) == 0
        assert "ACCEPTED" in capsys.readouterr().out
        # The same key file, another key: fsw says bad MAC, the ground shows the rejection.
        wrong = tmp_path / "wrong.key"
        wrong.write_text("ab" * 32)
        wrong.chmod(0o600)
        assert cli.main(["command", "arm", "--dds", "--key-file", str(wrong), "--timeout", "30"]) == 1
        assert "REJECTED: BadMac" in capsys.readouterr().out
        # An old sequence number: replayed.
        assert cli.main(["command", "arm", "--dds", "--key-file", str(key_file), "--sequence", "5",
                         "--timeout", "30"]) == 1
        assert "REJECTED: Replayed" in capsys.readouterr().out
        # Out of range: refused, nothing reaches the bus (straight onto CAN, no ground link between).
        before = len(fsw.received)
        assert cli.main(["command", "set-mode", "12", "--can", vcan0, "--key-file", str(key_file)]) == 2
        assert "REFUSED, nothing sent" in capsys.readouterr().err
        time.sleep(0.5)
        assert len(fsw.received) == before
    finally:
        link.stop()
        fsw.close()
    assert [r[4] for r in fsw.results] == [0, 1, 2]
    assert fsw.results[0][1:4] == (1, 0, 1.0)  # SetMode, Safe


def test_kill_9_under_load_loses_no_acknowledged_record(build_dir, vcan0, tmp_path):
    store = str(tmp_path / "store")
    rec = Recorder(store, can=[vcan0], commit_ms=20).start()
    # cangen (can-utils): 8-byte frames whose payload counts up (little-endian), a frame
    # as fast as cangen can send them.
    load = subprocess.Popen(["cangen", vcan0, "-g", "0", "-I", "123", "-L", "8", "-D", "i", "-n", "3000000"])
    try:
        assert rec.wait_acked(20000, 60), f"only {rec.acked} acknowledged"
        acked_before_kill = rec.acked
        rec.kill()  # SIGKILL, mid-stream
        acked = max(acked_before_kill, rec.acked)
    finally:
        load.kill()
        load.wait()
    db = sqlite3.connect(store_parts(store)[-1])
    rows = db.execute("SELECT id, data FROM frame ORDER BY id").fetchall()
    assert len(rows) >= acked, f"{acked} acknowledged, {len(rows)} stored"
    assert [r[0] for r in rows] == list(range(1, len(rows) + 1))
    # Frames the kernel dropped before the recorder read them (a flood at cangen's full
    # speed on a loaded machine) were never acknowledged: they are reported, not a failure
    # of this test. Sustained lossless ingest is measured by ./pixelrig bench ground.
    counters = [int.from_bytes(r[1], "little") for r in rows]
    gaps = [(a, b) for a, b in zip(counters, counters[1:]) if b != a + 1]
    print(f"kill -9 under load: {acked} acknowledged, {len(rows)} stored, "
          f"{sum(b - a - 1 for a, b in gaps)} frames dropped before ingest")
    print(f"kill -9 after {acked} acknowledged frames: {len(rows)} stored, none missing")


def synthetic_store(path, gaps_ms):
    t = 1_800_000_000_000_000_000
    with StoreWriter(path) as w:
        for i, gap in enumerate(gaps_ms):
            t += int(gap * 1e6)
            w.add(StoredFrame(t_ns=t, source="vcan0", can_id=0x302, flags=0, dlc=8,
                              data=bytes([i % 256, i // 256, 0, 0, 0, 0, 0, 0])))


def receive(bus, n, timeout):
    got = []
    end = time.monotonic() + timeout
    while len(got) < n and time.monotonic() < end:
        m = bus.recv(0.2)
        if m is not None and m.arbitration_id == 0x302:
            got.append(m)
    return got


@pytest.mark.parametrize("speed", [1.0, 10.0])
def test_replay_keeps_the_scaled_spacing_on_the_bus(build_dir, vcan0, tmp_path, speed):
    # 2..20 ms apart, 1.65 s of bus time at any speed (150 frames at 1x, 1500 at 10x): a
    # replay of 0.17 s would be judged on how long one VM stall (~0.1 s seen) lasts.
    gaps = [2 + (i * 7) % 19 for i in range(int(150 * speed))]
    synthetic_store(tmp_path / "s", gaps)
    original = list(StoreReader(tmp_path / "s"))
    from pixelrig_ground.player import Player
    with can.Bus(interface="socketcan", channel=vcan0) as rx:
        player = Player(str(tmp_path / "s"), can=vcan0, speed=speed).start()
        try:
            got = receive(rx, len(original), 30)
            result = player.wait(30)
        finally:
            player.child.stop()
    assert len(got) == len(original)
    assert [bytes(m.data) for m in got] == [f.data for f in original]  # payload untouched
    # Receiver's kernel timestamps against the recording, both from their first frame:
    # offset error of each frame (less the median offset), and error of each spacing.
    signed = [(m.timestamp - got[0].timestamp) * 1e3 - (f.t_ns - original[0].t_ns) / speed / 1e6
              for m, f in zip(got, original)]
    bias = statistics.median(signed)  # a constant latency is not a timing error
    offsets = sorted(abs(e - bias) for e in signed)
    spacings = sorted(abs((b.timestamp - a.timestamp) * 1e3 - (fb.t_ns - fa.t_ns) / speed / 1e6)
                      for a, b, fa, fb in zip(got, got[1:], original, original[1:]))
    print(f"replay {speed:g}x on {vcan0}: offset error median {statistics.median(offsets) * 1e3:.0f} us, "
          f"p90 {offsets[int(0.9 * len(offsets))] * 1e3:.0f} us; spacing error median "
          f"{statistics.median(spacings) * 1e3:.0f} us; player's own lateness {result}")
    # Bounds for a noisy VM (qemu TCG on 2 cores shared with other work). Measured there:
    # spacing error medians 0.24-2.9 ms, offset error medians 0.04-6 ms, both depending on
    # the host's load (a stalled VM delays every frame after the stall). Asserted: the
    # median spacing error under 3 ms and the whole replay within 10 % (+ 50 ms) of the
    # scaled recording; the offsets are printed. The benchmark (bench/ground) reports the
    # timing error's median and p99.
    assert statistics.median(spacings) < 3.0, spacings
    total = got[-1].timestamp - got[0].timestamp
    assert total == pytest.approx(sum(gaps[1:]) / 1e3 / speed, rel=0.10, abs=0.05)


def test_replay_into_fsw_is_announced_and_ended_with_signed_markers(build_dir, vcan0, key_file, tmp_path):
    synthetic_store(tmp_path / "s", [5] * 20)
    fsw = ScriptedFsw(vcan0, MissionKey.from_file(key_file).secret)
    order = []
    with can.Bus(interface="socketcan", channel=vcan0,
                 can_filters=[{"can_id": 0x200, "can_mask": 0x7FF}, {"can_id": 0x302, "can_mask": 0x7FF}]) as watch:
        fsw.start()
        try:
            rc = cli.main(["replay", str(tmp_path / "s"), "--can", vcan0, "--into-fsw", "--key-file", str(key_file),
                           "--speed", "10"])
            time.sleep(1.0)
        finally:
            fsw.close()
        while (m := watch.recv(0.1)) is not None:
            order.append("tc" if m.arbitration_id == 0x200 else "frame")
    assert rc == 0
    assert order == ["tc"] + ["frame"] * 20 + ["tc"], order
    # SetParameter (2) replay_input (65535) = 1 before, = 0 after; both accepted (signed, fresh).
    assert [(r[1], r[2], r[3], r[4]) for r in fsw.results] == [(2, 65535, 1.0, 0), (2, 65535, 0.0, 0)]
