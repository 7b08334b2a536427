"""The ground link's DDS side on loopback (host, no bus): loopback-only sockets, refusal of
profiles that would leave loopback, a recording of known DDS traffic that decodes to the
sent values, and replay onto DDS with the recorded spacing, marked as replayed, with
pause, single step and seek."""
import os
import statistics
import subprocess
import time

import pytest

from pixelrig_ground.links import DdsLink
from pixelrig_ground.player import Player
from pixelrig_ground.recorder import Recorder
from pixelrig_ground.store import REPLAYED, StoredFrame, StoreReader, StoreWriter
from pixelrig_msgs import codec

from ground_testing import threads_taking_stop_signals

KNOWN = [
    ("HkMode", {"mode": 4, "mission": 1, "armed": 1, "fire_enabled": 0, "replay_input": 0, "sensor_health": 0x7F,
                "faults": 0, "uptime_s": 86400}),
    ("HkPropulsion", {"fuel_pct": 73.4, "cathode_pct": 15.2, "thruster_on": 1, "firing_time_s": 3600}),
    ("Event", {"event_id": 42, "severity": 3, "sequence": 7, "argument": -12345}),
    ("TcAck", {"sequence": 99, "opcode": 1, "result": 0}),
]


def sockets_of(pid):
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    found = []
    for table in ("udp", "udp6", "tcp", "tcp6"):
        with open(f"/proc/net/{table}") as f:
            for line in f.readlines()[1:]:
                cols = line.split()
                if cols[9] in inodes:
                    found.append((table, cols[1]))
    return found


