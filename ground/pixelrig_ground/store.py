"""The ground store from Python: a directory of SQLite parts in WAL mode (ground/store/schema.sql),
written by ground_recorder (C++, the live ingest path) and by StoreWriter (imports), read by
StoreReader (show, plot, export, the live view).

    with StoreWriter("/data/pass-42", writer="import pass.asc") as w:
        for msg in can.ASCReader("pass.asc"):
            w.on_message_received(msg)           # a python-can Listener
    reader = StoreReader("/data/pass-42", sources=["vcan0"])
    for frame in reader:                         # StoredFrame, in time order
        ...
    reader.damage                                # [Damage(where, reason)] of damaged parts
    reader.ingest_dropped()                      # frames the recorder had to drop, per the store

A damaged or truncated part is read as far as it can be: the reader records where and why
(Damage), skips the unreadable region and goes on with the rows after it and with the other
parts. Nothing raises for damage; a path that holds no store raises StoreError.

Schema versions (schema.sql's user_version): parts of every version up to SCHEMA_VERSION
are read; a newer part is skipped and reported (Damage naming the file). The writer resumes
only a part of its own version and otherwise starts a new part, leaving the old one as it is.
"""
import datetime
import heapq
import math
import os
import re
import sqlite3
import time
from dataclasses import dataclass
from pathlib import Path

import can

from .limits import NOT_DECODABLE, WITHIN, limit_table

SCHEMA_PATH = Path(__file__).resolve().parent.parent / "store" / "schema.sql"
APPLICATION_ID = 1347965511
SCHEMA_VERSION = 3            # what this module writes (schema.sql)
OLDEST_READABLE_VERSION = 1   # read: OLDEST_READABLE_VERSION..SCHEMA_VERSION
DROP_COUNTER_VERSION = 2      # the first version with session.ingest_dropped
GAP_VERSION = 3               # the first version with the gap table (and link_position)
DBC_PATH = Path(__file__).resolve().parents[2] / "msgs" / "pixelrig.dbc"

# frame.flags (schema.sql)
EXTENDED, REMOTE, ERROR, FD, BRS, ESI, TRANSMITTED, REPLAYED = 1, 2, 4, 8, 16, 32, 64, 128

PART_RE = re.compile(r"^part-(\d{6})\.sqlite$")
_COLUMNS = "id, t_ns, source, can_id, flags, dlc, data, limit_level, origin_ns"


class StoreError(RuntimeError):
    pass


@dataclass
class Damage:
    where: str     # file, and row or region
    reason: str

    def __str__(self):
        return f"{self.where}: {self.reason}"


@dataclass
class StoredFrame:
    t_ns: int              # [ns since 1970] receive time
    source: str            # "vcan0", "dds:downlink", ...
    can_id: int
    flags: int
    dlc: int
    data: bytes
    limit_level: int = WITHIN
    origin_ns: int = 0
    id: int = 0            # row in its part
    part: str = ""

    is_extended = property(lambda self: bool(self.flags & EXTENDED))
    is_remote = property(lambda self: bool(self.flags & REMOTE))
    is_error = property(lambda self: bool(self.flags & ERROR))
    is_fd = property(lambda self: bool(self.flags & FD))
    is_replayed = property(lambda self: bool(self.flags & REPLAYED))

    def to_message(self):
        """The python-can Message (channel = source name; timestamp in s since 1970)."""
        return can.Message(
            timestamp=self.t_ns / 1e9, arbitration_id=self.can_id, is_extended_id=self.is_extended,
            is_remote_frame=self.is_remote, is_error_frame=self.is_error, is_fd=self.is_fd,
            bitrate_switch=bool(self.flags & BRS), error_state_indicator=bool(self.flags & ESI),
            is_rx=not self.flags & TRANSMITTED, dlc=self.dlc, data=self.data, channel=self.source,
            check=False)

    @staticmethod
    def from_message(msg, source=None):
        flags = ((EXTENDED if msg.is_extended_id else 0) | (REMOTE if msg.is_remote_frame else 0)
                 | (ERROR if msg.is_error_frame else 0) | (FD if msg.is_fd else 0)
                 | (BRS if msg.bitrate_switch else 0) | (ESI if msg.error_state_indicator else 0)
                 | (0 if msg.is_rx else TRANSMITTED))
        if source is None:
            source = channel_name(msg.channel)
        return StoredFrame(t_ns=int(round(msg.timestamp * 1e9)) if msg.timestamp else 0, source=source,
                           can_id=msg.arbitration_id, flags=flags, dlc=msg.dlc, data=bytes(msg.data or b""))


