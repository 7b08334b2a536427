// parameters unit tests: the table loader's checks (and default_from), the store's
// validated set, the file format's round trip, every corruption falling back to defaults
// with the sequence from the backup, the atomic write, and the cycle's hand-off to the
// service thread without waiting or allocating.
#include "parameter_file.hpp"
#include "parameters.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "heap_guard.hpp"

namespace fsw = pixelrig::fsw;

namespace {

const char* kTable = R"(
parameters:
  - {id: 1, name: sn_firing, type: float, unit: "-", min: 0.5, max: 100, default: 5.0,
     default_from: faraday_cup.sn_firing, persistent: true, description: firing threshold}
  - {id: 2, name: count_max, type: int, unit: "", min: 0, max: 10, default: 3, persistent: true,
     description: an int}
  - {id: 3, name: flag, type: bool, unit: "", default: 0, persistent: true, description: a bool}
  - {id: 65535, name: replay_input, type: bool, unit: "", default: 0, persistent: false,
     description: replay marker}
)";

std::vector<fsw::ParameterDecl> table(const char* mission_yaml = "faraday_cup: {sn_firing: 7.5}") {
  return fsw::load_table(YAML::Load(kTable), YAML::Load(mission_yaml), "parameters.yaml");
}

std::string temp_dir() {
  char tmpl[] = "/tmp/fsw-params-XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? d : "/tmp";
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const std::string& p, const std::string& text) { std::ofstream(p) << text; }

//! body with its crc32 line (valid checksums over whatever the body holds).
std::string with_checksum(std::string body) {
  char line[32];
  std::snprintf(line, sizeof line, "crc32 %08x\n", fsw::crc32(body.data(), body.size()));
  return body + line;
}

std::string error_of(const char* yaml, const char* mission = "{}") {
  try {
    fsw::load_table(YAML::Load(yaml), YAML::Load(mission), "t.yaml");
  } catch (const fsw::ParameterError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ParametersTable, LoadsWithDefaultFromTheMissionFile) {
  const auto t = table();
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].default_value, 7.5);  // from faraday_cup.sn_firing
  EXPECT_EQ(t[0].default_from, "faraday_cup.sn_firing");
  EXPECT_EQ(table("{}")[0].default_value, 5.0);  // the mission has no such field
  EXPECT_EQ(t[2].max, 1.0);
  EXPECT_FALSE(t[3].persistent);
}

