"""CI's HIL campaign: the short version of every shipped scenario on the whole rig (rosmaster,
sim_bridge, cage_node where the scenario has it, fsw, ground link and recorder, bus_log,
rosbag) over vcan0, judged against its criteria. Fails if any criterion fails or the rig
does; prints each verdict. Needs vcan0 and the release build: run under bus/vcan-run."""
import json

import pytest

from pixelrig_campaign import scenario
from pixelrig_campaign.cli import print_verdict
from pixelrig_campaign.run import run_one

pytestmark = pytest.mark.vcan

SHIPPED = sorted(scenario.shipped())
# A scenario marked `campaign.blocked` (a known defect, named there) still runs; CI leaves it out.
RUNNABLE = [n for n in SHIPPED if not scenario.load(n, short=True).blocked]


def test_every_kind_of_shipped_scenario_is_here():
    missions = {scenario.load(name).mission for name in SHIPPED}
    assert missions >= {"cubedealps", "pogsat"}, SHIPPED


# The HTML report (its plots) costs as much as the flight itself in the VM (44 s of a 45 s
# fault_response flight): one scenario writes it here, the others are about their criteria.
WITH_REPORT = "cubedealps_fault_response"


@pytest.mark.parametrize("name", RUNNABLE)
def test_short_run_meets_every_criterion(name, tmp_path, capsys):
    doc = run_one(name, tmp_path / name, short=True, progress=False, html=name == WITH_REPORT)
    with capsys.disabled():
        print()
        print_verdict(doc)
    assert doc["rig_ok"], doc.get("rig_error") or doc.get("judge_error")
    assert doc["criteria"], "a shipped scenario without criteria judges nothing"
    failed = [f"{v['name']}: {v['measured']} (expected {v['expected']}) {v['detail']}"
              for v in doc["criteria"] if not v["passed"]]
    assert not failed, failed
    # The report folder holds what the issue asks for.
    for part in ("store", "truth.bag", "bus.log", "summary.json", "truth.csv") + (
            ("report.html",) if name == WITH_REPORT else ()):
        assert (tmp_path / name / part).exists(), part
    if name == WITH_REPORT:
        page = (tmp_path / name / "report.html").read_text()
        assert ": <span class=\"PASSED\">PASSED</span>" in page
        assert page.count("<img src='data:image/png;base64,") >= 6, "the report's plots are missing"
    assert json.loads((tmp_path / name / "summary.json").read_text())["passed"] is True
    # Where the run's time went: its phases, and the CPU of the loop's parts per step.
    assert set(doc["wall_phases_s"]) >= {"start", "flight", "stop", "judge", "move"}, doc["wall_phases_s"]
    assert doc["cpu_ms_per_step"].get("fsw", 0) > 0 and doc["cpu_ms_per_step"].get("sim_bridge", 0) > 0, \
        doc["cpu_ms_per_step"]
    assert (tmp_path / name / "bus.log").stat().st_size > 0
