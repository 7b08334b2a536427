"""The bad-input table: the verbs of ./pixelrig given a missing file, a directory, an empty,
a truncated or a garbage file, absurd numbers (NaN, inf, negative, zero) and unknown names.
Each must answer with one line on stderr that names the input, and exit 2 (refused) or 1
(damage found, the rest processed): never a traceback, an abort, a hang or a silent wrong
answer. A good input beside each family shows the verb still works (so a refusal is about
the input, not a broken verb), and nothing already recorded is lost: the store a refused
command names is unchanged afterwards.

Campaign verbs have their own table (hil/campaign/test/test_campaign_cli_refusals.py), and
plant_run / plant_lifetime theirs (sim_bridge/*/test/arguments_test.sh, ctest). This one
runs the ground tool, the entry point's dispatch, release, fuzz and cage calibrate the way
./pixelrig runs them (the same module or binary with the same environment)."""
import hashlib
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PYTHONPATH = os.pathsep.join(str(ROOT / p) for p in
                             ("msgs", "ground", "hil", "hil/campaign", "sim_bridge", "firmware/release", "firmware/flash"))
ENV = {**os.environ, "PYTHONPATH": PYTHONPATH, "PIXELRIG_ROOT": str(ROOT)}
CAGE_CALIBRATE = ROOT / "build" / "dev" / "hil" / "cage" / "node" / "cage_calibrate"


def run(argv, cwd, timeout=60):
    return subprocess.run(argv, cwd=cwd, env=ENV, capture_output=True, text=True, timeout=timeout)