TEST(ParametersTable, ErrorsNameTheField) {
  EXPECT_NE(error_of("parameters: [{id: 1, name: a, type: float, unit: s, min: 0, max: 1, default: 2, "
                     "persistent: true, description: x}]")
                .find("t.yaml: parameters.a.default: 2 is outside [0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of("parameters: [{id: 1, name: a, type: double, unit: s, min: 0, max: 1, default: 0, "
                     "persistent: true, description: x}]")
                .find("parameters.a.type: must be float, int or bool"),
            std::string::npos);
  EXPECT_NE(error_of("parameters: [{id: 1, name: a, type: float, unit: s, min: 0, max: 1, default: 0, "
                     "persistent: true, description: x}, {id: 1, name: b, type: float, unit: s, min: 0, "
                     "max: 1, default: 0, persistent: true, description: x}]")
                .find("parameters.b.id: id 1 is used twice"),
            std::string::npos);
  EXPECT_NE(error_of("parameters: [{id: 1, name: a, type: float, unit: s, min: 0, max: 1, default: 0, "
                     "default_from: x.y, persistent: true, description: d}]",
                     "x: {y: 9}")
                .find("(from x.y) is outside"),
            std::string::npos);
  EXPECT_NE(error_of("parameters: [{id: 1, name: a, type: int, unit: s, min: 0, max: 1, default: 0.5, "
                     "persistent: true, description: d}]")
                .find("must be an integer"),
            std::string::npos);
  EXPECT_NE(error_of("params: []").find("parameters: must be a list"), std::string::npos);
}

TEST(ParametersStore, SetValidatesAndCountsGenerations) {
  fsw::ParameterStore s(table());
  EXPECT_EQ(s.value(s.bind("sn_firing")), 7.5);
  EXPECT_THROW(s.bind("no_such"), fsw::ParameterError);
  const std::uint32_t g = s.generation();
  EXPECT_EQ(s.set(1, 3.0), fsw::SetResult::kOk);
  EXPECT_EQ(s.generation(), g + 1);
  EXPECT_EQ(s.set(1, 0.1), fsw::SetResult::kOutOfRange);
  EXPECT_EQ(s.set(1, std::nan("")), fsw::SetResult::kNotFinite);
  EXPECT_EQ(s.set(2, 2.5), fsw::SetResult::kNotIntegral);
  EXPECT_EQ(s.set(3, 2.0), fsw::SetResult::kOutOfRange);
  EXPECT_EQ(s.set(9, 1.0), fsw::SetResult::kUnknownId);
  EXPECT_EQ(s.generation(), g + 1);
  EXPECT_EQ(s.value(0), 3.0);
  pixelrig::testing::HeapGuard guard;
  for (int i = 0; i < 100; ++i) s.set(2, i % 10);
  EXPECT_EQ(guard.allocations(), 0u);
}

TEST(ParametersFile, RoundTripsExactly) {
  fsw::ParameterStore s(table());
  s.set(1, 0.1 + 0.2 + 0.5);
  s.set(2, 9);
  s.set(65535, 1);  // not persistent: not written
  fsw::PersistentState st{4000000123u, true};
  fsw::ParameterSnapshot snap;
  fsw::take_snapshot(s, st, snap);
  EXPECT_EQ(snap.count, 3u);
  char buf[4096];
  const std::size_t n = fsw::format_parameter_file(snap, "pogsat", buf, sizeof buf);
  ASSERT_GT(n, 0u);
  const std::string text(buf, n);
  EXPECT_EQ(text.find("replay_input"), std::string::npos);
  fsw::ParameterStore fresh(table());
  const fsw::LoadResult r = fsw::parse_parameter_file(text, "pogsat", fresh);
  ASSERT_EQ(r.status, fsw::LoadStatus::kOk) << r.detail;
  EXPECT_EQ(r.state, st);
  ASSERT_EQ(r.values.size(), 3u);
  EXPECT_EQ(r.values[0].second, 0.1 + 0.2 + 0.5);  // bit-exact
  EXPECT_EQ(fsw::format_parameter_file(snap, "pogsat", buf, 40), 0u);  // too small: refused
  // CRC-32 check value of the standard: "123456789" -> cbf43926.
  EXPECT_EQ(fsw::crc32("123456789", 9), 0xCBF43926u);
}

// Every kind of damage gives a named status, never an exception; load_at_boot then uses
// the defaults and takes the sequence from the backup.
TEST(ParametersFile, CorruptionFallsBackToDefaultsAndTheBackupSequence) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/fsw.params";
  fsw::ParameterStore s(table());
  s.set(1, 2.0);
  fsw::PersistentState st{777u, false};
  fsw::ParameterSnapshot snap;
  fsw::take_snapshot(s, st, snap);
  char buf[4096];
  const std::string good(buf, fsw::format_parameter_file(snap, "cubedealps", buf, sizeof buf));

  struct Case {
    std::string text;
    fsw::LoadStatus status;
  };
  std::string flipped = good;
  flipped[good.find("2\n")] = '3';
  const std::vector<Case> cases = {
      {good.substr(0, good.size() / 2), fsw::LoadStatus::kBadChecksum},           // truncated
      {good.substr(0, good.size() - 3), fsw::LoadStatus::kBadChecksum},           // crc line cut
      {flipped, fsw::LoadStatus::kBadChecksum},                                   // one byte changed
      {"", fsw::LoadStatus::kBadChecksum},                                        // empty
      {good.substr(0, 90) + std::string(3000, '\x7f'), fsw::LoadStatus::kBadChecksum},  // garbage
      {std::string(3000, '\x7f'), fsw::LoadStatus::kForeign},                    // not ours at all
  };
  for (const Case& c : cases) {
    fsw::ParameterStore fresh(table());
    EXPECT_EQ(fsw::parse_parameter_file(c.text, "cubedealps", fresh).status, c.status);
  }
  // Valid checksums over bad content.
  const auto with_crc = with_checksum;
  fsw::ParameterStore fresh(table());
  EXPECT_EQ(fsw::parse_parameter_file(good, "pogsat", fresh).status, fsw::LoadStatus::kWrongMission);
  EXPECT_EQ(fsw::parse_parameter_file(with_crc("format 3\nmission cubedealps\n"), "cubedealps", fresh).status,
            fsw::LoadStatus::kBadHeader);
  EXPECT_EQ(fsw::parse_parameter_file(with_crc("format 1\nmission cubedealps\ntc_sequence 1\nhall_deorbit 0\n"
                                               "param 1 sn_firing 500\nend 1\n"),
                                      "cubedealps", fresh)
                .status,
            fsw::LoadStatus::kParameterMismatch);
  EXPECT_EQ(fsw::parse_parameter_file(with_crc("format 1\nmission cubedealps\ntc_sequence 1\nhall_deorbit 0\n"
                                               "param 99 other 1\nend 1\n"),
                                      "cubedealps", fresh)
                .status,
            fsw::LoadStatus::kParameterMismatch);
  EXPECT_EQ(fsw::parse_parameter_file(with_crc("format 1\nmission cubedealps\ntc_sequence 1\nhall_deorbit 0\n"
                                               "param 1 sn_firing 2\nend 2\n"),
                                      "cubedealps", fresh)
                .status,
            fsw::LoadStatus::kMalformed);
  EXPECT_EQ(fsw::parse_parameter_file(with_crc("format 1\nmission cubedealps\ntc_sequence x\n"), "cubedealps",
                                      fresh)
                .status,
            fsw::LoadStatus::kMalformed);

  // Boot: a good main file.
  ASSERT_EQ(fsw::write_file_atomically(path, good.data(), good.size()), 0);
  ASSERT_EQ(fsw::write_file_atomically(path + ".bak", good.data(), good.size()), 0);
  fsw::PersistentState boot_state;
  fsw::ParameterStore boot(table());
  fsw::BootLoad b = fsw::load_at_boot(path, "cubedealps", boot, boot_state);
  EXPECT_EQ(b.main, fsw::LoadStatus::kOk);
  EXPECT_EQ(b.loaded, 3u);  // the persistent ones: sn_firing, count_max, flag
  EXPECT_EQ(boot.value(0), 2.0);
  EXPECT_EQ(boot_state.tc_sequence, 777u);
  // Corrupt main: parameters and sequence from the backup.
  spit(path, good.substr(0, 20));
  b = fsw::load_at_boot(path, "cubedealps", boot, boot_state);
  EXPECT_EQ(b.main, fsw::LoadStatus::kBadChecksum);
  EXPECT_TRUE(b.loaded_from_backup);
  EXPECT_TRUE(b.sequence_from_backup);
  EXPECT_FALSE(b.sequence_lost);
  EXPECT_EQ(boot.value(0), 2.0);  // the backup's, not the default 7.5
  EXPECT_EQ(boot_state.tc_sequence, 777u);
  // Both corrupt: defaults and the sequence lost (reported as critical by the caller).
  spit(path + ".bak", good.substr(0, 60) + "garbage");
  b = fsw::load_at_boot(path, "cubedealps", boot, boot_state);
  EXPECT_TRUE(b.sequence_lost);
  EXPECT_EQ(boot.value(0), 7.5);  // default
  EXPECT_EQ(boot_state.tc_sequence, 0u);
  // First boot: nothing at all.
  std::remove(path.c_str());
  std::remove((path + ".bak").c_str());
  b = fsw::load_at_boot(path, "cubedealps", boot, boot_state);
  EXPECT_EQ(b.main, fsw::LoadStatus::kMissing);
  EXPECT_FALSE(b.sequence_lost);
}

// Probe 3: a corrupt main file and an intact backup with a tuned sn_firing. Boot takes the
// backup, and the first write after boot leaves the backup's content as it was (it used to
// put the defaults over both files). A missing main file with a backup is the same.
TEST(ParametersFile, AnIntactBackupIsLoadedAndNeverReplacedByDefaults) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/fsw.params";
  fsw::ParameterStore tuned(table());
  ASSERT_EQ(tuned.set(1, 7.25), fsw::SetResult::kOk);
  fsw::ParameterSnapshot snap;
  fsw::take_snapshot(tuned, fsw::PersistentState{4321u, false}, snap);
  char buf[4096];
  const std::string good(buf, fsw::format_parameter_file(snap, "cubedealps", buf, sizeof buf));
  for (const bool main_missing : {false, true}) {
    SCOPED_TRACE(main_missing ? "main missing" : "main corrupt");
    spit(path + ".bak", good);
    if (main_missing) {
      std::remove(path.c_str());
    } else {
      spit(path, good.substr(0, good.size() - 12));
    }
    fsw::ParameterStore store(table());
    fsw::PersistentState state;
    const fsw::BootLoad b = fsw::load_at_boot(path, "cubedealps", store, state);
    EXPECT_TRUE(b.loaded_from_backup);
    EXPECT_EQ(b.loaded, 3u);
    EXPECT_EQ(store.value(0), 7.25);
    EXPECT_EQ(state.tc_sequence, 4321u);
    fsw::EventQueue events;
    fsw::ParameterPersistence p(store, state, path, "cubedealps", events);
    p.run(fsw::CycleContext{});
    ASSERT_TRUE(p.service());
    EXPECT_EQ(slurp(path + ".bak"), good);
    EXPECT_EQ(slurp(path), good);  // the main file repaired from it
  }
}

