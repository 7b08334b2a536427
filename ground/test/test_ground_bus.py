"""The ground segment on the bus (vcan0; under bus/vcan-run, in the VM where the kernel has
no CAN). A scripted peer (python-can + cantools) plays fsw: it sends telemetry and checks
telecommands. Timing bounds are generous: the VM's clock and scheduling are noisy."""
import hashlib
import hmac
import os
import signal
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

from ground_testing import threads_taking_stop_signals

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


def _started_link(channel):
    """ground_link on the channel, once it says it is ready."""
    link = ChildProgram("ground_link", ["--can", channel])
    link.expect("ready", 30)
    return link


def _link_hk_rows(store):
    """HkMode frames the store holds from the ground link (dds:downlink)."""
    return sum(1 for f in StoreReader(store) if f.source == "dds:downlink" and f.can_id == 0x300)


def test_a_link_behind_the_bus_delivers_its_backlog_when_stopped(build_dir, vcan0, tmp_path):
    """At the end of a run under load the link is seconds of flight behind the bus: the frames
    are in its socket. Stopped (SIGINT) then, it must still deliver every one before it exits,
    while the recorder is running: they are the run's last telemetry (CI lost 5-7 s of it)."""
    store = str(tmp_path / "store")
    link = _started_link(vcan0)
    hk = codec.encode("HkMode", TELEMETRY[0][1])
    backlog = 2000
    try:
        with Recorder(store, dds=True, commit_ms=20) as rec, can.Bus(interface="socketcan", channel=vcan0) as fsw:
            deadline = time.monotonic() + 30
            while dds_rows(store) == 0:
                assert time.monotonic() < deadline, "the recorder never got a frame through the ground link"
                fsw.send(can.Message(arbitration_id=0x302, data=codec.encode(
                    "HkCycle", {"cycle_median_us": 1, "cycle_max_us": 2, "overruns": 0, "cycles": 1}),
                    is_extended_id=False))
                time.sleep(0.2)
            # The SIGINT below must reach the link's main thread, waiting in receive();
            # taken by a Fast DDS thread it lets the loop relay frames before the stop.
            assert threads_taking_stop_signals(link.proc.pid) == [link.proc.pid]
            # The link falls behind: stopped, it reads nothing while fsw sends.
            os.kill(link.proc.pid, signal.SIGSTOP)
            for _ in range(backlog):
                fsw.send(can.Message(arbitration_id=0x300, data=hk, is_extended_id=False))
            # The end of the run: SIGINT is pending when it runs again.
            os.kill(link.proc.pid, signal.SIGINT)
            os.kill(link.proc.pid, signal.SIGCONT)
            assert link.wait(30) == 0
            stopped = link.expect("stopped", 5)
            assert rec.stop() == 0
    finally:
        link.stop()
    hk_rows = _link_hk_rows(store)
    assert hk_rows == backlog, f"{backlog - hk_rows} of {backlog} frames lost at the stop ({stopped})"
    # The stop's drain delivered them, not the loop: SIGCONT may let the loop take the one
    # frame its receive() was waiting for before it sees the stop.
    flushed = int(stopped.split("flushed=", 1)[1].split()[0])
    assert flushed >= backlog - 1, stopped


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


