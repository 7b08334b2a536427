#include "store.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include <sqlite3.h>

#include "limits.hpp"
#include "store_schema.hpp"

namespace pixelrig::ground {

namespace {

constexpr int kApplicationId = 1347965511;  // schema.sql
constexpr int kSchemaVersion = 3;           // schema.sql's user_version: what this program writes
constexpr int kOldestReadableVersion = 1;   // the cursor reads kOldestReadableVersion..kSchemaVersion

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

std::string part_name(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "part-%06d.sqlite", index);
  return name;
}

// Index of "part-NNNNNN.sqlite", or 0.
int part_index_of(const std::string& name) {
  int index = 0;
  char tail[16] = {0};
  if (std::sscanf(name.c_str(), "part-%6d.%15s", &index, tail) == 2 && std::strcmp(tail, "sqlite") == 0) return index;
  return 0;
}

bool is_directory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::uint64_t file_size(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<std::uint64_t>(st.st_size) : 0u;
}

bool make_directories(const std::string& path, std::string& error) {
  std::string partial;
  std::stringstream parts(path);
  std::string piece;
  if (!path.empty() && path[0] == '/') partial = "/";
  while (std::getline(parts, piece, '/')) {
    if (piece.empty()) continue;
    partial += piece + "/";
    if (::mkdir(partial.c_str(), 0775) != 0 && errno != EEXIST) {
      error = "cannot create store directory " + partial + ": " + std::strerror(errno);
      return false;
    }
  }
  return true;
}

std::string sqlite_error(sqlite3* db, const std::string& what, const std::string& path) {
  return path + ": " + what + ": " + (db != nullptr ? sqlite3_errmsg(db) : "out of memory");
}

std::string hex(const std::array<std::uint8_t, 16>& bytes) {
  static const char digits[] = "0123456789abcdef";
  std::string text;
  for (std::uint8_t b : bytes) {
    text += digits[b >> 4];
    text += digits[b & 15];
  }
  return text;
}

bool parse_hex(const std::string& text, std::array<std::uint8_t, 16>& bytes) {
  if (text.size() != 32) return false;
  for (std::size_t i = 0; i < 16; ++i) {
    unsigned value = 0;
    if (std::sscanf(text.c_str() + 2 * i, "%2x", &value) != 1) return false;
    bytes[i] = static_cast<std::uint8_t>(value);
  }
  return true;
}

std::int64_t query_int(sqlite3* db, const char* sql, std::int64_t fallback) {
  sqlite3_stmt* stmt = nullptr;
  std::int64_t value = fallback;
  if (sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr) == SQLITE_OK && sqlite3_step(stmt) == SQLITE_ROW &&
      sqlite3_column_type(stmt, 0) != SQLITE_NULL) {
    value = sqlite3_column_int64(stmt, 0);
  }
  sqlite3_finalize(stmt);
  return value;
}

}  // namespace

std::vector<std::string> store_parts(const std::string& path) {
  std::vector<std::string> parts;
  if (!is_directory(path)) {
    if (file_size(path) > 0 || ::access(path.c_str(), R_OK) == 0) parts.push_back(path);
    return parts;
  }
  DIR* dir = ::opendir(path.c_str());
  if (dir == nullptr) return parts;
  std::vector<std::pair<int, std::string>> found;
  while (dirent* entry = ::readdir(dir)) {
    const int index = part_index_of(entry->d_name);
    if (index > 0) found.emplace_back(index, path + "/" + entry->d_name);
  }
  ::closedir(dir);
  std::sort(found.begin(), found.end());
  for (auto& f : found) parts.push_back(f.second);
  return parts;
}

// ---------------------------------------------------------------------------------------
// StoreWriter

StoreWriter::~StoreWriter() { close(); }

bool StoreWriter::exec(const char* sql, std::string& error) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    error = part_path_ + ": " + (message != nullptr ? message : "error") + " (in: " + std::string(sql).substr(0, 60) + ")";
    sqlite3_free(message);
    return false;
  }
  return true;
}

std::uint16_t StoreWriter::add_source(const std::string& name) {
  for (std::size_t i = 0; i < source_names_.size(); ++i) {
    if (source_names_[i] == name) return static_cast<std::uint16_t>(i);
  }
  source_names_.push_back(name);
  source_ids_.push_back(-1);  // resolved in the part at the first write
  resume_gap_from_.push_back(0);
  last_t_ns_.push_back(0);
  return static_cast<std::uint16_t>(source_names_.size() - 1);
}

