"""The end of a run: the rig stops fsw and the plant before the downlink, and the downlink in
its own order, and a store that holds less than the bus carried is a rig error. (CI at
18348e8 lost the last 5-7 s of telemetry of two runs: the recorder was stopped before the
link that fed it.)"""

from pixelrig_campaign import records
from pixelrig_campaign.records import Series
from pixelrig_campaign.rig import Child, Rig
from pixelrig_msgs import codec


def test_producers_stop_first_then_the_downlink_in_its_order(tmp_path, monkeypatch):
    rig = Rig.__new__(Rig)
    rig.children, rig.bus_log_path = [], tmp_path / "bus.log"
    started = ["rosmaster", "rosbag", "bus_log", "ground_link", "ground_recorder", "fsw", "cage_node", "sim_bridge"]
    stopped = []
    for name in started:
        c = Child.__new__(Child)
        c.name = name
        rig.children.append(c)
    monkeypatch.setattr(Child, "stop", lambda self: stopped.append(self.name) or 0)
    statuses = rig.stop()
    assert stopped == ["sim_bridge", "cage_node", "fsw", "bus_log", "ground_link", "ground_recorder",
                       "rosbag", "rosmaster"]
    assert statuses == dict.fromkeys(started, 0)
    assert rig.children == []


def _telemetry(**counts):
    out = {}
    for name, n in counts.items():
        s = Series()
        s.t_s = [float(i) for i in range(n)]
        out[name] = s
    return out


def test_a_store_with_fewer_downlink_frames_than_the_bus_is_a_shortfall(tmp_path):
    log = tmp_path / "bus.log"
    # candump -L lines: HkMode 0x300 three times, TcAck 0x304 once, a plant frame (0x100)
    # and fsw's StepAck (not downlink) that the store never holds.
    lines = ["(1.0) vcan0 300#0102030405060708", "(1.5) vcan0 100#00", "(2.0) vcan0 300#0102030405060708",
             "(2.5) vcan0 304#01", "(3.0) vcan0 300#0102030405060708", "garbage", ""]
    names = records.downlink_names()
    step_ack = codec.message("StepAck").frame_id
    lines.append(f"(3.5) vcan0 {step_ack:03X}#00")
    log.write_text("\n".join(lines) + "\n")
    assert names[0x300] == "HkMode" and step_ack not in names
    tc_ack = names[0x304]
    assert records.downlink_shortfall(log, _telemetry(HkMode=3, **{tc_ack: 1})) == []
    assert records.downlink_shortfall(log, _telemetry(HkMode=2, **{tc_ack: 1})) == [("HkMode", 3, 2)]
    assert records.downlink_shortfall(log, _telemetry(HkMode=3)) == [(tc_ack, 1, 0)]
    # While the ground link was down (a gap the store recorded: bus times 1.5 s to 2.5 s,
    # exclusive), the HkMode at 2.0 s never reached the ground: not expected, counted apart.
    # A window that excuses it must not excuse the frames at its edges, which did arrive.
    not_carried = {}
    assert records.downlink_shortfall(log, _telemetry(HkMode=2, **{tc_ack: 1}), [(1_500_000, 2_500_000)],
                                      not_carried) == []
    assert not_carried == {"HkMode": 1}
    assert records.downlink_shortfall(log, _telemetry(HkMode=1, **{tc_ack: 1}), [(1_000_000, 3_000_000)]) == \
        [("HkMode", 2, 1)]


def test_link_down_windows_are_the_bus_times_around_each_downlink_gap(tmp_path):
    """From the store's gaps on dds:downlink (recorded by the C++ StoreWriter when a ground link
    starts again, store_test.cpp) to bus-time windows: from the bus time of the last frame
    stored before the gap to that of the first after it; gaps of other sources do not count."""
    import sqlite3
    from pixelrig_ground.store import StoredFrame, StoreWriter, store_parts
    t0 = 1_800_000_000_000_000_000
    store = tmp_path / "store"
    with StoreWriter(store, evaluate_limits=False) as w:
        for i in (0, 1, 2, 7, 8):    # received 5 ms after they were on the bus
            w.add(StoredFrame(t_ns=t0 + i * 1_000_000_000 + 5_000_000, source="dds:downlink", can_id=0x300, flags=0,
                              dlc=8, data=bytes(8), origin_ns=t0 + i * 1_000_000_000))
        w.add(StoredFrame(t_ns=t0, source="vcan0", can_id=0x300, flags=0, dlc=8, data=bytes(8)))
    with sqlite3.connect(store_parts(store)[0]) as db:
        db.execute("INSERT INTO gap(source, start_ns, end_ns, missed, why) SELECT id, ?, ?, NULL, 'link' FROM source "
                   "WHERE name = 'dds:downlink'", (t0 + 2_005_000_000, t0 + 7_005_000_000))
        db.execute("INSERT INTO gap(source, start_ns, end_ns, missed, why) SELECT id, ?, ?, NULL, 'can' FROM source "
                   "WHERE name = 'vcan0'", (t0, t0 + 9_000_000_000))
    assert records.link_down_windows(store) == [((t0 + 2_000_000_000) // 1000, (t0 + 7_000_000_000) // 1000)]