// Probe 3: --params-file naming some other file (a mission YAML) is refused and the file is
// left as it was; so is a foreign PATH.bak. A damaged parameter file is not foreign.
TEST(ParametersFile, AFileThatIsNotAParameterFileIsRefusedAndKept) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/pogsat.yaml";
  const std::string yaml = "# POGSat mission\nmission: pogsat\norbit: {altitude_m: 500000}\n";
  spit(path, yaml);
  fsw::ParameterStore store(table());
  fsw::PersistentState state;
  const fsw::BootLoad b = fsw::load_at_boot(path, "cubedealps", store, state);
  EXPECT_EQ(b.main, fsw::LoadStatus::kForeign);
  EXPECT_NE(b.refusal.find(path + " exists and is not a parameter file"), std::string::npos) << b.refusal;
  EXPECT_EQ(fsw::foreign_parameter_file(path, "cubedealps"), b.refusal);
  EXPECT_EQ(slurp(path), yaml);
  EXPECT_EQ(store.value(0), 7.5);

  const std::string params = dir + "/fsw.params";
  spit(params + ".bak", yaml);
  EXPECT_NE(fsw::foreign_parameter_file(params, "cubedealps").find(params + ".bak exists"), std::string::npos);
  EXPECT_EQ(fsw::load_at_boot(params, "cubedealps", store, state).main, fsw::LoadStatus::kForeign);
  std::remove((params + ".bak").c_str());
  for (const char* damaged :
       {"", "# pixelrig fsw par", "format 1\nmission cube", "# pixelrig fsw parameter file\x7f"}) {
    spit(params, damaged);
    EXPECT_EQ(fsw::foreign_parameter_file(params, "cubedealps"), "") << damaged;
  }
  EXPECT_EQ(fsw::foreign_parameter_file(dir + "/absent", "cubedealps"), "");

  // Another mission's intact file (pogsat fsw given cubedealps' file) is not ours to replace;
  // its damaged copy carries no mission we could trust, so it is damage as above.
  // The snapshot's names point into the store's table: the store must outlive it (a
  // temporary here was a use after free, found by the sanitize preset).
  const fsw::ParameterStore other_store(table());
  fsw::ParameterSnapshot snap;
  fsw::take_snapshot(other_store, fsw::PersistentState{9u, false}, snap);
  char buf[4096];
  const std::string other(buf, fsw::format_parameter_file(snap, "cubedealps", buf, sizeof buf));
  spit(params, other);
  EXPECT_EQ(fsw::foreign_parameter_file(params, "cubedealps"), "");
  const std::string refusal = fsw::foreign_parameter_file(params, "pogsat");
  EXPECT_EQ(refusal, params + " is an intact parameter file of another mission (file of mission 'cubedealps', "
                              "this is pogsat); refusing to overwrite it");
  EXPECT_EQ(fsw::load_at_boot(params, "pogsat", store, state).main, fsw::LoadStatus::kForeign);
  EXPECT_EQ(slurp(params), other);
  spit(params, other.substr(0, other.size() - 4));
  EXPECT_EQ(fsw::foreign_parameter_file(params, "pogsat"), "");
}

