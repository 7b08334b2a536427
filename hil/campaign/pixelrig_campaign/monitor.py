"""Watching a run from the bus: simulated time (StepTick), fsw's mode (HkMode), telecommand
acknowledgements (TcAck). A python-can reader with kernel filters for just those frames, so
that it costs the loop nothing it would notice. Keeps the map from wall time to simulated
time (clock.csv) that places every recorded frame of the ground store on the run's clock."""
import struct
import threading
import time

import can

from pixelrig_msgs import codec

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
        self.sim_time_s = 0.0
        self.step = -1
        self.mode = "-"
        self.armed = False
        self.fire_enabled = False
        self.acks = {}               # sequence -> result name
        self.clock = []              # [(wall time ns, sim time s)], one per 0.2 s of wall time
        self._last_clock_ns = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="bus-monitor", daemon=True)
        self._thread.start()

    def _loop(self):
        # Drains what arrived every 50 ms: one wake-up per 50 ms, not one per step (the
        # kernel's receive timestamps keep the clock exact).
        while not self._stop.wait(0.05):
            while True:
                try:
                    msg = self.bus.recv(0)
                except can.CanError:
                    break
                if msg is None:
                    break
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
            ns = int(msg.timestamp * 1e9)
            if ns - self._last_clock_ns >= 200_000_000:
                self.clock.append((ns, self.sim_time_s))
                self._last_clock_ns = ns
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
            self.acks[int(v["sequence"])] = TC_RESULTS.get(int(v["result"]), str(v["result"]))

    def close(self):
        self._stop.set()
        self._thread.join(2)
        self.bus.shutdown()

    def write_clock(self, path):
        with open(path, "w") as f:
            f.write("# wall time (ns since 1970, kernel receive time of StepTick) -> simulated time\n")
            f.write("wall_ns,sim_time_s\n")
            for ns, t in self.clock:
                f.write(f"{ns},{t:.3f}\n")


class Commander:
    """Sends the scenario's telecommands through the ground segment's uplink (DDS ->
    ground_link -> bus), signed with the mission key, when the simulated time reaches them."""

    def __init__(self, telecommands, key_file, domain):
        from pixelrig_ground.links import DdsLink
        from pixelrig_ground.telecommand import MissionKey
        self.pending = list(telecommands)
        self.key = MissionKey.from_file(str(key_file))
        self.sent = []               # [(Telecommand spec, sequence, wall time)]
        self.sequence = 0
        self.link = DdsLink(domain=domain, wait_match=1, timeout=60.0, subscribe=()) if self.pending else None

    @staticmethod
    def _build(spec, sequence):
        from pixelrig_ground.telecommand import Telecommand
        argument = spec.parameter if spec.parameter is not None else spec.argument
        return Telecommand.build(spec.command, argument=argument, value=spec.value, sequence=sequence)

    def due(self, sim_time_s):
        while self.pending and self.pending[0].at_s <= sim_time_s:
            spec = self.pending.pop(0)
            self.sequence += 1
            self.link.send(self._build(spec, self.sequence).frames(self.key))
            self.sent.append((spec, self.sequence, time.time()))
            yield spec, self.sequence

    def check(self):
        """Validates every spec before the run starts (CommandRefused names the bad one)."""
        for i, spec in enumerate(self.pending):
            self._build(spec, i + 1)

    def close(self):
        if self.link:
            self.link.close()
