"""The bus monitor's clock (wall time -> simulated time) on vcan0: it must reach the run's
last StepTick, however far behind the bus the monitor's thread runs, or the telemetry
received after the clock's end is placed at that end (CI: a run's last 7 s of HkMode
reports placed before them, so the mode looked silent to the end)."""
import struct
import time

import can
import numpy as np
import pytest

from pixelrig_campaign import records
from pixelrig_campaign.monitor import STEP_TICK, BusMonitor

pytestmark = pytest.mark.vcan

STEP_S = 0.1


def tick(step):
    return can.Message(arbitration_id=STEP_TICK, is_extended_id=False,
                       data=struct.pack("<II", step, round(step * STEP_S * 1000)))


def test_the_clock_ends_at_the_last_tick_sent_just_before_close(tmp_path):
    mon = BusMonitor("vcan0")
    plant = can.Bus(interface="socketcan", channel="vcan0")
    try:
        time.sleep(0.3)                  # the monitor's thread is draining every 50 ms
        for k in range(60):              # a burst: all within one 0.2 s clock sample
            plant.send(tick(k))
        mon.close()                      # as run.py does, right after the plant exited
    finally:
        plant.shutdown()
    assert mon.step == 59, "ticks still in the socket when the monitor stopped were not read"
    path = tmp_path / "clock.csv"
    mon.write_clock(path)
    wall, sim = records.load_clock(path)
    assert sim[-1] == pytest.approx(59 * STEP_S)
    assert len(sim) >= 2
    # A frame received after the last tick lands at the last tick's time, not earlier.
    assert float(np.interp(wall[-1] + 1e9, wall, sim)) == pytest.approx(59 * STEP_S)


def test_an_idle_monitor_writes_no_clock_rows(tmp_path):
    mon = BusMonitor("vcan0")
    mon.close()
    assert mon.clock_rows() == []
    path = tmp_path / "clock.csv"
    mon.write_clock(path)
    with pytest.raises(records.RecordError, match="0 row"):
        records.load_clock(path)


def test_a_held_step_is_in_the_clock_and_every_tick_is_placed_within_its_tolerance(tmp_path):
    # The plant holding a step (fsw killed and started again): ticks in a burst, the last one
    # sent again after 0.6 s of wall time, then the run goes on. Every tick, at its kernel
    # receive time as another reader saw it, lands within 0.05 s of its own time.
    mon = BusMonitor("vcan0")
    witness = can.Bus(interface="socketcan", channel="vcan0",
                      can_filters=[{"can_id": STEP_TICK, "can_mask": 0x7FF, "extended": False}])
    plant = can.Bus(interface="socketcan", channel="vcan0")
    try:
        time.sleep(0.3)
        for k in range(40):
            plant.send(tick(k))
        time.sleep(0.6)
        plant.send(tick(39))
        time.sleep(0.6)
        for k in range(40, 80):
            plant.send(tick(k))
            time.sleep(0.002)
        time.sleep(0.2)
        mon.close()
        seen = []
        while (msg := witness.recv(0.5)) is not None:
            step, ms = struct.unpack("<II", bytes(msg.data))
            seen.append((msg.timestamp * 1e9, ms * 1e-3))
    finally:
        plant.shutdown()
        witness.shutdown()
    assert len(seen) == 81
    path = tmp_path / "clock.csv"
    mon.write_clock(path)
    wall, sim = records.load_clock(path)
    at, want = np.array(seen).T
    assert np.max(np.abs(np.interp(at, wall, sim) - want)) <= 0.05 + 1e-3