TEST(ParametersFile, AtomicWriteReplacesAndReportsErrors) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/p";
  ASSERT_EQ(fsw::write_file_atomically(path, "one\n", 4), 0);
  ASSERT_EQ(fsw::write_file_atomically(path, "two\n", 4), 0);
  EXPECT_EQ(slurp(path), "two\n");
  EXPECT_NE(access((path + ".tmp").c_str(), F_OK), 0);  // no temp left behind
  EXPECT_NE(fsw::write_file_atomically("/nonexistent-dir/p", "x", 1), 0);
}

// The cycle hands over without waiting (try_lock) or allocating; the service thread writes
// and the file loads back; a failing path is reported as an event once.
TEST(ParametersPersistence, CycleHandsOverServiceThreadWrites) {
  const std::string dir = temp_dir();
  fsw::ParameterStore s(table());
  fsw::PersistentState st{};
  fsw::EventQueue events;
  fsw::ParameterPersistence p(s, st, dir + "/fsw.params", "hexsat", events);
  fsw::CycleContext ctx{};
  p.run(ctx);  // the initial state is handed over too
  EXPECT_TRUE(p.service());
  EXPECT_FALSE(p.service());
  s.set(2, 5);
  st.tc_sequence = 42;
  {
    pixelrig::testing::HeapGuard guard;
    p.run(ctx);
    p.run(ctx);  // unchanged since: nothing new
    EXPECT_EQ(guard.allocations(), 0u);
  }
  std::thread service([&] { p.service(); });
  service.join();
  EXPECT_EQ(p.writes(), 2u);
  fsw::ParameterStore again(table());
  const fsw::LoadResult r = fsw::read_parameter_file(dir + "/fsw.params", "hexsat", again);
  ASSERT_EQ(r.status, fsw::LoadStatus::kOk) << r.detail;
  EXPECT_EQ(r.state.tc_sequence, 42u);
  EXPECT_EQ(fsw::read_parameter_file(dir + "/fsw.params.bak", "hexsat", again).status, fsw::LoadStatus::kOk);

  fsw::ParameterPersistence broken(s, st, "/nonexistent-dir/fsw.params", "hexsat", events);
  broken.run(ctx);
  broken.service();
  EXPECT_EQ(broken.failures(), 1u);
  broken.run(ctx);
  fsw::Event e;
  bool reported = false;
  while (events.pop(e)) reported |= e.id == fsw::EventId::kParametersWriteFailed;
  EXPECT_TRUE(reported);
}

