#!/usr/bin/env python3
"""Seeds for fuzz_parameter_file (tests/fuzz/targets/parameter_file): parameter files as
fsw writes them (parameter_file.cpp's format_parameter_file: header comment, format,
mission, tc_sequence, hall_deorbit, the persistent params at %.17g, HexSat's propellant
book, end, crc32) for every mission, through the parser and through load_at_boot with a
backup; format 1 as fsw wrote it before the book; plus damaged ones: truncated, another
mission's, a foreign file, bad values, unknown ids, content after end, bad book lines.

Input format (see the harness): [flags][split][text]; flags bits 0-1 mission index
(cubedealps, hexsat, pogsat), bit 2 the harness appends the crc32 line, bit 3 boot mode
(PATH = text[:16*split], PATH.bak = the rest; bits 4-5: which of the two exist).
Run with the project's venv (PyYAML): .venv/bin/python tests/fuzz/corpus/make_parameter_file_seeds.py
"""
import zlib
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[3]
OUT = Path(__file__).resolve().parent / "parameter_file"
MISSIONS = ["cubedealps", "hexsat", "pogsat"]
HEADER = "# pixelrig fsw parameter file: written by fsw, checked by its crc32; do not edit\n"
PARSE, FIX_CRC, BOOT, MAIN, BACKUP = 0, 4, 8, 16, 32


def table():
    return yaml.safe_load((ROOT / "config" / "fsw" / "parameters.yaml").read_text())["parameters"]


# HexSat's book: 1088 pixels at s = 0.55 m; pixel 3 half full, 7 spent and failed.
BOOK = "book 1088 2\npixel 3 0.5 0\npixel 7 0 1\n"


def body(mission, sequence=0, deorbit=0, values=None, extra="", book=None, version=2):
    params = [p for p in table() if p.get("persistent")]
    lines = [HEADER, f"format {version}\nmission {mission}\ntc_sequence {sequence}\nhall_deorbit {deorbit}\n"]
    for p in params:
        v = (values or {}).get(p["name"], p["default"])
        lines.append("param %u %s %.17g\n" % (p["id"], p["name"], float(v)))
    if book is None:
        book = BOOK if mission == "hexsat" and version == 2 else ""
    lines.append(book)
    lines.append(f"end {len(params)}\n{extra}")
    return "".join(lines)


def signed(text):
    return text + "crc32 %08x\n" % zlib.crc32(text.encode())


def aligned(text):
    """text signed, padded first with a comment line (inside the CRC) to a multiple of 16
    bytes, so that the boot split can end PATH exactly at its crc32 line."""
    for k in range(16):
        padded = text.replace("format 2\n", "#" + "." * k + "\nformat 2\n", 1)
        if len(signed(padded)) % 16 == 0:
            return signed(padded)
    raise AssertionError("no padding found")


def seed(flags, mission, text, split=0):
    return bytes([flags | MISSIONS.index(mission), split]) + text.encode()


def main():
    OUT.mkdir(exist_ok=True)
    for old in OUT.iterdir():
        old.unlink()
    t = table()
    maxima = {p["name"]: p.get("max", 1) for p in t}  # bool: 0..1 implied
    minima = {p["name"]: p.get("min", 0) for p in t}
    seeds = {}
    for m in MISSIONS:
        seeds[f"{m}-defaults"] = seed(PARSE, m, signed(body(m)))
        seeds[f"{m}-maxima-sequence"] = seed(PARSE, m, signed(body(m, 61234567, 1 if m == "pogsat" else 0, maxima)))
    pad = aligned(body("hexsat", 99, 0, minima))
    seeds["boot-main-and-backup"] = seed(BOOT | MAIN | BACKUP, "hexsat", pad + signed(body("hexsat", 98)),
                                         split=len(pad) // 16)
    seeds["boot-damaged-main-backup-used"] = seed(
        BOOT | MAIN | BACKUP, "hexsat", pad.replace("tc_sequence 99", "tc_sequence 97") + signed(body("hexsat", 98)),
        split=len(pad) // 16)
    seeds["boot-backup-only"] = seed(BOOT | BACKUP, "pogsat", signed(body("pogsat", 7)), split=0)
    seeds["boot-foreign-main"] = seed(BOOT | MAIN | BACKUP, "cubedealps",
                                      (ROOT / "config" / "missions" / "cubedealps.yaml").read_text()[:1024], split=32)
    seeds["boot-other-missions-backup"] = seed(BOOT | MAIN | BACKUP, "cubedealps", signed(body("pogsat")), split=0)
    seeds["truncated"] = seed(PARSE, "cubedealps", signed(body("cubedealps"))[:-5])
    seeds["other-mission"] = seed(PARSE, "hexsat", signed(body("pogsat")))
    seeds["format-line-only"] = seed(FIX_CRC, "pogsat", "format 2\nmission pogsat\ntc_sequence 1\nhall_deorbit 0\nend 0\n")
    seeds["format-1-before-the-book"] = seed(PARSE, "hexsat", signed(body("hexsat", 12, version=1)))
    seeds["book-pixel-outside"] = seed(FIX_CRC, "hexsat", body("hexsat", book="book 10 1\npixel 10 0.5 0\n"))
    seeds["book-fuel-above-full"] = seed(FIX_CRC, "hexsat", body("hexsat", book="book 10 1\npixel 2 1.5 0\n"))
    seeds["book-pixel-twice"] = seed(FIX_CRC, "hexsat", body("hexsat", book="book 10 2\npixel 2 0.5 0\npixel 2 0 1\n"))
    seeds["book-count-short"] = seed(FIX_CRC, "hexsat", body("hexsat", book="book 10 3\npixel 2 0.5 0\n"))
    seeds["book-too-large"] = seed(FIX_CRC, "hexsat", body("hexsat", book="book 5000 0\n"))
    first = next(p for p in t if p.get("persistent"))
    seeds["value-out-of-range"] = seed(FIX_CRC, "cubedealps", body("cubedealps", values={first["name"]: first.get("max", 1) * 2 + 1}))
    seeds["value-nan"] = seed(FIX_CRC, "cubedealps", body("cubedealps").replace(
        "%.17g\n" % float(first["default"]), "nan\n", 1))
    seeds["value-hex-float"] = seed(FIX_CRC, "cubedealps", body("cubedealps").replace(
        "%.17g\n" % float(first["default"]), "0x1.4p+2\n", 1))
    seeds["unknown-id"] = seed(FIX_CRC, "hexsat", body("hexsat").replace("end ", "param 999 nothing 1\nend ", 1))
    seeds["after-end"] = seed(FIX_CRC, "hexsat", body("hexsat", extra="tc_sequence 5\n"))
    seeds["negative-sequence"] = seed(FIX_CRC, "pogsat", body("pogsat").replace("tc_sequence 0", "tc_sequence -1"))
    seeds["end-count-wrong"] = seed(FIX_CRC, "pogsat", body("pogsat").replace("end ", "end 1", 1))
    for name, data in seeds.items():
        assert len(data) < 4096, name
        (OUT / name).write_bytes(data)


if __name__ == "__main__":
    main()
