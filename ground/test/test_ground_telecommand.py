"""Telecommands: the MAC is exactly the spec of ground/README.md (HMAC-SHA256 over the 16
payload bytes of TcHeader and TcArgument, first 8 bytes, little-endian mac_low/mac_high);
wrong arguments are refused before any frame exists; sequence numbers only increase."""
import hashlib
import subprocess
import time
import hmac

import pytest

from ground_testing import run_cli
from pixelrig_ground.telecommand import CommandRefused, MissionKey, SequenceCounter, Telecommand, mac_of
from pixelrig_msgs import codec


def test_mac_is_truncated_hmac_sha256_over_header_and_argument(key_file):
    key = MissionKey.from_file(key_file)
    tc = Telecommand.build("set-mode", "Safe", sequence=123456, key_id=3)
    (h_id, header), (a_id, argument), (m_id, auth) = tc.frames(key)
    assert (h_id, a_id, m_id) == (0x200, 0x201, 0x202)
    expected = hmac.new(bytes.fromhex(key_file.read_text().split("\n", 1)[1].strip()), header + argument,
                        hashlib.sha256).digest()[:8]
    assert auth == expected
    _, v = codec.decode(0x202, auth)
    assert v["mac_low"] == int.from_bytes(expected[:4], "little")
    assert v["mac_high"] == int.from_bytes(expected[4:], "little")
    _, hv = codec.decode(0x200, header)
    _, av = codec.decode(0x201, argument)
    assert (hv["sequence"], hv["opcode"], hv["argument_id"], hv["key_id"]) == (123456, 1, 0, 3)
    assert (av["sequence_low"], av["value"]) == (123456 & 0xFFFF, 1.0)


def test_mac_known_answer():
    # Fixed inputs, so fsw's implementation can check itself against the same numbers.
    mac = mac_of(bytes(range(32)), bytes.fromhex("0100000001000000"), bytes.fromhex("010000000000803f"))
    assert mac == hmac.new(bytes(range(32)), bytes.fromhex("0100000001000000010000000000803f"),
                           hashlib.sha256).digest()[:8]


@pytest.mark.parametrize("args, reason", [
    (("set-mode", "12"), "12 is out of range"),
    (("set-mode", "Warp"), "'Warp' is not one of"),
    (("set-mode",), "needs one of"),
    (("set-parameter", "replay_input", "2"), "2 is out of range [0, 1]"),
    (("set-parameter", "replay_input", "0.5"), "not an integer"),
    (("set-parameter", "thrust", "1"), "unknown parameter 'thrust'"),
    (("arm", "now"), "takes no argument"),
    (("self-destruct",), "unknown telecommand"),
])
def test_wrong_arguments_are_refused_with_the_reason(args, reason):
    with pytest.raises(CommandRefused, match=reason.replace("[", r"\[").replace("]", r"\]")):
        Telecommand.build(*args)


def test_sequence_beyond_32_bits_is_refused():
    with pytest.raises(CommandRefused, match="sequence"):
        Telecommand.build("no-op", sequence=1 << 32)


def test_cli_refuses_before_sending_and_says_why(key_file):
    r = run_cli("command", "set-mode", "12", "--key-file", key_file, "--can", "vcan-does-not-exist")
    assert r.returncode == 2
    assert "REFUSED, nothing sent" in r.stderr and "12 is out of range" in r.stderr
    # The sequence counter was not touched by a refused command.
    assert not (key_file.parent / "mission.key.sequence").exists()


def test_sequence_counter_only_increases(tmp_path):
    c = SequenceCounter(tmp_path / "seq")
    a, b = c.next(), c.next()
    assert b == a + 1
    assert SequenceCounter(tmp_path / "seq").next() == b + 1  # kept across runs
    (tmp_path / "seq").write_text("garbage")
    assert SequenceCounter(tmp_path / "seq").next() >= a       # a lost file never goes back to 0


def test_key_file_errors_are_clear(tmp_path):
    short = tmp_path / "short.key"
    short.write_text("0011")
    with pytest.raises(CommandRefused, match="2 bytes; the mission key is exactly 32"):
        MissionKey.from_file(short)
    with pytest.raises(CommandRefused, match="cannot read"):
        MissionKey.from_file(tmp_path / "missing.key")
    bad = tmp_path / "bad.key"
    bad.write_text("zz" * 20)
    with pytest.raises(CommandRefused, match="not hex"):
        MissionKey.from_file(bad)


@pytest.mark.parametrize("n", [16, 31, 33, 64])
def test_a_key_that_is_not_32_bytes_is_refused_naming_file_and_length(tmp_path, n):
    # fsw reads exactly 32 bytes: a 16- or 33-byte key was accepted here and then every
    # command failed authentication on board.
    path = tmp_path / "mission.key"
    path.write_text("# test key\n" + "ab" * n + "\n")
    with pytest.raises(CommandRefused) as e:
        MissionKey.from_file(path)
    assert str(e.value) == (f"mission key {path}: {n} bytes; the mission key is exactly 32 (64 hex digits), "
                            "as fsw reads it")


