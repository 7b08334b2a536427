// The ground store in C++: a directory of SQLite parts in WAL mode (schema: schema.sql).
// StoreWriter appends records in transactions (the ingest path of ground_recorder);
// StoreCursor reads them back in time order across parts (ground_player). The Python side
// (pixelrig_ground.store) reads and writes the same files.
//
//   StoreWriter w;
//   if (!w.open({"/data/pass-42", 1 << 30, 3600, false, "ground_recorder ..."}, error)) ...;
//   const std::uint16_t can = w.add_source("vcan0");
//   w.write(records, n, dropped, error);  // one transaction: when it returns true, acknowledged
//
// Schema versions (schema.sql): the writer resumes only a part of its own version; the
// cursor reads every version up to its own and refuses a newer part, naming the file.
//
// A writer started again on a store (a recorder after a crash) knows from the store how far
// each DDS writer's frames are stored (link_position): a link frame it holds already is
// skipped (a writer sends its history to a restarted recorder), and where frames are missing
// it records a gap (the gap table): a link sequence that jumps (missed known), a source
// that is not a link (missed unknown: the frames the bus carried while nothing recorded), and
// a ground link that started again (missed unknown: what the bus carried while it was down).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace pixelrig::ground {

// frame.flags bits (schema.sql).
enum FrameFlag : std::uint32_t {
  kFlagExtended = 1,
  kFlagRemote = 2,
  kFlagError = 4,
  kFlagFd = 8,
  kFlagBitrateSwitch = 16,
  kFlagErrorStateIndicator = 32,
  kFlagTransmitted = 64,
  kFlagReplayed = 128,
};

struct Record {
  std::int64_t t_ns = 0;        // [ns since 1970] receive time
  std::int64_t origin_ns = 0;   // [ns since 1970] time at the origin; 0: none
  std::uint32_t can_id = 0;
  std::uint32_t flags = 0;      // FrameFlag bits
  std::uint16_t source = 0;     // index returned by StoreWriter::add_source
  std::uint8_t dlc = 0;
  std::uint8_t size = 0;        // bytes of data used (0..8: the C++ paths are classic CAN)
  std::array<std::uint8_t, 8> data{};
  // From a DDS link only: the writer's GUID and LinkFrame.link_sequence (from 1, per writer).
  // link_sequence 0: not from a link. StoreWriter uses them to store a frame once and to
  // record a gap where a writer's sequence jumps.
  std::array<std::uint8_t, 16> link_writer{};
  std::uint64_t link_sequence = 0;
  // The first frame of a ground link after its start (LinkFrame FLAG_LINK_STARTED): when the
  // source has frames from before, what the bus carried in between is a gap of unknown count.
  bool link_started = false;
};

struct StoreOptions {
  std::string directory;            // created if missing
  std::uint64_t roll_bytes = 0;     // start a new part when a part reaches this size; 0: never
  double roll_seconds = 0.0;        // ... or is this old; 0: never
  bool synchronous_full = false;    // fsync every commit (survives power loss, not only kill -9)
  std::string writer;               // recorded in the session table
  std::string dbc_path;             // its text is stored in meta (the definitions used); may be empty
};

// "part-000001.sqlite" etc. of a directory, sorted; empty if none. A single file path is
// also accepted (a part on its own).
std::vector<std::string> store_parts(const std::string& path);

class StoreWriter {
 public:
  StoreWriter() = default;
  ~StoreWriter();
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  // Opens the store, resuming its last part (a new session row) unless that part is full,
  // damaged or not a store part, in which case a new part is started (and said on stderr).
  bool open(const StoreOptions& options, std::string& error);
  // Registers a source name; the index goes into Record::source.
  std::uint16_t add_source(const std::string& name);
  // Inserts the records (and their limit violations) in one transaction and commits it.
  // ingest_dropped: frames the caller has dropped since open() before these records
  // (monotonic); this session's share of it goes into session.ingest_dropped in the same
  // transaction, so what survives a kill -9 says how many were dropped up to that commit.
  // count may be 0 (only the counter is committed). Rolls to a new part afterwards when the
  // part is full or old. False with error on failure (nothing of this batch is then
  // acknowledged).
  bool write(const Record* records, std::size_t count, std::uint64_t ingest_dropped, std::string& error);
  // The same, for a writer that drops nothing of its own (imports, tests).
  bool write(const Record* records, std::size_t count, std::string& error) {
    return write(records, count, ingest_dropped_, error);
  }
  void close();

