// The C++ store: what is written reads back in time order across parts; a restart resumes
// the last part; rolling by size starts new parts; limits are evaluated on the way in; the
// drop counter is committed with the frames; older schema versions are read, newer refused;
// a link frame is stored once however often its writer sends it, and gaps are recorded.
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "store.hpp"

using pixelrig::ground::Record;
using pixelrig::ground::StoreCursor;
using pixelrig::ground::StoreOptions;
using pixelrig::ground::StoreWriter;

namespace {

std::string fresh_dir(const char* name) {
  std::string dir = testing::TempDir() + "/ground_store_" + name + "_" + std::to_string(getpid());
  std::system(("rm -rf '" + dir + "'").c_str());
  return dir;
}

Record frame(std::int64_t t_ns, std::uint32_t id, std::uint8_t first_byte, std::uint16_t source = 0) {
  Record r;
  r.t_ns = t_ns;
  r.can_id = id;
  r.dlc = 8;
  r.size = 8;
  r.data = {first_byte, 1, 2, 3, 4, 5, 6, 7};
  r.source = source;
  return r;
}

long long count(const std::string& part, const char* sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(part.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr);
  long long n = -1;
  if (sqlite3_step(stmt) == SQLITE_ROW) n = sqlite3_column_int64(stmt, 0);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return n;
}

}  // namespace

TEST(Store, WritesAndReadsBackInTimeOrder) {
  const std::string dir = fresh_dir("order");
  std::string error;
  {
    StoreWriter w;
    ASSERT_TRUE(w.open({dir, 0, 0, false, "test", ""}, error)) << error;
    const auto a = w.add_source("vcan0");
    const auto b = w.add_source("dds:downlink");
    const Record batch[] = {frame(3000, 0x100, 3, a), frame(1000, 0x100, 1, b), frame(2000, 0x101, 2, a)};
    ASSERT_TRUE(w.write(batch, 3, error)) << error;
    EXPECT_EQ(w.frames_written(), 3u);
    EXPECT_EQ(w.last_frame_id(), 3);
  }
  StoreCursor c;
  ASSERT_TRUE(c.open(dir, error)) << error;
  EXPECT_EQ(c.first_ns(), 1000);
  EXPECT_EQ(c.last_ns(), 3000);
  ASSERT_TRUE(c.start(INT64_MIN, INT64_MAX, {}, error)) << error;
  Record r;
  std::vector<int> order;
  while (c.next(r, error)) order.push_back(r.data[0]);
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3}));
  ASSERT_TRUE(c.start(INT64_MIN, INT64_MAX, {"vcan0"}, error));
  order.clear();
  while (c.next(r, error)) order.push_back(r.data[0]);
  EXPECT_EQ(order, (std::vector<int>{2, 3}));
  EXPECT_FALSE(c.start(INT64_MIN, INT64_MAX, {"can7"}, error));
  EXPECT_NE(error.find("no source 'can7'"), std::string::npos);
}

TEST(Store, RestartResumesTheLastPart) {
  const std::string dir = fresh_dir("resume");
  std::string error;
  for (int run = 0; run < 2; ++run) {
    StoreWriter w;
    ASSERT_TRUE(w.open({dir, 0, 0, false, "run " + std::to_string(run), ""}, error)) << error;
    const auto s = w.add_source("vcan0");
    const Record r = frame(1000 + run, 0x100, static_cast<std::uint8_t>(run), s);
    ASSERT_TRUE(w.write(&r, 1, error)) << error;
    EXPECT_EQ(w.part_index(), 1);
  }
  const auto parts = pixelrig::ground::store_parts(dir);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(count(parts[0], "SELECT count(*) FROM frame"), 2);
  EXPECT_EQ(count(parts[0], "SELECT count(*) FROM session"), 2);
  EXPECT_EQ(count(parts[0], "SELECT count(*) FROM source"), 1);
}

TEST(Store, RollsBySize) {
  const std::string dir = fresh_dir("roll");
  std::string error;
  StoreWriter w;
  ASSERT_TRUE(w.open({dir, 64 * 1024, 0, false, "roll", ""}, error)) << error;
  const auto s = w.add_source("vcan0");
  std::vector<Record> batch;
  for (int i = 0; i < 500; ++i) batch.push_back(frame(i, 0x100, static_cast<std::uint8_t>(i), s));
  for (int k = 0; k < 40; ++k) ASSERT_TRUE(w.write(batch.data(), batch.size(), error)) << error;
  w.close();
  const auto parts = pixelrig::ground::store_parts(dir);
  EXPECT_GE(parts.size(), 3u);
  long long total = 0;
  for (const auto& p : parts) total += count(p, "SELECT count(*) FROM frame");
  EXPECT_EQ(total, 20000);
}

