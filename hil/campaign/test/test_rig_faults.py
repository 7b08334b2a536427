"""The rig-fault injector (rig_faults.RigFaults) without a rig: a fake rig records kills and
restarts, a fake monitor is the plant's clock. The real kill and restart of fsw is flown by
the cubedealps_rig_faults campaign (tests/campaign)."""
import json

import pytest

from pixelrig_campaign import rig_faults
from pixelrig_campaign.scenario import RigFault


class FakeRig:
    def __init__(self):
        self.calls = []

    def kill(self, name):
        self.calls.append(("kill", name))
        return -9

    def restart(self, name, wait=True):
        self.calls.append(("restart", name))
        self.up = wait
        return name

    def ready(self, child):
        return self.up


class FakeMonitor:
    def __init__(self):
        self.sim_time_s, self.step = 0.0, -1


@pytest.fixture
def clock(monkeypatch):
    now = [100.0]
    monkeypatch.setattr(rig_faults.time, "monotonic", lambda: now[0])
    return now


def test_a_part_is_killed_at_its_time_restarted_after_down_s_and_its_recovery_timed(clock, tmp_path):
    rig, mon = FakeRig(), FakeMonitor()
    f = rig_faults.RigFaults([RigFault(60.0, "fsw", 2.0)], rig, mon, tmp_path / "rig_faults.json")
    mon.sim_time_s, mon.step = 59.9, 599
    f.poll()
    assert rig.calls == []
    mon.sim_time_s, mon.step = 60.1, 601
    f.poll()
    assert rig.calls == [("kill", "fsw")]
    clock[0] += 1.9
    f.poll()
    assert rig.calls == [("kill", "fsw")], "restarted before down_s"
    clock[0] += 0.2
    f.poll()
    assert rig.calls == [("kill", "fsw"), ("restart", "fsw")]
    clock[0] += 0.5
    f.poll()                                      # the plant still holds step 601
    assert f.records[0]["recovered_wall_s"] is None
    mon.step = 602
    f.poll()
    (r,) = json.loads((tmp_path / "rig_faults.json").read_text())
    assert (r["part"], r["killed_at_s"], r["killed_at_step"], r["exit_status"]) == ("fsw", 60.1, 601, -9)
    assert r["ready_wall_s"] == pytest.approx(2.1) and r["recovered_wall_s"] == pytest.approx(2.6)


def test_a_part_that_never_comes_back_is_recorded_with_why(clock, tmp_path):
    rig, mon = FakeRig(), FakeMonitor()
    f = rig_faults.RigFaults([RigFault(10.0, "fsw", 5.0), RigFault(20.0, "fsw", 1.0)], rig, mon,
                             tmp_path / "rig_faults.json")
    mon.sim_time_s, mon.step = 25.0, 250       # both due: one at a time, in order
    f.poll()
    assert rig.calls == [("kill", "fsw")]
    f.finish("the flight ended first")
    (r,) = json.loads((tmp_path / "rig_faults.json").read_text())
    assert r["recovered_wall_s"] is None and r["why"] == "the flight ended first"


def test_the_plant_runs_on_while_the_recorder_starts_and_another_part_can_fail_meanwhile(clock, tmp_path):
    """The recorder does not hold the plant: the runner does not wait for it (a minute of
    flight in the VM), so a fault of fsw due meanwhile is injected at its time."""
    rig, mon = FakeRig(), FakeMonitor()
    f = rig_faults.RigFaults([RigFault(100.0, "ground_recorder", 1.0), RigFault(110.0, "fsw", 1.0)], rig, mon,
                             tmp_path / "rig_faults.json")
    mon.sim_time_s, mon.step = 100.0, 1000
    f.poll()
    clock[0] += 1.0
    mon.sim_time_s, mon.step = 105.0, 1050
    f.poll()
    assert rig.calls == [("kill", "ground_recorder"), ("restart", "ground_recorder")] and not rig.up
    assert f.records[0]["ready_wall_s"] is None, "ready before its ready line"
    mon.sim_time_s, mon.step = 110.0, 1100
    f.poll()
    assert rig.calls[-1] == ("kill", "fsw"), "the fsw fault waited for the recorder"
    rig.up = True
    clock[0] += 1.5
    f.poll()                                        # the recorder is up; fsw restarted (waited for)
    assert f.records[0]["ready_wall_s"] == pytest.approx(2.5)
    assert f.records[0]["recovered_wall_s"] == pytest.approx(2.5)
    mon.step = 1101
    f.poll()
    assert f.records[1]["recovered_wall_s"] == pytest.approx(1.5)


# --- cage_node against the bench: its supplies made safe while it is down ---------------------

