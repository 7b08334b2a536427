"""The rig of one run: every process of the HIL loop as a watched child, started in order and
stopped producers first and the downlink last (Rig.stop), each with its own log file in the run folder.

  rosmaster (127.0.0.1:port) -> rosbag record (/cage/status, if the cage is in the loop) ->
  bus_log (the bus log) -> ground_link -> ground_recorder (the ground store) -> fsw ->
  [cage_bench, cage_calibrate against it: the bench backend] -> cage_node (if in the loop) ->
  sim_bridge (writes the truth bag and CSV itself)

sim_bridge is the master of time (stepped) and the last to start: it waits for its
/plant/state subscriber (cage_node) and for fsw's first StepAck. The run ends when
sim_bridge exits; any other process that exits before is a failure of the run.
"""
import os
import signal
import socket
import subprocess
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
SYSTEM_PYTHON = "/usr/bin/python3"   # Debian's, with rospy/rosbag (ROS 1 is Debian's)


class RigError(RuntimeError):
    """A process of the rig failed; the message names it and carries the end of its log."""


def build_dir():
    """The optimised build (the rig runs at the loop's speed); PIXELRIG_RIG_BUILD_DIR overrides."""
    env = os.environ.get("PIXELRIG_RIG_BUILD_DIR")
    return Path(env) if env else ROOT / "build" / "release"


def programs(build=None):
    b = Path(build or build_dir())
    p = {
        "fsw": b / "firmware" / "fsw" / "app" / "fsw",
        "sim_bridge": b / "sim_bridge" / "node" / "sim_bridge",
        "cage_node": b / "hil" / "cage" / "node" / "cage_node",
        "cage_bench": b / "hil" / "cage" / "node" / "cage_bench",
        "cage_calibrate": b / "hil" / "cage" / "node" / "cage_calibrate",
        "bus_log": b / "bus" / "bus_log",
        "ground_link": b / "ground" / "ground_link",
        "ground_recorder": b / "ground" / "ground_recorder",
        "ground_dds_pipe": b / "ground" / "ground_dds_pipe",
        "plant_lifetime": b / "sim_bridge" / "plant" / "lifetime" / "plant_lifetime",
    }
    missing = [str(v) for v in p.values() if not v.exists()]
    if missing:
        raise RigError(f"not built: {', '.join(missing)} (./pixelrig build release)")
    return p


def tail(path, lines=40):
    try:
        text = Path(path).read_text(errors="replace").splitlines()
    except OSError:
        return "(no log)"
    return "\n".join(text[-lines:])


