#!/usr/bin/env python3
"""Generate pixelrig's checked C++ message layer from msgs/pixelrig.dbc.

cantools' C generator (run beside this at build time) gives the bit-exact pack/unpack of
raw signal values. It does not check physical values: encoding NaN or an out-of-range
value would be wrapped or undefined. This generator emits, from the same DBC:

  pixelrig_messages.hpp  one struct of physical values per frame (units in the field
                         comments), with pack()/unpack() that reject non-finite and
                         out-of-range values and wrong lengths instead of wrapping;
  pixelrig_catalog.hpp   a table of every frame (id, name, length, signals with unit and
                         range) with value-array pack/unpack, for generic tools;
  pixelrig_messages.cpp  the implementation over cantools' functions.

It also refuses a DBC whose declared ranges do not fit the signals' bit widths, are
reversed (minimum above maximum) or not finite (1e400 reads as infinity), whose scale is 0
or not finite, whose identifiers are not 11-bit, or whose frames are longer than 8 bytes,
so a bad edit of the bus definition fails the build rather than the bus. Each refusal
names the frame and the signal.

Usage: generate_cpp.py DBC OUTPUT_DIR
"""
import math
import sys
from pathlib import Path

import cantools
from cantools.database.can.c_source import camel_to_snake_case

DB_NAME = "pixelrig"


class DbcError(Exception):
    pass


FLOAT32_MAX = 3.4028234663852886e38


def check_scaling(m, s):
    """Scale, offset and range usable at all: the generated checks compare against them and
    divide by the scale, so a reversed range would refuse every value and a zero scale
    or an infinite bound would not even generate."""
    where = f"{m.name}.{s.name}"
    if not (math.isfinite(s.scale) and s.scale != 0):
        raise DbcError(f"{where}: scale {s.scale} must be finite and not 0")
    if not math.isfinite(s.offset):
        raise DbcError(f"{where}: offset {s.offset} must be finite")
    if s.minimum is None or s.maximum is None:
        raise DbcError(f"{where}: no [min|max] range declared")
    for name, bound in (("minimum", s.minimum), ("maximum", s.maximum)):
        if not math.isfinite(bound):
            raise DbcError(f"{where}: {name} {bound} must be finite")
    if s.minimum > s.maximum:
        raise DbcError(f"{where}: range [{s.minimum}|{s.maximum}] is reversed (minimum above maximum)")
    if s.is_float and s.length == 32:
        for bound in (s.minimum, s.maximum):
            if abs((bound - s.offset) / s.scale) > FLOAT32_MAX:
                raise DbcError(f"{where}: range bound {bound} does not fit a 32-bit float")


def check(db):
    for m in db.messages:
        if m.is_extended_frame or m.frame_id > 0x7FF:
            raise DbcError(f"{m.name}: frame id {m.frame_id:#x} is not an 11-bit identifier")
        if m.length > 8:
            raise DbcError(f"{m.name}: length {m.length} exceeds classic CAN's 8 bytes")
        for s in m.signals:
            check_scaling(m, s)
            if s.is_float:
                continue
            if s.is_signed:
                lo, hi = -(2 ** (s.length - 1)), 2 ** (s.length - 1) - 1
            else:
                lo, hi = 0, 2 ** s.length - 1
            for bound in (s.minimum, s.maximum):
                raw = round((bound - s.offset) / s.scale)
                if not lo <= raw <= hi:
                    raise DbcError(
                        f"{m.name}.{s.name}: range bound {bound} {s.unit or ''} needs raw "
                        f"{raw}, outside the {s.length}-bit {'signed' if s.is_signed else 'unsigned'} "
                        f"raw range [{lo}, {hi}]")
                # unpack() accepts the bound's raw value and decodes it as raw * scale +
                # offset (the same IEEE operations as the generated C): that must land inside
                # [min, max], or pack() refuses what unpack() accepted (65535 * 0.0001 is
                # 6.5535000000000005, above a bound of 6.5535; found by fuzz_msgs_codec).
                decoded = raw * s.scale + s.offset
                if not s.minimum <= decoded <= s.maximum:
                    raise DbcError(
                        f"{m.name}.{s.name}: range bound {bound} {s.unit or ''} decodes from raw {raw} "
                        f"as {decoded!r}, outside [{s.minimum}|{s.maximum}]: give a bound that is a "
                        f"whole number of steps in floating point (one step inside)")