BENCH_LOG = """cage_bench: ready supplies=40000,40001,40002 bench=40003 clock=stepped watchdog=0.5s,2A/s
cage_bench: t=99.000000 supply x: watchdog tripped: no command for 0.500000 s; ramping 0.2 A to zero
cage_bench: t=100.540000 supply x: watchdog tripped: no command for 0.500000 s; ramping 0.610000 A to zero
cage_bench: t=100.541000 supply y: watchdog tripped: no command for 0.500000 s; ramping 0.100000 A to zero
cage_bench: t=100.560000 supply y: watchdog: at zero, output open
cage_bench: t=100.860000 supply x: watchdog: at zero, output open
"""


def test_the_bench_log_says_when_every_supply_cage_node_drove_was_made_safe():
    tripped, safe, safe_s, why = rig_faults.cage_made_safe(BENCH_LOG, killed_s=100.0, until_s=103.0)
    assert (tripped, safe, why) == (["x", "y"], ["x", "y"], None)
    assert safe_s == pytest.approx(0.86)          # the last one (x), after the kill; 99.0 is before it


def test_a_supply_still_ramping_when_cage_node_came_back_is_not_safe():
    tripped, safe, safe_s, why = rig_faults.cage_made_safe(BENCH_LOG, killed_s=100.0, until_s=100.7)
    assert (tripped, safe, safe_s) == (["x", "y"], ["y"], None)
    assert "supplies x tripped but were not at zero and open" in why


def test_no_trip_at_all_is_no_safety():
    assert rig_faults.cage_made_safe(BENCH_LOG, killed_s=101.0, until_s=110.0)[2:] == (
        None, "no supply's watchdog tripped while cage_node was down")


class FakeBenchRig(FakeRig):
    def __init__(self, log_path):
        super().__init__()
        self.bench = type("Child", (), {"log_path": log_path})()


def test_a_cage_node_restart_waits_for_it_and_records_the_supplies_before_it_starts(clock, tmp_path):
    log = tmp_path / "cage_bench.log"
    log.write_text(BENCH_LOG)
    rig, mon = FakeBenchRig(log), FakeMonitor()
    f = rig_faults.RigFaults([RigFault(30.0, "cage_node", 3.0)], rig, mon, tmp_path / "rig_faults.json")
    mon.sim_time_s, mon.step = 30.0, 300
    f.poll()
    clock[0] += 3.0
    f.poll()
    assert rig.calls == [("kill", "cage_node"), ("restart", "cage_node")] and rig.up, "cage_node holds the plant"
    (r,) = json.loads((tmp_path / "rig_faults.json").read_text())
    assert (r["supplies_tripped"], r["supplies_made_safe"], r["safe_wall_s"]) == (["x", "y"], 2, pytest.approx(0.86))


def test_a_part_still_starting_when_the_flight_ends_is_given_time_to_be_back(clock, tmp_path):
    """The ground link killed late: the flight ends while it starts again. settle() waits for
    its ready line (the plant is past the kill), up to its timeout, and injects nothing new."""
    rig, mon = FakeRig(), FakeMonitor()
    # The second fault of the link is due but waits for the first: the flight is over when
    # the first is back, so it is not injected.
    f = rig_faults.RigFaults([RigFault(210.0, "ground_link", 1.0), RigFault(300.0, "ground_link", 1.0)], rig, mon,
                             tmp_path / "rig_faults.json")
    mon.sim_time_s, mon.step = 210.0, 2100
    f.poll()
    clock[0] += 1.0
    mon.sim_time_s, mon.step = 420.0, 4200        # the flight is over, the link not up yet
    f.poll()
    assert rig.calls == [("kill", "ground_link"), ("restart", "ground_link")] and not rig.up
    waited = []

    def sleep(s):
        waited.append(s)
        clock[0] += s
        if len(waited) == 20:                     # up after 1 s more of wall time
            rig.up = True

    f.settle(30.0, sleep=sleep)
    f.finish("not back")
    (r,) = json.loads((tmp_path / "rig_faults.json").read_text())
    assert r["recovered_wall_s"] == pytest.approx(2.0) and "why" not in r
    assert rig.calls[-1] == ("restart", "ground_link") and len(rig.calls) == 2, "a fault injected after the flight"


def test_settle_gives_up_at_its_timeout_and_the_part_is_not_back(clock, tmp_path):
    rig, mon = FakeRig(), FakeMonitor()
    f = rig_faults.RigFaults([RigFault(210.0, "ground_link", 1.0)], rig, mon, tmp_path / "rig_faults.json")
    mon.sim_time_s, mon.step = 210.0, 2100
    f.poll()
    clock[0] += 1.0
    mon.sim_time_s, mon.step = 420.0, 4200
    f.poll()

    def sleep(s):
        clock[0] += s

    start = clock[0]
    f.settle(5.0, sleep=sleep)
    assert clock[0] - start == pytest.approx(5.0, abs=0.06)
    f.finish("not back 5 s after the flight ended")
    (r,) = json.loads((tmp_path / "rig_faults.json").read_text())
    assert r["recovered_wall_s"] is None and r["why"] == "not back 5 s after the flight ended"
