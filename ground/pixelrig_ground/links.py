"""The two ways the ground reaches the spacecraft's bus: the ground link over DDS (as in
operations: through ground_link, via the ground_dds_pipe program) or straight onto a CAN
interface (bench work, no ground link). Both send telecommand frames and receive telemetry
frames as (frame_id, data, time_ns)."""
import queue
import time

import can

from pixelrig_msgs import codec

from .processes import ChildProgram, ProcessError, dds_args
from .telecommand import RESULT_TEXT, RESULTS

TC_ACK = 0x280
PEER_MISSING = 3   # ground_dds_pipe's exit status: no participant of the --wait-peer name came


class CanLink:
    def __init__(self, channel):
        self.channel = channel
        self.bus = can.Bus(interface="socketcan", channel=channel, receive_own_messages=False)

    def send(self, frames):
        for frame_id, data in frames:
            self.bus.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False))

    def receive(self, timeout):
        m = self.bus.recv(timeout)
        if m is None or m.is_error_frame:
            return None
        return m.arbitration_id, bytes(m.data), int(m.timestamp * 1e9)

    def close(self):
        self.bus.shutdown()


class LinkDown(RuntimeError):
    """The ground link is not there: nothing was sent."""


class DdsLink:
    """pixelrig/uplink out, pixelrig/downlink in, through ground_dds_pipe.

    require_peer: the participant that must be there for a send to mean anything (for
    telecommands: "ground_link", the one that puts them on the bus; the recorder also reads
    the uplink, so a matched reader alone proves nothing). Opening waits for it; send()
    refuses with LinkDown once it has left (a clean exit is seen at once, a crash when its
    DDS lease runs out, 10 s)."""

    def __init__(self, domain=None, profile=None, wait_match=1, timeout=10.0, publish="uplink",
                 subscribe=("downlink",), attempts=3, require_peer=None):
        self.require_peer = require_peer
        self.peers = {}                  # participant name -> how many are there
        self.domain = domain
        args = ["--wait-peer", require_peer] if require_peer else []
        if publish:
            args += ["--publish", publish]
        for s in subscribe:
            args += ["--subscribe", s]
        # Discovery on a slow or busy machine (the VM) now and then matches one direction and
        # not the other for a long time; a new participant matches at once. So: a few tries.
        per_try = max(10.0, timeout / attempts) if wait_match else timeout
        self.frames = queue.Queue()
        for attempt in range(attempts):
            self.pipe = ChildProgram("ground_dds_pipe", args + ["--wait-match", wait_match, "--timeout-s", per_try]
                                     + dds_args(domain, profile), stdin=True)
            self.pipe.on_line = self._on_line
            try:
                self.pipe.expect("ready", per_try + 10)
                return
            except ProcessError:
                self.pipe.stop()
                # A missing peer is not discovery being slow one way: asking again won't help.
                if attempt == attempts - 1 or self.pipe.proc.returncode == PEER_MISSING:
                    raise

    def _on_line(self, line):
        if line.startswith("frame "):
            parts = line.split()
            data = bytes.fromhex(parts[7]) if len(parts) > 7 else b""
            self.frames.put((int(parts[6], 16), data, int(parts[2]), parts[1], int(parts[5])))
        elif line.startswith("peer "):
            _, name, state = line.split(maxsplit=2)
            self.peers[name] = max(0, self.peers.get(name, 0) + (1 if state == "up" else -1))
        else:
            self.pipe.lines.put(line)

    def send(self, frames):
        if self.require_peer and not self.peers.get(self.require_peer):
            raise LinkDown(f"{self.require_peer} has left DDS domain {self.domain if self.domain is not None else 'default'}"
                           f": not sent (is it running?)")
        for frame_id, data in frames:
            self.pipe.send_line(f"{frame_id:03x} {data.hex() or '-'}")
        for _ in frames:
            self.pipe.expect("sent", 5)

    def receive(self, timeout):
        try:
            f = self.frames.get(timeout=timeout)
        except queue.Empty:
            return None
        return f[0], f[1], f[2]

    def close(self):
        try:
            self.pipe.send_line("quit")
        except Exception:
            pass
        try:
            self.pipe.wait(10)
        except Exception:
            self.pipe.stop()


def send_until_acked(link, tc, frames, timeout, retry_s=2.0):
    """Sends tc's frames and waits for its TcAck, sending the same frames again every retry_s
    without one, until timeout: ((result number, text) or None, transmissions). A DDS reader
    that has not yet matched the writer drops what it is sent (discovery on a loaded machine
    matches one direction first), so one transmission may never arrive; the same sequence
    again is safe, as fsw answers a copy of an accepted command with Replayed, after the
    first answer this has already returned on."""
    deadline = time.monotonic() + timeout
    transmissions = 0
    while True:
        link.send(frames)
        transmissions += 1
        left = deadline - time.monotonic()
        ack = wait_for_ack(link, tc, min(retry_s, max(0.0, left)))
        if ack is not None or time.monotonic() >= deadline:
            return ack, transmissions


def wait_for_ack(link, tc, timeout):
    """(result number, text) of the TcAck for tc, or None if none came within timeout."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        got = link.receive(max(0.01, deadline - time.monotonic()))
        if got is None:
            continue
        frame_id, data, _ = got
        if frame_id != TC_ACK:
            continue
        try:
            _, v = codec.decode(frame_id, data)
        except codec.FrameError:
            continue
        if int(v["sequence"]) == tc.sequence and int(v["opcode"]) == tc.opcode:
            r = int(v["result"])
            return r, f"{RESULTS.get(r, r)} ({RESULT_TEXT.get(r, 'unknown result')})"
    return None