class Candump:
    """The bus as a second receiver saw it: candump (can-utils) logging kernel receive times
    of the given ids to a file, independent of the program under test. A large receive
    buffer (-r) keeps the witness itself from dropping; -d makes it say if it did. Ready once
    a marker frame (0x7FF, never sent otherwise) shows in its log."""

    MARKER = 0x7FF

    def __init__(self, channel, ids, path):
        self.channel, self.path = channel, path
        filters = ",".join(f"{i:03X}:7FF" for i in [*ids, self.MARKER])
        self.proc = subprocess.Popen(["stdbuf", "-oL", "candump", "-L", "-d", "-r", str(8 << 20),
                                      f"{channel},{filters}"], stdout=open(path, "w"), stderr=subprocess.STDOUT)
        with can.Bus(interface="socketcan", channel=channel) as bus:
            deadline = time.monotonic() + 30
            while f"{self.MARKER:03X}#" not in path.read_text():
                assert time.monotonic() < deadline and self.proc.poll() is None, f"candump never started: {path.read_text()}"
                bus.send(can.Message(arbitration_id=self.MARKER, data=b"", is_extended_id=False))
                time.sleep(0.1)

    def stop(self):
        """[(kernel time [s], id, data)] of the ids asked for; fails if the witness dropped any."""
        time.sleep(0.3)  # the last frames into the log
        self.proc.terminate()
        self.proc.wait(10)
        frames, text = [], self.path.read_text()
        assert "DROPCOUNT" not in text, f"the witness (candump) dropped frames: {self.path}"
        for line in text.splitlines():
            if not line.startswith("("):
                continue
            t, _, frame = line.split()
            can_id, data = frame.split("#")
            if int(can_id, 16) != self.MARKER:
                frames.append((float(t.strip("()")), int(can_id, 16), bytes.fromhex(data)))
        return frames


def counter(data):
    return int.from_bytes(data, "little")


def stored_rows(store):
    """(frame ids of every row, counters of the 0x123 rows, committed drop count) of the
    store's last part, as a kill -9 left it."""
    db = sqlite3.connect(store_parts(store)[-1])
    rows = db.execute("SELECT id, can_id, data FROM frame ORDER BY id").fetchall()
    dropped = db.execute("SELECT sum(ingest_dropped) FROM session").fetchone()[0]
    db.close()
    return [r[0] for r in rows], [counter(r[2]) for r in rows if r[1] == 0x123], dropped


def kill_9_under_load(vcan0, tmp_path, acked_frames, commit_ms=20, **recorder_options):
    """cangen offers numbered 8-byte frames (id 0x123, payload a little-endian counter) in
    bursts of 8 a millisecond apart (at most 8000 frames/s; fewer when the VM is busy, as
    cangen's sleeps then overshoot); the recorder and candump both receive them; the recorder
    is killed (SIGKILL) once acked_frames are acknowledged, cangen a little later."""
    store = str(tmp_path / "store")
    rec = Recorder(store, can=[vcan0], commit_ms=commit_ms, **recorder_options).start()
    witness = Candump(vcan0, [0x123], tmp_path / "candump.log")
    load = subprocess.Popen(["cangen", vcan0, "-g", "1", "-c", "8", "-I", "123", "-L", "8", "-D", "i", "-p", "10"])
    started = time.monotonic()
    try:
        assert rec.wait_acked(acked_frames, 120), f"only {rec.acked} acknowledged"
        acked, acked_dropped = rec.acked, rec.dropped
        rec.kill()  # SIGKILL, mid-stream
        seconds = time.monotonic() - started
        time.sleep(0.3)  # frames on the bus after the kill: never acknowledged
    finally:
        load.kill()
        load.wait()
    on_bus = [counter(d) for _, _, d in witness.stop()]
    assert on_bus == list(range(on_bus[0], on_bus[0] + len(on_bus))), "cangen's counter has gaps on the bus"
    ids, stored, dropped = stored_rows(store)
    assert ids == list(range(1, len(ids) + 1))  # rows never reused or rolled back
    return {"acked": max(acked, rec.acked), "acked_dropped": acked_dropped, "rows": len(ids), "stored": stored,
            "on_bus": on_bus, "dropped": dropped, "rate": len(on_bus) / seconds}