namespace {
//! A book of n pixels: pixel 3 half full, 7 empty and failed, n - 1 a third, the rest full.
fsw::PropellantBook sample_book(std::uint16_t n) {
  fsw::PropellantBook b;
  b.pixels = n;
  b.fuel.fill(1.0f);
  b.fuel[3] = 0.5f;
  b.fuel[7] = 0.0f;
  b.failed[7] = true;
  b.fuel[n - 1] = 1.0f / 3.0f;
  return b;
}

std::string formatted(const fsw::ParameterSnapshot& snap, std::vector<char>& buf) {
  const std::size_t n = fsw::format_parameter_file(snap, "hexsat", buf.data(), buf.size());
  return std::string(buf.data(), n);
}
}  // namespace

// The propellant book (format 2): only pixels not full and healthy are written, every
// value comes back bit-exact, and a format 1 file (no book) still loads.
TEST(ParametersFile, ThePropellantBookRoundTripsAndFormat1StillLoads) {
  fsw::ParameterStore s(table());
  fsw::ParameterSnapshot snap;
  fsw::take_snapshot(s, fsw::PersistentState{7u, false}, snap);
  snap.book = sample_book(1088);
  std::vector<char> buf(8192);
  const std::string text = formatted(snap, buf);
  ASSERT_FALSE(text.empty());
  EXPECT_NE(text.find("format 2\n"), std::string::npos);
  EXPECT_NE(text.find("book 1088 3\n"), std::string::npos);
  EXPECT_NE(text.find("pixel 7 0 1\n"), std::string::npos);
  fsw::ParameterStore fresh(table());
  const fsw::LoadResult r = fsw::parse_parameter_file(text, "hexsat", fresh);
  ASSERT_EQ(r.status, fsw::LoadStatus::kOk) << r.detail;
  EXPECT_TRUE(r.book.same_as(snap.book));
  EXPECT_EQ(r.book.fuel[1087], 1.0f / 3.0f);  // bit-exact through %.9g
  EXPECT_TRUE(r.book.failed[7]);
  EXPECT_FALSE(r.book.failed[3]);
  EXPECT_EQ(r.book.partial(), 3u);
  // No DuPS: no book line at all.
  snap.book = fsw::PropellantBook{};
  EXPECT_EQ(formatted(snap, buf).find("book"), std::string::npos);
  // A file of format 1, as fsw wrote before the book: loads, with no book.
  const std::string old = with_checksum("format 1\nmission hexsat\ntc_sequence 9\nhall_deorbit 0\nend 0\n");
  const fsw::LoadResult o = fsw::parse_parameter_file(old, "hexsat", fresh);
  ASSERT_EQ(o.status, fsw::LoadStatus::kOk) << o.detail;
  EXPECT_EQ(o.state.tc_sequence, 9u);
  EXPECT_EQ(o.book.pixels, 0u);
}