def channel_name(channel):
    """The store's source name of a python-can channel: names stay, numbers n become 'can<n>'."""
    if channel is None or channel == "":
        return "can0"
    if isinstance(channel, int) or (isinstance(channel, str) and channel.isdigit()):
        return f"can{int(channel)}"
    return str(channel)


def store_parts(path):
    """Sorted part files of a store directory, or [path] for a single part file."""
    p = Path(path)
    if p.is_dir():
        return sorted(str(c) for c in p.iterdir() if PART_RE.match(c.name))
    if p.exists():
        return [str(p)]
    return []


def _evaluate_limits(frame, decoder_cache={}):
    """(limit_level, [(signal, value, level)]) as the C++ recorder computes them."""
    from .decoding import Decoder
    if frame.flags & (ERROR | REMOTE | EXTENDED | FD):
        return NOT_DECODABLE, []
    decoder = decoder_cache.setdefault("d", Decoder())
    d = decoder.decode(frame.can_id, frame.data)
    if d.error:
        return NOT_DECODABLE, []
    violations = [(f"{d.name}.{s}", d.values[s], lvl) for s, lvl in d.levels.items() if lvl > WITHIN]
    return d.level, violations


class StoreWriter(can.Listener):
    """Appends frames to a store (new part, or the last one resumed), committing every
    commit_every frames and at stop(); rolls to a new part by size or age like the recorder."""

    def __init__(self, path, writer="pixelrig_ground", roll_bytes=1 << 30, roll_seconds=0.0, commit_every=5000,
                 evaluate_limits=True):
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise StoreError(f"{path}: is a file, not a store folder (a directory of part-NNNNNN.sqlite files)")
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise StoreError(f"{path}: cannot create the store folder ({e.strerror})") from None
        self.writer = writer
        self.roll_bytes = roll_bytes
        self.roll_seconds = roll_seconds
        self.commit_every = commit_every
        self.evaluate_limits = evaluate_limits  # False: limit_level 0, no violations (synthetic data)
        self.frames_written = 0
        self.rejected = []  # Damage: frames the store cannot hold, skipped at flush
        self._pending = []
        self._db = None
        parts = store_parts(self.path)
        last = int(PART_RE.match(Path(parts[-1]).name).group(1)) if parts else 0
        if last and self._resumable(parts[-1]):
            self._open_part(last, resume=True)
        else:
            self._open_part(last + 1, resume=False)

    def _resumable(self, part):
        if self.roll_bytes and _file_size(part) + _file_size(part + "-wal") >= self.roll_bytes:
            return False
        try:
            db = sqlite3.connect(part)
            ok = db.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID and \
                db.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION
            db.close()
            return ok
        except sqlite3.DatabaseError:
            return False

    def _open_part(self, index, resume):
        self.part_index = index
        self.part_path = str(self.path / f"part-{index:06d}.sqlite")
        db = sqlite3.connect(self.part_path, isolation_level=None)
        fresh = db.execute("PRAGMA application_id").fetchone()[0] == 0 and \
            db.execute("SELECT count(*) FROM sqlite_schema").fetchone()[0] == 0
        if not fresh and db.execute("PRAGMA application_id").fetchone()[0] != APPLICATION_ID:
            raise StoreError(f"{self.part_path}: not a pixelrig ground store part")
        db.execute("PRAGMA journal_mode=WAL")
        db.execute("PRAGMA synchronous=NORMAL")
        if fresh:
            db.executescript("BEGIN;\n" + SCHEMA_PATH.read_text() + "\nCOMMIT;")
            dbc = DBC_PATH.read_text() if DBC_PATH.exists() else ""
            db.executemany("INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)", [
                ("format", "pixelrig ground store"), ("schema", str(SCHEMA_VERSION)), ("part", str(index)),
                ("created_ns", str(time.time_ns())), ("dbc", dbc)])
        last_id = db.execute("SELECT coalesce(max(id), 0) FROM frame").fetchone()[0]
        db.execute("INSERT INTO session(started_ns, writer, first_frame) VALUES (?, ?, ?)",
                   (time.time_ns(), self.writer, last_id + 1))
        self._db = db
        self._sources = {}
        self._opened = time.monotonic()

    def _source_id(self, name):
        sid = self._sources.get(name)
        if sid is None:
            self._db.execute("INSERT OR IGNORE INTO source(name) VALUES (?)", (name,))
            sid = self._db.execute("SELECT id FROM source WHERE name = ?", (name,)).fetchone()[0]
            self._sources[name] = sid
        return sid

    def on_message_received(self, msg):
        self.add(StoredFrame.from_message(msg))

    def add(self, frame):
        self._pending.append(frame)
        if len(self._pending) >= self.commit_every:
            self.flush()

    def flush(self):
        """Commits what is pending: from then on it survives a crash."""
        if not self._pending:
            return
        db = self._db
        db.execute("BEGIN")
        written = 0
        try:
            for f in self._pending:
                level, violations = _evaluate_limits(f) if self.evaluate_limits else (WITHIN, [])
                try:
                    cur = db.execute(
                        "INSERT INTO frame(t_ns, source, can_id, flags, dlc, data, limit_level, origin_ns) "
                        "VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                        (f.t_ns, self._source_id(f.source), f.can_id, f.flags, f.dlc, bytes(f.data), level,
                         f.origin_ns or None))
                except OverflowError as e:  # a field beyond SQLite's 64 bits: that frame, not the batch
                    self.rejected.append(Damage(f"frame at t_ns {f.t_ns}", f"not storable ({e}): skipped"))
                    continue
                written += 1
                for signal, value, lvl in violations:
                    db.execute("INSERT INTO limit_violation(frame, signal, value, level) VALUES (?, ?, ?, ?)",
                               (cur.lastrowid, signal, float(value), lvl))
            db.execute("COMMIT")
        except BaseException:
            db.execute("ROLLBACK")
            self._sources = {}
            raise
        self.frames_written += written
        self._pending = []
        due = (self.roll_seconds and time.monotonic() - self._opened >= self.roll_seconds) or \
              (self.roll_bytes and _file_size(self.part_path) + _file_size(self.part_path + "-wal") >= self.roll_bytes)
        if due:
            self._close_part()
            self._open_part(self.part_index + 1, resume=False)

    def _close_part(self):
        if self._db is not None:
            self._db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
            self._db.close()
            self._db = None

    def stop(self):
        self.flush()
        self._close_part()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()