  const std::string& part_path() const noexcept { return part_path_; }
  std::int64_t last_frame_id() const noexcept { return last_frame_id_; }  // in the current part
  std::uint64_t frames_written() const noexcept { return frames_written_; }  // since open()
  std::uint64_t ingest_dropped() const noexcept { return ingest_dropped_; }  // committed, since open()
  int part_index() const noexcept { return part_index_; }
  // Link frames not stored because the store held them already (since open()).
  std::uint64_t duplicates_skipped() const noexcept { return duplicates_skipped_; }
  // Rows added to the gap table (since open()).
  std::uint64_t gaps_recorded() const noexcept { return gaps_recorded_; }

 private:
  struct LinkPosition {
    std::uint16_t source = 0;                 // index into source_names_
    std::array<std::uint8_t, 16> writer{};
    std::uint64_t sequence = 0;               // last stored
    std::int64_t t_ns = 0;
    bool dirty = false;                       // to be written in the next transaction
  };
  struct LoadedPosition {                     // read from the store at open, by source name
    std::string source;
    std::array<std::uint8_t, 16> writer{};
    std::uint64_t sequence = 0;
    std::int64_t t_ns = 0;
  };
  void load_resume_state(sqlite3* db);
  // Whether r is stored (false: a duplicate); records a gap first if one ends at r. t_ns:
  // the receive time to store, never before the last stored of r's link writer (DDS stamps
  // a frame it had to ask for again later than the frames that came after it).
  bool admit(const Record& r, std::int64_t& t_ns, std::string& error);
  bool classify(const Record& r, std::int64_t& t_ns, std::string& error);  // admit()'s decision
  bool insert_gap(std::uint16_t source, std::int64_t start_ns, std::int64_t end_ns, std::int64_t missed,
                  const char* why, std::string& error);
  bool open_part(int index, bool resume, std::string& error);
  bool roll_if_due(std::string& error);
  void close_part();
  bool exec(const char* sql, std::string& error);

  StoreOptions options_;
  std::vector<std::string> source_names_;
  std::vector<std::int64_t> source_ids_;  // in the current part
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_frame_ = nullptr;
  sqlite3_stmt* insert_violation_ = nullptr;
  sqlite3_stmt* update_dropped_ = nullptr;
  std::string part_path_;
  int part_index_ = 0;
  std::int64_t part_opened_ns_ = 0;
  std::int64_t last_frame_id_ = 0;
  std::uint64_t frames_written_ = 0;
  std::int64_t session_id_ = 0;                  // this writer's session row in the current part
  std::uint64_t ingest_dropped_ = 0;             // last committed, since open()
  std::uint64_t dropped_at_session_start_ = 0;   // ingest_dropped_ when the current part's session began
  std::uint32_t batches_since_size_check_ = 0;
  sqlite3_stmt* insert_gap_ = nullptr;
  sqlite3_stmt* upsert_position_ = nullptr;
  std::vector<LinkPosition> positions_;
  std::vector<LoadedPosition> loaded_positions_;
  std::vector<std::pair<std::string, std::int64_t>> resumed_sources_;  // name, last t_ns before the restart
  std::vector<std::int64_t> resume_gap_from_;  // per source index: last t_ns before the restart; 0: none
  std::vector<std::int64_t> last_t_ns_;        // per source index: its last frame stored; 0: none
  std::uint64_t duplicates_skipped_ = 0;
  std::uint64_t gaps_recorded_ = 0;
};

