// fuzz_parameter_file: fsw's parameter file loader (firmware/fsw/parameters/parameter_file)
// fed arbitrary file contents, against each mission's real parameter table.
//
// Why: the file carries the replay protection (the last accepted telecommand sequence) and
// every tuned parameter across reboots; a damaged or hostile file must be refused (or the
// intact backup used) and must never crash the boot, nor put a value outside its declared
// range into the store.
//
// Input: byte 0 = flags: bits 0-1 the mission (the store is load_config()'s table for
// config/missions/<m>.yaml, read once at start-up), bit 2: the harness appends a correct
// "crc32 xxxxxxxx" line (the fuzzer would otherwise almost never get past the checksum into
// the parser), bit 3: through load_at_boot() with real files (PATH and PATH.bak in one
// temporary directory per process) instead of parse_parameter_file(); byte 1 = where the
// rest is split (at 16 x byte 1) into PATH's and PATH.bak's contents (boot mode; flag
// bits 4-5 say which of the two files exist); the rest = the text.
//
// Asserts (abort on violation):
//   - parse: a file that loads (kOk) holds only known parameters, each finite and inside
//     its range (ParameterStore::check), and its values and state survive a round trip:
//     applied to a store, written by format_parameter_file() and parsed again, the result
//     loads with the same persistent values, the same state and the same propellant book
//     (every pixel of it inside the book, its fuel in [0, 1]);
//   - a file the parser accepts has a crc32 line whose value matches the bytes before it;
//   - boot: the store's values are all in range afterwards; a refusal (kForeign) leaves the
//     defaults and the default state; sequence_lost only when the main file existed and was
//     damaged and the backup unusable; what was loaded is what the file that was used says.
// Exceptions (std::bad_alloc aside) must not escape: the loader reports by status.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "configuration.hpp"
#include "parameter_file.hpp"
#include "parameters.hpp"

namespace fsw = pixelrig::fsw;

