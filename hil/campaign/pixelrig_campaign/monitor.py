"""Watching a run from the bus: simulated time (StepTick), fsw's mode (HkMode), telecommand
acknowledgements (TcAck). A python-can reader with kernel filters for just those frames, so
that it costs the loop nothing it would notice. Keeps the map from wall time to simulated
time (clock.csv, clock_map.py) that places every recorded frame of the ground store on the
run's clock."""
import socket
import struct
import threading
import time
from dataclasses import dataclass

import can

from pixelrig_msgs import codec

from .clock_map import ClockMap

STEP_TICK = 0x010
TC_ACK = 0x280
HK_MODE = 0x300
MODE_NAMES = {int(v): str(n) for v, n in codec.message("HkMode").get_signal_by_name("mode").choices.items()}
TC_RESULTS = {int(v): str(n) for v, n in codec.message("TcAck").get_signal_by_name("result").choices.items()}


class BusMonitor:
    def __init__(self, interface):
        self.bus = can.Bus(interface="socketcan", channel=interface, receive_own_messages=False,
                           can_filters=[{"can_id": i, "can_mask": 0x7FF, "extended": False}
                                        for i in (STEP_TICK, TC_ACK, HK_MODE)])
        # Room for seconds of ticks: a thread starved under load must find them still there
        # (the kernel drops what overflows the socket, and the clock would end early).
        self.bus.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        self.sim_time_s = 0.0
        self.step = -1
        self.mode = "-"
        self.armed = False
        self.fire_enabled = False
        self.acks = {}               # sequence -> result name
        self.clock = ClockMap()      # wall time ns -> sim time s, every StepTick within 0.05 s
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="bus-monitor", daemon=True)
        self._thread.start()

    def _loop(self):
        # Drains what arrived every 50 ms: one wake-up per 50 ms, not one per step (the
        # kernel's receive timestamps keep the clock exact). Once told to stop it drains
        # once more: under load this thread runs a fraction of a second behind the bus, and
        # the run's last StepTicks are still in the socket when the plant has exited.
        while True:
            stopping = self._stop.wait(0.05)
            self._drain()
            if stopping:
                return

    def _drain(self):
        while True:
            try:
                msg = self.bus.recv(0)
            except can.CanError:
                return
            if msg is None:
                return
            self._handle(msg)

    def _handle(self, msg):
        if msg.arbitration_id == STEP_TICK:
            # One per step: unpacked by hand (the DBC's layout: step u32, sim_time_s u32
            # in ms, little-endian), as cantools' decoding would cost the loop a core's
            # fifth in the VM. A frame of another length is not the plant's tick.
            if len(msg.data) != 8:
                return
            step, ms = struct.unpack("<II", bytes(msg.data))
            self.step = step
            self.sim_time_s = ms * 1e-3
            self.clock.add(int(msg.timestamp * 1e9), self.sim_time_s)
            return
        try:
            _, v = codec.decode(msg.arbitration_id, bytes(msg.data))
        except codec.FrameError:
            return
        if msg.arbitration_id == HK_MODE:
            self.mode = MODE_NAMES.get(int(v["mode"]), str(v["mode"]))
            self.armed = bool(v["armed"])
            self.fire_enabled = bool(v["fire_enabled"])
        elif msg.arbitration_id == TC_ACK:
            # The first answer to a sequence is fsw's verdict on it; a retransmission that
            # crossed its TcAck only adds a Replayed.
            self.acks.setdefault(int(v["sequence"]), TC_RESULTS.get(int(v["result"]), str(v["result"])))

    def close(self):
        """Stops watching once everything the socket holds is read (call it after the plant
        has exited: every StepTick of the run is then in the socket or read)."""
        self._stop.set()
        self._thread.join(10)      # recv(0) never blocks: the last drain is all it waits for
        self.bus.shutdown()

    @property
    def last_tick(self):
        """(wall time ns, sim time s) of the newest StepTick, or None."""
        return self.clock.last

    def clock_rows(self):
        """The map from wall time to simulated time (ClockMap), ending at the run's last
        StepTick always. Without that last row a frame received after the last kept tick
        is placed at that tick's time (np.interp holds the end value): on CI the run's last
        7 s of HkMode reports were placed before them, so the mode looked silent to the
        end (cubedealps_1f, 'no HkMode for 7.9 s from t = 1192.1 s')."""
        return self.clock.rows()

    def write_clock(self, path):
        with open(path, "w") as f:
            f.write("# wall time (ns since 1970, kernel receive time of StepTick) -> simulated time\n")
            f.write("wall_ns,sim_time_s\n")
            for ns, t in self.clock_rows():
                f.write(f"{ns},{t:.3f}\n")


@dataclass
class _InFlight:
    spec: object                 # the scenario's Telecommand
    sequence: int
    frames: list                 # the signed frames, sent again as they are
    transmissions: int = 0
    last_wall_s: float = 0.0     # time.monotonic() of the last transmission