TEST(Store, LimitsAreFlaggedOnTheWayIn) {
  const std::string dir = fresh_dir("limits");
  std::string error;
  StoreWriter w;
  ASSERT_TRUE(w.open({dir, 0, 0, false, "limits", ""}, error)) << error;
  const auto s = w.add_source("vcan0");
  // HkPropulsion (0x303): fuel_pct 10 bits at 0.1 %: raw 50 = 5 % (red: below 10 %).
  Record r = frame(1, 0x303, 50, s);
  r.data = {50, 0, 0, 0, 0, 0, 0, 0};
  // Unknown frame: not decodable.
  Record u = frame(2, 0x7AB, 0, s);
  const Record batch[] = {r, u};
  ASSERT_TRUE(w.write(batch, 2, error)) << error;
  w.close();
  const auto part = pixelrig::ground::store_parts(dir).at(0);
  EXPECT_EQ(count(part, "SELECT limit_level FROM frame WHERE id = 1"), 2);
  EXPECT_EQ(count(part, "SELECT limit_level FROM frame WHERE id = 2"), -1);
  EXPECT_EQ(count(part, "SELECT count(*) FROM limit_violation WHERE frame = 1 AND signal = 'HkPropulsion.fuel_pct' AND level = 2"), 1);
}

TEST(Store, NotAStoreIsRefusedClearly) {
  const std::string dir = fresh_dir("foreign");
  std::system(("mkdir -p '" + dir + "' && echo 'hello' > '" + dir + "/part-000001.sqlite'").c_str());
  StoreCursor c;
  std::string error;
  EXPECT_FALSE(c.open(dir, error));
  EXPECT_NE(error.find("no readable part"), std::string::npos) << error;
}

namespace {

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void run_sql(const std::string& part, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(part.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr), SQLITE_OK);
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  EXPECT_EQ(rc, SQLITE_OK) << (message != nullptr ? message : "");
  sqlite3_free(message);
  sqlite3_close(db);
}

// A part as a version-1 writer left it (schema_v1.sql is that schema, frozen), with one frame.
void write_version_1_part(const std::string& dir) {
  std::system(("mkdir -p '" + dir + "'").c_str());
  run_sql(dir + "/part-000001.sqlite",
          text_of(std::string(PIXELRIG_SOURCE_DIR) + "/ground/store/test/schema_v1.sql") +
              "INSERT INTO source(id, name) VALUES (1, 'vcan0');"
              "INSERT INTO session(started_ns, writer, first_frame) VALUES (1, 'version 1', 1);"
              "INSERT INTO frame(t_ns, source, can_id, flags, dlc, data, limit_level) "
              "VALUES (500, 1, 256, 0, 8, x'0901020304050607', -1);");
}

}  // namespace

TEST(Store, DropCounterIsCommittedWithTheFrames) {
  const std::string dir = fresh_dir("dropped");
  std::string error;
  StoreWriter w;
  ASSERT_TRUE(w.open({dir, 0, 0, false, "dropped", ""}, error)) << error;
  const auto s = w.add_source("vcan0");
  const std::string part = w.part_path();
  const Record r = frame(1, 0x100, 1, s);
  ASSERT_TRUE(w.write(&r, 1, 5, error)) << error;
  // Read by another connection while the writer is open: committed, as after a kill -9.
  EXPECT_EQ(count(part, "SELECT ingest_dropped FROM session"), 5);
  EXPECT_EQ(count(part, "SELECT count(*) FROM frame"), 1);
  ASSERT_TRUE(w.write(nullptr, 0, 7, error)) << error;  // only the counter grew
  EXPECT_EQ(count(part, "SELECT ingest_dropped FROM session"), 7);
  EXPECT_EQ(w.last_frame_id(), 1);
  ASSERT_TRUE(w.write(&r, 1, error)) << error;  // no count given: it stays
  EXPECT_EQ(count(part, "SELECT ingest_dropped FROM session"), 7);
  EXPECT_EQ(w.ingest_dropped(), 7u);
}

