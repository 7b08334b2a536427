"""The store: time order across parts and sources, resume and roll, and damage: a truncated
or overwritten part gives a clear report of where, and every row outside the damaged pages
is still read (by Python here; the C++ player reads the same way, ground/store/store.cpp).
Schema versions: a version-1 part (store/test/schema_v1.sql) is read and never resumed; a
newer part is refused, naming the file."""
import os
import random
import re
import shutil
import sqlite3
import subprocess
from pathlib import Path

import pytest

from ground_testing import run_cli
from pixelrig_ground.store import StoredFrame, StoreError, StoreReader, StoreWriter, store_parts

T0 = 1_800_000_000_000_000_000
SCHEMA_V1 = Path(__file__).resolve().parents[1] / "store" / "test" / "schema_v1.sql"
N = 40000


def frame(i, source="vcan0"):
    return StoredFrame(t_ns=T0 + i * 1_000_000, source=source, can_id=0x302, flags=0, dlc=8,
                       data=i.to_bytes(8, "little"))


@pytest.fixture(scope="module")
def big_store(tmp_path_factory):
    path = tmp_path_factory.mktemp("big") / "store"
    with StoreWriter(path, evaluate_limits=False, commit_every=10000) as w:
        for i in range(N):
            w.add(frame(i))
    return path


def numbers(reader):
    return [int.from_bytes(f.data, "little") for f in reader]


def test_time_order_across_sources_and_parts(tmp_path):
    with StoreWriter(tmp_path / "s", roll_bytes=0) as w:
        for i in range(0, 100, 2):
            w.add(frame(i, "vcan0"))
    with StoreWriter(tmp_path / "s", roll_bytes=1) as w:  # the last part is "full": a new part
        for i in range(1, 100, 2):
            w.add(frame(i, "dds:downlink"))
    assert len(store_parts(tmp_path / "s")) >= 2
    assert numbers(StoreReader(tmp_path / "s")) == list(range(100))
    assert numbers(StoreReader(tmp_path / "s", sources=["dds:downlink"])) == list(range(1, 100, 2))
    assert numbers(StoreReader(tmp_path / "s", start_ns=T0 + 10_000_000, stop_ns=T0 + 12_000_000)) == [10, 11, 12]
    with pytest.raises(StoreError, match="no source 'can9'"):
        StoreReader(tmp_path / "s", sources=["can9"])


def test_resume_appends_to_the_last_part(tmp_path):
    for k in range(3):
        with StoreWriter(tmp_path / "s") as w:
            w.add(frame(k))
    assert len(store_parts(tmp_path / "s")) == 1
    assert numbers(StoreReader(tmp_path / "s")) == [0, 1, 2]


def test_not_a_store_is_a_clear_error(tmp_path):
    with pytest.raises(StoreError, match="no store there"):
        StoreReader(tmp_path / "nothing")
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "part-000001.sqlite").write_bytes(b"not sqlite at all" * 100)
    with pytest.raises(StoreError, match="no readable part"):
        StoreReader(tmp_path / "junk")


def test_truncated_part_reports_and_keeps_what_is_left(big_store, tmp_path):
    copy = tmp_path / "t"
    shutil.copytree(big_store, copy)
    part = store_parts(copy)[0]
    size = os.path.getsize(part)
    os.truncate(part, int(size * 0.6))
    reader = StoreReader(copy)
    got = numbers(reader)
    assert any("truncated" in d.reason for d in reader.damage), reader.damage
    assert got == sorted(set(got))                # in order, none twice
    assert got[:20000] == list(range(20000))      # the start of the part, all of it
    assert 0.5 * N < len(got) < 0.62 * N          # about what the cut left