// A damaged place found by StoreCursor: frames first_id..last_id of a part could not be
// read (last_id < 0: from first_id to the end of the part). Records whose rows were read
// are never counted here.
struct StoreDamage {
  std::string part;             // file
  std::int64_t first_id = 0;    // frame.id; 0: the whole part (it could not be opened)
  std::int64_t last_id = 0;     // -1: to the end of the part
  std::int64_t rows_lost = 0;   // -1: unknown (the part's end, or the whole part, is unreadable)
  std::int64_t after_ns = 0;    // [ns since 1970] time of the last readable frame before; 0: none
  std::int64_t before_ns = 0;   // ... of the first readable frame after; 0: none
  std::string reason;           // for a whole part: why it was skipped
  // One line: the file, the frame ids and times (s from origin_ns), how many rows are lost.
  std::string describe(std::int64_t origin_ns) const;
};

// Reads frames in time order (t_ns, then storing order) across all parts of a store,
// limited to [from_ns, to_ns] and to the named sources (all when empty).
// A damaged part is read row by row around the damage: every row that can be read is, in
// storing order after the damage; each unreadable run of rows is listed in damage().
class StoreCursor {
 public:
  StoreCursor() = default;
  ~StoreCursor();
  StoreCursor(const StoreCursor&) = delete;
  StoreCursor& operator=(const StoreCursor&) = delete;

  // Lists the parts, their sources and time span. A part that is not readable (damaged, not
  // a store part, or of a schema version newer than this program reads) is skipped and said
  // on stderr with its file name. False with error (names the file) when the store has no
  // readable part.
  bool open(const std::string& path, std::string& error);
  // Every source name found in the store, sorted.
  const std::vector<std::string>& sources() const noexcept { return all_sources_; }
  std::int64_t first_ns() const noexcept { return first_ns_; }
  std::int64_t last_ns() const noexcept { return last_ns_; }

  // (Re)starts reading at from_ns. Source names must exist (error otherwise).
  bool start(std::int64_t from_ns, std::int64_t to_ns, const std::vector<std::string>& sources, std::string& error);
  // The next record, or false at the end. Record::source is an index into sources().
  // Damage does not end a part: the rows after it are read too (see damage()).
  bool next(Record& record, std::string& error);
  // Every damaged place found so far (parts skipped at open(), unreadable runs of rows met
  // by reading), each once however often it was read over (loops, seeks).
  const std::vector<StoreDamage>& damage() const noexcept { return damage_; }

 private:
  struct Row {
    std::int64_t id = 0;
    Record record;
  };
  struct Part {
    std::string path;
    sqlite3* db = nullptr;
    sqlite3_stmt* stmt = nullptr;  // the fast path: through the time index
    std::vector<std::pair<std::int64_t, std::uint16_t>> source_map;  // part id -> index in all_sources_
    std::int64_t first_ns = 0, last_ns = 0;
    std::int64_t max_id = -1;      // -1: unknown (the end of the part is damaged)
    std::int64_t page_count = 0;
    bool has = false;
    Record current;
    std::int64_t current_id = 0;
    // Reading by row id after the fast path met damage.
    bool salvaging = false;
    std::int64_t done_t_ns = 0, done_id = 0;  // what the fast path gave, up to (t_ns, id)
    std::int64_t next_id = 1;                 // the next chunk starts here
    bool salvage_ended = false;
    std::vector<Row> buffer;
    std::size_t buffer_at = 0;
    std::int64_t run_first = 0;               // an unreadable run being measured; 0: none
    std::int64_t last_read_id = 0, last_failed_id = 0;
    std::int64_t run_after_ns = 0, last_read_ns = 0;
    std::vector<std::int64_t> wanted_ids;     // source ids of this part to return
    std::int64_t from_ns = 0, to_ns = 0;
  };
  bool advance(Part& part, std::string& error);
  bool salvage_next(Part& part);
  void read_chunk(Part& part, std::int64_t lo, std::int64_t hi, std::vector<Row>& rows,
                  std::vector<std::int64_t>& failed);
  int probe(Part& part, std::int64_t id);
  void close_run(Part& part, std::int64_t last_id, std::int64_t before_ns);
  void note(const StoreDamage& d);
  void finish_statements();

  std::vector<Part> parts_;
  std::vector<std::string> all_sources_;
  std::vector<StoreDamage> damage_;
  std::int64_t first_ns_ = 0, last_ns_ = 0;
};

}  // namespace pixelrig::ground