def test_kill_9_at_a_sustained_rate_loses_no_acknowledged_frame(build_dir, vcan0, tmp_path):
    # At most 8000 frames/s offered (the rate reached is printed); ./pixelrig bench ground
    # measured 16,600 frames/s lossless here: a rate the recorder sustains, so every frame on
    # the bus up to the last commit must be in the store.
    r = kill_9_under_load(vcan0, tmp_path, 20000)
    stored, on_bus = r["stored"], r["on_bus"]
    after = len(on_bus) - len(stored)
    print(f"kill -9 at {r['rate']:.0f} frames/s offered: {r['acked']} acknowledged, {r['rows']} stored, "
          f"{len(on_bus)} on the bus (candump), {after} of them after the last commit, "
          f"recorder's drop count on disk {r['dropped']}")
    # Acknowledged: committed, as the ack lines say. Every acknowledged frame is in the store.
    assert r["rows"] >= r["acked"], f"{r['acked']} acknowledged, {r['rows']} stored"
    # No counter gap: the store holds every frame the bus carried, from the first up to its
    # last commit, once each and in order (what came after the last commit was never acked).
    assert stored == on_bus[:len(stored)], \
        f"missing from the store: {sorted(set(on_bus[:on_bus.index(stored[-1]) + 1]) - set(stored))[:20]}"
    # The recorder dropped none, by its own count committed with the frames.
    assert r["dropped"] == 0 and r["acked_dropped"] == 0


def test_drops_are_counted_in_the_store_while_the_recorder_runs(build_dir, vcan0, tmp_path):
    # A queue of 100 records emptied every 200 ms cannot hold the ~800 frames offered in
    # between: the recorder must drop, and after a kill -9 (no clean "stopped" line) the count
    # committed with the frames says how many. Frames missing from the store before its last
    # frame were all dropped before that frame's commit, so they are all counted; the count
    # can include frames dropped after the last stored one, up to the commit.
    r = kill_9_under_load(vcan0, tmp_path, 2000, queue=100, commit_ms=200)
    stored, on_bus = r["stored"], r["on_bus"]
    upto = on_bus[:on_bus.index(stored[-1]) + 1]
    missing = len(upto) - len(stored)
    after = len(on_bus) - len(upto)
    print(f"queue of 100 at {r['rate']:.0f} frames/s offered: {len(stored)} stored, {missing} missing before the "
          f"last commit, {after} after it; drop count on disk {r['dropped']} (last ack said {r['acked_dropped']})")
    assert missing > 0, "the tiny queue dropped nothing: this test tests nothing"
    assert set(stored) <= set(upto) and stored == sorted(stored)
    assert missing <= r["dropped"] <= missing + after
    assert r["dropped"] >= r["acked_dropped"]  # what was acknowledged is on disk


# Bound of a replay's median spacing error, as a fraction of the median gap on the bus.
# Measured in the VM (qemu TCG, 2 cores shared with up to two other VMs, load up to 6.5) for
# 2-20 ms gaps: 0.6-26 % at 1x, 18 % at 10x. A player blind to timing (as fast as it can, or
# in bursts) scores about 100 %, one at half or double speed 50-100 %; the whole replay's
# length is checked to 10 % besides.
SPACING_ERROR_OF_GAP = 0.40


