"""ground: the ground segment's one command line (./pixelrig ground VERB ..., which runs
`python -m pixelrig_ground VERB ...`).

  record   record the ground link (DDS) and/or CAN interfaces into a store
  replay   replay a store onto CAN and/or DDS: speed, seek, range, pause, step, loop
  show     decoded frames of a store, or the live view (--live) of a store, CAN or DDS
  plot     signals over a time range to PNG or HTML, limits drawn
  export   a store (or range) to CSV (decoded), ASC, BLF or candump .log
  import   ASC, BLF or candump .log files into a store
  command  build, validate, sign and send a telecommand; show its acceptance
  link     run the ground link (CAN <-> DDS), optionally with a link model

Times (--from, --to, --seek) are seconds from the store's first frame, or absolute UTC
times like 2026-12-01T10:00:00. Every verb has --help. Exit status: 0 ok, 1 failed or
damage found, 2 usage error or refused.
"""
import argparse
import datetime
import io
import math
import os
import select
import signal
import sys
import termios
import time
import tty
from pathlib import Path

from . import binaries
from .processes import ProcessError

REPO = Path(__file__).resolve().parents[2]


class Progress:
    """One line on stderr, rewritten at most every interval s when stderr is a terminal,
    printed as a new line every 5 s otherwise (CI logs)."""

    def __init__(self, verb, interval=0.5):
        self.verb = verb
        self.tty = sys.stderr.isatty()
        self.interval = interval if self.tty else 5.0
        self.last = 0.0
        self.shown = False

    def __call__(self, text, force=False):
        now = time.monotonic()
        if not force and now - self.last < self.interval:
            return
        self.last = now
        if self.tty:
            sys.stderr.write(f"\r\x1b[K{self.verb}: {text}")
        else:
            sys.stderr.write(f"{self.verb}: {text}\n")
        sys.stderr.flush()
        self.shown = True

    def done(self, text):
        if self.tty and self.shown:
            sys.stderr.write("\r\x1b[K")
        sys.stderr.write(f"{self.verb}: {text}\n")
        sys.stderr.flush()