TEST(ParametersFile, AFullBookOfPartialPixelsFitsTheWriterBuffer) {
  // The writer's buffer (ParameterPersistence, 128 kB) holds the largest book: every one of
  // 4096 pixels partial, at the longest value.
  fsw::ParameterStore s(table());
  fsw::ParameterSnapshot snap;
  fsw::take_snapshot(s, fsw::PersistentState{}, snap);
  snap.book.pixels = static_cast<std::uint16_t>(fsw::PropellantBook::kMaxPixels);
  snap.book.fuel.fill(0.123456791f);
  snap.book.failed.set();
  std::vector<char> buf(131072);
  const std::string text = formatted(snap, buf);
  ASSERT_FALSE(text.empty());
  EXPECT_GT(text.size(), 90000u);
  fsw::ParameterStore fresh(table());
  const fsw::LoadResult r = fsw::parse_parameter_file(text, "hexsat", fresh);
  ASSERT_EQ(r.status, fsw::LoadStatus::kOk) << r.detail;
  EXPECT_TRUE(r.book.same_as(snap.book));
}

TEST(ParametersFile, ABadBookLineIsMalformedAndNamed) {
  fsw::ParameterStore fresh(table());
  const std::string head = "format 2\nmission hexsat\ntc_sequence 1\nhall_deorbit 0\n";
  const std::pair<const char*, const char*> cases[] = {
      {"book 10 1\npixel 10 0.5 0\n", "pixel line 'pixel 10 0.5 0'"},     // not a pixel of the book
      {"book 10 1\npixel 2 1.5 0\n", "pixel line 'pixel 2 1.5 0'"},       // fuel above full
      {"book 10 1\npixel 2 -0 2\n", "pixel line 'pixel 2 -0 2'"},         // failed not 0/1
      {"book 10 2\npixel 2 0.5 0\npixel 2 0.5 0\n", "pixel line 'pixel 2 0.5 0'"},  // twice
      {"pixel 2 0.5 0\n", "pixel line 'pixel 2 0.5 0'"},                  // before any book
      {"book 10 2\npixel 2 0.5 0\n", "announces 2 pixel lines, 1 follow"},
      {"book 0 0\n", "book line 'book 0 0'"},
      {"book 5000 0\n", "book line 'book 5000 0'"},
      {"book 10 0\nbook 10 0\n", "book line 'book 10 0'"},               // two books
  };
  for (const auto& [body, named] : cases) {
    const fsw::LoadResult r = fsw::parse_parameter_file(with_checksum(head + body + "end 0\n"), "hexsat", fresh);
    EXPECT_EQ(r.status, fsw::LoadStatus::kMalformed) << body;
    EXPECT_NE(r.detail.find(named), std::string::npos) << body << " -> " << r.detail;
  }
}