def ground(*args):
    return [sys.executable, "-m", "pixelrig_ground", *args]


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """The inputs, made once: a good store of two HkMode frames, and every kind of bad file."""
    d = tmp_path_factory.mktemp("inputs")
    (d / "folder").mkdir()
    (d / "empty.log").write_bytes(b"")
    (d / "garbage.bin").write_bytes(hashlib.sha256(b"garbage").digest() * 100)
    for suffix in ("blf", "asc", "log", "sqlite"):
        (d / f"garbage.{suffix}").write_bytes((d / "garbage.bin").read_bytes())
    (d / "ok.log").write_text("(1700000000.000000) vcan0 300#0301010000001B02\n"
                              "(1700000001.000000) vcan0 300#0301010000001B02\n")
    (d / "ok.asc").write_text("date Thu Dec 24 10:00:00.000 am 2026\nbase hex  timestamps absolute\n")
    r = run(ground("import", "ok.log", "--store", "store"), d)
    assert r.returncode == 0, r.stderr
    # The good store cut in half: a truncated part.
    part = next((d / "store").glob("part-*.sqlite"))
    data = part.read_bytes()
    (d / "truncated").mkdir()
    (d / "truncated" / part.name).write_bytes(data[: len(data) // 2])
    (d / "key.hex").write_text("ab" * 32 + "\n")
    os.chmod(d / "key.hex", 0o600)
    (d / "short.hex").write_text("ab" * 16 + "\n")
    (d / "binary.key").write_bytes(b"\x00\xff" * 32)
    return d


def store_digest(d):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted((d / "store").glob("*.sqlite"))}


# (verb words, exit status, what the one line must say). "{w}" is the work folder.
GROUND = [
    # the store that is read
    (["show", "missing"], 2, "missing: no store there"),
    (["show", "folder"], 2, "folder: no store there"),
    (["show", "empty.log"], 2, "empty.log: no readable part"),
    (["show", "garbage.bin"], 2, "garbage.bin: no readable part"),
    (["show", "garbage.sqlite"], 2, "garbage.sqlite: no readable part"),
    (["export", "garbage.bin", "-o", "x.csv"], 2, "garbage.bin: no readable part"),
    (["plot", "missing", "HkMode.mode", "-o", "x.png"], 2, "missing: no store there"),
    (["replay", "missing", "--dry-run"], 2, "missing: no store there"),
    (["replay", "garbage.bin", "--dry-run"], 2, "garbage.bin: no readable part"),
    # times and numbers
    (["show", "store", "--from", "nan"], 2, "--from 'nan': seconds must be a finite number"),
    (["show", "store", "--from", "inf"], 2, "--from 'inf': seconds must be a finite number"),
    (["show", "store", "--to", "1e12"], 2, "--to '1e12': out of range"),
    (["show", "store", "--from", "yesterday"], 2, "--from 'yesterday' is neither seconds nor an ISO time"),
    (["show", "store", "--limit", "-1"], 2, "--limit: '-1': must be 1 or more"),
    (["show", "store", "--limit", "0"], 2, "--limit: '0': must be 1 or more"),
    (["show", "store", "--limit", "many"], 2, "--limit: 'many' is not a whole number"),
    (["replay", "store", "--dry-run", "--speed", "nan"], 2, "--speed must be between 0.1 and 1000"),
    (["replay", "store", "--dry-run", "--speed", "inf"], 2, "--speed must be between 0.1 and 1000"),
    (["replay", "store", "--dry-run", "--speed", "0"], 2, "--speed must be between 0.1 and 1000"),
    (["replay", "store", "--dry-run", "--loop", "-1"], 2, "--loop -1: give 1 or more times"),
    (["replay", "store", "--dry-run", "--seek", "1e30"], 2, "--seek '1e30': out of range"),
    (["replay", "store", "--dry-run", "--from=-inf"], 2, "--from '-inf': seconds must be a finite number"),
    # unknown names
    (["show", "store", "--frame", "NoSuch"], 2, "--frame NoSuch: no such frame in msgs/pixelrig.dbc"),
    (["plot", "store", "NoSuch.sig", "-o", "x.png"], 2, "'NoSuch.sig': no frame NoSuch"),
    (["plot", "store", "HkMode.nosuch", "-o", "x.png"], 2, "HkMode has no signal nosuch"),
    (["frobnicate"], 2, "invalid choice: 'frobnicate'"),
    (["show", "store", "--bogus"], 2, "unrecognized arguments: --bogus"),
    # where results go
    (["plot", "store", "HkMode.mode", "-o", "nodir/x.png"], 2, "nodir/x.png: no folder nodir to write it in"),
    (["plot", "store", "HkMode.mode", "-o", "x.txt"], 2, "x.txt: give an output ending in .png or .html"),
    (["export", "store", "-o", "nodir/x.csv"], 2, "nodir/x.csv: no folder nodir to write it in"),
    (["export", "store", "-o", "x.weird"], 2, "x.weird: cannot tell the format from the name"),
    (["export", "store", "-o", "folder"], 2, "folder: cannot tell the format from the name"),
    # logs that are imported: refused before the store is touched, or damage named (exit 1)
    (["import", "missing.log", "--store", "new1"], 2, "missing.log: no such file"),
    (["import", "folder", "--store", "new2"], 2, "folder: is a directory"),
    (["import", "empty.log", "--store", "new3"], 1, "empty.log: empty file (0 bytes)"),
    (["import", "garbage.blf", "--store", "new4"], 1, "garbage.blf: not a BLF file"),
    (["import", "garbage.asc", "--store", "new5"], 1, "DAMAGE: garbage.asc line"),
    (["import", "garbage.log", "--store", "new6"], 1, "DAMAGE: garbage.log line"),
    (["import", "ok.log", "--store", "garbage.bin"], 2, "garbage.bin"),
    # telecommands: everything checked before anything is sent
    (["command", "no-op", "--key-file", "missing", "--dry-run"], 2, "mission key missing: cannot read"),
    (["command", "no-op", "--key-file", "folder", "--dry-run"], 2, "mission key folder"),
    (["command", "no-op", "--key-file", "binary.key", "--dry-run"], 2, "not a text file of hex digits"),
    (["command", "no-op", "--key-file", "empty.log", "--dry-run"], 2, "0 bytes; the mission key is exactly 32"),
    (["command", "no-op", "--key-file", "short.hex", "--dry-run"], 2, "16 bytes; the mission key is exactly 32"),
    (["command", "frobnicate", "--key-file", "key.hex", "--dry-run"], 2, "unknown telecommand 'frobnicate'"),
    (["command", "set-mode", "Bogus", "--key-file", "key.hex", "--dry-run"], 2, "'Bogus' is not one of"),
    (["command", "set-parameter", "nosuch", "1", "--key-file", "key.hex", "--dry-run"], 2,
     "unknown parameter 'nosuch'"),
    (["command", "no-op", "--key-file", "key.hex", "--dry-run", "--timeout", "nan"], 2, "must be seconds > 0"),
    (["command", "no-op", "--key-file", "key.hex", "--dry-run", "--retry-s", "0"], 2, "must be seconds > 0"),
    (["command", "no-op", "--key-file", "key.hex", "--dry-run", "--key-id", "300"], 2,
     "key_id: 300 out of range [0, 255]"),
    (["command", "no-op", "--key-file", "key.hex", "--dry-run", "--sequence", "-1"], 2,
     "sequence: -1 out of range"),
    (["command", "no-op", "--key-file", "key.hex"], 2, "give --can IFACE or --dds (or --dry-run)"),
    (["record", "new7"], 2, "record: give --can IFACE and/or --dds"),
]


def one_line(r):
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    return lines


@pytest.mark.parametrize("words, status, says", GROUND, ids=[" ".join(w) for w, _, _ in GROUND])
def test_ground_refuses_bad_input_in_one_line(work, words, status, says):
    before = store_digest(work)
    r = run(ground(*words), work)
    lines = one_line(r)
    assert "Traceback" not in r.stderr, r.stderr
    assert r.returncode == status, f"exit {r.returncode}, wanted {status}: {r.stderr}"
    assert any(says in line for line in lines), f"no line says {says!r}: {r.stderr}"
    if status == 2:
        assert len(lines) == 1, f"a refusal is one line: {r.stderr}"
    else:   # damage: one line per damaged place, a count, and the summary, nothing else
        assert all(line.startswith("import: ") for line in lines), r.stderr
    assert store_digest(work) == before, "a refused command changed the store"


def test_the_good_inputs_beside_them_work(work):
    r = run(ground("show", "store", "--frame", "HkMode", "--limit", "1"), work)
    assert r.returncode == 0 and r.stdout.count("HkMode") == 1, r.stderr
    r = run(ground("export", "store", "-o", "good.csv"), work)
    assert r.returncode == 0 and (work / "good.csv").read_text().count("\n") >= 3, r.stderr
    r = run(ground("command", "no-op", "--key-file", "key.hex", "--dry-run"), work)
    assert r.returncode == 0, r.stderr


def test_a_truncated_store_is_damage_not_silence(work):
    """Half a part: what is readable is shown and the rest named as damage (exit 1), or the
    part is refused as unreadable (exit 2); never exit 0 with less than was recorded."""
    r = run(ground("show", "truncated"), work)
    assert "Traceback" not in r.stderr, r.stderr
    assert r.returncode in (1, 2), f"exit {r.returncode} on a truncated store: {r.stdout} {r.stderr}"
    assert "truncated" in r.stderr or "DAMAGE" in r.stderr, r.stderr


ENTRY = [
    (["frobnicate"], "pixelrig: unknown verb 'frobnicate'"),
    (["build", "nosuch"], "unknown preset 'nosuch'"),
    (["bus", "nosuch"], "pixelrig bus: unknown or missing sub-verb 'nosuch'"),
    (["bench", "nosuch"], "pixelrig bench: unknown or missing benchmark 'nosuch'"),
    (["plant", "nosuch"], "pixelrig plant: unknown or missing sub-verb 'nosuch'"),
    (["cage", "nosuch"], "pixelrig cage: unknown or missing sub-verb 'nosuch'"),
    (["bus", "run"], "give a command"),
]


@pytest.mark.parametrize("words, says", ENTRY, ids=[" ".join(w) for w, _ in ENTRY])
def test_the_entry_point_refuses_unknown_verbs_and_names(tmp_path, words, says):
    r = run([str(ROOT / "pixelrig"), *words], tmp_path, timeout=120)
    assert r.returncode == 2, r.stderr
    assert says in r.stderr, r.stderr
    assert "Traceback" not in r.stderr


RELEASE = [
    (["--verify", "missing.tar"], "missing.tar"),
    (["--verify", "folder"], "folder"),
    (["--verify", "empty.log"], "empty.log"),
    (["--verify", "garbage.bin"], "garbage.bin"),
    (["--bogus"], "unrecognized arguments: --bogus"),
]


@pytest.mark.parametrize("words, says", RELEASE, ids=[" ".join(w) for w, _ in RELEASE])
def test_release_verify_refuses_what_is_not_a_bundle(work, words, says):
    r = run([sys.executable, "-m", "pixelrig_release", *words], work)
    lines = one_line(r)
    assert "Traceback" not in r.stderr, r.stderr
    assert r.returncode in (1, 2) and r.returncode != 0, r.stderr
    assert any(says in line for line in lines), r.stderr


FUZZ = [
    (["--time", "nan"], "positive number of seconds"),
    (["--time", "-5"], "positive number of seconds"),
    (["--time", "abc"], "is not a number of seconds"),
    (["--input-timeout", "0"], "positive number of seconds"),
    (["--bogus"], "unrecognized arguments: --bogus"),
]


@pytest.mark.parametrize("words, says", FUZZ, ids=[" ".join(w) for w, _ in FUZZ])
def test_fuzz_refuses_wrong_options(work, words, says):
    r = run([sys.executable, str(ROOT / "tests" / "fuzz" / "run-fuzz"), *words], work)
    assert r.returncode == 2, r.stderr
    assert len(one_line(r)) == 1 and says in r.stderr, r.stderr


CAGE_CALIBRATE_INPUTS = [
    (["--config", "missing.yaml"], "missing.yaml: no such file"),
    (["--config", "folder"], "folder: is a directory"),
    (["--config", "empty.log"], "empty.log"),
    (["--config", "garbage.bin"], "garbage.bin"),
    (["--backend", "nosuch"], "--backend nosuch: unknown backend"),
    (["--output", "folder"], "--output folder: is a directory"),
    (["--bogus"], "--bogus: unknown option"),
    (["--config"], "--config: needs a value"),
    (["--backend", "bench"], "--bench-port : cage_bench's first port"),
    (["--backend", "bench", "--bench-port", "65533"], "--bench-port 65533: cage_bench's first port"),
    (["--backend", "bench", "--bench-port", "12x"], "--bench-port 12x: cage_bench's first port"),
    (["--bench-port", "5025"], "--bench-port: only with --backend bench"),
]


CAGE_BENCH_INPUTS = [
    (["--config", "missing.yaml"], "missing.yaml: no such file"),
    (["--config", "folder"], "folder: is a directory"),
    (["--config", "garbage.bin"], "garbage.bin"),
    (["--port", "65533"], "--port 65533: not a port for four consecutive ones"),
    (["--port", "-1"], "--port -1: not a port"),
    (["--port", "abc"], "--port abc: not a port"),
    (["--clock", "wall"], "--clock wall: stepped or realtime"),
    (["--bogus"], "--bogus: unknown option"),
    (["--port"], "--port: needs a value"),
]


CAGE_PROGRAMS = [("cage_calibrate", w, s) for w, s in CAGE_CALIBRATE_INPUTS] + [
    ("cage_bench", w, s) for w, s in CAGE_BENCH_INPUTS]


@pytest.mark.parametrize("program, words, says", CAGE_PROGRAMS,
                         ids=[f"{p} {' '.join(w)}" for p, w, _ in CAGE_PROGRAMS])
def test_the_cage_programs_refuse_bad_input(work, program, words, says):
    exe = CAGE_CALIBRATE.with_name(program)
    assert exe.exists(), f"{exe} is not built (./pixelrig build dev)"
    r = run([str(exe), *words], work)
    lines = one_line(r)
    assert r.returncode == 2, f"exit {r.returncode}: {r.stderr}"
    assert len(lines) == 1 and says in lines[0], r.stderr
