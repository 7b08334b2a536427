"""cage_node on vcan0 with a real ROS master on 127.0.0.1, in stepped mode, against a
scripted plant (plant_stepper.py): for every /plant/state(k) the cage answers with its
Magnetometer frame, then StepAck(k, participant 2), in order; once the loop has pulled
in, the magnetometer frames follow the target field (turning at 1 deg/s) to within
0.5 uT (10 nT noise, 0.25 nT frame resolution). Needs vcan0: run under bus/vcan-run."""
import json
import os
import socket
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SYSTEM_PYTHON = "/usr/bin/python3"
STEPPER = str(Path(__file__).with_name("plant_stepper.py"))

pytestmark = pytest.mark.vcan


def ros_env(folder):
    env = dict(os.environ)
    env.pop("ROS_HOSTNAME", None)
    env.update(ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1", ROS_MASTER_URI="http://127.0.0.1:11311",
               ROS_HOME=str(folder / "ros"), ROS_LOG_DIR=str(folder / "ros" / "log"))
    site = next((ROOT / ".venv" / "lib").glob("python3*/site-packages"))
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "msgs"), str(site)])
    return env


@pytest.fixture(scope="module")
def cage_node_exe():
    build = Path(os.environ.get("PIXELRIG_BUILD_DIR", ROOT / "build" / "dev"))
    exe = build / "hil" / "cage" / "node" / "cage_node"
    if not exe.exists():
        pytest.fail(f"{exe} is missing: run ./pixelrig build (or set PIXELRIG_BUILD_DIR)")
    return str(exe)


@pytest.fixture(scope="module")
def roscore(tmp_path_factory):
    folder = tmp_path_factory.mktemp("roscore")
    log = open(folder / "rosmaster.log", "w")
    master = subprocess.Popen([SYSTEM_PYTHON, "/usr/bin/rosmaster", "--core", "-p", "11311", "-w", "3"],
                              env=ros_env(folder), stdout=log, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 120
    while True:
        try:
            socket.create_connection(("127.0.0.1", 11311), timeout=1).close()
            break
        except OSError:
            if master.poll() is not None or time.monotonic() > deadline:
                pytest.fail(f"rosmaster did not start: {(folder / 'rosmaster.log').read_text()}")
            time.sleep(0.2)
    yield master
    master.terminate()
    master.wait(20)


def test_stepped_magnetometer_then_ack(roscore, cage_node_exe, tmp_path):
    import can  # noqa: F401  (the venv's; fails loudly if missing)
    try:
        socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW).bind(("vcan0",))
    except OSError as e:
        pytest.fail(f"vcan0 is not usable ({e}): run under ./pixelrig bus run -- pytest ...")
    env = ros_env(tmp_path)
    node = subprocess.Popen([cage_node_exe, "_time_mode:=stepped", "_can_interface:=vcan0",
                             f"_calibration:={tmp_path / 'none.yaml'}", "_plant_step_s:=0.05"],
                            env=env, stdout=open(tmp_path / "node.out", "w"),
                            stderr=open(tmp_path / "node.err", "w"))
    out = tmp_path / "steps.json"
    steps = 40
    try:
        stepper = subprocess.run([SYSTEM_PYTHON, STEPPER, str(out), "--steps", str(steps), "--dt", "0.05"],
                                 env=env, capture_output=True, text=True, timeout=300)
        assert stepper.returncode == 0, stepper.stderr + (tmp_path / "node.err").read_text()
    finally:
        node.terminate()
        node.wait(20)
    log = (tmp_path / "node.err").read_text() + (tmp_path / "node.out").read_text()
    records = json.loads(out.read_text())["steps"]
    assert len(records) == steps
    for k, r in enumerate(records):
        assert r["ack"] is not None, f"no StepAck for step {k}"
        assert r["ack"]["step"] == k
        assert len(r["magnetometer_nt"]) == 1, f"step {k}: expected one Magnetometer frame before the ack"
    # After pull-in (the first steps carry the loop's start), the frames track the target.
    for r in records[10:]:
        measured = r["magnetometer_nt"][0][:3]
        for axis in range(3):
            assert abs(measured[axis] - r["target_t"][axis] * 1e9) < 500.0, (r["step"], measured, r["target_t"], log)
    counters = [r["magnetometer_nt"][0][3] for r in records]
    assert all((b - a) % 16 == 1 for a, b in zip(counters, counters[1:]))


def _wait_for(path, text, timeout_s, proc=None):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        body = Path(path).read_text(errors="replace") if Path(path).exists() else ""
        if text in body:
            return body
        if proc is not None and proc.poll() is not None:
            pytest.fail(f"{proc.args[0]} exited ({proc.returncode}) before '{text}':\n{body}")
        time.sleep(0.05)
    pytest.fail(f"no '{text}' within {timeout_s:g} s in {path}:\n{Path(path).read_text(errors='replace')}")