namespace {
struct Book final : fsw::BookSource {
  void write_book(fsw::PropellantBook& out) const noexcept override {
    ++takes;
    out = book;
  }
  fsw::PropellantBook book = sample_book(100);
  mutable int takes = 0;
};
}  // namespace

// The book changes every firing cycle: it is taken every interval of cycle time only, and
// written when it changed; load_at_boot gives it back.
TEST(ParametersPersistence, TheBookIsTakenEveryIntervalAndWrittenWhenChanged) {
  const std::string dir = temp_dir();
  fsw::ParameterStore s(table());
  fsw::PersistentState st{};
  fsw::EventQueue events;
  fsw::ParameterPersistence p(s, st, dir + "/fsw.params", "hexsat", events);
  Book source;
  p.keep_book(source, 10.0, fsw::PropellantBook{});
  fsw::CycleContext ctx{};
  p.run(ctx);
  EXPECT_EQ(source.takes, 1);
  EXPECT_TRUE(p.service());
  source.book.fuel[5] = 0.25f;
  for (int k = 1; k < 100; ++k) {  // 9.9 s at 10 Hz: not yet
    ctx.time_s = 0.1 * k;
    p.run(ctx);
  }
  EXPECT_EQ(source.takes, 1);
  EXPECT_FALSE(p.service());
  ctx.time_s = 10.0;
  {
    pixelrig::testing::HeapGuard guard;
    p.run(ctx);
    EXPECT_EQ(guard.allocations(), 0u);
  }
  EXPECT_EQ(source.takes, 2);
  EXPECT_TRUE(p.service());
  ctx.time_s = 20.0;  // taken again, unchanged: nothing written
  p.run(ctx);
  EXPECT_EQ(source.takes, 3);
  EXPECT_FALSE(p.service());
  EXPECT_EQ(p.writes(), 2u);
  // Shutdown: the book of this instant, not of the last interval.
  source.book.fuel[6] = 0.5f;
  p.take_book();
  p.run(ctx);
  EXPECT_TRUE(p.service());
  EXPECT_EQ(p.writes(), 3u);
  fsw::ParameterStore again(table());
  fsw::PersistentState loaded_state;
  fsw::PropellantBook loaded;
  const fsw::BootLoad b = fsw::load_at_boot(dir + "/fsw.params", "hexsat", again, loaded_state, &loaded);
  ASSERT_EQ(b.main, fsw::LoadStatus::kOk) << b.detail;
  EXPECT_TRUE(loaded.same_as(source.book));
  EXPECT_EQ(loaded.fuel[5], 0.25f);
  EXPECT_EQ(loaded.fuel[6], 0.5f);
  // Started from the book on disk, an unchanged book is not written again.
  fsw::ParameterPersistence restarted(s, st, dir + "/fsw.params", "hexsat", events);
  restarted.keep_book(source, 10.0, loaded);
  ctx.time_s = 0.0;
  restarted.run(ctx);   // the first hand-over of a boot always goes (the state with it)
  EXPECT_TRUE(restarted.service());
  ctx.time_s = 10.0;
  restarted.run(ctx);
  EXPECT_FALSE(restarted.service());
}
