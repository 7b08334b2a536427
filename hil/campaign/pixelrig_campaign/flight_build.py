"""Which flight build a run flies (`campaign run --fsw`), and how to start it.

  host            the rig's own native build (build/release/.../fsw): fast, for development
  bundle:FILE     a release bundle (./pixelrig release): verified against the release public
                  key, unpacked into the run folder, and its aarch64 `fsw`, byte for byte as
                  it would be flashed, run under qemu-aarch64 (user mode) on the rig's bus
  ssh://...       the fsw flashed on a board (./pixelrig flash), started there over SSH on the
                  board's CAN interface (hil/campaign/README.md, "Flying the flashed build")
  mutant:NAME     fsw broken on purpose (build/mutants, firmware/fsw/mutants): the mutant
                  NAME, for `campaign mutants`; never a build that flies

In every case fsw reads the scenario's mission file as flown (the plant flies the same one);
with a bundle or a board, fsw's own configuration (executive, limits, parameter table) is
the build's, not the work tree's.
"""
import os
import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

from .rig import ROOT, RigError

DEV_RELEASE_PUB = ROOT / "config" / "fsw" / "release-development.pub"
QEMU_AARCH64 = "qemu-aarch64-static"
MUTANTS_FSW = ROOT / "build" / "mutants" / "firmware" / "fsw" / "app" / "fsw"


@dataclass
class FlightBuild:
    kind: str                      # host | bundle | ssh | mutant
    spec: str
    bundle: Path = None
    manifest: dict = field(default_factory=dict)
    argv_prefix: list = field(default_factory=list)
    fsw_config: Path = None
    target: object = None          # ssh: the pixelrig_flash Target
    remote_mission: str = None     # ssh: the run's mission file, copied to the board
    board_interface: str = None    # ssh: the board's CAN interface (its pixelrig-fsw.env)
    board_exec_wrapper: str = None  # ssh: what the board runs fsw through (FSW_EXEC_WRAPPER), if anything

    def command(self, mission, mission_path, params_file, key_file, interface, clock):
        """fsw's command line for one run. On a board, fsw reads the board's own mission key,
        parameter file, configuration and CAN interface, and the run's mission file copied
        there; mission_path, params_file, key_file and interface are the host's."""
        if self.kind == "ssh":
            from pixelrig_flash import remote
            return remote.fsw_command(self.target, ["--config", self.remote_mission, "--interface",
                                                    self.board_interface, "--clock", clock])
        return self.argv_prefix + ["--mission", mission, "--config", str(mission_path),
                                   "--fsw-config", str(self.fsw_config), "--params-file", str(params_file),
                                   "--key-file", str(key_file), "--interface", interface, "--clock", clock]

    @property
    def cannot_receive(self):
        """{input: why} of what this build, where it runs, never gets from the bus
        (scenario.INPUTS): the criteria that need it are left out of its runs, saying why."""
        # qemu-user refuses the CAN error filter (CAN_RAW_ERR_FILTER): an fsw under it never
        # receives the controllers' error frames. The host build and a board's own CPU do.
        emulator = QEMU_AARCH64 if self.kind == "bundle" else None
        if self.kind == "ssh" and self.board_exec_wrapper and "qemu" in self.board_exec_wrapper:
            emulator = f"{self.board_exec_wrapper} on the board"
        if emulator:
            return {"error_frames": f"fsw runs under {emulator}, which refuses the CAN error filter "
                                    "(CAN_RAW_ERR_FILTER), so it never receives the controllers' error frames; "
                                    "the host build and a board's own CPU do"}
        return {}

    @property
    def needs_stdin(self):
        """ssh: the remote fsw lives as long as its channel's stdin is open (remote.py)."""
        return self.kind == "ssh"

    def describe(self):
        """The summary's fsw_build: what flew, for the report's header."""
        return {"kind": self.kind, "spec": self.spec,
                "bundle": self.bundle.name if self.bundle else None,
                "build_id": self.manifest.get("build_id"), "version": self.manifest.get("version"),
                "commit": self.manifest.get("commit"), "arch": self.manifest.get("arch"),
                "runs_under": QEMU_AARCH64 if self.kind == "bundle" else None}