TEST(Store, DropCounterOfARolledPartCountsItsOwnSession) {
  const std::string dir = fresh_dir("dropped_roll");
  std::string error;
  StoreWriter w;
  ASSERT_TRUE(w.open({dir, 1, 0, false, "dropped roll", ""}, error)) << error;  // roll after every 4th batch
  const auto s = w.add_source("vcan0");
  const Record r = frame(1, 0x100, 1, s);
  std::uint64_t dropped = 0;
  for (int k = 0; k < 8; ++k) ASSERT_TRUE(w.write(&r, 1, dropped += 3, error)) << error;
  w.close();
  const auto parts = pixelrig::ground::store_parts(dir);
  ASSERT_GE(parts.size(), 2u);
  long long total = 0;
  for (const auto& p : parts) total += count(p, "SELECT sum(ingest_dropped) FROM session");
  EXPECT_EQ(total, 24);
}

TEST(Store, LastFrameIdIsTheFrameNotItsLimitViolation) {
  const std::string dir = fresh_dir("last_id");
  std::string error;
  StoreWriter w;
  ASSERT_TRUE(w.open({dir, 0, 0, false, "last id", ""}, error)) << error;
  const auto s = w.add_source("vcan0");
  Record red = frame(1, 0x303, 50, s);  // HkPropulsion fuel 5 %: one violation row
  red.data = {50, 0, 0, 0, 0, 0, 0, 0};
  const Record batch[] = {frame(1, 0x100, 1, s), frame(2, 0x100, 2, s), red};
  ASSERT_TRUE(w.write(batch, 3, error)) << error;
  EXPECT_EQ(w.last_frame_id(), 3);
}

TEST(Store, AVersion1PartIsReadButNotResumed) {
  const std::string dir = fresh_dir("v1");
  write_version_1_part(dir);
  std::string error;
  {
    StoreWriter w;
    ASSERT_TRUE(w.open({dir, 0, 0, false, "version 2", ""}, error)) << error;
    EXPECT_EQ(w.part_index(), 2);  // the old part is left as it is
    const auto s = w.add_source("vcan0");
    const Record r = frame(1000, 0x100, 2, s);
    ASSERT_TRUE(w.write(&r, 1, 4, error)) << error;
  }
  const auto parts = pixelrig::ground::store_parts(dir);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(count(parts[0], "PRAGMA user_version"), 1);
  EXPECT_EQ(count(parts[0], "SELECT count(*) FROM frame"), 1);
  EXPECT_EQ(count(parts[1], "PRAGMA user_version"), 3);
  EXPECT_EQ(count(parts[1], "SELECT ingest_dropped FROM session"), 4);
  StoreCursor c;
  ASSERT_TRUE(c.open(dir, error)) << error;
  ASSERT_TRUE(c.start(INT64_MIN, INT64_MAX, {}, error)) << error;
  Record r;
  std::vector<int> order;
  while (c.next(r, error)) order.push_back(r.data[0]);
  EXPECT_EQ(order, (std::vector<int>{9, 2}));
}

TEST(Store, ANewerSchemaVersionIsRefusedNamingTheFile) {
  const std::string dir = fresh_dir("v4");
  std::string error;
  {
    StoreWriter w;
    ASSERT_TRUE(w.open({dir, 0, 0, false, "today", ""}, error)) << error;
    const auto s = w.add_source("vcan0");
    const Record r = frame(1, 0x100, 1, s);
    ASSERT_TRUE(w.write(&r, 1, error)) << error;
  }
  const std::string part = pixelrig::ground::store_parts(dir).at(0);
  run_sql(part, "PRAGMA user_version = 4");
  StoreCursor c;
  EXPECT_FALSE(c.open(dir, error));
  EXPECT_NE(error.find(part + ": store schema version 4, this program reads versions 1 to 3"), std::string::npos)
      << error;
  StoreWriter w;  // not resumed either: a new part beside it
  ASSERT_TRUE(w.open({dir, 0, 0, false, "today", ""}, error)) << error;
  EXPECT_EQ(w.part_index(), 2);
}