def _file_size(path):
    try:
        return os.path.getsize(path)
    except OSError:
        return 0


def _open_read_only(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    # A truncated file is shorter than its header says: SQLite then refuses the whole file
    # as malformed, unless writable_schema is on, when it reads what is there (the connection
    # is read-only: nothing can be written either way).
    db.execute("PRAGMA writable_schema=ON")
    return db


def _check_size(path, damage):
    try:
        with open(path, "rb") as f:
            header = f.read(100)
        if len(header) < 100 or not header.startswith(b"SQLite format 3\0"):
            return
        page_size = int.from_bytes(header[16:18], "big")
        page_size = 65536 if page_size == 1 else page_size
        pages = int.from_bytes(header[28:32], "big")
        actual = os.path.getsize(path)
        if header[24:28] == header[92:96] and pages * page_size > actual:
            damage.append(Damage(path, f"truncated: {actual} bytes of {pages * page_size}; reading what is left"))
    except OSError:
        pass


class _Part:
    """One part, read defensively."""

    def __init__(self, path, damage):
        self.path = path
        self.damage = damage
        self.db = None
        self.sources = {}
        self.version = None
        self.first_ns = self.last_ns = None
        try:
            self.db = _open_read_only(path)
            _check_size(path, damage)
            app = self.db.execute("PRAGMA application_id").fetchone()[0]
            if app != APPLICATION_ID:
                damage.append(Damage(path, f"not a pixelrig ground store part (application_id {app}): skipped"))
                self.close()
                return
            self.version = self.db.execute("PRAGMA user_version").fetchone()[0]
            if not OLDEST_READABLE_VERSION <= self.version <= SCHEMA_VERSION:
                damage.append(Damage(path, f"store schema version {self.version}, this program reads versions "
                                           f"{OLDEST_READABLE_VERSION} to {SCHEMA_VERSION}: skipped"))
                self.close()
                return
            self.sources = dict(self.db.execute("SELECT id, name FROM source"))
        except sqlite3.DatabaseError as e:
            damage.append(Damage(path, f"cannot be opened ({e}): skipped"))
            self.close()
            return
        # Through the time index; where that is damaged, the first and last rows stored; what
        # neither gives is unknown (the part is then read whatever range is asked for).
        self.first_ns = self._time("SELECT min(t_ns) FROM frame", "SELECT t_ns FROM frame ORDER BY id LIMIT 1",
                                   -math.inf)
        self.last_ns = self._time("SELECT max(t_ns) FROM frame", "SELECT t_ns FROM frame ORDER BY id DESC LIMIT 1",
                                  math.inf)
        if self.first_ns is None and self.last_ns is not None:
            self.first_ns = -math.inf   # no row at the start that reads, rows further on
        if self.last_ns is None and self.first_ns is not None:
            self.last_ns = math.inf

    def _time(self, by_index, by_id, unknown):
        for sql in (by_index, by_id):
            try:
                row = self.db.execute(sql).fetchone()
                return row[0] if row else None
            except sqlite3.DatabaseError:
                continue
        return unknown

    def close(self):
        if self.db is not None:
            self.db.close()
        self.db = None

    def ingest_dropped(self):
        """Frames its writers dropped (committed count), or None for a part older than the counter."""
        if self.version < DROP_COUNTER_VERSION:
            return None
        try:
            return self.db.execute("SELECT coalesce(sum(ingest_dropped), 0) FROM session").fetchone()[0]
        except sqlite3.DatabaseError as e:
            self.damage.append(Damage(self.path, f"drop counter unreadable ({e})"))
            return None

    def gaps(self):
        """[Gap] recorded in this part ([] for a part older than the gap table)."""
        if self.version < GAP_VERSION:
            return []
        try:
            rows = self.db.execute("SELECT source, start_ns, end_ns, missed, why FROM gap ORDER BY end_ns").fetchall()
        except sqlite3.DatabaseError as e:
            self.damage.append(Damage(self.path, f"gap table unreadable ({e})"))
            return []
        return [Gap(source=self.sources.get(r[0], f"source{r[0]}"), start_ns=r[1] or None, end_ns=r[2],
                    missed=r[3], why=r[4]) for r in rows]

    def _row(self, r):
        return StoredFrame(t_ns=r[1], source=self.sources.get(r[2], f"source{r[2]}"), can_id=r[3], flags=r[4],
                           dlc=r[5], data=bytes(r[6]), limit_level=r[7], origin_ns=r[8] or 0, id=r[0],
                           part=self.path)

    def frames(self, start_ns, stop_ns, source_ids):
        """In time order through the index; on damage, the rest by row id around the damaged
        pages (the order there is the order of storing), every readable row of them."""
        where = "t_ns >= ? AND t_ns <= ?"
        args = [start_ns, stop_ns]
        if source_ids is not None:
            where += f" AND source IN ({','.join(str(int(s)) for s in source_ids)})"
        last = None
        try:
            cur = self.db.execute(f"SELECT {_COLUMNS} FROM frame WHERE {where} ORDER BY t_ns, id", args)
            for r in cur:
                if not _plausible(r):
                    raise sqlite3.DatabaseError("a row of NULLs or zeros (overwritten or zeroed page)")
                last = (r[1], r[0])
                yield self._row(r)
            return
        except sqlite3.DatabaseError as e:
            self._note(Damage(self.path, f"damaged ({e}); read on in storing order"
                                         f"{' after row ' + str(last[1]) if last else ''}, row by row around the damage"))
        wanted = None if source_ids is None else set(source_ids)
        for r in self._salvage():
            if (last is None or (r[1], r[0]) > last) and start_ns <= r[1] <= stop_ns and \
                    (wanted is None or r[2] in wanted):
                yield self._row(r)

    def _note(self, damage):
        if damage not in self.damage:  # once, however often the part is read over
            self.damage.append(damage)

    def _read_ids(self, lo, hi, rows, failed):
        """Rows lo..hi into rows; the ids that cannot be read into failed, bisecting a failing
        range down to single rows (looked up by equality: a range scan steps on past its last
        row, into the next page, which may be the damaged one)."""
        try:
            if lo == hi:
                got = self.db.execute(f"SELECT {_COLUMNS} FROM frame WHERE id = ?", (lo,)).fetchall()
            else:
                got = self.db.execute(f"SELECT {_COLUMNS} FROM frame WHERE id BETWEEN ? AND ? ORDER BY id",
                                      (lo, hi)).fetchall()
            if all(_plausible(r) for r in got):
                rows += got
                return
        except sqlite3.DatabaseError:
            pass
        if lo == hi:
            failed.append(lo)
            return
        mid = (lo + hi) // 2
        self._read_ids(lo, mid, rows, failed)
        self._read_ids(mid + 1, hi, rows, failed)

    def _salvage(self):
        """Every readable row by id, in chunks; each unreadable run of ids is noted as Damage
        with its frame ids, the times of its readable neighbours and the rows lost (ids run
        from 1 without gaps, nothing is deleted: a missing id is a lost row too)."""
        try:
            max_id = self.db.execute("SELECT coalesce(max(id), 0) FROM frame").fetchone()[0]
        except sqlite3.DatabaseError:
            max_id = None   # the end of the part is damaged
        try:
            pages = self.db.execute("PRAGMA page_count").fetchone()[0] * \
                max(1, self.db.execute("PRAGMA page_size").fetchone()[0] // 4096)
        except sqlite3.DatabaseError:
            pages = _file_size(self.path) // 4096 + 1
        # Without max(id), no more rows than 4 KiB pages could hold at the smallest row size.
        bound = max_id if max_id is not None else pages * 4096 // 16
        run = None            # [first id, time of the readable row before it]
        last_id, last_ns, last_failed = 0, None, 0

        def close(last, before_ns):
            first, after_ns = run
            when = ", ".join(x for x in (f"after {_utc(after_ns)}" if after_ns else "",
                                         f"before {_utc(before_ns)}" if before_ns else "") if x)
            if last is None:
                self._note(Damage(f"{self.path} frames {first} to the end of the part" + (f" ({when})" if when else ""),
                                  "unreadable (damaged pages), how many rows is unknown"))
            else:
                self._note(Damage(f"{self.path} frames {first}..{last}" + (f" ({when})" if when else ""),
                                  f"{last - first + 1} rows unreadable (damaged pages), lost"))

        lo = 1
        while lo <= bound:
            hi = min(lo + 1023, bound)
            rows, failed = [], []
            self._read_ids(lo, hi, rows, failed)
            fi = 0
            for r in rows + [None]:
                rid = r[0] if r is not None else math.inf
                while fi < len(failed) and failed[fi] < rid:
                    if run is None:
                        run = [last_id + 1, last_ns]
                    last_failed = failed[fi]
                    fi += 1
                if r is None:
                    break
                if rid > last_id + 1 and run is None:
                    run = [last_id + 1, last_ns]
                if run is not None:
                    close(rid - 1, r[1])
                    run = None
                last_id, last_ns = rid, r[1]
                yield r
            lo = hi + 1
            if max_id is None and not rows:
                if not failed:
                    if run is not None:
                        close(last_failed, None)
                        run = None
                    return  # past the last row
                if not any(self._probe(hi + step) for step in _doublings(bound - hi)):
                    if run is not None:
                        close(None, None)
                    return
        if run is not None:
            close(bound if max_id is not None else None, None)

    def _probe(self, row_id):
        rows, failed = [], []
        self._read_ids(row_id, row_id, rows, failed)
        return bool(rows)


def _utc(t_ns):
    """An ISO UTC time of a t_ns, to the microsecond."""
    t = datetime.datetime.fromtimestamp(t_ns // 1000 / 1e6, datetime.timezone.utc)
    return t.strftime("%Y-%m-%dT%H:%M:%S.%fZ")


def _doublings(limit):
    step = 1
    while step <= limit:
        yield step
        step *= 2


def _plausible(r):
    """A row whose NOT NULL columns hold what schema.sql says: a zeroed or overwritten page
    can read back as rows of NULLs and zeros, which are damage, not frames."""
    return all(isinstance(r[i], int) for i in (0, 1, 2, 3, 4, 5, 7)) and r[1] != 0 and isinstance(r[6], bytes)


@dataclass
class Gap:
    """A stretch of time when a source's frames were not all stored (schema.sql, gap): the
    recorder was down, or a link writer's sequence jumped."""
    source: str
    start_ns: object               # receive time of the last frame stored before; None: none
    end_ns: int                    # ... of the first frame stored after
    missed: object                 # frames known to be missing; None: unknown
    why: str

    def describe(self, origin_ns=0):
        start = "the start" if self.start_ns is None else f"{(self.start_ns - origin_ns) * 1e-9:.6f} s"
        missed = "an unknown number of frames" if self.missed is None else f"{self.missed} frames"
        return f"gap in {self.source} from {start} to {(self.end_ns - origin_ns) * 1e-9:.6f} s: {missed} missing ({self.why})"


@dataclass
class IngestDrops:
    frames: int                    # dropped, summed over the parts that count drops
    parts_without_counter: list    # parts of schema version 1 (no counter: unknown there)

    def __str__(self):
        unknown = f", unknown in {len(self.parts_without_counter)} older part(s)" if self.parts_without_counter else ""
        return f"{self.frames} frames dropped by the recorder{unknown}"


class StoreReader:
    """Frames of a store in time order (a k-way merge over its parts), optionally limited to
    [start_ns, stop_ns] (absolute, ns since 1970) and to some sources."""

    def __init__(self, path, start_ns=None, stop_ns=None, sources=None):
        self.path = str(path)
        self.damage = []
        paths = store_parts(path)
        if not paths:
            raise StoreError(f"{path}: no store there (a directory of part-NNNNNN.sqlite files, or one such file)")
        self._parts = [p for p in (_Part(x, self.damage) for x in paths) if p.db is not None]
        if not self._parts:
            raise StoreError(f"{path}: no readable part ({'; '.join(map(str, self.damage))})")
        self.start_ns = start_ns if start_ns is not None else -(1 << 62)
        self.stop_ns = stop_ns if stop_ns is not None else (1 << 62)
        self.sources = sources
        known = self.source_names()
        for s in sources or []:
            if s not in known:
                raise StoreError(f"{path}: no source '{s}' (the store has: {', '.join(known) or 'none'})")

    def source_names(self):
        return sorted({n for p in self._parts for n in p.sources.values()})

    def time_span(self):
        """(first_ns, last_ns) over the readable parts; (None, None) when empty."""
        firsts = [p.first_ns for p in self._parts if p.first_ns is not None and math.isfinite(p.first_ns)]
        lasts = [p.last_ns for p in self._parts if p.last_ns is not None and math.isfinite(p.last_ns)]
        return (min(firsts) if firsts else None, max(lasts) if lasts else None)

    def count(self):
        n = 0
        for p in self._parts:
            try:
                n += p.db.execute("SELECT count(*) FROM frame").fetchone()[0]
            except sqlite3.DatabaseError:
                pass
        return n

    def ingest_dropped(self):
        """IngestDrops: frames the recorder had to drop (its queue full), as committed with the
        frames, over the parts that count them; parts older than the counter are listed apart."""
        counts = [(p.path, p.ingest_dropped()) for p in self._parts]
        return IngestDrops(frames=sum(n for _, n in counts if n is not None),
                           parts_without_counter=[path for path, n in counts if n is None])

    def gaps(self, sources=None):
        """[Gap] of every readable part, by end time; only those of the named sources if given,
        and only those that overlap [start_ns, stop_ns]."""
        out = [g for p in self._parts for g in p.gaps()
               if (not sources or g.source in sources) and g.end_ns >= self.start_ns
               and (g.start_ns is None or g.start_ns <= self.stop_ns)]
        return sorted(out, key=lambda g: g.end_ns)

    def __iter__(self):
        streams = []
        for p in self._parts:
            if p.first_ns is not None and (p.last_ns < self.start_ns or p.first_ns > self.stop_ns):
                continue
            ids = None
            if self.sources:
                ids = [i for i, n in p.sources.items() if n in self.sources]
                if not ids:
                    continue
            streams.append(p.frames(self.start_ns, self.stop_ns, ids))
        if len(streams) == 1:
            yield from streams[0]
        else:
            yield from heapq.merge(*streams, key=lambda f: f.t_ns)

    def messages(self):
        """The frames as python-can Messages (channel = source name)."""
        for f in self:
            yield f.to_message()

    def violations(self, frame):
        """[(signal, value, level)] stored for a frame."""
        for p in self._parts:
            if p.path == frame.part:
                return p.db.execute("SELECT signal, value, level FROM limit_violation WHERE frame = ?",
                                    (frame.id,)).fetchall()
        return []

    def close(self):
        for p in self._parts:
            p.close()


def follow(path, poll_s=0.2, sources=None, stop=lambda: False):
    """Frames as they are stored (by a running recorder): the store's new rows, in the order
    of storing, until stop() is true. Parts appearing later are followed too."""
    last_ids = {}
    started = False
    while not stop():
        for part in store_parts(path):
            try:
                db = _open_read_only(part)
                srcs = dict(db.execute("SELECT id, name FROM source"))
                if part not in last_ids:
                    # Existing data before the first look is history, not live.
                    last_ids[part] = 0 if started else db.execute("SELECT coalesce(max(id), 0) FROM frame").fetchone()[0]
                rows = db.execute(f"SELECT {_COLUMNS} FROM frame WHERE id > ? ORDER BY id LIMIT 20000",
                                  (last_ids[part],)).fetchall()
                db.close()
            except sqlite3.DatabaseError:
                continue
            for r in rows:
                last_ids[part] = r[0]
                f = StoredFrame(t_ns=r[1], source=srcs.get(r[2], f"source{r[2]}"), can_id=r[3], flags=r[4], dlc=r[5],
                                data=bytes(r[6]), limit_level=r[7], origin_ns=r[8] or 0, id=r[0], part=part)
                if sources is None or f.source in sources:
                    yield f
        started = True
        yield None  # a tick: lets the caller redraw while nothing arrives
        time.sleep(poll_s)