bool StoreWriter::open(const StoreOptions& options, std::string& error) {
  close();
  options_ = options;
  frames_written_ = 0;
  ingest_dropped_ = dropped_at_session_start_ = 0;
  duplicates_skipped_ = gaps_recorded_ = 0;
  positions_.clear();
  loaded_positions_.clear();
  resumed_sources_.clear();
  std::fill(resume_gap_from_.begin(), resume_gap_from_.end(), 0);
  std::fill(last_t_ns_.begin(), last_t_ns_.end(), 0);
  if (!make_directories(options.directory, error)) return false;
  const std::vector<std::string> parts = store_parts(options.directory);
  int last = 0;
  for (const std::string& p : parts) last = std::max(last, part_index_of(p.substr(p.find_last_of('/') + 1)));
  // Where the store stands (which link frames it holds, each source's last frame): from the
  // newest part that holds a frame, whether it is resumed or not (full, damaged, older),
  // since a roll leaves an empty part behind.
  for (auto p = parts.rbegin(); p != parts.rend(); ++p) {
    sqlite3* db = nullptr;
    const bool opened = sqlite3_open_v2(p->c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK;
    const bool holds_frames = opened && query_int(db, "SELECT count(*) FROM (SELECT 1 FROM frame LIMIT 1)", 0) > 0;
    if (holds_frames) load_resume_state(db);
    sqlite3_close_v2(db);
    if (holds_frames) break;
  }
  if (last > 0) {
    const std::string path = options.directory + "/" + part_name(last);
    const bool full = options.roll_bytes > 0 && file_size(path) + file_size(path + "-wal") >= options.roll_bytes;
    if (!full) {
      std::string resume_error;
      if (open_part(last, true, resume_error)) return true;
      std::fprintf(stderr, "ground store: not resuming %s (%s): starting a new part\n", path.c_str(),
                   resume_error.c_str());
      close_part();
    }
  }
  return open_part(last + 1, false, error);
}

void StoreWriter::load_resume_state(sqlite3* db) {
  // Fails quietly on a damaged or older part (no link_position table): then nothing is
  // known, every link frame is stored, and the gap of a non-link source is not recorded.
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db,
                         "SELECT s.name, (SELECT f.t_ns FROM frame f WHERE f.source = s.id ORDER BY f.id DESC LIMIT 1) "
                         "FROM source s",
                         -1, &stmt, nullptr) == SQLITE_OK) {
    while (sqlite3_step(stmt) == SQLITE_ROW) {
      if (sqlite3_column_type(stmt, 1) == SQLITE_NULL) continue;
      resumed_sources_.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)),
                                    sqlite3_column_int64(stmt, 1));
    }
  }
  sqlite3_finalize(stmt);
  stmt = nullptr;
  if (sqlite3_prepare_v2(db,
                         "SELECT s.name, p.writer, p.sequence, p.t_ns FROM link_position p JOIN source s ON s.id = "
                         "p.source",
                         -1, &stmt, nullptr) == SQLITE_OK) {
    while (sqlite3_step(stmt) == SQLITE_ROW) {
      LoadedPosition p;
      p.source = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
      const char* writer = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 1));
      if (writer == nullptr || !parse_hex(writer, p.writer)) continue;
      p.sequence = static_cast<std::uint64_t>(std::max<std::int64_t>(0, sqlite3_column_int64(stmt, 2)));
      p.t_ns = sqlite3_column_int64(stmt, 3);
      loaded_positions_.push_back(p);
    }
  }
  sqlite3_finalize(stmt);
}