namespace {

// Frames of a part that a lookup by id still finds, with a plausible time: what a reader
// around damage must give, no fewer.
long long readable_by_id(const std::string& part, long long max_id) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(part.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  long long n = 0;
  for (long long id = 1; id <= max_id; ++id) {
    sqlite3_stmt* stmt = nullptr;
    sqlite3_prepare_v2(db, "SELECT t_ns FROM frame WHERE id = ?", -1, &stmt, nullptr);
    sqlite3_bind_int64(stmt, 1, id);
    if (sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_type(stmt, 0) == SQLITE_INTEGER &&
        sqlite3_column_int64(stmt, 0) != 0) {
      ++n;
    }
    sqlite3_finalize(stmt);
  }
  sqlite3_close(db);
  return n;
}

}  // namespace

// Three pages of garbage in the middle of a part: the cursor (what ground_player replays)
// reads every row outside them, and says which frames are lost and how many.
TEST(Store, DamagedPagesLoseOnlyTheirRowsAndAreReported) {
  const std::string dir = fresh_dir("damaged");
  const long long n = 20000;
  {
    StoreWriter w;
    std::string error;
    ASSERT_TRUE(w.open({dir, 0, 0, false, "test", ""}, error)) << error;
    const std::uint16_t s = w.add_source("vcan0");
    std::vector<Record> batch;
    for (long long i = 0; i < n; ++i) batch.push_back(frame(1000000 + i * 1000, 0x302, static_cast<std::uint8_t>(i), s));
    ASSERT_TRUE(w.write(batch.data(), batch.size(), error)) << error;
    w.close();
  }
  const std::string part = dir + "/part-000001.sqlite";
  {
    std::fstream f(part, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(0, std::ios::end);
    const long long size = f.tellg();
    f.seekp((size / 3) / 4096 * 4096);
    std::string garbage(3 * 4096, '\0');
    unsigned state = 12345;
    for (char& c : garbage) c = static_cast<char>((state = state * 1103515245u + 12345u) >> 16);
    f.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  const long long readable = readable_by_id(part, n);
  ASSERT_LT(readable, n);
  StoreCursor c;
  std::string error;
  ASSERT_TRUE(c.open(dir, error)) << error;
  ASSERT_TRUE(c.start(INT64_MIN, INT64_MAX, {}, error)) << error;
  Record r;
  long long got = 0;
  std::vector<bool> seen(n, false);
  while (c.next(r, error)) {
    const long long i = (r.t_ns - 1000000) / 1000;
    ASSERT_TRUE(i >= 0 && i < n) << r.t_ns;
    EXPECT_FALSE(seen[i]) << "frame " << i << " twice";
    seen[i] = true;
    ++got;
  }
  EXPECT_EQ(got, readable);
  long long lost = 0;
  bool named = false;
  for (const auto& d : c.damage()) {
    if (d.first_id > 0) {
      EXPECT_GE(d.rows_lost, 0) << d.describe(1000000);
      lost += d.rows_lost;
      named = named || d.describe(1000000).find(part + ": frames ") == 0;
    }
  }
  EXPECT_EQ(lost, n - readable);
  EXPECT_TRUE(named);
}

namespace {

Record link_frame(std::int64_t t_ns, std::uint64_t sequence, std::uint8_t writer, std::uint16_t source) {
  Record r = frame(t_ns, 0x101, static_cast<std::uint8_t>(sequence), source);
  r.link_writer.fill(0);
  r.link_writer[0] = writer;
  r.link_sequence = sequence;
  return r;
}

std::vector<Record> link_frames(std::uint64_t first, std::uint64_t last, std::uint8_t writer, std::uint16_t source) {
  std::vector<Record> out;
  for (std::uint64_t q = first; q <= last; ++q) out.push_back(link_frame(1000 * static_cast<std::int64_t>(q), q, writer, source));
  return out;
}

}  // namespace

// A recorder started again after kill -9 is sent the writer's history (frames 1..60 of
// which it stored 1..40 before): it stores 41..60 once, and no gap, since none is missing.
TEST(StoreLink, AWritersHistorySentAgainIsStoredOnce) {
  const std::string dir = fresh_dir("link_history");
  std::string error;
  {
    StoreWriter w;
    ASSERT_TRUE(w.open({dir, 0, 0, false, "first", ""}, error)) << error;
    const auto s = w.add_source("dds:downlink");
    const auto batch = link_frames(1, 40, 7, s);
    ASSERT_TRUE(w.write(batch.data(), batch.size(), error)) << error;
  }  // as after kill -9: the commit is what counts, nothing is done at close
  StoreWriter w;
  ASSERT_TRUE(w.open({dir, 0, 0, false, "again", ""}, error)) << error;
  const auto s = w.add_source("dds:downlink");
  const auto history = link_frames(1, 60, 7, s);
  ASSERT_TRUE(w.write(history.data(), 25, error)) << error;  // in two batches: 1..25, 26..60
  ASSERT_TRUE(w.write(history.data() + 25, history.size() - 25, error)) << error;
  EXPECT_EQ(w.duplicates_skipped(), 40u);
  EXPECT_EQ(w.frames_written(), 20u);
  EXPECT_EQ(w.gaps_recorded(), 0u);
  w.close();
  const std::string part = pixelrig::ground::store_parts(dir).at(0);
  EXPECT_EQ(count(part, "SELECT count(*) FROM frame"), 60);
  EXPECT_EQ(count(part, "SELECT count(DISTINCT t_ns) FROM frame"), 60);
  EXPECT_EQ(count(part, "SELECT count(*) FROM gap"), 0);
  EXPECT_EQ(count(part, "SELECT sequence FROM link_position"), 60);
}

// Another writer (a second link, or the player) has its own sequence: its frames are not
// taken for duplicates of the first writer's.
TEST(StoreLink, EachWriterHasItsOwnSequence) {
  const std::string dir = fresh_dir("link_writers");
  std::string error;
  StoreWriter w;
  ASSERT_TRUE(w.open({dir, 0, 0, false, "two writers", ""}, error)) << error;
  const auto s = w.add_source("dds:downlink");
  auto batch = link_frames(1, 10, 1, s);
  const auto other = link_frames(1, 10, 2, s);
  batch.insert(batch.end(), other.begin(), other.end());
  ASSERT_TRUE(w.write(batch.data(), batch.size(), error)) << error;
  EXPECT_EQ(w.frames_written(), 20u);
  EXPECT_EQ(w.duplicates_skipped(), 0u);
  w.close();
  EXPECT_EQ(count(pixelrig::ground::store_parts(dir).at(0), "SELECT count(*) FROM link_position"), 2);
}

// A reliable DDS reader hands a writer's frames over in order but stamps each when it
// arrived: frame 2, lost once and sent again, arrives after frame 3. The store keeps the
// writer's order in time too (its readers and the player go by time), and its gap edges.
TEST(StoreLink, AFrameSentAgainKeepsItsPlaceInTime) {
  const std::string dir = fresh_dir("link_order");
  std::string error;
  StoreWriter w;
  ASSERT_TRUE(w.open({dir, 0, 0, false, "order", ""}, error)) << error;
  const auto s = w.add_source("dds:downlink");
  const Record batch[] = {link_frame(1000, 1, 1, s), link_frame(3000, 2, 1, s), link_frame(2000, 3, 1, s),
                          link_frame(2500, 5, 1, s), link_frame(900, 1, 2, s)};
  ASSERT_TRUE(w.write(batch, 5, error)) << error;
  w.close();
  const std::string part = pixelrig::ground::store_parts(dir).at(0);
  EXPECT_EQ(count(part, "SELECT t_ns FROM frame WHERE id = 3"), 3000);  // not before frame 2
  EXPECT_EQ(count(part, "SELECT t_ns FROM frame WHERE id = 4"), 3000);
  EXPECT_EQ(count(part, "SELECT count(*) FROM gap WHERE start_ns = 3000 AND end_ns = 3000 AND missed = 1"), 1);
  EXPECT_EQ(count(part, "SELECT t_ns FROM frame WHERE id = 5"), 900);  // another writer: its own time
  EXPECT_EQ(count(part, "SELECT t_ns FROM link_position WHERE writer LIKE '01%'"), 3000);
}

// Frames a writer numbered and never delivered (its history overflowed while the recorder
// was down, or the recorder joined late) are a gap with the count missing.
TEST(StoreLink, ASequenceThatJumpsIsAGapWithTheFramesMissed) {
  const std::string dir = fresh_dir("link_gap");
  std::string error;
  StoreWriter w;
  ASSERT_TRUE(w.open({dir, 0, 0, false, "gap", ""}, error)) << error;
  const auto s = w.add_source("dds:downlink");
  auto batch = link_frames(5, 10, 1, s);             // joined late: 1..4 never seen
  const auto after = link_frames(18, 20, 1, s);      // 11..17 missing
  batch.insert(batch.end(), after.begin(), after.end());
  ASSERT_TRUE(w.write(batch.data(), batch.size(), error)) << error;
  EXPECT_EQ(w.gaps_recorded(), 2u);
  w.close();
  const std::string part = pixelrig::ground::store_parts(dir).at(0);
  EXPECT_EQ(count(part, "SELECT missed FROM gap WHERE start_ns = 0"), 4);
  EXPECT_EQ(count(part, "SELECT missed FROM gap WHERE start_ns = 10000 AND end_ns = 18000"), 7);
}

// A CAN source has no sequence: a restart is a gap from its last frame to its next one,
// with the count unknown (what the bus carried meanwhile went unrecorded).
TEST(StoreLink, ARestartOnACanSourceIsAGapOfUnknownCount) {
  const std::string dir = fresh_dir("can_gap");
  std::string error;
  for (int run = 0; run < 2; ++run) {
    StoreWriter w;
    ASSERT_TRUE(w.open({dir, 0, 0, false, "run", ""}, error)) << error;
    const auto s = w.add_source("vcan0");
    const Record batch[] = {frame(1000 + 10000 * run, 0x100, 1, s), frame(2000 + 10000 * run, 0x100, 2, s)};
    ASSERT_TRUE(w.write(batch, 2, error)) << error;
    EXPECT_EQ(w.gaps_recorded(), run == 0 ? 0u : 1u);
  }
  const std::string part = pixelrig::ground::store_parts(dir).at(0);
  EXPECT_EQ(count(part, "SELECT count(*) FROM gap WHERE start_ns = 2000 AND end_ns = 11000 AND missed IS NULL"), 1);
}

// The positions go with the store into each new part: a writer's history sent again after
// a roll, or to a recorder that starts a new part because the last is full, is still
// stored once.
TEST(StoreLink, PositionsCarryIntoANewPart) {
  const std::string dir = fresh_dir("link_roll");
  std::string error;
  {
    StoreWriter w;
    ASSERT_TRUE(w.open({dir, 16 * 1024, 0, false, "roll", ""}, error)) << error;
    const auto s = w.add_source("dds:downlink");
    for (std::uint64_t first = 1; first <= 400; first += 50) {
      const auto batch = link_frames(first, first + 49, 3, s);
      ASSERT_TRUE(w.write(batch.data(), batch.size(), error)) << error;
    }
    EXPECT_GE(w.part_index(), 2);
  }
  StoreWriter w;  // the last part may be full: a new one, which must still know 1..400
  ASSERT_TRUE(w.open({dir, 16 * 1024, 0, false, "again", ""}, error)) << error;
  const auto s = w.add_source("dds:downlink");
  const auto history = link_frames(301, 420, 3, s);
  ASSERT_TRUE(w.write(history.data(), history.size(), error)) << error;
  EXPECT_EQ(w.duplicates_skipped(), 100u);
  EXPECT_EQ(w.frames_written(), 20u);
  EXPECT_EQ(w.gaps_recorded(), 0u);
}

// A ground link started again is a new writer from sequence 1, its first frame flagged: the
// frames the bus carried while it was down never reached the link, so the store records a
// gap of unknown count between the old link's last frame and the new one's first. A fresh
// store's first link frame is no gap.
TEST(StoreLink, AGroundLinkStartedAgainIsAGapOfUnknownCount) {
  const std::string dir = fresh_dir("link_started");
  std::string error;
  StoreWriter w;
  ASSERT_TRUE(w.open({dir, 0, 0, false, "link restart", ""}, error)) << error;
  const auto s = w.add_source("dds:downlink");
  auto batch = link_frames(1, 10, 1, s);
  batch.front().link_started = true;
  auto again = link_frames(1, 5, 2, s);
  for (Record& r : again) r.t_ns += 50000;
  again.front().link_started = true;
  batch.insert(batch.end(), again.begin(), again.end());
  ASSERT_TRUE(w.write(batch.data(), batch.size(), error)) << error;
  EXPECT_EQ(w.frames_written(), 15u);
  EXPECT_EQ(w.gaps_recorded(), 1u);
  w.close();
  EXPECT_EQ(count(pixelrig::ground::store_parts(dir).at(0),
                  "SELECT count(*) FROM gap WHERE start_ns = 10000 AND end_ns = 51000 AND missed IS NULL"),
            1);
}
