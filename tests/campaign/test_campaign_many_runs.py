"""Many runs: two seeds of a short Cube-de-ALPS flight at once, on the local process pool and
on Dask's scheduler (a LocalCluster on 127.0.0.1), each worker on its own interface, ROS
port and DDS domain. Checks that both runs flew (different seeds, different truths), that
the aggregate counts them and gives a mean and 95 % interval per criterion. Needs vcan:
run under bus/vcan-run."""
import json

import numpy as np
import pytest

from pixelrig_campaign.pool import run_many
from pixelrig_campaign.records import load_truth

pytestmark = pytest.mark.vcan


@pytest.mark.parametrize("engine", ["local", "dask"])
def test_two_seeds_in_parallel_are_aggregated(engine, tmp_path):
    doc = run_many("cubedealps_1f", tmp_path, runs=2, workers=2, short=True, duration_s=10.0, base_seed=100,
                   engine=engine)
    assert doc["runs"] == 2 and doc["seeds"] == [100, 101]
    summaries = [json.loads((tmp_path / f"seed-{s}" / "summary.json").read_text()) for s in (100, 101)]
    for s in summaries:
        assert s["rig_ok"], s.get("rig_error") or s.get("judge_error")
    assert {s["interface"] for s in summaries} == {"vcan0", "vcan1"}, "the two runs shared a bus"
    a, b = (load_truth(tmp_path / f"seed-{s}" / "truth.csv") for s in (100, 101))
    assert not np.array_equal(a["gyro_rate_x_rad_s"], b["gyro_rate_x_rad_s"]), "different seeds, same noise"
    rows = {r["name"]: r for r in doc["criteria"]}
    assert rows and all(r["runs"] == 2 for r in rows.values())
    fired = rows["no_firing_far_outside_cone"]
    assert fired["mean"] == 0.0 and fired["passed_runs"] == 2
    assert (tmp_path / "campaign.html").exists() and json.loads((tmp_path / "campaign.json").read_text())["runs"] == 2