def overwrite_pages(part, at_fraction, pages, seed=1):
    """Garbage over whole pages from at_fraction of the part on (seeded: the same every run)."""
    rnd = random.Random(seed)
    with open(part, "r+b") as f:
        f.seek(int(os.path.getsize(part) * at_fraction) // 4096 * 4096)
        f.write(bytes(rnd.getrandbits(8) for _ in range(pages * 4096)))


def readable_by_id(part, n):
    """Frame numbers a lookup by id still finds with a plausible time: what a reader around
    damage must give, no fewer."""
    db = sqlite3.connect(f"file:{part}?mode=ro", uri=True)
    db.execute("PRAGMA writable_schema=ON")
    found = []
    for i in range(1, n + 1):
        try:
            row = db.execute("SELECT t_ns FROM frame WHERE id = ?", (i,)).fetchone()
        except sqlite3.DatabaseError:
            continue
        if row and isinstance(row[0], int) and row[0]:
            found.append(i - 1)   # frame(i) is row i + 1
    db.close()
    return found


def rows_lost(damage):
    return sum(int(m.group(1)) for d in damage for m in [re.match(r"(\d+) rows unreadable", d.reason)] if m)


@pytest.mark.parametrize("pages", [3, 30])
def test_overwritten_pages_lose_only_their_rows_and_say_how_many(big_store, tmp_path, pages):
    copy = tmp_path / "g"
    shutil.copytree(big_store, copy)
    part = store_parts(copy)[0]
    overwrite_pages(part, 1 / 3, pages)
    readable = readable_by_id(part, N)
    assert len(readable) < N
    reader = StoreReader(copy)
    got = numbers(reader)
    assert sorted(got) == readable                # every readable row, none twice
    assert rows_lost(reader.damage) == N - len(readable), reader.damage   # the true count
    assert any(d.where.startswith(f"{part} frames ") for d in reader.damage), reader.damage


def test_a_damaged_end_of_a_part_is_reported_as_such(big_store, tmp_path):
    copy = tmp_path / "e"
    shutil.copytree(big_store, copy)
    part = store_parts(copy)[0]
    with open(part, "r+b") as f:
        f.seek(os.path.getsize(part) - 8 * 4096)
        f.write(bytes(random.Random(2).getrandbits(8) for _ in range(8 * 4096)))
    readable = readable_by_id(part, N)
    reader = StoreReader(copy)
    assert sorted(numbers(reader)) == readable
    assert any("to the end of the part" in d.where and "unknown" in d.reason for d in reader.damage), reader.damage


def test_cli_on_a_damaged_store_reports_and_goes_on(big_store, tmp_path):
    copy = tmp_path / "c"
    shutil.copytree(big_store, copy)
    part = store_parts(copy)[0]
    os.truncate(part, int(os.path.getsize(part) * 0.5))
    r = run_cli("export", copy, "-o", tmp_path / "out.log")
    assert r.returncode == 1
    assert "DAMAGE:" in r.stderr and "truncated" in r.stderr
    assert len((tmp_path / "out.log").read_text().splitlines()) > 0.4 * N


def test_cpp_player_reads_a_truncated_store_up_to_the_cut_and_says_so(big_store, tmp_path, build_dir):
    copy = tmp_path / "p"
    shutil.copytree(big_store, copy)
    part = store_parts(copy)[0]
    os.truncate(part, int(os.path.getsize(part) * 0.5))
    readable = readable_by_id(part, N)
    r = subprocess.run([str(build_dir / "ground" / "ground_player"), "--store", str(copy), "--dry-run", "--asap"],
                       capture_output=True, text=True, timeout=30)
    assert r.returncode == 1, r.stderr
    sent = int(re.search(r"done sent=(\d+)", r.stdout).group(1))
    assert sent == len(readable) > 0.4 * N        # every frame a lookup finds, up to the cut
    assert f"DAMAGE: {part}: frames " in r.stderr and "to the end of the part" in r.stderr, r.stderr


def version_1_part(directory):
    """A part as a version-1 writer left it (no drop counter), holding frame 7."""
    directory.mkdir(parents=True, exist_ok=True)
    part = directory / "part-000001.sqlite"
    db = sqlite3.connect(part)
    db.executescript(SCHEMA_V1.read_text() + """
        INSERT INTO source(id, name) VALUES (1, 'vcan0');
        INSERT INTO session(started_ns, writer, first_frame) VALUES (1, 'version 1', 1);""")
    f = frame(7)
    db.execute("INSERT INTO frame(t_ns, source, can_id, flags, dlc, data, limit_level) VALUES (?, 1, ?, 0, 8, ?, 0)",
               (f.t_ns, f.can_id, f.data))
    db.commit()
    db.close()
    return str(part)


def test_a_version_1_part_is_read_and_not_resumed(tmp_path):
    old = version_1_part(tmp_path / "s")
    with StoreWriter(tmp_path / "s") as w:
        w.add(frame(8))
    parts = store_parts(tmp_path / "s")
    assert parts == [old, str(tmp_path / "s" / "part-000002.sqlite")]   # the old part left as it is
    assert sqlite3.connect(old).execute("PRAGMA user_version").fetchone()[0] == 1
    reader = StoreReader(tmp_path / "s")
    assert numbers(reader) == [7, 8] and reader.damage == []
    drops = reader.ingest_dropped()
    assert drops.frames == 0 and drops.parts_without_counter == [old]


def test_a_newer_schema_version_is_refused_naming_the_file(tmp_path):
    with StoreWriter(tmp_path / "s") as w:
        w.add(frame(1))
    part = store_parts(tmp_path / "s")[0]
    db = sqlite3.connect(part)
    db.execute("PRAGMA user_version = 4")
    db.close()
    with pytest.raises(StoreError, match=f"{part}: store schema version 4, this program reads versions 1 to 3"):
        StoreReader(tmp_path / "s")
    with StoreWriter(tmp_path / "s") as w:   # not resumed: a new part beside it
        w.add(frame(2))
    reader = StoreReader(tmp_path / "s")
    assert numbers(reader) == [2]
    assert [d.where for d in reader.damage] == [part]


def test_cli_replay_sends_every_readable_frame_and_reports_each_damaged_range(big_store, tmp_path, build_dir):
    copy = tmp_path / "r"
    shutil.copytree(big_store, copy)
    part = store_parts(copy)[0]
    overwrite_pages(part, 1 / 3, 3)
    readable = readable_by_id(part, N)
    r = run_cli("replay", copy, "--dry-run", "--asap")   # the player's store cursor, no bus
    assert r.returncode == 1, r.stderr
    assert f"sent={len(readable)} " in r.stderr
    lost = [int(m) for m in re.findall(rf"DAMAGE: {re.escape(part)}: frames \d+\.\.\d+ \(after [^)]*\): (\d+) rows", r.stderr)]
    assert sum(lost) == N - len(readable), r.stderr
    s = run_cli("show", copy)
    assert s.returncode == 1
    assert len(s.stdout.splitlines()) == len(readable)
    assert f"{N - len(readable)} rows unreadable" in s.stderr


@pytest.mark.parametrize("verb, args, named", [
    ("show", ["--to", "1e12"], "--to '1e12'"),
    ("show", ["--from", "inf"], "--from 'inf'"),
    ("replay", ["--from", "inf", "--dry-run"], "--from 'inf'"),
    ("export", ["-o", "MISSING/out.csv"], "MISSING"),
    ("import", [], "FILE"),
])
def test_a_bad_argument_is_one_line_naming_it(big_store, tmp_path, verb, args, named):
    (tmp_path / "a-file").write_text("not a store\n")
    args = [str(a).replace("MISSING", str(tmp_path / "no-such-folder")) for a in args]
    if verb == "import":
        log = tmp_path / "x.log"
        log.write_text("(1800000000.000000) vcan0 302#0102\n")
        argv, named = ["import", log, "--store", tmp_path / "a-file"], str(tmp_path / "a-file")
    else:
        argv = [verb, big_store, *args]
    r = run_cli(*argv)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and named.replace("MISSING", str(tmp_path / "no-such-folder")) in lines[0], r.stderr


def test_a_recorded_gap_is_shown_in_its_place_and_breaks_a_plotted_line(tmp_path):
    """The gap table (written by the C++ StoreWriter, tests in store_test.cpp): show prints it
    between the frames around it, and a plot's line breaks there instead of crossing it."""
    from pixelrig_ground.plotting import collect
    from pixelrig_msgs import codec
    store = tmp_path / "store"
    fid = codec.message("HkCycle").frame_id
    with StoreWriter(store, evaluate_limits=False) as w:
        for i in list(range(10)) + list(range(20, 30)):
            w.add(StoredFrame(t_ns=T0 + i * 1_000_000, source="vcan0", can_id=fid, flags=0, dlc=8,
                              data=bytes([i, 0, 0, 0, 0, 0, 0, 0])))
    part = store_parts(store)[0]
    with sqlite3.connect(part) as db:
        db.execute("INSERT INTO gap(source, start_ns, end_ns, missed, why) SELECT id, ?, ?, NULL, ? FROM source",
                   (T0 + 9_000_000, T0 + 20_000_000, "not recorded: the recorder was not running"))
    reader = StoreReader(store)
    [gap] = reader.gaps()
    assert (gap.source, gap.missed) == ("vcan0", None)
    r = run_cli("show", store)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    at = next(i for i, line in enumerate(lines) if "-- gap in vcan0" in line)
    assert "0.009000 s to 0.020000 s: an unknown number of frames missing" in lines[at], lines[at]
    assert lines[at - 1].split()[0] == "0.009000" and lines[at + 1].split()[0] == "0.020000"
    # --limit stops before the gap: it is not shown, as the frames after the limit are not.
    r = run_cli("show", store, "--limit", "5")
    assert r.returncode == 0 and len(r.stdout.splitlines()) == 5 and "-- gap" not in r.stdout, r.stdout
    series = collect(StoreReader(store), ["HkCycle.cycle_median_us"], gaps=reader.gaps())
    t, v, _ = series["HkCycle.cycle_median_us"]
    nan_at = [i for i, x in enumerate(v) if x != x]
    assert nan_at == [10] and t[10] == T0 + 20_000_000, (nan_at, t[9:12])