class Child:
    def __init__(self, name, argv, log_path, env, cwd, stdout_path=None, stdin_pipe=False):
        self.name = name
        self.argv = [str(a) for a in argv]
        self.log_path = Path(log_path)
        self.log = open(self.log_path, "wb")
        out = open(stdout_path, "wb") if stdout_path else self.log
        self._out = out
        # Own process group: a Ctrl-C on the terminal reaches the runner only, which then
        # stops each child in order (the recorder and rosbag must close their files).
        # stdin_pipe: a child that lives while its stdin is open (fsw on a board over ssh).
        self.proc = subprocess.Popen(self.argv, stdout=out, stderr=self.log, env=env, cwd=cwd,
                                     stdin=subprocess.PIPE if stdin_pipe else None, start_new_session=True)

    def poll(self):
        return self.proc.poll()

    def cpu_s(self):
        """CPU time (user + system, s) the process and its waited-for children have used so
        far, from /proc/<pid>/stat; None once it has exited. Read before stop(): it says which
        part of the loop limits the step rate (./pixelrig bench rig prints it per step)."""
        try:
            fields = Path(f"/proc/{self.proc.pid}/stat").read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            return None
        # After the ')' of the name: field 3 (state) is fields[0]; utime..cstime are 14..17.
        return sum(int(v) for v in fields[11:15]) / os.sysconf("SC_CLK_TCK")

    def stop(self, sig=signal.SIGINT, timeout=15.0):
        if self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                pass
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(self.proc.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                self.proc.wait(5)
        # Children of the child (rosbag's recorder, roslaunch-style helpers) go with it.
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        for f in {self.log, self._out}:
            f.close()
        return self.proc.returncode

    def failure(self, what):
        return RigError(f"{self.name} {what} (exit status {self.proc.returncode}); "
                        f"last lines of {self.log_path}:\n{tail(self.log_path)}")


def wait_port(port, child, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            return
        except OSError:
            if child.poll() is not None:
                raise child.failure("exited while starting")
            time.sleep(0.2)
    raise RigError(f"{child.name} did not open 127.0.0.1:{port} within {timeout_s:g} s")


def wait_log(child, text, timeout_s):
    """Until text appears in the child's log (a ready line)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if text in Path(child.log_path).read_text(errors="replace"):
            return
        if child.poll() is not None:
            raise child.failure(f"exited before '{text}'")
        time.sleep(0.1)
    raise RigError(f"{child.name} did not say '{text}' within {timeout_s:g} s; last lines:\n{tail(child.log_path)}")


class Rig:
    """Starts, watches and stops the processes of one run (see the module's text)."""

    def __init__(self, run, interface, ros_port, dds_domain, clock="stepped", build=None,
                 step_timeout_s=20.0, startup_timeout_s=180.0):
        self.run = run                     # pixelrig_campaign.report.RunFolder
        self.interface = interface
        self.ros_port = ros_port
        self.dds_domain = dds_domain
        self.clock = clock
        self.prog = programs(build)
        self.step_timeout_s = step_timeout_s
        self.startup_timeout_s = startup_timeout_s
        self.children = []
        self.sim_bridge = None
        self.bench = None       # cage_bench's Child (the bench backend): its log has the watchdogs' lines
        self._killed = {}       # name -> Child: killed by kill(), not yet restarted
        self.restarted = []     # the Children restart() started
        # sample_cpu(): CPU seconds by process (pid: a restarted part is a new one), at the
        # first sample of the steady window and at the latest; and the window's sim times.
        self._cpu_at_start, self._cpu_latest = {}, {}
        self._cpu_window = None
        # The recordings (ground store, rosbag, bus log) are written where they are fast and
        # safe: on the VM route the repository is a 9p share of the host, slow to write at the
        # loop's rate, and it lacks the shared memory (mmap of the -shm file) that SQLite's WAL
        # needs. There they go to the guest's own disk and finish() moves them into the run
        # folder once their writers have closed them.
        if os.environ.get("PIXELRIG_BUS_ROUTE_USED") == "vm":
            import tempfile
            self.scratch = Path(tempfile.mkdtemp(prefix="pixelrig-run-", dir="/tmp"))
        else:
            self.scratch = None
        base = self.scratch or run.path
        self.store_path = base / "store"
        self.bag_path = run.truth_bag     # small (1 Hz): written in place, by sim_bridge
        self.cage_bag_path = run.cage_bag
        self.bus_log_path = base / "bus.log"
        logs = run.path / "logs"
        logs.mkdir(parents=True, exist_ok=True)
        self.logs = logs
        env = dict(os.environ)
        env.pop("ROS_HOSTNAME", None)
        env.update(ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1", ROS_MASTER_URI=f"http://127.0.0.1:{ros_port}",
                   ROS_HOME=str(run.path / "ros"), ROS_LOG_DIR=str(run.path / "ros" / "log"),
                   PIXELRIG_DDS_DOMAIN=str(dds_domain),
                   PIXELRIG_DDS_PROFILE=str(ROOT / "config" / "ground" / "fastdds_loopback.xml"))
        # Debian's python runs rosbag: no venv on its path.
        env.pop("PYTHONHOME", None)
        env.pop("VIRTUAL_ENV", None)
        env["PYTHONPATH"] = ""
        self.env = env

    def _start(self, name, argv, stdout_path=None, stdin_pipe=False):
        c = Child(name, argv, self.logs / f"{name}.log", self.env, self.run.path, stdout_path, stdin_pipe)
        self.children.append(c)
        return c

    def start(self, scenario_path, mission_path, mission, cage, cage_step_s, calibration, flight=None,
              before_plant=None, cage_backend="model"):
        """flight: the flight build to fly (flight_build.FlightBuild); None: the host build.
        cage_backend: model (the cage model inside cage_node) or bench (cage_bench, the lab as a
        process of its own, calibrated by cage_calibrate before cage_node starts).
        before_plant: called once everything but the plant runs (fsw ready), before the plant,
        the master of time, starts: what must be ready before the first step (the bus monitor,
        the uplink matched)."""
        from .flight_build import prepare
        run = self.run
        flight = flight or prepare("host", run.path, self.prog["fsw"])
        master = self._start("rosmaster", [SYSTEM_PYTHON, "/usr/bin/rosmaster", "--core", "-p", self.ros_port, "-w", "3"])
        wait_port(self.ros_port, master, 120)
        if cage:
            # rosbag's C++ recorder itself (not the Python wrapper, whose exit on SIGINT would
            # leave the bag .active): SIGINT closes the bag. Only with the cage: the truth bag
            # is sim_bridge's own (a recorder idles at a fifth of a VM core).
            self._start("rosbag", ["/usr/lib/rosbag/record", "--quiet", "--min-space", "50M",
                                   "-O", self.cage_bag_path, "/cage/status"])
        # Every frame, and the controllers' error frames too (the plant's error_frames faults
        # put them on the bus, and they are fsw's input), as candump -L writes them; drained
        # every 20 ms instead of waking per frame as candump did (bus/log/bus_log.cpp).
        self._start("bus_log", [self.prog["bus_log"], self.interface], stdout_path=self.bus_log_path)
        dds = ["--domain", self.dds_domain]
        self._start("ground_link", [self.prog["ground_link"], "--can", self.interface] + dds)
        self._start("ground_recorder", [self.prog["ground_recorder"], "--store", self.store_path, "--dds"] + dds)
        (run.path / "fsw").mkdir(exist_ok=True)
        fsw = self._start("fsw", flight.command(mission, mission_path, run.path / "fsw" / "parameters.bin",
                                                ROOT / "config" / "fsw" / "development.key", self.interface,
                                                self.clock), stdin_pipe=flight.needs_stdin)
        # Under qemu-aarch64 (a bundle) fsw's start-up, configuration included, is emulated.
        self.fsw_ready_timeout_s = 60 if flight.kind == "host" else 180
        wait_log(fsw, "fsw: ready", self.fsw_ready_timeout_s)
        subscribers = 0
        if cage:
            subscribers += 1
            config = ROOT / "config" / "cage" / "cage.yaml"
            backend = ["_backend:=model"]
            if cage_backend == "bench":
                backend = ["_backend:=bench", f"_bench_port:={self._start_bench(config, calibration)}"]
            self._start("cage_node", [self.prog["cage_node"], f"_time_mode:={self.clock}"] + backend + [
                f"_config:={config}", f"_calibration:={calibration}", f"_can_interface:={self.interface}",
                f"_plant_step_s:={cage_step_s}"])
        if before_plant:
            before_plant()
        self.sim_bridge = self._start("sim_bridge", [
            self.prog["sim_bridge"], f"_scenario:={scenario_path}", f"_can_interface:={self.interface}",
            f"_mode:={'stepped' if self.clock == 'stepped' else 'realtime'}",
            f"_step_timeout_s:={self.step_timeout_s}", f"_startup_timeout_s:={self.startup_timeout_s}",
            f"_wait_for_subscribers:={subscribers}", f"_truth_csv:={run.truth_csv}", f"_truth_bag:={self.bag_path}",
            f"_summary_file:={run.plant_summary}"])

    def _start_bench(self, config, calibration):
        """cage_bench on four free ports, then cage_calibrate against it (the calibration file
        every cage_node of the run loads, a restarted one too); returns the bench's first port."""
        clock = "stepped" if self.clock == "stepped" else "realtime"
        bench = self._start("cage_bench", [self.prog["cage_bench"], "--config", config, "--clock", clock])
        wait_log(bench, "cage_bench: ready", 60)
        self.bench = bench
        ready = next(line for line in Path(bench.log_path).read_text().splitlines() if "cage_bench: ready" in line)
        port = int(ready.split("supplies=")[1].split(",")[0])
        log = self.logs / "cage_calibrate.log"
        with open(log, "wb") as out:
            r = subprocess.run([str(self.prog["cage_calibrate"]), "--config", str(config), "--output", str(calibration),
                                "--backend", "bench", "--bench-port", str(port)], stdout=out, stderr=subprocess.STDOUT,
                               env=self.env, cwd=self.run.path, timeout=300)
        if r.returncode != 0:
            raise RigError(f"cage_calibrate against the bench failed (exit status {r.returncode}); "
                           f"last lines of {log}:\n{tail(log)}")
        return port

    def kill(self, name):
        """SIGKILL to one part (a watchdog's view of a crash): it gets no chance to close
        anything. Returns the exit status; the part is no longer watched by check()."""
        child = next(c for c in self.children if c.name == name)
        rc = child.stop(signal.SIGKILL, timeout=10.0)
        self.children.remove(child)
        self._killed[name] = child
        return rc

    # What a part says once it is up (in its log).
    READY_LINES = {"fsw": "fsw: ready", "ground_recorder": "ready part=", "ground_link": "ready can=",
                   "cage_node": "cage_node: ready"}

    def restart(self, name, ready_timeout_s=None, wait=True):
        """Starts a killed part again with its own command line; its log is a new file
        (<name>.restart<N>.log). wait: until it says its ready line (READY_LINES; fsw: 'fsw:
        ready', the recorder 'ready part=': its store resumed, its DDS readers created);
        else ready() says when it has."""
        old = self._killed.pop(name)
        n = sum(1 for c in self.restarted if c.name == name) + 1
        c = Child(name, old.argv, self.logs / f"{name}.restart{n}.log", self.env, self.run.path,
                  stdout_path=None, stdin_pipe=old.proc.stdin is not None)
        self.children.append(c)
        self.restarted.append(c)
        if wait and name in self.READY_LINES:
            wait_log(c, self.READY_LINES[name], ready_timeout_s or getattr(self, "fsw_ready_timeout_s", 60))
        return c

    def ready(self, child):
        """Whether a restarted part has said its ready line (a part without one: at once)."""
        line = self.READY_LINES.get(child.name)
        return line is None or line in Path(child.log_path).read_text(errors="replace")

    def sample_cpu(self, sim_time_s, from_s):
        """Samples every part's CPU time (the run loop calls it about once a second); the
        first sample at or past sim time from_s starts the steady window, so start-up is
        left out. A part that has exited keeps its last sample (sim_bridge ends the run); a
        part started again is a new process, counted from its start, under the same name."""
        if self._cpu_window is None and sim_time_s < from_s:
            return
        for c in self.children:
            cpu = c.cpu_s()
            if cpu is None:
                continue
            if self._cpu_window is None:
                self._cpu_at_start[c.proc.pid] = cpu
            self._cpu_latest[c.proc.pid] = (c.name, cpu)
        start = self._cpu_window[0] if self._cpu_window else sim_time_s
        self._cpu_window = (start, sim_time_s)

    def cpu_per_sim_s(self):
        """{name: CPU seconds per simulated second} over the steady window, or {} when the
        run was too short to have one. Times the step gives CPU per step."""
        if not self._cpu_window or self._cpu_window[1] <= self._cpu_window[0]:
            return {}
        span = self._cpu_window[1] - self._cpu_window[0]
        out = {}
        for pid, (name, cpu) in self._cpu_latest.items():
            out[name] = out.get(name, 0.0) + cpu - self._cpu_at_start.get(pid, 0.0)
        return {name: round(v / span, 6) for name, v in out.items()}

    def check(self):
        """None while running; sim_bridge's exit status once it has finished. Raises RigError
        if sim_bridge failed or any other process ended first."""
        for c in self.children:
            if c is self.sim_bridge:
                continue
            if c.poll() is not None:
                raise c.failure("exited during the run")
        rc = self.sim_bridge.poll()
        if rc is None:
            return None
        if rc != 0:
            raise self.sim_bridge.failure("failed")
        return rc

    # Stopped after every producer (sim_bridge, cage_node, fsw), in this order: the bus tap,
    # the link (it delivers what it still holds and waits for the recorder's acknowledgement),
    # the recorder (it stores what it holds), the cage's bag, the master. Under load the link
    # and the recorder run seconds of flight behind the bus; stopping the recorder before the
    # link lost the run's tail (CI, 18348e8: no HkMode in the last 5-7 s of two runs).
    STOPPED_LAST = ("bus_log", "ground_link", "ground_recorder", "rosbag", "rosmaster")

    def stop(self):
        """Stops the producers newest first, then STOPPED_LAST in its order; returns
        {name: exit status}."""
        rank = {name: i for i, name in enumerate(self.STOPPED_LAST)}
        producers = [c for c in reversed(self.children) if c.name not in rank]
        rest = sorted((c for c in self.children if c.name in rank), key=lambda c: rank[c.name])
        out = {}
        for c in producers + rest:
            out[c.name] = c.stop()  # bus_log drains its socket until the bus is quiet
        self.children = []
        return out

    def finish(self):
        """After stop(): the recordings in the run folder (see __init__)."""
        if self.scratch is None:
            return
        import shutil
        for src, dst in ((self.store_path, self.run.store), (self.bus_log_path, self.run.bus_log)):
            if src.is_dir():
                shutil.copytree(src, dst, dirs_exist_ok=True)
            elif src.exists():
                shutil.copyfile(src, dst)
        shutil.rmtree(self.scratch, ignore_errors=True)
        self.scratch = None
        self.store_path, self.bus_log_path = self.run.store, self.run.bus_log