def test_a_binary_key_file_gives_one_line_not_a_traceback(tmp_path, key_file):
    binary = tmp_path / "binary.key"
    binary.write_bytes(bytes(range(256)))
    with pytest.raises(CommandRefused, match="not a text file of hex digits"):
        MissionKey.from_file(binary)
    for path in (binary, tmp_path):  # binary, and a directory (unreadable as a file)
        r = run_cli("command", "no-op", "--key-file", path, "--dry-run")
        assert r.returncode == 2, r.stderr
        assert r.stderr.startswith(f"command: REFUSED, nothing sent: mission key {path}: "), r.stderr
        assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr, r.stderr
    r = run_cli("replay", tmp_path / "no-store", "--can", "vcan-does-not-exist", "--into-fsw",
                "--key-file", binary)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert f"mission key {binary}: not a text file" in r.stderr, r.stderr
    assert len(MissionKey.from_file(key_file).secret) == 32


class LinkThatLosesTheFirst:
    """A link whose first `lost` transmissions never arrive; the next is answered Accepted."""

    def __init__(self, lost):
        self.lost = lost
        self.sent = []
        self.answer = []

    def send(self, frames):
        self.sent.append(frames)
        if len(self.sent) > self.lost:
            h = codec.decode(0x200, frames[0][1])[1]
            self.answer.append((0x280, codec.encode("TcAck", {"sequence": h["sequence"], "opcode": h["opcode"],
                                                               "result": 0}), 0))

    def receive(self, timeout):
        return self.answer.pop(0) if self.answer else None


def test_a_lost_command_is_sent_again_until_answered(key_file):
    from pixelrig_ground.links import send_until_acked
    tc = Telecommand.build("arm", sequence=77)
    frames = tc.frames(MissionKey.from_file(key_file))
    link = LinkThatLosesTheFirst(lost=2)
    ack, transmissions = send_until_acked(link, tc, frames, timeout=5.0, retry_s=0.05)
    assert ack is not None and ack[0] == 0 and transmissions == 3
    assert link.sent == [frames] * 3, "the same signed frames, the same sequence"
    never = LinkThatLosesTheFirst(lost=10 ** 6)
    ack, transmissions = send_until_acked(never, tc, frames, timeout=0.3, retry_s=0.05)
    assert ack is None and 4 <= transmissions <= 8


def test_command_refuses_a_retry_interval_that_is_not_positive(key_file):
    r = run_cli("command", "arm", "--dds", "--key-file", key_file, "--retry-s", "0")
    assert r.returncode == 2 and "--retry-s 0 must be seconds > 0" in r.stderr


def test_over_dds_a_command_with_no_ground_link_is_refused_naming_it(key_file, build_dir):
    """Only the ground link puts the uplink on the bus; the recorder reads it too, so a matched
    reader proves nothing. With no participant named ground_link on the domain the command is
    refused with a line that says so, not written to the uplink and lost."""
    recorder_stand_in = subprocess.Popen([str(build_dir / "ground" / "ground_dds_pipe"), "--subscribe", "uplink",
                                          "--name", "ground_recorder", "--duration-s", "30"],
                                         stdout=subprocess.PIPE, text=True)
    try:
        assert recorder_stand_in.stdout.readline().startswith("ready")
        r = run_cli("command", "no-op", "--key-file", key_file, "--dds", "--link-timeout", "3", timeout=120)
    finally:
        recorder_stand_in.terminate()
        recorder_stand_in.wait()
    assert r.returncode == 1, r.stderr
    assert "no link, nothing sent" in r.stderr and "no ground_link on DDS domain" in r.stderr, r.stderr


def test_a_dds_link_refuses_to_send_once_the_ground_link_has_left(build_dir):
    """The ground link seen, then gone (a clean exit is seen at once): send() raises LinkDown
    and writes nothing."""
    from pixelrig_ground.links import DdsLink, LinkDown
    link_stand_in = subprocess.Popen([str(build_dir / "ground" / "ground_dds_pipe"), "--subscribe", "uplink",
                                      "--name", "ground_link", "--duration-s", "60"], stdout=subprocess.PIPE, text=True)
    link = None
    try:
        assert link_stand_in.stdout.readline().startswith("ready")
        link = DdsLink(publish="uplink", subscribe=(), wait_match=1, require_peer="ground_link")
        link.send([(0x200, bytes(8))])                 # there: sent
        link_stand_in.terminate()
        link_stand_in.wait()
        deadline = time.monotonic() + 15
        while link.peers.get("ground_link") and time.monotonic() < deadline:
            time.sleep(0.1)
        with pytest.raises(LinkDown, match="ground_link has left DDS domain"):
            link.send([(0x200, bytes(8))])
    finally:
        if link:
            link.close()
        link_stand_in.kill()
