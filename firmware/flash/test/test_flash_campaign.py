"""A campaign flies the flashed build on a board: the release bundle ./pixelrig release just
built (dist/), flashed over ssh to a target root on this machine (the local sshd; the
"board" runs the aarch64 fsw through qemu-aarch64 as FSW_EXEC_WRAPPER, on vcan0), started
by the campaign runner over ssh and judged like the host build. Needs vcan0: runs in the
bus step (bus/vcan-run)."""
import pytest

from flash_standin import provision_root
from pixelrig_campaign.cli import print_verdict
from pixelrig_campaign.run import run_one
from pixelrig_flash import slots
from pixelrig_release import bundle
from pixelrig_release.build import ROOT, bundle_name, identity

pytestmark = pytest.mark.vcan

SCENARIO = "cubedealps_fault_response"


def test_a_campaign_flies_the_build_flashed_on_a_board_over_ssh(sshd, root_dir, tmp_path, capsys):
    dist = ROOT / "dist" / bundle_name(identity())
    if not dist.exists():
        pytest.fail(f"no bundle of this commit at {dist}: run ./pixelrig release first (tests/run-all does)")
    board = sshd.target(root_dir)
    provision_root(board, mission="cubedealps", interface="vcan0", exec_wrapper="qemu-aarch64-static")
    slots.flash(board, dist, say=lambda m: None)
    manifest = bundle.read_manifest(dist)
    doc = run_one(SCENARIO, tmp_path / "run", short=True, progress=False, fsw=sshd.spec(root_dir),
                  known_hosts=sshd.known_hosts, identity=sshd.identity)
    with capsys.disabled():
        print()
        print_verdict(doc)
    assert doc["rig_ok"], doc.get("rig_error") or doc.get("judge_error")
    flew = doc["fsw_build"]
    assert flew["kind"] == "ssh" and flew["build_id"] == manifest["build_id"]
    # it ran on the board: the slot's binary, through the board's wrapper, with its config
    log = (tmp_path / "run" / "logs" / "fsw.log").read_text()
    assert f"build-id {manifest['build_id']}" in log and "slot a" in log, log[-2000:]
    failed = [f"{v['name']}: {v['measured']} (expected {v['expected']}) {v['detail']}"
              for v in doc["criteria"] if not v["passed"]]
    assert doc["criteria"] and not failed, failed
    # The board's qemu-user cannot receive error frames: that criterion is left out, saying so.
    left_out = doc.get("criteria_left_out") or []
    assert any("bus_errors_reported" in w and "qemu-aarch64-static on the board" in w for w in left_out), left_out