def synthetic_store(path, gaps_ms):
    t = 1_800_000_000_000_000_000
    with StoreWriter(path) as w:
        for i, gap in enumerate(gaps_ms):
            t += int(gap * 1e6)
            w.add(StoredFrame(t_ns=t, source="vcan0", can_id=0x302, flags=0, dlc=8,
                              data=bytes([i % 256, i // 256, 0, 0, 0, 0, 0, 0])))


@pytest.mark.parametrize("speed", [1.0, 10.0])
def test_replay_keeps_the_scaled_spacing_on_the_bus(build_dir, vcan0, tmp_path, speed):
    # 150 frames recorded 2..20 ms times the speed apart, so 2..20 ms apart on the bus
    # (median 11 ms) and 1.65 s of bus time at any speed: a replay of 0.17 s would be judged
    # on how long one VM stall (~0.1 s seen) lasts. Not 0.2..2 ms on the bus at 10x: the
    # player's wake-ups in this VM are late by about that much (spacing errors of 34-79 % of
    # such gaps measured), so such a test would judge the machine's load, not the player.
    gaps = [(2 + (i * 7) % 19) * speed for i in range(150)]
    synthetic_store(tmp_path / "s", gaps)
    original = list(StoreReader(tmp_path / "s"))
    from pixelrig_ground.player import Player
    # The receiver is candump (C, kernel receive times): a Python receiver in the VM takes
    # the CPU the player needs and made the 10x figures worse.
    witness = Candump(vcan0, [0x302], tmp_path / "candump.log")
    player = Player(str(tmp_path / "s"), can=vcan0, speed=speed).start()
    try:
        result = player.wait(60)
    finally:
        player.child.stop()
    got = witness.stop()
    assert len(got) == len(original)
    assert [d for _, _, d in got] == [f.data for f in original]  # payload untouched
    # Receiver's kernel timestamps against the recording, both from their first frame:
    # offset error of each frame (less the median offset), and error of each spacing.
    rx_ms = [(t - got[0][0]) * 1e3 for t, _, _ in got]
    due_ms = [(f.t_ns - original[0].t_ns) / speed / 1e6 for f in original]
    signed = [r - d for r, d in zip(rx_ms, due_ms)]
    bias = statistics.median(signed)  # a constant latency is not a timing error
    offsets = sorted(abs(e - bias) for e in signed)
    spacings = [abs((rb - ra) - (db - da)) for ra, rb, da, db in zip(rx_ms, rx_ms[1:], due_ms, due_ms[1:])]
    gap_ms = statistics.median(db - da for da, db in zip(due_ms, due_ms[1:]))
    error_ratio = statistics.median(spacings) / gap_ms
    print(f"replay {speed:g}x on {vcan0}: spacing error median {statistics.median(spacings) * 1e3:.0f} us = "
          f"{error_ratio:.0%} of the median gap ({gap_ms * 1e3:.0f} us); offset error median "
          f"{statistics.median(offsets) * 1e3:.0f} us, p90 {offsets[int(0.9 * len(offsets))] * 1e3:.0f} us; "
          f"player's own lateness {result}")
    # The spacing is judged against the gap itself: a player that ignored the timing (sent
    # as fast as it could, or in bursts) has a spacing error of about the whole gap (100 %),
    # one at half or double the speed 100 % or 50 %. The offsets are printed; the benchmark
    # (bench/ground) reports the timing error's median and p99.
    assert error_ratio < SPACING_ERROR_OF_GAP, f"median spacing error {error_ratio:.0%} of the median gap"
    total = got[-1][0] - got[0][0]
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


def test_a_link_stopped_before_any_reader_matched_waits_for_one(build_dir, vcan0, tmp_path):
    """A link started again late in a run (the rig-fault campaign's ground_link restart) can
    be stopped before the recorder's reader has matched its writer. Its frames are in the
    writer's history, and it must wait for a reader and deliver them before it exits, not
    leave at once because no matched reader has anything to acknowledge (CI lost 88 s of
    flight that way)."""
    store = str(tmp_path / "store")
    link = _started_link(vcan0)
    hk = codec.encode("HkMode", TELEMETRY[0][1])
    frames = 50
    try:
        with can.Bus(interface="socketcan", channel=vcan0) as fsw:
            for _ in range(frames):
                fsw.send(can.Message(arbitration_id=0x300, data=hk, is_extended_id=False))
        time.sleep(1.0)                      # the link has written them; no reader exists yet
        os.kill(link.proc.pid, signal.SIGINT)  # stopped first, then the recorder comes
        with Recorder(store, dds=True, commit_ms=20) as rec:
            assert link.wait(30) == 0
            link.expect("stopped", 5)
            assert rec.stop() == 0
    finally:
        link.stop()
    hk_rows = _link_hk_rows(store)
    assert hk_rows == frames, f"{frames - hk_rows} of {frames} frames lost: the link left before a reader matched"