def test_dds_processes_use_loopback_sockets_only(build_dir):
    p = subprocess.Popen([str(build_dir / "ground" / "ground_dds_pipe"), "--subscribe", "downlink", "--duration-s", "5"],
                         stdout=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().startswith("ready")
        time.sleep(0.5)
        found = sockets_of(p.pid)
    finally:
        p.terminate()
        p.wait()
    assert found, "the participant opened no UDP socket?"
    for table, local in found:
        address, port = local.split(":")
        assert table == "udp", f"{table} socket {local}: only UDPv4 on loopback is allowed"
        assert address.endswith("7F"), f"UDP socket bound to {local}: not 127.x (little-endian hex)"
        # No socket on the domain's multicast discovery port (7400 + 250 * domain).
        assert int(port, 16) != 7400 + 250 * int(os.environ["PIXELRIG_DDS_DOMAIN"])


@pytest.mark.parametrize("change, setting", [
    ("<useBuiltinTransports>false</useBuiltinTransports>", "useBuiltinTransports"),
    ("<metatrafficUnicastLocatorList>", "metatrafficMulticastLocatorList"),
    ("<address>127.0.0.1</address>\n        </interfaceWhiteList>", "interfaceWhiteList has '10.1.2.3'"),
])
def test_profile_that_would_leave_loopback_is_refused(build_dir, tmp_path, change, setting):
    from pixelrig_ground.binaries import ROOT
    text = (ROOT / "config" / "ground" / "fastdds_loopback.xml").read_text()
    if setting == "useBuiltinTransports":
        text = text.replace(change, "<useBuiltinTransports>true</useBuiltinTransports>")
    elif setting.startswith("metatrafficMulticast"):
        text = text.replace(change, "<metatrafficMulticastLocatorList><locator><udpv4><address>239.255.0.1</address>"
                                    "</udpv4></locator></metatrafficMulticastLocatorList>\n" + change)
    else:
        text = text.replace(change, "<address>127.0.0.1</address><address>10.1.2.3</address>\n        </interfaceWhiteList>")
    bad = tmp_path / "bad.xml"
    bad.write_text(text)
    r = subprocess.run([str(build_dir / "ground" / "ground_dds_pipe"), "--subscribe", "downlink", "--profile", bad,
                        "--duration-s", "1"], capture_output=True, text=True, timeout=30)
    assert r.returncode == 2
    assert "refusing to start" in r.stderr and setting in r.stderr, r.stderr


def test_recording_of_known_dds_traffic_decodes_to_the_sent_values(build_dir, tmp_path):
    store = tmp_path / "store"
    with Recorder(str(store), dds=True, commit_ms=20) as rec:
        link = DdsLink(publish="downlink", subscribe=(), wait_match=1)
        try:
            frames = [(codec.message(name).frame_id, codec.encode(name, values)) for name, values in KNOWN]
            link.send(frames * 5)
        finally:
            link.close()
        assert rec.wait_acked(len(frames) * 5, 10), f"acknowledged {rec.acked}"
    got = list(StoreReader(store))
    assert len(got) == 20 and {f.source for f in got} == {"dds:downlink"}
    for i, f in enumerate(got):
        name, values = KNOWN[i % 4]
        msg, decoded = codec.decode(f.can_id, f.data)
        assert msg.name == name
        for s in msg.signals:
            assert decoded[s.name] == pytest.approx(values[s.name], abs=s.scale / 2), f"{name}.{s.name}"
    # Limits flagged on the way in: Event severity 3 is red, cathode 15.2 % yellow.
    levels = {codec.message(f.can_id).name: f.limit_level for f in got[:4]}
    assert levels == {"HkMode": 0, "HkPropulsion": 1, "Event": 2, "TcAck": 0}


def synthetic_store(path, spacings_ms, frame="HkCycle"):
    fid = codec.message(frame).frame_id
    t = 1_800_000_000_000_000_000
    with StoreWriter(path) as w:
        for i, gap in enumerate(spacings_ms):
            t += int(gap * 1e6)
            w.add(StoredFrame(t_ns=t, source="vcan0", can_id=fid, flags=0, dlc=8,
                              data=bytes([i % 256, i // 256, 0, 0, 0, 0, 0, 0])))


def collect(link, n, timeout):
    out = []
    end = time.monotonic() + timeout
    while len(out) < n and time.monotonic() < end:
        item = None
        try:
            item = link.frames.get(timeout=0.2)
        except Exception:
            pass
        if item is not None:
            out.append(item)
    return out


@pytest.mark.parametrize("speed", [1.0, 10.0])
def test_replay_onto_dds_keeps_the_scaled_spacing(build_dir, tmp_path, speed):
    gaps = [5 + (i * 7) % 23 for i in range(120)]  # 5..27 ms, irregular
    synthetic_store(tmp_path / "s", gaps)
    original = list(StoreReader(tmp_path / "s"))
    link = DdsLink(publish=None, subscribe=("downlink",), wait_match=0)
    player = Player(str(tmp_path / "s"), dds=True, speed=speed, dds_wait_readers=1)
    try:
        player.start()
        got = collect(link, len(original), 30)
        player.wait(30)
    finally:
        link.close()
        player.child.stop()
    assert len(got) == len(original)
    assert [g[1] for g in got] == [f.data for f in original]     # payload untouched, in order
    assert all(g[4] & 1 for g in got)                              # FLAG_REPLAYED
    # Receiver-side timing (DDS reception time in this Python process) against the recording
    # is reported, not asserted: on a shared 2-core machine it measures the machine's load
    # (errors of 100+ ms were seen in CI with builds running beside it). The spacing is
    # asserted on the CAN path, from kernel timestamps (test_ground_bus.py), and measured by
    # ./pixelrig bench ground.
    signed = [((g[2] - got[0][2]) - (f.t_ns - original[0].t_ns) / speed) / 1e6 for g, f in zip(got, original)]
    bias = statistics.median(signed)
    errors_ms = sorted(abs(e - bias) for e in signed)
    print(f"DDS replay at {speed}x: spacing error median {statistics.median(errors_ms):.3f} ms, "
          f"p90 {errors_ms[int(0.9 * len(errors_ms))]:.3f} ms")


def test_pause_step_seek_and_resume(build_dir, tmp_path):
    synthetic_store(tmp_path / "s", [10] * 200)  # 200 frames, 10 ms apart: 1.99 s
    link = DdsLink(publish=None, subscribe=("downlink",), wait_match=0)
    player = Player(str(tmp_path / "s"), dds=True, paused=True, dds_wait_readers=1)
    try:
        player.start()
        time.sleep(0.5)
        assert link.frames.empty(), "a paused player sends nothing"
        for _ in range(3):
            player.step()
        stepped = collect(link, 3, 5)
        assert [g[1][0] for g in stepped] == [0, 1, 2]
        time.sleep(0.3)
        assert link.frames.empty(), "after single steps the player stays paused"
        player.seek(1.5)                 # frame 150
        player.resume()
        rest = collect(link, 50, 10)
        player.wait(10)
    finally:
        link.close()
        player.child.stop()
    assert [g[1][0] for g in rest] == list(range(150, 200))


def test_a_recorder_killed_and_started_again_stores_every_frame_once(build_dir, tmp_path):
    """kill -9 of the recorder mid-stream, frames written while it is down, then a new
    recorder on the same store: writers keep their history (TRANSIENT_LOCAL) and the new
    recorder asks for it, so it is sent what it missed and what it held already; the store
    keeps each frame once (link_position) and records no gap, since none is missing."""
    store = tmp_path / "store"
    fid = codec.message("HkCycle").frame_id
    frames = [(fid, bytes([i % 256, i // 256, 0, 0, 0, 0, 0, 0])) for i in range(300)]
    first = Recorder(str(store), dds=True, commit_ms=20).start()
    link = DdsLink(publish="downlink", subscribe=(), wait_match=1)
    second = None
    try:
        link.send(frames[:100])
        assert first.wait_acked(100, 10), f"acknowledged {first.acked}"
        first.kill()
        link.send(frames[100:200])               # nobody records these
        second = Recorder(str(store), dds=True, commit_ms=20).start()
        link.send(frames[200:])
        assert second.wait_acked(200, 20), f"the new recorder acknowledged {second.acked} of the 200 it lacked"
    finally:
        link.close()
        if second:
            second.stop()
    assert "duplicates=100 gaps=0" in second.result, second.result
    reader = StoreReader(store)
    got = [f.data[0] + 256 * f.data[1] for f in reader]
    assert sorted(got) == list(range(300)), f"{len(got)} frames, {len(set(got))} distinct"
    assert reader.gaps() == []


def test_only_the_main_thread_of_a_dds_program_takes_a_stop_signal(build_dir, tmp_path):
    """SIGINT/SIGTERM sent to a ground program must reach its main thread, so that they
    interrupt its wait and it stops at once. Fast DDS starts threads of its own; one that
    took the signal left ground_link relaying 4 more frames in CI before it saw the stop."""
    synthetic_store(tmp_path / "s", [10] * 20)
    recorder = Recorder(str(tmp_path / "store"), dds=True).start()
    pipe = subprocess.Popen([str(build_dir / "ground" / "ground_dds_pipe"), "--subscribe", "downlink",
                             "--duration-s", "30"], stdout=subprocess.PIPE, text=True)
    player = Player(str(tmp_path / "s"), dds=True, paused=True, dds_wait_readers=1)
    try:
        for line in pipe.stdout:  # "peer ..." lines may come first
            if line.startswith("ready"):
                break
        player.start()
        time.sleep(1.0)  # discovery has matched them: its threads are running
        for name, pid in (("ground_recorder", recorder.child.proc.pid), ("ground_dds_pipe", pipe.pid),
                          ("ground_player", player.child.proc.pid)):
            threads = len(os.listdir(f"/proc/{pid}/task"))
            assert threads > 2, f"{name}: {threads} threads; Fast DDS starts more"
            assert threads_taking_stop_signals(pid) == [pid], f"{name}: threads taking SIGINT/SIGTERM"
    finally:
        if player.child:
            player.child.stop()
        pipe.terminate()
        pipe.wait()
        recorder.stop()