def version_of(fsw_program, prefix=()):
    """The identity `fsw --version` prints (version, commit, build_id; {} if it cannot run)."""
    try:
        r = subprocess.run([*prefix, str(fsw_program), "--version"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return {}
    lines = r.stdout.splitlines()
    if r.returncode != 0 or not lines:
        return {}
    fields = dict(line.split(": ", 1) for line in lines[1:] if ": " in line)
    return {"version": lines[0].rsplit(" ", 1)[-1], "commit": fields.get("commit"),
            "build_id": fields.get("build-id"), "arch": os.uname().machine if not prefix else "aarch64"}


def check_spec(spec):
    """A --fsw value's error (None when it is well formed): checked before the rig starts."""
    if spec == "host" or spec.startswith("ssh://"):
        return None
    if spec.startswith("mutant:"):
        return None if spec[len("mutant:"):] else f"--fsw {spec}: name the mutant (./pixelrig campaign mutants --list)"
    if spec.startswith("bundle:"):
        path = Path(spec[len("bundle:"):])
        if not path.is_file():
            return f"--fsw {spec}: no such bundle file"
        return None
    return f"--fsw {spec}: must be host, bundle:FILE, ssh://user@host[:port][/root] or mutant:NAME"


def prepare(spec, run_path, fsw_program, release_key=DEV_RELEASE_PUB, mission=None, mission_path=None,
            known_hosts=None, identity=None, run_s=None):
    """The build named by spec, ready to start: for a bundle, verified and unpacked into
    run_path/fsw/bundle; for a board, its active slot read and the run's mission file copied
    there (mission, mission_path; known_hosts and identity as for flash); for a mutant, the
    mutants build told the run's length run_s. Raises RigError naming what is wrong."""
    err = check_spec(spec)
    if err:
        raise RigError(err)
    if spec == "host":
        return FlightBuild("host", spec, argv_prefix=[str(fsw_program)], manifest=version_of(fsw_program),
                           fsw_config=ROOT / "config" / "fsw" / "fsw.yaml")
    if spec.startswith("ssh://"):
        return _prepare_board(spec, mission, mission_path, known_hosts, identity)
    if spec.startswith("mutant:"):
        return _prepare_mutant(spec, run_s)
    from pixelrig_release import bundle as bundle_mod
    path = Path(spec[len("bundle:"):]).resolve()
    try:
        manifest = bundle_mod.verify(path, release_key)
        members = bundle_mod.read_members(path)
    except bundle_mod.BundleError as e:
        raise RigError(f"--fsw {spec}: refused: {e}") from None
    if manifest.get("arch") != "aarch64":
        raise RigError(f"--fsw {spec}: a bundle for {manifest.get('arch')}, the rig runs aarch64 bundles only")
    if shutil.which(QEMU_AARCH64) is None:
        raise RigError(f"--fsw {spec}: {QEMU_AARCH64} is missing (Debian's qemu-user-static)")
    dest = Path(run_path) / "fsw" / "bundle"
    if dest.exists():
        shutil.rmtree(dest)
    for name, data in members.items():
        out = dest / name
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_bytes(data)
    (dest / "bin" / "fsw").chmod(0o755)
    return FlightBuild("bundle", spec, bundle=path, manifest=manifest,
                       argv_prefix=[QEMU_AARCH64, str(dest / "bin" / "fsw")],
                       fsw_config=dest / "config" / "fsw" / "fsw.yaml")


def _prepare_mutant(spec, run_s):
    name = spec[len("mutant:"):]
    if not MUTANTS_FSW.is_file():
        raise RigError(f"--fsw {spec}: the mutants build is missing ({MUTANTS_FSW}): ./pixelrig build mutants")
    known = mutant_names()
    if name not in known:
        raise RigError(f"--fsw {spec}: not a mutant of this build ({', '.join(known)})")
    argv = [str(MUTANTS_FSW), "--mutant", name] + (["--mutant-run-s", f"{run_s:g}"] if run_s else [])
    return FlightBuild("mutant", spec, argv_prefix=argv, manifest=version_of(MUTANTS_FSW),
                       fsw_config=ROOT / "config" / "fsw" / "fsw.yaml")


def mutant_names():
    """The mutants the mutants build knows (fsw --list-mutants), in its order; [] if unbuilt."""
    try:
        r = subprocess.run([str(MUTANTS_FSW), "--list-mutants"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return []
    return [line.split(":", 1)[0] for line in r.stdout.splitlines() if ":" in line] if r.returncode == 0 else []


def _prepare_board(spec, mission, mission_path, known_hosts, identity):
    from pixelrig_flash import slots
    from pixelrig_flash.target import TargetError, TargetSpecError, parse
    try:
        target = parse(spec, known_hosts, identity)
        st = slots.status(target)
        if not st["current"]:
            raise RigError(f"--fsw {spec}: nothing is flashed there (./pixelrig flash {spec} BUNDLE)")
        if mission and st.get("mission") != mission:
            raise RigError(f"--fsw {spec}: the board is provisioned for {st.get('mission')}, the scenario flies {mission}")
        rel = "state/campaign-mission.yaml"
        target.write(rel, Path(mission_path).read_bytes())
    except (TargetError, TargetSpecError) as e:
        raise RigError(f"--fsw {spec}: {e}") from None
    active = st["slots"][st["current"]]
    return FlightBuild("ssh", spec, manifest={k: active.get(k) for k in ("version", "build_id", "commit", "arch")},
                       target=target, remote_mission=f"{target.root.rstrip('/')}/{rel}",
                       board_interface=st.get("interface") or "can0", board_exec_wrapper=st.get("exec_wrapper"))