bool StoreWriter::open_part(int index, bool resume, std::string& error) {
  part_index_ = index;
  part_path_ = options_.directory + "/" + part_name(index);
  if (sqlite3_open_v2(part_path_.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    error = sqlite_error(db_, "cannot open", part_path_);
    return false;
  }
  sqlite3_busy_timeout(db_, 2000);
  const std::int64_t application_id = query_int(db_, "PRAGMA application_id", -1);
  const std::int64_t tables = query_int(db_, "SELECT count(*) FROM sqlite_schema", -1);
  if (application_id < 0 || tables < 0) {
    error = sqlite_error(db_, "cannot read (damaged or not SQLite)", part_path_);
    return false;
  }
  const bool fresh = application_id == 0 && tables == 0;
  if (!fresh && application_id != kApplicationId) {
    error = part_path_ + ": not a pixelrig ground store part (application_id " + std::to_string(application_id) + ")";
    return false;
  }
  if (!fresh && query_int(db_, "PRAGMA user_version", -1) != kSchemaVersion) {
    error = part_path_ + ": store schema version " + std::to_string(query_int(db_, "PRAGMA user_version", -1)) +
            ", this program writes version " + std::to_string(kSchemaVersion);
    return false;
  }
  if (!exec("PRAGMA journal_mode=WAL", error)) return false;
  if (!exec(options_.synchronous_full ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL", error)) return false;
  if (!exec("PRAGMA cache_size=-16384", error)) return false;  // 16 MiB
  if (fresh) {
    if (!exec("BEGIN", error) || !exec(kStoreSchema, error)) return false;
    std::string dbc;
    if (!options_.dbc_path.empty()) {
      std::ifstream in(options_.dbc_path);
      std::stringstream text;
      text << in.rdbuf();
      dbc = text.str();
    }
    sqlite3_stmt* meta = nullptr;
    sqlite3_prepare_v2(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)", -1, &meta, nullptr);
    const std::pair<std::string, std::string> rows[] = {
        {"format", "pixelrig ground store"}, {"schema", std::to_string(kSchemaVersion)},
        {"part", std::to_string(index)},     {"created_ns", std::to_string(now_ns())},
        {"dbc", dbc}};
    for (const auto& row : rows) {
      sqlite3_bind_text(meta, 1, row.first.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(meta, 2, row.second.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_step(meta);
      sqlite3_reset(meta);
    }
    sqlite3_finalize(meta);
    if (!exec("COMMIT", error)) return false;
  } else if (!resume) {
    error = part_path_ + ": exists already";
    return false;
  }
  last_frame_id_ = query_int(db_, "SELECT max(id) FROM frame", 0);
  {
    sqlite3_stmt* session = nullptr;
    sqlite3_prepare_v2(db_, "INSERT INTO session(started_ns, writer, first_frame) VALUES (?, ?, ?)", -1, &session,
                       nullptr);
    sqlite3_bind_int64(session, 1, now_ns());
    sqlite3_bind_text(session, 2, options_.writer.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(session, 3, last_frame_id_ + 1);
    const int rc = sqlite3_step(session);
    sqlite3_finalize(session);
    if (rc != SQLITE_DONE) {
      error = sqlite_error(db_, "cannot add session", part_path_);
      return false;
    }
    session_id_ = sqlite3_last_insert_rowid(db_);
    dropped_at_session_start_ = ingest_dropped_;
  }
  if (sqlite3_prepare_v2(db_,
                         "INSERT INTO frame(t_ns, source, can_id, flags, dlc, data, limit_level, origin_ns) "
                         "VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                         -1, &insert_frame_, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db_, "INSERT INTO limit_violation(frame, signal, value, level) VALUES (?, ?, ?, ?)", -1,
                         &insert_violation_, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db_, "UPDATE session SET ingest_dropped = ? WHERE id = ?", -1, &update_dropped_, nullptr) !=
          SQLITE_OK ||
      sqlite3_prepare_v2(db_, "INSERT INTO gap(source, start_ns, end_ns, missed, why) VALUES (?, ?, ?, ?, ?)", -1,
                         &insert_gap_, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db_,
                         "INSERT INTO link_position(source, writer, sequence, t_ns) VALUES (?, ?, ?, ?) "
                         "ON CONFLICT(source, writer) DO UPDATE SET sequence = excluded.sequence, t_ns = excluded.t_ns",
                         -1, &upsert_position_, nullptr) != SQLITE_OK) {
    error = sqlite_error(db_, "cannot prepare statements", part_path_);
    return false;
  }
  std::fill(source_ids_.begin(), source_ids_.end(), -1);
  for (LinkPosition& p : positions_) p.dirty = true;  // a new part holds every writer's position
  part_opened_ns_ = now_ns();
  return true;
}

void StoreWriter::close_part() {
  sqlite3_finalize(insert_frame_);
  sqlite3_finalize(insert_violation_);
  sqlite3_finalize(update_dropped_);
  sqlite3_finalize(insert_gap_);
  sqlite3_finalize(upsert_position_);
  insert_frame_ = insert_violation_ = update_dropped_ = insert_gap_ = upsert_position_ = nullptr;
  if (db_ != nullptr) {
    // Fold the WAL into the database so a closed part is one self-contained file.
    sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr);
    sqlite3_close_v2(db_);
  }
  db_ = nullptr;
}

void StoreWriter::close() { close_part(); }

bool StoreWriter::roll_if_due(std::string& error) {
  bool due = options_.roll_seconds > 0 &&
             static_cast<double>(now_ns() - part_opened_ns_) * 1e-9 >= options_.roll_seconds;
  if (!due && options_.roll_bytes > 0 && ++batches_since_size_check_ >= 4) {
    batches_since_size_check_ = 0;
    due = file_size(part_path_) + file_size(part_path_ + "-wal") >= options_.roll_bytes;
  }
  if (!due) return true;
  close_part();
  return open_part(part_index_ + 1, false, error);
}

bool StoreWriter::write(const Record* records, std::size_t count, std::uint64_t ingest_dropped,
                        std::string& error) {
  if (db_ == nullptr) {
    error = "store is not open";
    return false;
  }
  for (std::size_t i = 0; i < source_ids_.size(); ++i) {
    if (source_ids_[i] >= 0) continue;
    sqlite3_stmt* stmt = nullptr;
    sqlite3_prepare_v2(db_, "INSERT OR IGNORE INTO source(name) VALUES (?)", -1, &stmt, nullptr);
    sqlite3_bind_text(stmt, 1, source_names_[i].c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_step(stmt);
    sqlite3_finalize(stmt);
    sqlite3_prepare_v2(db_, "SELECT id FROM source WHERE name = ?", -1, &stmt, nullptr);
    sqlite3_bind_text(stmt, 1, source_names_[i].c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(stmt) == SQLITE_ROW) source_ids_[i] = sqlite3_column_int64(stmt, 0);
    sqlite3_finalize(stmt);
    if (source_ids_[i] < 0) {
      error = sqlite_error(db_, "cannot add source " + source_names_[i], part_path_);
      return false;
    }
    // What the store said of this source at open(), now that it has an index.
    for (const LoadedPosition& p : loaded_positions_) {
      if (p.source == source_names_[i]) {
        positions_.push_back({static_cast<std::uint16_t>(i), p.writer, p.sequence, p.t_ns, false});
      }
    }
    for (const auto& [name, last_t_ns] : resumed_sources_) {
      if (name == source_names_[i]) resume_gap_from_[i] = last_t_ns_[i] = last_t_ns;
    }
  }
  loaded_positions_.clear();
  resumed_sources_.clear();
  if (!exec("BEGIN", error)) return false;
  std::int64_t frame_id = last_frame_id_;
  std::size_t stored = 0;
  const std::uint64_t gaps_before = gaps_recorded_, duplicates_before = duplicates_skipped_;
  const std::vector<LinkPosition> positions_before = positions_;
  const std::vector<std::int64_t> resume_gap_before = resume_gap_from_, last_t_before = last_t_ns_;
  // A failed transaction leaves the store as it was; so must it leave what we know of it.
  auto undo = [&] {
    gaps_recorded_ = gaps_before;
    duplicates_skipped_ = duplicates_before;
    positions_ = positions_before;
    resume_gap_from_ = resume_gap_before;
    last_t_ns_ = last_t_before;
  };
  auto abandon = [&](std::string why) {
    std::string ignored;
    exec("ROLLBACK", ignored);
    undo();
    error = std::move(why);
    return false;
  };
  Violation violations[16];
  for (std::size_t i = 0; i < count; ++i) {
    const Record& r = records[i];
    std::int64_t t_ns = r.t_ns;
    if (!admit(r, t_ns, error)) {
      if (error.empty()) continue;  // stored already
      return abandon(error);
    }
    ++stored;
    std::size_t violation_count = 0;
    LimitLevel level = kNotDecodable;
    if ((r.flags & (kFlagError | kFlagRemote | kFlagExtended | kFlagFd)) == 0) {
      level = check_frame(r.can_id, r.data.data(), r.size, violations, 16, violation_count);
    }
    sqlite3_stmt* s = insert_frame_;
    sqlite3_bind_int64(s, 1, t_ns);
    sqlite3_bind_int64(s, 2, source_ids_[r.source]);
    sqlite3_bind_int64(s, 3, r.can_id);
    sqlite3_bind_int64(s, 4, r.flags);
    sqlite3_bind_int(s, 5, r.dlc);
    sqlite3_bind_blob(s, 6, r.data.data(), r.size, SQLITE_STATIC);
    sqlite3_bind_int(s, 7, level);
    if (r.origin_ns != 0) {
      sqlite3_bind_int64(s, 8, r.origin_ns);
    } else {
      sqlite3_bind_null(s, 8);
    }
    const int rc = sqlite3_step(s);
    sqlite3_reset(s);
    if (rc != SQLITE_DONE) {
      return abandon(sqlite_error(db_, "cannot insert frame", part_path_));
    }
    frame_id = sqlite3_last_insert_rowid(db_);
    for (std::size_t v = 0; v < violation_count; ++v) {
      const std::string name = std::string(violations[v].limit->frame_name) + "." + violations[v].limit->signal_name;
      sqlite3_stmt* sv = insert_violation_;
      sqlite3_bind_int64(sv, 1, frame_id);
      sqlite3_bind_text(sv, 2, name.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_double(sv, 3, violations[v].value);
      sqlite3_bind_int(sv, 4, violations[v].level);
      sqlite3_step(sv);
      sqlite3_reset(sv);
    }
  }
  // The drop counter goes into the same transaction as the frames: both survive, or neither.
  const std::uint64_t dropped = std::max(ingest_dropped, ingest_dropped_);  // never goes back
  sqlite3_bind_int64(update_dropped_, 1, static_cast<std::int64_t>(dropped - dropped_at_session_start_));
  sqlite3_bind_int64(update_dropped_, 2, session_id_);
  const int update_rc = sqlite3_step(update_dropped_);
  sqlite3_reset(update_dropped_);
  if (update_rc != SQLITE_DONE) {
    return abandon(sqlite_error(db_, "cannot update the drop counter", part_path_));
  }
  // How far each link writer is stored, in the same transaction as its frames.
  for (LinkPosition& p : positions_) {
    if (!p.dirty) continue;
    const std::string writer = hex(p.writer);
    sqlite3_stmt* sp = upsert_position_;
    sqlite3_bind_int64(sp, 1, source_ids_[p.source]);
    sqlite3_bind_text(sp, 2, writer.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(sp, 3, static_cast<std::int64_t>(p.sequence));
    sqlite3_bind_int64(sp, 4, p.t_ns);
    const int position_rc = sqlite3_step(sp);
    sqlite3_reset(sp);
    if (position_rc != SQLITE_DONE) {
      return abandon(sqlite_error(db_, "cannot update a link position", part_path_));
    }
  }
  if (std::string commit_error; !exec("COMMIT", commit_error)) return abandon(commit_error);
  for (LinkPosition& p : positions_) p.dirty = false;
  // The last frame's row id, not sqlite3_last_insert_rowid(): a limit violation inserted
  // after the last frame would be that.
  last_frame_id_ = frame_id;
  frames_written_ += stored;
  ingest_dropped_ = dropped;
  return roll_if_due(error);
}

bool StoreWriter::admit(const Record& r, std::int64_t& t_ns, std::string& error) {
  error.clear();
  t_ns = r.t_ns;
  if (!classify(r, t_ns, error)) return false;
  last_t_ns_[r.source] = std::max(last_t_ns_[r.source], t_ns);
  return true;
}

bool StoreWriter::classify(const Record& r, std::int64_t& t_ns, std::string& error) {
  if (r.link_sequence == 0) {
    // Not from a link: whatever the bus carried between the last frame before the restart
    // and this one is unknown.
    if (resume_gap_from_[r.source] != 0) {
      const std::int64_t from = resume_gap_from_[r.source];
      resume_gap_from_[r.source] = 0;
      return insert_gap(r.source, from, r.t_ns, -1, "not recorded: the recorder was not running", error);
    }
    return true;
  }
  resume_gap_from_[r.source] = 0;  // a link source: its writers' sequences say what is missing
  auto p = std::find_if(positions_.begin(), positions_.end(),
                        [&](const LinkPosition& q) { return q.source == r.source && q.writer == r.link_writer; });
  if (p == positions_.end()) {
    positions_.push_back({r.source, r.link_writer, 0, 0, false});
    p = positions_.end() - 1;
    if (r.link_sequence > 1 &&
        !insert_gap(r.source, 0, t_ns, static_cast<std::int64_t>(r.link_sequence - 1),
                    "a writer's first frames were not received (the recorder joined it late)", error)) {
      return false;
    }
  } else if (r.link_sequence <= p->sequence) {
    ++duplicates_skipped_;  // the writer's history, sent again to a recorder started again
    return false;
  } else {
    // A reliable reader hands frames over in the writer's order but stamps each when it
    // arrived, and a frame sent again after a loss arrives after later ones. Its receive
    // time is then the moment the ground could have it in order: the store's time order
    // (by which it is read and played back) stays the order fsw sent.
    t_ns = std::max(t_ns, p->t_ns);
    if (r.link_sequence > p->sequence + 1 &&
        !insert_gap(r.source, p->t_ns, t_ns, static_cast<std::int64_t>(r.link_sequence - p->sequence - 1),
                    "the link sequence jumped: frames the writer numbered were never received", error)) {
      return false;
    }
  }
  if (r.link_started && r.link_sequence == 1 && last_t_ns_[r.source] != 0 &&
      !insert_gap(r.source, last_t_ns_[r.source], t_ns, -1,
                  "the ground link started again: what the bus carried while it was down is not known", error)) {
    return false;
  }
  p->sequence = r.link_sequence;
  p->t_ns = t_ns;
  p->dirty = true;
  return true;
}

bool StoreWriter::insert_gap(std::uint16_t source, std::int64_t start_ns, std::int64_t end_ns, std::int64_t missed,
                             const char* why, std::string& error) {
  sqlite3_stmt* s = insert_gap_;
  sqlite3_bind_int64(s, 1, source_ids_[source]);
  sqlite3_bind_int64(s, 2, start_ns);
  sqlite3_bind_int64(s, 3, end_ns);
  if (missed >= 0) {
    sqlite3_bind_int64(s, 4, missed);
  } else {
    sqlite3_bind_null(s, 4);
  }
  sqlite3_bind_text(s, 5, why, -1, SQLITE_STATIC);
  const int rc = sqlite3_step(s);
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) {
    error = sqlite_error(db_, "cannot record a gap", part_path_);
    return false;
  }
  ++gaps_recorded_;
  return true;
}

// ---------------------------------------------------------------------------------------
// StoreCursor

namespace {

constexpr std::int64_t kUnread = INT64_MIN;  // query_int's fallback: the query failed
// Rows read at a time by id once a part is damaged; a failing chunk is bisected down to
// single rows, so only the rows that cannot be read at all are lost.
constexpr std::int64_t kSalvageChunk = 1024;
constexpr const char* kRowColumns = "t_ns, coalesce(origin_ns, 0), can_id, flags, source, dlc, data, id";

std::string seconds_text(std::int64_t t_ns, std::int64_t origin_ns) {
  char text[48];
  std::snprintf(text, sizeof text, "%.6f s", static_cast<double>(t_ns - origin_ns) * 1e-9);
  return text;
}

}  // namespace

std::string StoreDamage::describe(std::int64_t origin_ns) const {
  if (first_id == 0) return reason;
  std::string text = part + ": frames " + std::to_string(first_id) +
                     (last_id < 0 ? " to the end of the part" : ".." + std::to_string(last_id));
  if (after_ns != 0 || before_ns != 0) {
    text += " (";
    if (after_ns != 0) text += "after " + seconds_text(after_ns, origin_ns);
    if (after_ns != 0 && before_ns != 0) text += ", ";
    if (before_ns != 0) text += "before " + seconds_text(before_ns, origin_ns);
    text += ")";
  }
  text += rows_lost < 0 ? ": unreadable, how many rows is unknown" : ": " + std::to_string(rows_lost) + " rows unreadable, lost";
  return text;
}

StoreCursor::~StoreCursor() {
  finish_statements();
  for (Part& p : parts_) sqlite3_close_v2(p.db);
}

void StoreCursor::finish_statements() {
  for (Part& p : parts_) {
    sqlite3_finalize(p.stmt);
    p.stmt = nullptr;
    p.has = false;
  }
}

void StoreCursor::note(const StoreDamage& d) {
  for (const StoreDamage& known : damage_) {
    if (known.part == d.part && known.first_id == d.first_id && known.reason == d.reason) return;
  }
  damage_.push_back(d);
}

bool StoreCursor::open(const std::string& path, std::string& error) {
  const std::vector<std::string> paths = store_parts(path);
  if (paths.empty()) {
    error = path + ": no store there (a directory of part-NNNNNN.sqlite files, or one such file)";
    return false;
  }
  std::vector<std::string> problems;
  bool any_time = false;
  for (const std::string& p : paths) {
    Part part;
    part.path = p;
    // A truncated part is refused whole as malformed unless writable_schema is on (the
    // connection is read-only): then what is left of it is read.
    if (sqlite3_open_v2(p.c_str(), &part.db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK ||
        sqlite3_exec(part.db, "PRAGMA writable_schema=ON", nullptr, nullptr, nullptr) != SQLITE_OK ||
        query_int(part.db, "PRAGMA application_id", -1) != kApplicationId) {
      problems.push_back(sqlite_error(part.db, "not a readable store part", p));
      sqlite3_close_v2(part.db);
      continue;
    }
    const std::int64_t version = query_int(part.db, "PRAGMA user_version", -1);
    if (version < kOldestReadableVersion || version > kSchemaVersion) {
      problems.push_back(p + ": store schema version " + std::to_string(version) + ", this program reads versions " +
                         std::to_string(kOldestReadableVersion) + " to " + std::to_string(kSchemaVersion));
      sqlite3_close_v2(part.db);
      continue;
    }
    sqlite3_busy_timeout(part.db, 2000);
    // Through the time index first; where that is damaged, the first and last rows stored.
    std::int64_t first = query_int(part.db, "SELECT coalesce(min(t_ns), 0) FROM frame", kUnread);
    std::int64_t last = query_int(part.db, "SELECT coalesce(max(t_ns), 0) FROM frame", kUnread);
    if (first == kUnread) first = query_int(part.db, "SELECT t_ns FROM frame ORDER BY id LIMIT 1", kUnread);
    if (last == kUnread) last = query_int(part.db, "SELECT t_ns FROM frame ORDER BY id DESC LIMIT 1", kUnread);
    part.max_id = query_int(part.db, "SELECT coalesce(max(id), 0) FROM frame", -1);
    part.page_count = query_int(part.db, "PRAGMA page_count", 0);
    const std::int64_t page_size = query_int(part.db, "PRAGMA page_size", 4096);
    part.page_count *= std::max<std::int64_t>(1, page_size / 4096);  // in 4 KiB pages
    // Row ids run from 1 without gaps, and a row takes at least 16 bytes: a max(id) beyond
    // what the file's pages can hold is a damaged id, not the end of the part. Taken as the
    // end, a salvage walked ids up to 2^62 in chunks, forever (tests/fuzz/targets/store_reader).
    if (part.max_id > part.page_count * 4096 / 16) part.max_id = -1;
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(part.db, "SELECT id, name FROM source ORDER BY id", -1, &stmt, nullptr) != SQLITE_OK) {
      problems.push_back(sqlite_error(part.db, "its tables cannot be read (schema damaged)", p));
      sqlite3_close_v2(part.db);
      continue;
    }
    while (sqlite3_step(stmt) == SQLITE_ROW) {
      // A damaged row can hold NULL where schema.sql says NOT NULL (found by
      // tests/fuzz/targets/store_reader): its frames are still read, under a name that says so.
      const unsigned char* text = sqlite3_column_text(stmt, 1);
      const std::string name = text != nullptr ? reinterpret_cast<const char*>(text)
                                               : "source " + std::to_string(sqlite3_column_int64(stmt, 0)) + " (name unreadable)";
      auto it = std::find(all_sources_.begin(), all_sources_.end(), name);
      if (it == all_sources_.end()) it = all_sources_.insert(all_sources_.end(), name);
      part.source_map.emplace_back(sqlite3_column_int64(stmt, 0),
                                   static_cast<std::uint16_t>(it - all_sources_.begin()));
    }
    sqlite3_finalize(stmt);
    // An unknown end of the span: the part is read whatever the range asked for.
    part.first_ns = first == kUnread ? INT64_MIN : first;
    part.last_ns = last == kUnread ? INT64_MAX : last;
    if ((first != 0 || last != 0) && first != kUnread) {
      first_ns_ = any_time ? std::min(first_ns_, first) : first;
      if (!any_time) last_ns_ = first;
      any_time = true;
    }
    if ((first != 0 || last != 0) && last != kUnread) {
      last_ns_ = any_time ? std::max(last_ns_, last) : last;
      if (!any_time) first_ns_ = last;
      any_time = true;
    }
    parts_.push_back(std::move(part));
  }
  for (const std::string& p : problems) {
    std::fprintf(stderr, "ground store: skipping %s\n", p.c_str());
    StoreDamage d;
    d.part = p.substr(0, p.find(": "));
    d.last_id = d.rows_lost = -1;
    d.reason = p + ": skipped, how many rows is unknown";
    note(d);
  }
  if (parts_.empty()) {
    error = path + ": no readable part" + (problems.empty() ? "" : " (" + problems.front() + ")");
    return false;
  }
  return true;
}

bool StoreCursor::start(std::int64_t from_ns, std::int64_t to_ns, const std::vector<std::string>& sources,
                        std::string& error) {
  finish_statements();
  std::vector<std::uint16_t> wanted;
  for (const std::string& name : sources) {
    auto it = std::find(all_sources_.begin(), all_sources_.end(), name);
    if (it == all_sources_.end()) {
      std::string known;
      for (const std::string& s : all_sources_) known += (known.empty() ? "" : ", ") + s;
      error = "no source '" + name + "' in the store (it has: " + known + ")";
      return false;
    }
    wanted.push_back(static_cast<std::uint16_t>(it - all_sources_.begin()));
  }
  for (Part& part : parts_) {
    part.salvaging = false;
    part.buffer.clear();
    part.buffer_at = 0;
    part.wanted_ids.clear();
    if (part.last_ns < from_ns || part.first_ns > to_ns) continue;
    std::string ids;
    for (const auto& m : part.source_map) {
      if (wanted.empty() || std::find(wanted.begin(), wanted.end(), m.second) != wanted.end()) {
        ids += (ids.empty() ? "" : ",") + std::to_string(m.first);
        part.wanted_ids.push_back(m.first);
      }
    }
    if (ids.empty()) continue;
    part.from_ns = from_ns;
    part.to_ns = to_ns;
    part.done_t_ns = INT64_MIN;
    part.done_id = 0;
    const std::string sql = std::string("SELECT ") + kRowColumns +
                            " FROM frame WHERE t_ns >= ?1 AND t_ns <= ?2 AND source IN (" + ids +
                            ") ORDER BY t_ns, id";
    if (sqlite3_prepare_v2(part.db, sql.c_str(), -1, &part.stmt, nullptr) != SQLITE_OK) {
      error = sqlite_error(part.db, "cannot query", part.path);
      return false;
    }
    sqlite3_bind_int64(part.stmt, 1, from_ns);
    sqlite3_bind_int64(part.stmt, 2, to_ns);
    if (!advance(part, error)) return false;
  }
  return true;
}

namespace {

// A row of kRowColumns into a record; its frame.id.
std::int64_t read_row(sqlite3_stmt* stmt, const std::vector<std::pair<std::int64_t, std::uint16_t>>& source_map,
                      Record& r) {
  r.t_ns = sqlite3_column_int64(stmt, 0);
  r.origin_ns = sqlite3_column_int64(stmt, 1);
  r.can_id = static_cast<std::uint32_t>(sqlite3_column_int64(stmt, 2));
  r.flags = static_cast<std::uint32_t>(sqlite3_column_int64(stmt, 3));
  const std::int64_t source = sqlite3_column_int64(stmt, 4);
  r.source = 0;
  for (const auto& m : source_map) {
    if (m.first == source) r.source = m.second;
  }
  r.dlc = static_cast<std::uint8_t>(sqlite3_column_int(stmt, 5));
  const int bytes = sqlite3_column_bytes(stmt, 6);
  r.size = static_cast<std::uint8_t>(std::min(bytes, 8));
  r.data = {};
  if (r.size > 0) std::memcpy(r.data.data(), sqlite3_column_blob(stmt, 6), r.size);
  return sqlite3_column_int64(stmt, 7);
}

// A row whose NOT NULL columns hold what schema.sql says: a zeroed or overwritten page can
// read back as rows of NULLs and zeros, which are damage, not frames.
// Garbled bytes inside a row can also read back as an identifier no bus carries (found by
// tests/fuzz/targets/store_reader): such a row is damage too, or ground_player would send
// it. Both writers store 11-bit identifiers, 29-bit ones when extended, and an error
// frame's class (never sent, so any 32-bit value).
bool plausible_row(sqlite3_stmt* stmt) {
  for (int c : {0, 2, 3, 4, 5, 7}) {
    if (sqlite3_column_type(stmt, c) != SQLITE_INTEGER) return false;
  }
  const std::int64_t can_id = sqlite3_column_int64(stmt, 2);
  const std::int64_t flags = sqlite3_column_int64(stmt, 3);
  const std::int64_t id_limit = (flags & kFlagError) != 0 ? 0xFFFFFFFF : (flags & kFlagExtended) != 0 ? 0x1FFFFFFF : 0x7FF;
  if (can_id < 0 || can_id > id_limit) return false;
  return sqlite3_column_type(stmt, 6) == SQLITE_BLOB && sqlite3_column_int64(stmt, 0) != 0;
}

}  // namespace

bool StoreCursor::advance(Part& part, std::string& /*error*/) {
  part.has = false;
  if (part.salvaging) return salvage_next(part);
  if (part.stmt == nullptr) return true;
  int rc = sqlite3_step(part.stmt);
  if (rc == SQLITE_ROW && !plausible_row(part.stmt)) rc = SQLITE_CORRUPT;
  if (rc == SQLITE_ROW) {
    part.current_id = read_row(part.stmt, part.source_map, part.current);
    part.done_t_ns = part.current.t_ns;
    part.done_id = part.current_id;
    part.has = true;
    return true;
  }
  if (rc != SQLITE_DONE) {
    // Damage on the way through the time index: the rest of the part by row id, around the
    // damaged pages.
    StoreDamage d;
    d.part = part.path;
    d.reason = part.path + ": damaged (" + (rc == SQLITE_CORRUPT ? "database disk image is malformed" : sqlite3_errmsg(part.db)) + "); read on in storing order" +
               (part.done_id > 0 ? " after frame " + std::to_string(part.done_id) : "") +
               ", row by row around the damage";
    note(d);
    part.salvaging = true;
    part.salvage_ended = false;
    part.next_id = 1;
    part.run_first = part.last_read_id = part.last_failed_id = 0;
    part.last_read_ns = 0;
  }
  sqlite3_finalize(part.stmt);
  part.stmt = nullptr;
  return part.salvaging ? salvage_next(part) : true;
}

int StoreCursor::probe(Part& part, std::int64_t id) {
  std::vector<Row> rows;
  std::vector<std::int64_t> failed;
  read_chunk(part, id, id, rows, failed);
  return !failed.empty() ? -1 : rows.empty() ? 0 : 1;
}

void StoreCursor::read_chunk(Part& part, std::int64_t lo, std::int64_t hi, std::vector<Row>& rows,
                             std::vector<std::int64_t>& failed) {
  // One row by equality: a range scan steps on past its last row, into the next page, which
  // may be the damaged one.
  const std::string sql = std::string("SELECT ") + kRowColumns +
                          (lo == hi ? " FROM frame WHERE id = ?1" : " FROM frame WHERE id BETWEEN ?1 AND ?2 ORDER BY id");
  sqlite3_stmt* stmt = nullptr;
  const std::size_t had = rows.size();
  int rc = sqlite3_prepare_v2(part.db, sql.c_str(), -1, &stmt, nullptr);
  if (rc == SQLITE_OK) {
    sqlite3_bind_int64(stmt, 1, lo);
    if (lo != hi) sqlite3_bind_int64(stmt, 2, hi);
    while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
      if (!plausible_row(stmt)) {
        rc = SQLITE_CORRUPT;
        break;
      }
      Row row;
      row.id = read_row(stmt, part.source_map, row.record);
      rows.push_back(row);
    }
  }
  sqlite3_finalize(stmt);
  if (rc == SQLITE_DONE) return;
  rows.resize(had);
  if (lo == hi) {
    failed.push_back(lo);
    return;
  }
  const std::int64_t mid = lo + (hi - lo) / 2;
  read_chunk(part, lo, mid, rows, failed);
  read_chunk(part, mid + 1, hi, rows, failed);
}

void StoreCursor::close_run(Part& part, std::int64_t last_id, std::int64_t before_ns) {
  if (part.run_first == 0) return;
  StoreDamage d;
  d.part = part.path;
  d.first_id = part.run_first;
  d.last_id = last_id;
  d.after_ns = part.run_after_ns;
  d.before_ns = before_ns;
  // Row ids run from 1 without gaps (nothing is deleted): a missing id is a lost row too.
  d.rows_lost = last_id < 0 ? -1 : last_id - part.run_first + 1;
  note(d);  // once, however often it is read over (loops, seeks)
  part.run_first = 0;
}

bool StoreCursor::salvage_next(Part& part) {
  while (true) {
    if (part.buffer_at < part.buffer.size()) {
      const Row& row = part.buffer[part.buffer_at++];
      part.current = row.record;
      part.current_id = row.id;
      part.has = true;
      return true;
    }
    part.buffer.clear();
    part.buffer_at = 0;
    if (part.salvage_ended) return true;
    // Without a readable max(id) (the end of the part is damaged), no more rows than a
    // 4 KiB page could hold at the smallest row size.
    const std::int64_t bound = part.max_id >= 0 ? part.max_id : part.page_count * 4096 / 16;
    const std::int64_t lo = part.next_id;
    if (lo > bound) {
      close_run(part, part.max_id >= 0 ? bound : -1, 0);
      part.salvage_ended = true;
      continue;
    }
    const std::int64_t hi = std::min(lo + kSalvageChunk - 1, bound);
    std::vector<Row> rows;
    std::vector<std::int64_t> failed;
    read_chunk(part, lo, hi, rows, failed);
    // Walk the chunk in id order: failed ids open or extend a run, a row read closes it.
    std::size_t f = 0;
    for (std::size_t i = 0; i <= rows.size(); ++i) {
      const std::int64_t id = i < rows.size() ? rows[i].id : INT64_MAX;
      for (; f < failed.size() && failed[f] < id; ++f) {
        if (part.run_first == 0) {
          part.run_first = part.last_read_id + 1;  // with any ids missing before it
          part.run_after_ns = part.last_read_ns;
        }
        part.last_failed_id = failed[f];
      }
      if (i == rows.size()) break;
      if (id > part.last_read_id + 1 && part.run_first == 0) {  // ids missing (a page read as empty)
        part.run_first = part.last_read_id + 1;
        part.run_after_ns = part.last_read_ns;
      }
      part.last_read_id = id;
      const Record& r = rows[i].record;
      close_run(part, id - 1, r.t_ns);
      part.last_read_ns = r.t_ns;
      bool source_ok = false;
      for (const auto& m : part.source_map) {
        if (m.second == r.source &&
            std::find(part.wanted_ids.begin(), part.wanted_ids.end(), m.first) != part.wanted_ids.end()) {
          source_ok = true;
        }
      }
      const bool after_done = r.t_ns > part.done_t_ns || (r.t_ns == part.done_t_ns && id > part.done_id);
      if (source_ok && after_done && r.t_ns >= part.from_ns && r.t_ns <= part.to_ns) part.buffer.push_back(rows[i]);
    }
    part.next_id = hi + 1;
    if (part.max_id < 0 && rows.empty()) {
      if (failed.empty()) {
        part.salvage_ended = true;  // past the last row
        close_run(part, part.last_failed_id, 0);
        continue;
      }
      // All of it unreadable and the end unknown: is anything readable further on?
      bool found = false;
      for (std::int64_t step = 1; hi + step <= bound && !found; step *= 2) found = probe(part, hi + step) > 0;
      if (!found) {
        close_run(part, -1, 0);
        part.salvage_ended = true;
      }
    }
  }
}

bool StoreCursor::next(Record& record, std::string& error) {
  Part* best = nullptr;
  for (Part& p : parts_) {
    if (p.has && (best == nullptr || p.current.t_ns < best->current.t_ns)) best = &p;
  }
  if (best == nullptr) return false;
  record = best->current;
  advance(*best, error);
  error.clear();
  return true;
}

}  // namespace pixelrig::ground
