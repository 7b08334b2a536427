"""CPU per part of the rig (the summary's cpu_ms_per_step, ./pixelrig bench rig's table): read
from /proc for real processes, over the steady window only, and kept for a part that has
exited (sim_bridge ends every run). A busy and an idle child must come out apart."""
import sys
import time

from pixelrig_campaign.rig import Child, Rig

BUSY = "import time\nt = time.process_time()\nwhile time.process_time() - t < 30: pass\n"
IDLE = "import time\ntime.sleep(30)\n"


def _rig(tmp_path, **programs):
    rig = Rig.__new__(Rig)
    rig.children, rig._cpu_at_start, rig._cpu_latest, rig._cpu_window = [], {}, {}, None
    for name, code in programs.items():
        rig.children.append(Child(name, [sys.executable, "-c", code], tmp_path / f"{name}.log", None, tmp_path))
    return rig


def test_a_busy_part_uses_a_core_and_an_idle_one_none(tmp_path):
    rig = _rig(tmp_path, busy=BUSY, idle=IDLE)
    try:
        rig.sample_cpu(0.0, from_s=1.0)       # before the window: ignored
        assert rig.cpu_per_sim_s() == {}
        rig.sample_cpu(1.0, from_s=1.0)       # the window starts
        time.sleep(1.0)
        rig.sample_cpu(2.0, from_s=1.0)       # 1 simulated s later
        cpu = rig.cpu_per_sim_s()
    finally:
        for c in rig.children:
            c.stop()
    # 1 s of wall between the samples: the busy loop used most of a core (a loaded machine
    # gives it less), the sleeper next to nothing.
    assert 0.3 < cpu["busy"] < 1.2, cpu
    assert cpu["idle"] < 0.05, cpu


def test_a_part_that_has_exited_keeps_its_last_sample(tmp_path):
    rig = _rig(tmp_path, busy=BUSY)
    try:
        rig.sample_cpu(0.0, from_s=0.0)
        time.sleep(0.5)
        rig.sample_cpu(10.0, from_s=0.0)
        before = rig.cpu_per_sim_s()["busy"]
        rig.children[0].stop()
        assert rig.children[0].cpu_s() is None
        rig.sample_cpu(20.0, from_s=0.0)      # gone: its CPU stays what it was
        after = rig.cpu_per_sim_s()["busy"]
    finally:
        for c in rig.children:
            c.stop()
    assert before > 0.0
    assert abs(after * 20.0 - before * 10.0) < 1e-9, (before, after)


def test_a_part_started_again_adds_its_own_cpu_under_the_same_name(tmp_path):
    # fsw killed and started again (a rig fault): the new process counts from its start,
    # and the old one's CPU at the window's start is not taken off the new one's (that gave
    # a negative figure in CI's cubedealps_rig_faults run).
    rig = _rig(tmp_path, busy=BUSY)
    try:
        time.sleep(0.6)
        rig.sample_cpu(1.0, from_s=1.0)       # the window starts with the old one's 0.6 s
        time.sleep(0.3)
        rig.sample_cpu(2.0, from_s=1.0)
        first = rig.cpu_per_sim_s()["busy"]
        rig.children[0].stop()
        rig.children = [Child("busy", [sys.executable, "-c", BUSY], tmp_path / "busy2.log", None, tmp_path)]
        time.sleep(0.2)
        rig.sample_cpu(3.0, from_s=1.0)
        both = rig.cpu_per_sim_s()["busy"]
    finally:
        for c in rig.children:
            c.stop()
    assert first > 0.0
    # Over [1, 3] s: the old one's share of the window plus all of the new one's.
    assert both * 2.0 > first * 1.0, (first, both)