namespace {

constexpr const char* kMissions[] = {"cubedealps", "hexsat", "pogsat"};
std::unique_ptr<fsw::ParameterStore> g_stores[3];
std::string g_path;  // PATH; PATH.bak beside it

[[noreturn]] void fail(const char* what, const std::string& detail = "") {
  std::fprintf(stderr, "parameter_file: %s %s\n", what, detail.c_str());
  std::abort();
}

void check_values_in_range(const fsw::ParameterStore& store, const char* what) {
  for (std::size_t i = 0; i < store.size(); ++i) {
    if (store.check(store.decl(i).id, store.value(i)) != fsw::SetResult::kOk) fail(what, store.decl(i).name);
  }
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool is_default(const fsw::ParameterStore& store) {
  for (std::size_t i = 0; i < store.size(); ++i) {
    if (!same_bits(store.value(i), store.decl(i).default_value)) return false;
  }
  return true;
}

// kOk: the crc32 line is the last "crc32 " and matches what precedes it.
void check_crc(const std::string& text) {
  const std::size_t at = text.rfind("crc32 ");
  if (at == std::string::npos) fail("accepted a file without a crc32 line");
  const unsigned long value = std::strtoul(text.c_str() + at + 6, nullptr, 16);
  if (fsw::crc32(text.data(), at) != value) fail("accepted a file whose crc32 does not match");
}

void check_loaded(const fsw::LoadResult& r, const fsw::ParameterStore& store, const char* mission,
                  const std::string& text) {
  check_crc(text);
  for (const auto& [id, v] : r.values) {
    if (store.check(id, v) != fsw::SetResult::kOk) fail("accepted a value the store refuses", std::to_string(id));
  }
  // Round trip: apply, write, read again.
  fsw::ParameterStore applied = store;
  for (const auto& [id, v] : r.values) applied.set(id, v);
  fsw::ParameterSnapshot snapshot;
  fsw::take_snapshot(applied, r.state, snapshot);
  if (r.book.pixels > fsw::PropellantBook::kMaxPixels) fail("accepted a book larger than its capacity");
  for (std::size_t i = 0; i < r.book.pixels; ++i) {
    if (!(r.book.fuel[i] >= 0.0f && r.book.fuel[i] <= 1.0f)) fail("accepted a pixel's fuel outside [0, 1]");
  }
  snapshot.book = r.book;
  static char buffer[131072];  // ParameterPersistence's
  const std::size_t n = fsw::format_parameter_file(snapshot, mission, buffer, sizeof buffer);
  if (n == 0) fail("format_parameter_file: the table and book do not fit 128 KiB");
  const std::string written(buffer, n);
  const fsw::LoadResult again = fsw::parse_parameter_file(written, mission, store);
  if (again.status != fsw::LoadStatus::kOk) fail("fsw cannot read back what it wrote:", again.detail);
  if (again.state != r.state) fail("the state changed in the round trip");
  if (!again.book.same_as(r.book)) fail("the propellant book changed in the round trip");
  std::map<std::uint16_t, double> expected, got;
  for (std::size_t i = 0; i < snapshot.count; ++i) expected[snapshot.ids[i]] = snapshot.values[i];
  for (const auto& [id, v] : again.values) got[id] = v;
  if (expected.size() != got.size()) fail("the round trip lost or added parameters");
  for (const auto& [id, v] : expected) {
    if (!same_bits(got[id], v)) fail("a value changed in the round trip", std::to_string(id));
  }
}

std::string with_crc(std::string text) {
  char line[32];
  std::snprintf(line, sizeof line, "crc32 %08x\n", static_cast<unsigned>(fsw::crc32(text.data(), text.size())));
  return text + line;
}

void write_or_remove(const std::string& path, const std::string* text) {
  if (text == nullptr) {
    ::unlink(path.c_str());
    return;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text->data(), static_cast<std::streamsize>(text->size()));
  if (!out) fail("cannot write the temporary file", path);
}

void boot(const std::string& main, const std::string& backup, unsigned presence, const fsw::ParameterStore& table,
          const char* mission) {
  write_or_remove(g_path, (presence & 1u) != 0 ? &main : nullptr);
  write_or_remove(g_path + ".bak", (presence & 2u) != 0 ? &backup : nullptr);
  fsw::ParameterStore store = table;
  fsw::PersistentState state;
  state.tc_sequence = 12345;  // load_at_boot starts from the defaults itself
  fsw::PropellantBook book;
  book.pixels = 7;  // load_at_boot clears it itself
  const fsw::BootLoad b = fsw::load_at_boot(g_path, mission, store, state, &book);
  check_values_in_range(store, "boot left a value outside its range:");
  if (!b.refusal.empty()) {
    if (state != fsw::PersistentState{}) fail("a refused file changed the state");
    if (book.pixels != 0) fail("a refused file left a book");
    if (!is_default(store)) fail("a refused file changed a parameter");
    return;
  }
  if (b.sequence_lost && (b.main == fsw::LoadStatus::kMissing || b.main == fsw::LoadStatus::kOk ||
                          b.backup == fsw::LoadStatus::kOk)) {
    fail("sequence_lost without a damaged main file and an unusable backup");
  }
  // What was loaded is what the file used says.
  const std::string* used = b.main == fsw::LoadStatus::kOk ? &main : (b.backup == fsw::LoadStatus::kOk ? &backup : nullptr);
  if (used == nullptr) {
    if (state != fsw::PersistentState{} || !is_default(store)) fail("nothing loaded, yet the defaults changed");
    if (book.pixels != 0) fail("nothing loaded, yet a book");
    return;
  }
  const fsw::LoadResult r = fsw::parse_parameter_file(*used, mission, table);
  if (r.status != fsw::LoadStatus::kOk) fail("boot used a file the parser refuses");
  if (state != r.state) fail("boot's state is not the file's");
  if (!book.same_as(r.book)) fail("boot's propellant book is not the file's");
  fsw::ParameterStore expected = table;
  for (const auto& [id, v] : r.values) expected.set(id, v);
  for (std::size_t i = 0; i < store.size(); ++i) {
    if (!same_bits(store.value(i), expected.value(i))) fail("boot's values are not the file's");
  }
}

// The temporary files go when the fuzzer exits (not after a crash: they are then evidence).
void remove_files() {
  for (const std::string& p : {g_path, g_path + ".bak", g_path + ".tmp"}) ::unlink(p.c_str());
  ::rmdir(g_path.substr(0, g_path.rfind('/')).c_str());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  for (std::size_t i = 0; i < 3; ++i) {
    fsw::CommandLine cl;
    cl.mission = kMissions[i];
    cl.config_path = std::string(PIXELRIG_CONFIG_DIR) + "/missions/" + kMissions[i] + ".yaml";
    try {
      g_stores[i] = std::make_unique<fsw::ParameterStore>(fsw::load_config(cl).parameters);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "parameter_file: cannot load %s: %s\n", cl.config_path.c_str(), e.what());
      std::abort();
    }
  }
  char dir[] = "/tmp/fuzz_parameter_file.XXXXXX";
  if (::mkdtemp(dir) == nullptr) fail("mkdtemp failed");
  g_path = std::string(dir) + "/parameters.txt";
  std::atexit(remove_files);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const unsigned flags = data[0];
  const std::size_t mission_index = (flags & 3u) % 3;
  const char* mission = kMissions[mission_index];
  const fsw::ParameterStore& store = *g_stores[mission_index];
  const bool fix_crc = (flags & 4u) != 0;
  std::string text(reinterpret_cast<const char*>(data) + 2, size - 2);
  try {
    if ((flags & 8u) == 0) {
      if (fix_crc) text = with_crc(text);
      const fsw::LoadResult r = fsw::parse_parameter_file(text, mission, store);
      if (r.status == fsw::LoadStatus::kOk) check_loaded(r, store, mission, text);
    } else {
      const std::size_t split = std::min<std::size_t>(data[1] * 16u, text.size());
      std::string main = text.substr(0, split), backup = text.substr(split);
      if (fix_crc) {
        main = with_crc(main);
        backup = with_crc(backup);
      }
      boot(main, backup, (flags >> 4) & 3u, store, mission);
    }
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    fail("an exception escaped the loader:", e.what());
  }
  return 0;
}
