"""CI flies the flight artifact itself: the release bundle ./pixelrig release just built
(tests/run-all builds dist/ before the tests), its aarch64 fsw under qemu-aarch64 on the
same vcan0, judged against the same criteria as the host build in
test_campaign_short_runs.py. Needs vcan0 and the release build: run under bus/vcan-run."""
import pytest

from pixelrig_campaign.cli import print_verdict
from pixelrig_campaign.run import run_one
from pixelrig_release import bundle
from pixelrig_release.build import ROOT, bundle_name, identity

pytestmark = pytest.mark.vcan

# The shortest shipped scenario that still exercises fsw's input checks (garbage frames, a
# dead pixel, a gyro dropout, a frozen cup) and its mode machine.
SCENARIO = "cubedealps_fault_response"


@pytest.fixture(scope="module")
def dist_bundle():
    path = ROOT / "dist" / bundle_name(identity())
    if not path.exists():
        pytest.fail(f"no bundle of this commit at {path}: run ./pixelrig release first (tests/run-all does)")
    return path


def test_the_bundle_flies_the_short_scenario_and_meets_every_criterion(dist_bundle, tmp_path, capsys):
    # No HTML report: its plots cost as much as the flight in the VM, and the short-run
    # test checks it; this one is about which binary flew.
    doc = run_one(SCENARIO, tmp_path / SCENARIO, short=True, progress=False, fsw=f"bundle:{dist_bundle}",
                  html=False)
    with capsys.disabled():
        print()
        print_verdict(doc)
    assert doc["rig_ok"], doc.get("rig_error") or doc.get("judge_error")
    flew = doc["fsw_build"]
    manifest = bundle.read_manifest(dist_bundle)
    assert flew["kind"] == "bundle" and flew["bundle"] == dist_bundle.name
    assert flew["build_id"] == manifest["build_id"] and flew["runs_under"] == "qemu-aarch64-static"
    # The binary that ran is the bundle's, byte for byte.
    unpacked = tmp_path / SCENARIO / "fsw" / "bundle" / "bin" / "fsw"
    assert bundle.sha256(unpacked.read_bytes()) == next(f["sha256"] for f in manifest["files"]
                                                        if f["path"] == "bin/fsw")
    assert doc["criteria"], "a scenario without criteria judges nothing"
    # Under qemu-user fsw cannot receive error frames: that criterion is left out, saying so.
    left_out = doc.get("criteria_left_out") or []
    assert any("bus_errors_reported" in w and "qemu-aarch64-static" in w for w in left_out), left_out
    failed = [f"{v['name']}: {v['measured']} (expected {v['expected']}) {v['detail']}"
              for v in doc["criteria"] if not v["passed"]]
    assert not failed, failed


def test_a_bundle_that_does_not_verify_is_refused_before_anything_starts(dist_bundle, tmp_path):
    from pixelrig_campaign.rig import RigError
    bad = tmp_path / "tampered.tar"
    data = bytearray(dist_bundle.read_bytes())
    data[len(data) // 2] ^= 0xFF           # a flipped bit somewhere inside bin/fsw or its debug file
    bad.write_bytes(bytes(data))
    with pytest.raises(RigError, match="refused"):
        run_one(SCENARIO, tmp_path / "run", short=True, progress=False, fsw=f"bundle:{bad}")


def test_host_and_target_make_the_same_decisions_on_the_recorded_input(dist_bundle, tmp_path_factory, capsys):
    """The bundle's run above, its bus input replayed stepped into the host build and into the
    bundle's aarch64 fsw: every frame fsw sends must agree (verify_target.py's rules)."""
    from pixelrig_campaign.rig import programs
    from pixelrig_campaign.verify_target import verify_run
    runs = sorted(tmp_path_factory.getbasetemp().glob(f"test_the_bundle_flies*/{SCENARIO}"))
    if not runs or not (runs[-1] / "bus.log").exists():
        pytest.fail("the bundle's run did not leave a bus log to replay (see the test before this one)")
    c, host, target, rec = verify_run(runs[-1], programs()["fsw"], dist_bundle, interface="vcan1",
                                      progress=lambda s: None)
    with capsys.disabled():
        print(f"\nverify-target {SCENARIO}: {host.steps} steps, {len(rec.inputs)} input frames, {c.frames} frames "
              f"compared, host {host.wall_s:.1f} s, target {target.wall_s:.1f} s: "
              f"{'identical' if c.identical else 'DIFFER: ' + c.first_difference}")
    assert host.steps > 1000 and host.steps == target.steps
    assert len(host.frames) >= host.steps           # at least the acks: the replay really ran fsw
    assert c.identical, c.first_difference