def _bench_lines(text, since=0.0):
    """cage_bench's watchdog lines at or after since (CLOCK_MONOTONIC): [(t, axis, what)]."""
    out = []
    for line in text.splitlines():
        if line.startswith("cage_bench: t="):
            t, _, rest = line.removeprefix("cage_bench: t=").partition(" supply ")
            if float(t) >= since:
                out.append((float(t), rest[0], rest[3:]))
    return out


def _fly(env, tmp_path, name, steps, extra=()):
    out = tmp_path / f"{name}.json"
    stepper = subprocess.run([SYSTEM_PYTHON, STEPPER, str(out), "--steps", str(steps), "--dt", "0.05", *extra],
                             env=env, capture_output=True, text=True, timeout=300)
    assert stepper.returncode == 0, stepper.stderr
    records = json.loads(out.read_text())["steps"]
    assert len(records) == steps and all(r["ack"] is not None for r in records), f"{name}: not every step acked"
    return records


def _assert_tracks(records, name):
    for r in records[10:]:
        measured = r["magnetometer_nt"][0][:3]
        for axis in range(3):
            assert abs(measured[axis] - r["target_t"][axis] * 1e9) < 500.0, (name, r["step"], measured, r["target_t"])


def test_a_killed_cage_node_leaves_the_bench_safe_and_a_new_one_takes_over(roscore, cage_node_exe, tmp_path):
    """The lab as a process of its own (cage_bench): cage_node drives its supplies over SCPI.
    A plant pausing 1.5 s between steps trips no watchdog (the keep-alive); cage_node killed
    with SIGKILL leaves every supply it drove at zero with its output open, by the supply's
    own watchdog (0.5 s delay, 2 A/s ramp); a new cage_node turns them on again and tracks
    the target as the first did."""
    env = ros_env(tmp_path)
    node_dir = Path(cage_node_exe).parent
    bench_log = tmp_path / "bench.log"
    bench = subprocess.Popen([str(node_dir / "cage_bench")], env=env, stdout=open(bench_log, "w"),
                             stderr=subprocess.STDOUT)
    nodes = []
    try:
        ready = _wait_for(bench_log, "cage_bench: ready", 30, bench)
        port = int(ready.split("supplies=")[1].split(",")[0])
        calibration = tmp_path / "calibration.yaml"
        cal = subprocess.run([str(node_dir / "cage_calibrate"), "--backend", "bench", "--bench-port", str(port),
                              "--output", str(calibration)], capture_output=True, text=True, timeout=300)
        assert cal.returncode == 0, cal.stderr + cal.stdout

        def start_node(n):
            log = tmp_path / f"node{n}.log"
            p = subprocess.Popen([cage_node_exe, "_time_mode:=stepped", "_can_interface:=vcan0", "_backend:=bench",
                                  f"_bench_port:={port}", f"_calibration:={calibration}", "_plant_step_s:=0.05"],
                                 env=env, stdout=open(log, "w"), stderr=subprocess.STDOUT)
            nodes.append(p)
            _wait_for(log, "cage_node: ready", 60, p)
            return p

        first = start_node(1)
        # From here on a live controller (cage_calibrate's end left the supplies silent at
        # 0 A until cage_node came up: their watchdogs may have tripped meanwhile, harmlessly).
        live = time.monotonic()
        records = _fly(env, tmp_path, "first", 40, ("--pause-at", "20", "--pause-s", "1.5"))
        _assert_tracks(records, "first")
        assert not [w for _, _, w in _bench_lines(bench_log.read_text(), live) if "tripped" in w], \
            f"a supply's watchdog tripped under a live cage_node:\n{bench_log.read_text()}"

        killed = time.monotonic()
        first.kill()
        first.wait(10)
        deadline = killed + 10.0
        while time.monotonic() < deadline:
            safe = {axis for _, axis, what in _bench_lines(bench_log.read_text(), killed) if "output open" in what}
            if safe == {"x", "y", "z"}:
                break
            time.sleep(0.1)
        lines = _bench_lines(bench_log.read_text(), killed)
        assert {a for _, a, w in lines if "output open" in w} == {"x", "y", "z"}, bench_log.read_text()
        tripped = {a: t for t, a, w in lines if "watchdog tripped" in w}
        assert set(tripped) == {"x", "y", "z"}, bench_log.read_text()
        # The watchdog's delay (0.5 s), not sooner; safe within the delay plus a 2.5 A ramp at 2 A/s.
        assert all(t - killed >= 0.45 for t in tripped.values()), (killed, lines)
        assert max(t for t, _, w in lines if "output open" in w) - killed < 0.5 + 1.25 + 1.0, (killed, lines)

        started = time.monotonic()
        start_node(2)
        records = _fly(env, tmp_path, "second", 40)
        _assert_tracks(records, "second")
        cleared = {a for _, a, w in _bench_lines(bench_log.read_text(), started) if "watchdog cleared" in w}
        assert cleared == {"x", "y", "z"}, bench_log.read_text()
    finally:
        for p in nodes:
            if p.poll() is None:
                p.terminate()
                p.wait(20)
        bench.terminate()
        bench.wait(20)