def struct_name(m):
    return m.name  # DBC names are already CamelCase


def c_prefix(m):
    return f"{DB_NAME}_{camel_to_snake_case(m.name)}"


def field(s):
    return camel_to_snake_case(s.name)


def cpp_double(x):
    r = repr(float(x))
    return r if ("e" in r or "." in r or "inf" in r or "nan" in r) else r + ".0"


def c_string(text):
    return '"' + (text or "").replace("\\", "\\\\").replace('"', '\\"').replace("\n", " ") + '"'


def header_messages(db):
    out = [
        "// Generated from msgs/pixelrig.dbc by msgs/codegen/generate_cpp.py. Do not edit.",
        "#pragma once",
        "",
        "#include <cstddef>",
        "#include <cstdint>",
        "",
        '#include "pixelrig_codec_status.hpp"',
        "",
        "namespace pixelrig::msgs {",
        "",
    ]
    for m in db.messages:
        comment = (m.comment or "").replace("\n", " ")
        out.append(f"// {m.name} (frame {m.frame_id:#05x}, {m.length} bytes, sent by {', '.join(m.senders)}): {comment}")
        out.append(f"struct {struct_name(m)} {{")
        out.append(f"  static constexpr std::uint32_t frame_id = {m.frame_id:#05x}u;")
        out.append(f"  static constexpr std::uint8_t length = {m.length}u;")
        out.append(f'  static constexpr const char* name = "{m.name}";')
        for s in m.signals:
            unit = f"[{s.unit}] " if s.unit else ""
            note = (s.comment or "").replace("\n", " ")
            out.append(f"  double {field(s)} = 0.0;  //!< {unit}range [{s.minimum:g}, {s.maximum:g}]. {note}".rstrip())
        out.append("")
        out.append("  // Packs into data[0..length): rejects non-finite and out-of-range values.")
        out.append("  CodecResult pack(std::uint8_t* data) const noexcept;")
        out.append("  // Unpacks a frame payload: rejects a wrong length and raw values outside the range.")
        out.append("  CodecResult unpack(const std::uint8_t* data, std::size_t size) noexcept;")
        out.append("};")
        out.append("")
    out.append("}  // namespace pixelrig::msgs")
    return "\n".join(out) + "\n"


