"""bus_log, the rig's bus log: every frame on vcan0 written exactly as `candump -L
IFACE,#FFFFFFFF` writes it (the two run side by side on the same traffic and their files are
compared byte for byte), and frames the kernel dropped for a full receive buffer make it say
so and exit 1, never a log that silently lacks them."""
import signal
import subprocess
import time

import can
import pytest

pytestmark = pytest.mark.vcan


@pytest.fixture
def bus_log(build_dir):
    path = build_dir / "bus" / "bus_log"
    if not path.exists():
        pytest.fail(f"{path} is missing: run ./pixelrig build")
    return str(path)


def _traffic():
    """Every kind of frame a rig's bus carries: 11- and 29-bit, 0 to 8 bytes, remote frames
    with and without a DLC, and controller error frames (the plant's bus faults)."""
    out = []
    for i in range(600):
        n = i % 9
        out.append(can.Message(arbitration_id=(i * 37) % 0x800, is_extended_id=False, data=bytes((i + k) % 256 for k in range(n))))
        out.append(can.Message(arbitration_id=(i * 7919) % 0x20000000, is_extended_id=True, data=bytes([i % 256] * (8 - n))))
        if i % 50 == 0:
            out.append(can.Message(arbitration_id=0x123, is_remote_frame=True, dlc=i % 9))
            out.append(can.Message(arbitration_id=0x040, is_error_frame=True, data=bytes([0, 4, 0, 0, 0, 0, 0, i % 256])))
    return out


def _send(channel, messages):
    with can.Bus(interface="socketcan", channel=channel, receive_own_messages=False) as bus:
        for m in messages:
            for _ in range(200):
                try:
                    bus.send(m, timeout=1.0)
                    break
                except can.CanOperationError:  # the transmit queue is full: wait for room
                    time.sleep(0.005)
            else:
                raise AssertionError(f"could not send {m}")


def test_the_log_is_candumps_byte_for_byte(bus_log, vcan0, tmp_path):
    theirs, ours = tmp_path / "candump.log", tmp_path / "bus_log.log"
    with open(theirs, "wb") as a, open(ours, "wb") as b:
        candump = subprocess.Popen(["candump", "-L", f"{vcan0},#FFFFFFFF"], stdout=a)
        logger = subprocess.Popen([bus_log, vcan0], stdout=b, stderr=subprocess.PIPE, text=True)
        time.sleep(1.0)
        sent = _traffic()
        _send(vcan0, sent)
        time.sleep(1.0)  # candump ends on SIGINT without reading what it still holds
        candump.send_signal(signal.SIGINT)
        logger.send_signal(signal.SIGINT)
        candump.wait(10)
        _, err = logger.communicate(timeout=10)
    assert logger.returncode == 0, err
    expected = theirs.read_text()
    assert len(expected.splitlines()) == len(sent), "candump itself missed frames"
    assert ours.read_text() == expected
    assert f"{len(sent)} frames, 0 dropped" in err, err


def test_frames_dropped_for_a_full_buffer_are_reported_and_fail(bus_log, vcan0, tmp_path):
    log, reference = tmp_path / "bus.log", tmp_path / "candump.log"
    with open(log, "wb") as out, open(reference, "wb") as ref:
        # What reached the sockets at all (a burst can also overflow the kernel's backlog,
        # before any socket): candump, awake, with the default buffer.
        candump = subprocess.Popen(["candump", "-L", "-r", str(8 << 20), vcan0], stdout=ref)
        # The smallest buffer, and the logger stopped while a burst goes by: the kernel must
        # drop most of it for this socket.
        logger = subprocess.Popen([bus_log, vcan0, "--receive-buffer", "1024"], stdout=out, stderr=subprocess.PIPE,
                                  text=True)
        time.sleep(1.0)
        logger.send_signal(signal.SIGSTOP)
        burst = [can.Message(arbitration_id=0x100 + i % 16, is_extended_id=False, data=bytes([i % 256])) for i in range(2000)]
        _send(vcan0, burst)
        logger.send_signal(signal.SIGCONT)
        time.sleep(0.5)
        # Frames queued after the drops carry the kernel's drop count to the logger: one at
        # a time, each drained before the next (the buffer holds only a few).
        after = [can.Message(arbitration_id=0x200, is_extended_id=False, data=bytes([i])) for i in range(5)]
        for m in after:
            _send(vcan0, [m])
            time.sleep(0.2)
        time.sleep(0.5)
        logger.send_signal(signal.SIGINT)
        candump.send_signal(signal.SIGINT)
        _, err = logger.communicate(timeout=10)
        candump.wait(10)
    assert logger.returncode == 1, err
    assert "the log is incomplete" in err, err
    lines = len(log.read_text().splitlines())
    reached = len(reference.read_text().splitlines())
    dropped = int(err.split(" frames, ")[1].split(" dropped")[0])
    assert dropped > len(burst) // 2, err
    assert lines + dropped == reached, (lines, dropped, reached, err)


@pytest.mark.parametrize("argv, says", [
    (["--period-ms", "0"], "--period-ms '0': not a number in 1..1000"),
    (["--receive-buffer", "lots"], "--receive-buffer 'lots': not a number"),
    (["--bogus"], "unexpected argument '--bogus'"),
])
def test_a_wrong_option_is_named(bus_log, vcan0, argv, says):
    r = subprocess.run([bus_log, vcan0] + argv, capture_output=True, text=True, timeout=10)
    assert r.returncode == 2 and says in r.stderr, r.stderr


def test_an_interface_that_is_not_there_is_named(bus_log):
    r = subprocess.run([bus_log, "vcan9"], capture_output=True, text=True, timeout=10)
    assert r.returncode == 2 and r.stderr.startswith("bus_log: vcan9: "), r.stderr