class Commander:
    """Sends the scenario's telecommands through the ground segment's uplink (DDS ->
    ground_link -> bus), signed with the mission key, when the simulated time reaches them.

    One command in flight at a time, retransmitted until fsw acknowledges it, as a ground
    station's command operation procedure does: the uplink is reliable DDS, but a reader that
    has not yet matched the writer (discovery on a loaded VM matches one direction first)
    drops what it is sent, and fsw accepts only sequences above the last one it accepted,
    so a later command that overtook a lost one would make the lost one a replay. A TcAck of
    Incomplete (a frame lost on the way) is retransmitted too; any other TcAck is final."""

    RETRY_AFTER_S = 2.0      # wall time without a TcAck before the same frames go again
    TRANSMISSIONS = 5        # then the command is given up (the criteria say what it cost)

    def __init__(self, telecommands, key_file, domain, acks, link=None):
        """link: anything with send(frames) and close(); by default the ground's DDS uplink."""
        from pixelrig_ground.links import DdsLink
        from pixelrig_ground.telecommand import MissionKey
        self.pending = list(telecommands)
        self.key = MissionKey.from_file(str(key_file))
        # A forged command's key: as long as the mission's, never equal to it.
        self.forged_key = MissionKey(bytes(b ^ 0x5A for b in self.key.secret), "forged")
        self.acks = acks             # sequence -> TcAck result name (the BusMonitor's, live)
        self.sent = []               # [(Telecommand spec, sequence, transmissions, TcAck result or None)]
        self.sequence = 0
        self._recorded = []          # [(spec, sequence, frames)] of the genuine ones sent: what a replay sends
        self._in_flight = None       # _InFlight
        if link is None and self.pending:
            link = DdsLink(domain=domain, wait_match=1, timeout=60.0, subscribe=())
        self.link = link

    @staticmethod
    def _build(spec, sequence):
        from pixelrig_ground.telecommand import Telecommand
        argument = spec.parameter if spec.parameter is not None else spec.argument
        return Telecommand.build(spec.command, argument=argument, value=spec.value, sequence=sequence)

    def _transmit(self, flight):
        self.link.send(flight.frames)
        flight.transmissions += 1
        flight.last_wall_s = time.monotonic()

    def _settle(self):
        """Finishes the command in flight if fsw answered it (or it ran out of tries);
        retransmits it if it is overdue. True when nothing is in flight any more."""
        flight = self._in_flight
        if flight is None:
            return True
        result = self.acks.get(flight.sequence)
        overdue = time.monotonic() - flight.last_wall_s >= self.RETRY_AFTER_S
        if result is not None and result != "Incomplete":
            done = True
        elif (result == "Incomplete" or overdue) and flight.transmissions < self.TRANSMISSIONS:
            if result == "Incomplete":
                del self.acks[flight.sequence]
            self._transmit(flight)
            done = False
        else:
            done = overdue or result == "Incomplete"
        if done:
            self.sent.append((flight.spec, flight.sequence, flight.transmissions, self.acks.get(flight.sequence)))
            if not flight.spec.hostile:
                self._recorded.append((flight.spec, flight.sequence, flight.frames))
            self._in_flight = None
        return done

    def due(self, sim_time_s):
        """Sends what is due; yields (spec, sequence) for each command sent the first time."""
        while self._settle() and self.pending and self.pending[0].at_s <= sim_time_s:
            spec = self.pending.pop(0)
            # Every telecommand takes the next number, a replay too (its own is never on the
            # bus): the scenario's n-th command is sequence n (scenario.sequence_of).
            self.sequence += 1
            if spec.replay:
                recorded = [r for r in self._recorded if r[0].same_command(spec)]
                if not recorded:   # the scenario's check refuses this; its original was never sent
                    self.sent.append((spec, None, 0, None))
                    continue
                _, sequence, frames = recorded[-1]
                self.acks.pop(sequence, None)      # the original's answer: the replay's is awaited
                self._in_flight = _InFlight(spec, sequence, frames)
            else:
                key = self.forged_key if spec.forged else self.key
                self._in_flight = _InFlight(spec, self.sequence, self._build(spec, self.sequence).frames(key))
            self._transmit(self._in_flight)
            yield spec, self._in_flight.sequence

    def unsent(self):
        """Commands not yet finished when the run ended (in flight or still scheduled)."""
        f = self._in_flight
        out = [(f.spec, f.sequence, f.transmissions, self.acks.get(f.sequence))] if f else []
        return out + [(spec, None, 0, None) for spec in self.pending]

    def check(self):
        """Validates every spec before the run starts (CommandRefused names the bad one)."""
        for i, spec in enumerate(self.pending):
            self._build(spec, i + 1)

    def close(self):
        if self.link:
            self.link.close()