def source(db):
    out = [
        "// Generated from msgs/pixelrig.dbc by msgs/codegen/generate_cpp.py. Do not edit.",
        '#include "pixelrig_messages.hpp"',
        '#include "pixelrig_catalog.hpp"',
        "",
        "#include <cmath>",
        "",
        'extern "C" {',
        '#include "pixelrig.h"',
        "}",
        "",
        "namespace pixelrig::msgs {",
        "",
    ]
    for m in db.messages:
        p = c_prefix(m)
        out.append(f"CodecResult {struct_name(m)}::pack(std::uint8_t* data) const noexcept {{")
        out.append(f"  {p}_t raw{{}};")
        for i, s in enumerate(m.signals):
            f = field(s)
            out.append(f"  if (!std::isfinite({f})) return {{CodecStatus::not_finite, {i}}};")
            out.append(f"  if (!{p}_{f}_is_in_phys_range({f})) return {{CodecStatus::out_of_range, {i}}};")
            out.append(f"  raw.{f} = {p}_{f}_encode({f});")
            out.append(f"  if (!{p}_{f}_is_in_range(raw.{f})) return {{CodecStatus::out_of_range, {i}}};")
        out.append(f"  if ({p}_pack(data, &raw, length) != static_cast<int>(length)) return {{CodecStatus::wrong_length, -1}};")
        out.append("  return {CodecStatus::ok, -1};")
        out.append("}")
        out.append("")
        out.append(f"CodecResult {struct_name(m)}::unpack(const std::uint8_t* data, std::size_t size) noexcept {{")
        out.append("  if (size != length) return {CodecStatus::wrong_length, -1};")
        out.append(f"  {p}_t raw{{}};")
        out.append(f"  if ({p}_unpack(&raw, data, size) != 0) return {{CodecStatus::wrong_length, -1}};")
        for i, s in enumerate(m.signals):
            f = field(s)
            out.append(f"  if (!{p}_{f}_is_in_range(raw.{f})) return {{CodecStatus::out_of_range, {i}}};")
        for s in m.signals:
            f = field(s)
            out.append(f"  {f} = {p}_{f}_decode(raw.{f});")
        out.append("  return {CodecStatus::ok, -1};")
        out.append("}")
        out.append("")

    # Catalog: signals table and value-array adaptors.
    for m in db.messages:
        sn = struct_name(m)
        out.append(f"static const SignalInfo k{sn}Signals[] = {{")
        for s in m.signals:
            out.append(
                f"  {{{c_string(s.name)}, {c_string(s.unit)}, {cpp_double(s.minimum)}, {cpp_double(s.maximum)}, "
                f"{cpp_double(s.scale)}, {cpp_double(s.offset)}, {str(bool(s.is_float)).lower()}}},")
        out.append("};")
        out.append(f"static CodecResult pack_{sn}(const double* v, std::uint8_t* data) noexcept {{")
        out.append(f"  {sn} m;")
        for i, s in enumerate(m.signals):
            out.append(f"  m.{field(s)} = v[{i}];")
        out.append("  return m.pack(data);")
        out.append("}")
        out.append(f"static CodecResult unpack_{sn}(const std::uint8_t* data, std::size_t size, double* v) noexcept {{")
        out.append(f"  {sn} m;")
        out.append("  const CodecResult r = m.unpack(data, size);")
        out.append("  if (!r) return r;")
        for i, s in enumerate(m.signals):
            out.append(f"  v[{i}] = m.{field(s)};")
        out.append("  return r;")
        out.append("}")
        out.append("")
    out.append("static const MessageInfo kMessages[] = {")
    for m in db.messages:
        sn = struct_name(m)
        out.append(f"  {{{m.frame_id:#05x}u, \"{m.name}\", {m.length}u, {len(m.signals)}u, k{sn}Signals, &pack_{sn}, &unpack_{sn}}},")
    out.append("};")
    out.append("")
    out.append("const MessageInfo* messages_begin() noexcept { return kMessages; }")
    out.append("const MessageInfo* messages_end() noexcept { return kMessages + sizeof(kMessages) / sizeof(kMessages[0]); }")
    out.append("")
    out.append("}  // namespace pixelrig::msgs")
    return "\n".join(out) + "\n"


def header_catalog(db):
    max_signals = max(len(m.signals) for m in db.messages)
    return f"""// Generated from msgs/pixelrig.dbc by msgs/codegen/generate_cpp.py. Do not edit.
// The table of every frame on the pixelrig bus, for tools that handle frames generically.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pixelrig_codec_status.hpp"

namespace pixelrig::msgs {{

constexpr std::size_t kMessageCount = {len(db.messages)}u;
constexpr std::size_t kMaxSignalsPerMessage = {max_signals}u;

struct SignalInfo {{
  const char* name;
  const char* unit;
  double minimum;  // physical range, in unit
  double maximum;
  double scale;    // physical = raw * scale + offset
  double offset;
  bool is_float;   // IEEE float on the wire instead of a scaled integer
}};

struct MessageInfo {{
  std::uint32_t frame_id;
  const char* name;
  std::uint8_t length;
  std::uint8_t signal_count;
  const SignalInfo* signals;
  // values[i] is signal i, in the DBC's order; the same checks as the typed pack/unpack.
  CodecResult (*pack)(const double* values, std::uint8_t* data) noexcept;
  CodecResult (*unpack)(const std::uint8_t* data, std::size_t size, double* values) noexcept;
}};

const MessageInfo* messages_begin() noexcept;
const MessageInfo* messages_end() noexcept;

}}  // namespace pixelrig::msgs
"""


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    dbc, outdir = Path(argv[1]), Path(argv[2])
    try:
        db = cantools.database.load_file(str(dbc), strict=True)
        check(db)
    except (DbcError, cantools.database.UnsupportedDatabaseFormatError, ValueError) as e:
        print(f"{dbc}: {e}", file=sys.stderr)
        return 1
    outdir.mkdir(parents=True, exist_ok=True)
    files = {
        "pixelrig_messages.hpp": header_messages(db),
        "pixelrig_catalog.hpp": header_catalog(db),
        "pixelrig_messages.cpp": source(db),
    }
    for name, text in files.items():
        path = outdir / name
        if not path.exists() or path.read_text() != text:  # keep timestamps: no needless rebuilds
            path.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