def positive_int(text):
    """argparse type: a whole number >= 1 (a limit of 0 or -1 showed nothing and said nothing)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"'{text}': must be 1 or more")
    return v


def unknown_frames(names):
    """The names of `names` that are no frame of msgs/pixelrig.dbc."""
    from pixelrig_msgs import database
    known = {m.name for m in database().messages}
    return sorted(set(names) - known)


def fail(text, code=1):
    print(f"ground: {text}", file=sys.stderr)
    return code


# Times are stored as signed 64-bit ns since 1970: about +-292 years.
_TIME_LIMIT_NS = (1 << 63) - 1


def parse_time(text, first_ns, option="--from/--to/--seek"):
    """ns since 1970 of a --from/--to/--seek value."""
    if text is None:
        return None
    try:
        seconds = float(text)
    except ValueError:
        seconds = None
    if seconds is not None:
        if not math.isfinite(seconds):
            raise argparse.ArgumentTypeError(f"{option} '{text}': seconds must be a finite number")
        t_ns = first_ns + int(round(seconds * 1e9))
    else:
        try:
            t = datetime.datetime.fromisoformat(text.replace("Z", "+00:00"))
        except ValueError:
            raise argparse.ArgumentTypeError(f"{option} '{text}' is neither seconds nor an ISO time") from None
        if t.tzinfo is None:
            t = t.replace(tzinfo=datetime.timezone.utc)
        t_ns = int(t.timestamp() * 1e9)
    if abs(t_ns) > _TIME_LIMIT_NS:
        raise argparse.ArgumentTypeError(f"{option} '{text}': out of range (a store's times span at most "
                                         f"about 292 years either side of 1970)")
    return t_ns


def add_dds(p):
    p.add_argument("--domain", type=int, help="DDS domain id (default $PIXELRIG_DDS_DOMAIN, else 0)")
    p.add_argument("--profile", help="Fast DDS XML profile (default config/ground/fastdds_loopback.xml)")


def add_range(p):
    p.add_argument("--from", dest="start", metavar="T", help="start: seconds from the first frame, or a UTC time")
    p.add_argument("--to", dest="stop", metavar="T", help="end: seconds from the first frame, or a UTC time")
    p.add_argument("--source", action="append", default=[], help="only this source (repeatable), e.g. vcan0, dds:downlink")


def open_store(args):
    from .store import StoreReader
    probe = StoreReader(args.store)
    first, _ = probe.time_span()
    probe.close()
    first = first or 0
    reader = StoreReader(args.store, parse_time(args.start, first, "--from"), parse_time(args.stop, first, "--to"),
                         args.source or None)
    return reader, first


def report_damage(verb, damage):
    for d in damage:
        print(f"{verb}: DAMAGE: {d}", file=sys.stderr)
    if damage:
        print(f"{verb}: {len(damage)} damaged place(s) skipped; everything else was read", file=sys.stderr)
    return 1 if damage else 0


# ---------------------------------------------------------------------------------------

def cmd_record(args):
    from .recorder import Recorder
    if not args.can and not args.dds:
        return fail("record: give --can IFACE and/or --dds", 2)
    rec = Recorder(args.store, can=args.can, dds=args.dds, roll_size_mb=args.roll_size_mb,
                   roll_time_s=args.roll_time_s, commit_ms=args.commit_ms, sync=args.sync,
                   domain=args.domain, profile=args.profile)
    progress = Progress("record")
    stop = {"now": False}
    signal.signal(signal.SIGINT, lambda *_: stop.update(now=True))
    signal.signal(signal.SIGTERM, lambda *_: stop.update(now=True))
    try:
        rec.start()
    except ProcessError as e:
        return fail(f"record: {e}")
    print(f"record: recording into {rec.part_path} (Ctrl-C to stop)", file=sys.stderr)
    start = time.monotonic()
    last_n, last_t = 0, start
    while not stop["now"] and rec.child.proc.poll() is None:
        time.sleep(0.2)
        now = time.monotonic()
        if args.duration and now - start >= args.duration:
            break
        if now - last_t >= 1.0:
            rate = (rec.acked - last_n) / (now - last_t)
            last_n, last_t = rec.acked, now
            progress(f"{rec.acked} frames stored ({rate:.0f}/s), part {rec.part}")
    rc = rec.stop()
    progress.done(f"{rec.acked} frames stored in {args.store} ({rec.result or 'ended'})")
    for line in rec.child.stderr_lines:
        if "DROPPED" in line or "error" in line:
            print(f"record: {line}", file=sys.stderr)
    return 0 if rc == 0 else 1


def _send_marker(args, value):
    """The documented replay marker: a signed SetParameter replay_input=value on the bus."""
    from .links import CanLink, wait_for_ack
    from .telecommand import MissionKey, SequenceCounter, Telecommand
    key = MissionKey.from_file(args.key_file)
    counter = SequenceCounter(args.sequence_file or f"{args.key_file}.sequence")
    tc = Telecommand.build("SetParameter", "replay_input", value, sequence=counter.next(), key_id=args.key_id)
    link = CanLink(args.can)
    try:
        link.send(tc.frames(key))
        ack = wait_for_ack(link, tc, args.marker_ack_timeout)
    finally:
        link.close()
    what = f"replay marker replay_input={value} (sequence {tc.sequence})"
    if ack is None:
        print(f"replay: {what}: sent, no TcAck within {args.marker_ack_timeout:g} s (is fsw running?)", file=sys.stderr)
        return None
    print(f"replay: {what}: {ack[1]}", file=sys.stderr)
    return ack[0]


def cmd_replay(args):
    from .player import Player
    from .store import StoreReader
    if not args.can and not args.dds and not args.dry_run:
        return fail("replay: give --can IFACE and/or --dds (or --dry-run)", 2)
    if args.into_fsw and not args.can:
        return fail("replay: --into-fsw replays onto the bus fsw is on: give --can IFACE", 2)
    if args.into_fsw and not args.key_file:
        return fail("replay: --into-fsw marks the replay with a signed telecommand: give --key-file", 2)
    if args.into_fsw:  # the key checked before anything is replayed, not at the first marker
        from .telecommand import CommandRefused, MissionKey
        try:
            MissionKey.from_file(args.key_file)
        except CommandRefused as e:
            return fail(f"replay: {e}", 2)
    # --speed 0 was taken as --asap without a word (0 is the player's "as fast as possible").
    if not args.asap and not 0.1 <= args.speed <= 1000:
        return fail(f"replay: --speed {args.speed:g}: --speed must be between 0.1 and 1000 (or --asap)", 2)
    if args.loop < 0:
        return fail(f"replay: --loop {args.loop}: give 1 or more times, or 0 for until stopped", 2)
    speed = 0 if args.asap else args.speed
    try:
        probe = StoreReader(args.store)
    except Exception as e:
        return fail(f"replay: {e}", 2)
    first, _ = probe.time_span()
    probe.close()
    rel = lambda t, option: None if t is None else (parse_time(t, first or 0, option) - (first or 0)) / 1e9
    try:
        start, stop, seek = rel(args.start, "--from"), rel(args.stop, "--to"), rel(args.seek, "--seek")
    except argparse.ArgumentTypeError as e:
        return fail(f"replay: {e}", 2)
    player = Player(args.store, can=args.can, dds=args.dds, dds_topic=args.dds_topic, sources=args.source,
                    start=start, stop=stop, seek=seek, speed=speed, loop=args.loop,
                    paused=args.paused, progress=True, domain=args.domain, profile=args.profile,
                    dds_wait_readers=1 if args.dds else None, dry_run=args.dry_run)
    if args.into_fsw:
        result = _send_marker(args, 1)
        if result not in (0, None) or (result is None and args.require_ack):
            return fail("replay: fsw did not accept the replay marker: not replaying", 1)
    try:
        player.start()
    except ProcessError as e:
        if args.into_fsw:
            _send_marker(args, 0)
        return fail(f"replay: {e}")
    span = player.last_s - player.first_s
    print(f"replay: {span:.3f} s of recording at {'as fast as possible' if not speed else f'{speed:g}x'}"
          + (" (controls: space pause/resume, n step, +/- speed x2 / /2, q quit)" if sys.stdin.isatty() else ""),
          file=sys.stderr)
    progress = Progress("replay")
    old_tty = None
    try:
        stdin_usable = sys.stdin is not None and not sys.stdin.closed and sys.stdin.fileno() >= 0
    except (ValueError, OSError, AttributeError, io.UnsupportedOperation):
        stdin_usable = False
    if stdin_usable and sys.stdin.isatty():
        old_tty = termios.tcgetattr(sys.stdin)
        tty.setcbreak(sys.stdin.fileno())
    interrupted = {"flag": False}
    old_sigint = signal.signal(signal.SIGINT, lambda *_: interrupted.update(flag=True))
    paused = args.paused
    cur_speed = speed or 1.0
    result = None
    try:
        while True:
            if interrupted["flag"]:
                player.quit()
                interrupted["flag"] = False
            if stdin_usable and not sys.stdin.closed:
                ready, _, _ = select.select([sys.stdin], [], [], 0.05)
            else:
                ready = []
                time.sleep(0.05)
            if ready:
                if old_tty is not None:
                    key = sys.stdin.read(1)
                    if key == " ":
                        (player.resume if paused else player.pause)()
                        paused = not paused
                    elif key in ("n", "."):
                        player.step()
                        paused = True
                    elif key in ("+", "="):
                        cur_speed = min(1000.0, cur_speed * 2)
                        player.set_speed(cur_speed)
                    elif key == "-":
                        cur_speed = max(0.1, cur_speed / 2)
                        player.set_speed(cur_speed)
                    elif key == "q":
                        player.quit()
                else:
                    line = sys.stdin.readline()
                    if not line:
                        stdin_usable = False
                    elif line.strip():
                        player.child.send_line(line.strip())  # the player's own commands
            try:
                while True:
                    line = player.child.lines.get_nowait()
                    if line is None or line.startswith("done"):
                        result = line
                        break
                    if line.startswith("progress"):
                        f = dict(kv.split("=") for kv in line.split()[1:])
                        at = float(f["at"]) - player.first_s
                        progress(f"{int(f['sent'])} frames sent, at {at:.3f} of {span:.3f} s")
                    elif not line.startswith("ready"):
                        progress(line, force=True)
            except Exception:
                pass
            if result is not None:
                break
    finally:
        signal.signal(signal.SIGINT, old_sigint)
        if old_tty is not None:
            termios.tcsetattr(sys.stdin, termios.TCSADRAIN, old_tty)
        if args.into_fsw:
            _send_marker(args, 0)
    player.child.wait(30)
    progress.done(result or "ended")
    for line in player.child.stderr_lines:
        print(f"replay: {line}", file=sys.stderr)
    return 0 if player.child.proc.returncode == 0 else 1


def _live_frames(args):
    from .store import StoredFrame, follow
    if args.store:
        return follow(args.store, sources=args.source or None)
    if args.can:
        import can
        bus = can.Bus(interface="socketcan", channel=args.can)

        def gen():
            while True:
                m = bus.recv(0.2)
                yield None if m is None else StoredFrame.from_message(m, source=args.can)
        return gen()
    from .links import DdsLink
    link = DdsLink(domain=args.domain, profile=args.profile, wait_match=0, publish=None,
                   subscribe=("downlink", "uplink"))

    def gen_dds():
        while True:
            item = None
            try:
                item = link.frames.get(timeout=0.2)
            except Exception:
                pass
            if item is None:
                yield None
                continue
            frame_id, data, t_ns, topic, flags = item
            yield StoredFrame(t_ns=t_ns, source=f"dds:{topic}", can_id=frame_id, flags=128 if flags & 1 else 0,
                              dlc=len(data), data=data)
    return gen_dds()


def cmd_show(args):
    from .decoding import Decoder
    from .limits import LEVEL_NAMES
    from .monitor import Monitor, describe
    colour = sys.stdout.isatty() and not args.no_colour
    if args.live:
        if sum(bool(x) for x in (args.store, args.can, args.dds)) != 1:
            return fail("show --live: give one of STORE (follow it as it fills), --can IFACE, --dds", 2)
        monitor = Monitor(colour=colour)
        end = time.monotonic() + args.duration if args.duration else None
        last_draw = 0.0
        try:
            for f in _live_frames(args):
                if f is not None:
                    monitor.on_frame(f)
                now = time.monotonic()
                if now - last_draw >= 0.2 or (end and now >= end):
                    last_draw = now
                    screen = monitor.render()
                    if sys.stdout.isatty():
                        sys.stdout.write("\x1b[H\x1b[2J" + screen + "\n")
                        sys.stdout.flush()
                if end and now >= end:
                    break
        except KeyboardInterrupt:
            pass
        if not sys.stdout.isatty():
            print(monitor.render())
        return 0
    if not args.store:
        return fail("show: give a STORE (or --live with a source)", 2)
    unknown = unknown_frames(args.frame or [])
    if unknown:   # a misspelt --frame showed nothing and exited 0
        return fail(f"show: --frame {', '.join(unknown)}: no such frame in msgs/pixelrig.dbc", 2)
    try:
        reader, first = open_store(args)
    except Exception as e:
        return fail(f"show: {e}", 2)
    decoder = Decoder()
    names = set(args.frame or [])
    shown = 0
    # Where frames are missing, a line says so, in its place in time (schema.sql, gap).
    gaps = reader.gaps(reader.sources)
    limited = False
    try:
        for f in reader:
            while gaps and gaps[0].end_ns <= f.t_ns:
                print(f"{'':14} -- {gaps.pop(0).describe(first)}")
            d = decoder.decode(f.can_id, f.data, f.is_extended, f.is_remote, f.is_error, f.is_fd)
            if names and d.name not in names:
                continue
            rel = (f.t_ns - first) / 1e9
            body = d.error if d.error else describe(d, colour)
            mark = " REPLAYED" if f.is_replayed else ""
            print(f"{rel:14.6f} {f.source:<13} {d.name or hex(f.can_id):<14} {body}{mark}")
            shown += 1
            if args.limit and shown >= args.limit:
                limited = True
                break
        for g in [] if limited else gaps:  # after the last frame; past --limit, not shown
            print(f"{'':14} -- {g.describe(first)}")
    except BrokenPipeError:
        return 0
    return report_damage("show", reader.damage)


def cmd_plot(args):
    from .plotting import PlotError, collect, plot_signals
    # Where the plot goes is checked before the store is read (minutes for a long pass).
    out = Path(args.output)
    if out.suffix.lower() not in (".png", ".html"):
        return fail(f"plot: {args.output}: give an output ending in .png or .html", 2)
    if not out.parent.is_dir():
        return fail(f"plot: {args.output}: no folder {out.parent} to write it in", 2)
    try:
        reader, _ = open_store(args)
        progress = Progress("plot")
        gaps = reader.gaps(reader.sources)
        series = collect(reader, args.signal, progress=lambda n: progress(f"{n} frames read"), gaps=gaps)
        path = plot_signals(series, args.output, title=args.title or f"pixelrig ground: {Path(args.store).name}",
                            gaps=gaps)
    except (PlotError, Exception) as e:
        return fail(f"plot: {e}", 2)
    samples = ", ".join(f"{k}: {len(v[0])}" for k, v in series.items())
    progress.done(f"wrote {path} ({samples} samples)")
    return report_damage("plot", reader.damage)


def cmd_export(args):
    from .decoding import CsvWriter
    from .logformats import LogFormatError, format_of, open_writer
    try:
        reader, _ = open_store(args)
    except Exception as e:
        return fail(f"export: {e}", 2)
    fmt = args.format or Path(args.output).suffix.lower().lstrip(".")
    folder = Path(args.output).parent
    if not folder.is_dir():
        return fail(f"export: {args.output}: no folder {folder} to write it in", 2)
    try:
        if fmt == "csv":
            writer, put = CsvWriter(args.output), None
            put = writer.on_frame
        else:
            writer = open_writer(args.output, format_of(args.output, args.format))
            put = lambda f: writer.on_message_received(f.to_message())
    except LogFormatError as e:
        return fail(f"export: {e} (or csv)", 2)
    except OSError as e:
        return fail(f"export: {args.output}: cannot write ({e.strerror})", 2)
    total = reader.count()
    progress = Progress("export")
    n = 0
    for f in reader:
        put(f)
        n += 1
        if n % 5000 == 0:
            progress(f"{n} of about {total} frames ({100 * n / max(total, 1):.0f} %)")
    writer.stop()
    progress.done(f"{n} frames written to {args.output}")
    return report_damage("export", reader.damage)


_DAMAGE_SHOWN = 50  # damaged places printed per file: a garbage file gives a bounded report


def cmd_import(args):
    from .logformats import LogFormatError, open_reader
    from .store import StoreWriter
    for path in args.files:  # wrong arguments stop before the store is touched
        if Path(path).is_dir():
            return fail(f"import: {path}: is a directory: give the log files in it", 2)
        if not Path(path).exists():
            return fail(f"import: {path}: no such file", 2)
    total_damage = []
    writer = StoreWriter(args.store, writer="ground import " + " ".join(args.files))
    progress = Progress("import")
    n = 0
    try:
        for path in args.files:
            try:
                reader = open_reader(path, args.format)
            except LogFormatError as e:
                total_damage.append(str(e))
                print(f"import: {e}", file=sys.stderr)
                continue
            if os.path.getsize(path) == 0:   # the wrong file, most likely: say so, never "0 frames, ok"
                total_damage.append(f"{path}: empty file (0 bytes)")
                print(f"import: DAMAGE: {path}: empty file (0 bytes): nothing to import", file=sys.stderr)
                continue
            size = os.path.getsize(path)
            try:
                for msg in reader:
                    writer.on_message_received(msg)
                    n += 1
                    if n % 5000 == 0:
                        pos = reader.file.tell() if hasattr(reader.file, "tell") and reader.file.__class__.__name__ != "_Lines" else None
                        progress(f"{n} frames" + (f" ({100 * pos / size:.0f} % of {Path(path).name})" if pos else ""))
            except Exception as e:  # a reader's own bug: what came before is still committed
                reader.damage.append(f"{path}: reading stopped ({type(e).__name__}: {e}): the rest is not imported")
            total_damage += [str(d) for d in reader.damage]
            for d in reader.damage[:_DAMAGE_SHOWN]:
                print(f"import: DAMAGE: {d}", file=sys.stderr)
            if len(reader.damage) > _DAMAGE_SHOWN:
                print(f"import: DAMAGE: ... and {len(reader.damage) - _DAMAGE_SHOWN} more damaged places in {path}",
                      file=sys.stderr)
    finally:
        writer.stop()
    for d in writer.rejected[:_DAMAGE_SHOWN]:
        total_damage.append(str(d))
        print(f"import: DAMAGE: {d}", file=sys.stderr)
    n -= len(writer.rejected)
    progress.done(f"{n} frames imported into {args.store}")
    if total_damage:
        print(f"import: {len(total_damage)} damaged place(s) skipped; the rest was imported", file=sys.stderr)
    return 1 if total_damage else 0


def cmd_command(args):
    from .links import CanLink, DdsLink, LinkDown, send_until_acked
    from .telecommand import CommandRefused, MissionKey, SequenceCounter, Telecommand
    if not args.dry_run and bool(args.can) == bool(args.dds):
        return fail("command: give --can IFACE or --dds (or --dry-run)", 2)
    if not (args.retry_s > 0 and args.timeout > 0):
        return fail(f"command: --timeout {args.timeout:g} and --retry-s {args.retry_s:g} must be seconds > 0", 2)
    # Everything is checked before anything is sent.
    try:
        Telecommand.build(args.opcode, args.argument, args.value, sequence=0, key_id=args.key_id)
        key = MissionKey.from_file(args.key_file)
        if key.warning:
            print(f"command: warning: {key.warning}", file=sys.stderr)
        counter = SequenceCounter(args.sequence_file or f"{args.key_file}.sequence")
        if args.sequence is not None:
            seq = args.sequence
        else:
            seq = counter.peek() if args.dry_run else counter.next()  # stored before sending
        tc = Telecommand.build(args.opcode, args.argument, args.value, sequence=seq, key_id=args.key_id)
        frames = tc.frames(key)
    except CommandRefused as e:
        print(f"command: REFUSED, nothing sent: {e}", file=sys.stderr)
        return 2
    text = " ".join(f"{i:03x}#{d.hex()}" for i, d in frames)
    print(f"command: {tc.description} sequence {tc.sequence} key {tc.key_id}: {text}", file=sys.stderr)
    if args.dry_run:
        return 0
    try:
        # Over DDS only while a ground link is there to put it on the bus: a command written
        # to the uplink with none would be read by the recorder alone and lost, not queued.
        link = CanLink(args.can) if args.can else DdsLink(domain=args.domain, profile=args.profile,
                                                          timeout=args.link_timeout, require_peer="ground_link")
    except (OSError, ProcessError) as e:
        return fail(f"command: no link, nothing sent: {e}")
    try:
        if args.no_wait:
            link.send(frames)
            print("command: sent", file=sys.stderr)
            return 0
        ack, transmissions = send_until_acked(link, tc, frames, args.timeout, args.retry_s)
    except LinkDown as e:
        return fail(f"command: REFUSED, the ground link went away: {e}", 2)
    finally:
        link.close()
    if transmissions > 1:
        print(f"command: sent {transmissions} times (no TcAck after {args.retry_s:g} s)", file=sys.stderr)
    if ack is None:
        print(f"command: sent; no TcAck for sequence {tc.sequence} within {args.timeout:g} s", file=sys.stderr)
        return 3
    result, text = ack
    print(f"command: {'ACCEPTED' if result == 0 else 'REJECTED'}: {text}")
    return 0 if result == 0 else 1


def cmd_link(args):
    argv = [binaries.program("ground_link"), "--can", args.can]
    for flag, v in (("--latency-ms", args.latency_ms), ("--loss", args.loss), ("--contact", args.contact),
                    ("--seed", args.seed), ("--domain", args.domain), ("--profile", args.profile)):
        if v is not None:
            argv += [flag, str(v)]
    os.execv(argv[0], argv)


def parser():
    from .one_line_parser import OneLineParser
    p = OneLineParser(prog="ground", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="verb", required=True, metavar="VERB")

    r = sub.add_parser("record", help="record DDS and/or CAN into a store",
                       description="Record every frame of the ground link (DDS topics pixelrig/downlink and "
                                   "pixelrig/uplink) and/or CAN interfaces into a store directory, with receive "
                                   "times. Acknowledged frames survive a crash or kill -9. Resumes a store that "
                                   "exists. Ctrl-C stops cleanly.")
    r.add_argument("store", help="store directory (created if missing)")
    r.add_argument("--can", action="append", default=[], metavar="IFACE", help="tap this CAN interface (repeatable)")
    r.add_argument("--dds", action="store_true", help="record the ground link's DDS topics")
    r.add_argument("--roll-size-mb", type=float, help="new part when a part reaches this size (default 1024)")
    r.add_argument("--roll-time-s", type=float, help="new part every so many seconds (default never)")
    r.add_argument("--commit-ms", type=int, help="commit (acknowledge) interval (default 50 ms)")
    r.add_argument("--sync", choices=["normal", "full"], help="full: fsync every commit (power-loss safe)")
    r.add_argument("--duration", type=float, help="stop after so many seconds")
    add_dds(r)
    r.set_defaults(func=cmd_record)

    rp = sub.add_parser("replay", help="replay a store onto CAN and/or DDS",
                        description="Replay frames of a store keeping their spacing scaled by the speed factor, "
                                    "payloads untouched. On a terminal: space pause/resume, n single step, + and - "
                                    "double or halve the speed, q quit; from a pipe, one player command per line "
                                    "(pause, resume, step, seek S, speed X|asap, quit).")
    rp.add_argument("store")
    rp.add_argument("--can", metavar="IFACE", help="replay onto this CAN interface")
    rp.add_argument("--dds", action="store_true", help="replay onto the ground link's DDS topic (marked REPLAYED)")
    rp.add_argument("--dds-topic", choices=["downlink", "uplink"], help="DDS topic (default downlink)")
    add_range(rp)
    rp.add_argument("--seek", metavar="T", help="start at T within the range")
    rp.add_argument("--speed", type=float, default=1.0, help="speed factor 0.1 to 1000 (default 1)")
    rp.add_argument("--asap", action="store_true", help="as fast as possible")
    rp.add_argument("--loop", type=int, default=1, help="times to play the range (0: until stopped)")
    rp.add_argument("--paused", action="store_true", help="start paused")
    rp.add_argument("--dry-run", action="store_true",
                    help="send nowhere: read and pace the store as a replay would (checks it: exit 1 on damage)")
    rp.add_argument("--into-fsw", action="store_true",
                    help="the bus has a live fsw: mark the replay (signed SetParameter replay_input=1 before, =0 after)")
    rp.add_argument("--key-file", help="mission key (for --into-fsw)")
    rp.add_argument("--key-id", type=int, default=0)
    rp.add_argument("--sequence-file", help="telecommand sequence state (default KEY_FILE.sequence)")
    rp.add_argument("--marker-ack-timeout", type=float, default=2.0, help="wait for fsw's TcAck of the marker (s)")
    rp.add_argument("--require-ack", action="store_true", help="do not replay unless fsw accepts the marker")
    add_dds(rp)
    rp.set_defaults(func=cmd_replay)

    s = sub.add_parser("show", help="decoded frames of a store, or the live view",
                       description="Print a store's frames decoded from msgs/pixelrig.dbc with limits marked "
                                   "([Y] yellow, [R] red; coloured on a terminal), or with --live a live view of "
                                   "the latest values and events from a store as it fills, a CAN interface or DDS.")
    s.add_argument("store", nargs="?")
    add_range(s)
    s.add_argument("--frame", action="append", help="only frames of this name (repeatable)")
    s.add_argument("--limit", type=positive_int, help="at most so many frames (1 or more)")
    s.add_argument("--live", action="store_true", help="live view until Ctrl-C")
    s.add_argument("--can", metavar="IFACE", help="live view of a CAN interface")
    s.add_argument("--dds", action="store_true", help="live view of the ground link's DDS topics")
    s.add_argument("--duration", type=float, help="live view: stop after so many seconds")
    s.add_argument("--no-colour", action="store_true")
    add_dds(s)
    s.set_defaults(func=cmd_show)

    pl = sub.add_parser("plot", help="signals over a time range to PNG or HTML",
                        description="Plot signals (Frame.signal) of a store over a time range, with their yellow "
                                    "and red limits; the output's suffix chooses PNG (matplotlib) or HTML (plotly, "
                                    "self-contained).")
    pl.add_argument("store")
    pl.add_argument("signal", nargs="+", help="Frame.signal, e.g. HkPropulsion.fuel_pct")
    pl.add_argument("-o", "--output", required=True, help="out.png or out.html")
    pl.add_argument("--title")
    add_range(pl)
    pl.set_defaults(func=cmd_plot)

    e = sub.add_parser("export", help="a store to CSV, ASC, BLF or candump .log",
                       description="Export a store (or a time range or sources of it) to a decoded CSV (one row "
                                   "per signal: time, source, frame, signal, value, unit, limit) or to a bus log "
                                   "(ASC, BLF, candump .log; see ground/README.md for what each format keeps).")
    e.add_argument("store")
    e.add_argument("-o", "--output", required=True)
    e.add_argument("--format", choices=["csv", "asc", "blf", "log"], help="default: from the output's suffix")
    add_range(e)
    e.set_defaults(func=cmd_export)

    i = sub.add_parser("import", help="ASC, BLF or candump .log files into a store",
                       description="Import bus logs into a store. A damaged or truncated file is imported as far as "
                                   "it can be read; each damaged place is reported and the exit status is 1.")
    i.add_argument("files", nargs="+")
    i.add_argument("--store", required=True)
    i.add_argument("--format", choices=["asc", "blf", "log"], help="default: from each file's suffix")
    i.set_defaults(func=cmd_import)

    c = sub.add_parser("command", help="send a telecommand and show its acceptance",
                       description="Build a telecommand from its definition (msgs/pixelrig.dbc and "
                                   "config/ground/telecommands.yaml), validate its argument, sign it with the "
                                   "mission key, send it over the ground link (--dds) or onto a CAN interface, and "
                                   "show fsw's TcAck. A wrong argument is refused before anything is sent. "
                                   "Examples: command set-mode Safe; command set-parameter replay_input 1; command arm. "
                                   "Exit: 0 accepted, 1 rejected, 2 refused (nothing sent), 3 no TcAck.")
    c.add_argument("opcode", help="no-op, set-mode, set-parameter, arm, fire-enable, disarm, reset-counters, clear-faults")
    c.add_argument("argument", nargs="?", help="set-mode: the mode; set-parameter: the parameter name")
    c.add_argument("value", nargs="?", help="set-parameter: the value")
    c.add_argument("--key-file", required=True, help="mission key file (hex)")
    c.add_argument("--key-id", type=int, default=0, help="TcHeader.key_id (default 0)")
    c.add_argument("--sequence", type=int, help="sequence number (default: the next of the sequence file)")
    c.add_argument("--sequence-file", help="default KEY_FILE.sequence")
    c.add_argument("--can", metavar="IFACE", help="send straight onto this CAN interface")
    c.add_argument("--dds", action="store_true", help="send over the ground link (DDS)")
    c.add_argument("--timeout", type=float, default=5.0, help="wait this long for the TcAck (s)")
    c.add_argument("--no-wait", action="store_true", help="do not wait for the TcAck")
    c.add_argument("--retry-s", type=float, default=2.0,
                   help="send the same command again after this long without a TcAck (s, default 2)")
    c.add_argument("--link-timeout", type=float, default=30.0, help="wait this long for the ground link on DDS (s)")
    c.add_argument("--dry-run", action="store_true", help="build, validate and sign; print the frames; send nothing")
    add_dds(c)
    c.set_defaults(func=cmd_command)

    lk = sub.add_parser("link", help="run the ground link (CAN <-> DDS)",
                        description="Run ground_link: fsw's telemetry and events from the bus onto "
                                    "pixelrig/downlink, telecommands from pixelrig/uplink onto the bus.")
    lk.add_argument("--can", required=True, metavar="IFACE")
    lk.add_argument("--latency-ms", type=float)
    lk.add_argument("--loss", type=float, help="fraction of frames lost, each way")
    lk.add_argument("--contact", metavar="PERIOD:OPEN", help="contact windows in seconds")
    lk.add_argument("--seed", type=int)
    add_dds(lk)
    lk.set_defaults(func=cmd_link)
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except binaries.MissingProgram as e:
        return fail(str(e), 2)
    except argparse.ArgumentTypeError as e:
        return fail(str(e), 2)
    except Exception as e:
        from .store import StoreError
        if isinstance(e, StoreError):  # a path that is not a store (or cannot become one)
            return fail(str(e), 2)
        raise
