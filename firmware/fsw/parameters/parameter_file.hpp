// parameter_file: the persisted parameters and state, and how they reach the disk.
//
// The file (--params-file PATH) is text, written only by fsw:
//
//   # pixelrig fsw parameter file: written by fsw, checked by its crc32; do not edit
//   format 2
//   mission hexsat
//   tc_sequence 61234567          <- last accepted telecommand sequence (replay protection)
//   hall_deorbit 0                <- POGSat: phase 3 commanded
//   param 3 detumble_exit_rate_rad_s 0.0087266462599716477
//   ...
//   book 1088 2                   <- HexSat: the DuPS's pixels, and how many lines follow:
//   pixel 17 0.487230003 0        <-   pixel, fuel (of a full pixel), failed (0/1), for
//   pixel 18 0 1                  <-   every pixel not full and healthy
//   end 9                         <- number of param lines
//   crc32 8d1f2a3b                <- CRC-32 (IEEE) of every byte before this line
//
// Only persistent parameters are written (replay_input is not). Values round-trip exactly
// (%.17g; the book's fuel, a float, %.9g). A format 1 file (no book) still loads. Writing is atomic: PATH.tmp is written, fsync'ed and renamed over PATH, then the
// directory is fsync'ed; the same content then goes to PATH.bak the same way. A crash leaves
// either the old or the new file, never a mix.
//
// At boot (load_at_boot): a valid PATH sets the parameters and the state. A missing or
// corrupt PATH (checksum, header, a line that does not parse, another mission's file, an
// unknown parameter or a value outside its range) is reported, never a crash, and PATH.bak
// is loaded instead if it is intact: parameters and state, so tuned values and replay
// protection survive a damaged main file, and the first write puts the same content back
// (an intact backup is never replaced by defaults). If neither is usable: the defaults,
// and for a corrupt PATH the sequence is lost (a critical event: rotate the key).
//
// A PATH or PATH.bak that exists but is not a parameter file at all (it neither starts with
// the header comment nor with a format line: a mission YAML given by mistake, say), or is
// another mission's intact parameter file, is refused (kForeign): nothing is loaded and
// nothing may be written, since the first write would replace someone's file with ours.
//
// Who writes: ParameterPersistence runs in the executive's background slot. When the
// parameters or the state changed it copies them into a mailbox under a mutex it only
// try_locks (the cycle never waits); fsw's service thread takes the mailbox and writes.
// The propellant book changes every cycle the DuPS fires, so it is taken from its
// BookSource only every book interval, and a changed book is handed over then: a restart
// loses at most that much of the book (the plant's DupsStatus reports correct it).
#pragma once

#include <array>
#include <atomic>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "events.hpp"
#include "executive.hpp"
#include "parameters.hpp"

namespace pixelrig::fsw {

struct PersistentState {
  std::uint32_t tc_sequence = 0;  //!< last accepted telecommand sequence
  bool hall_deorbit = false;      //!< POGSat: phase 3 commanded by telecommand
  bool operator==(const PersistentState& o) const noexcept {
    return tc_sequence == o.tc_sequence && hall_deorbit == o.hall_deorbit;
  }
  bool operator!=(const PersistentState& o) const noexcept { return !(*this == o); }
};

//! HexSat: the DuPS pixels' propellant as fsw books it (the pixel scheduler's table,
//! propellant_account.hpp), kept so that a restarted fsw does not take a spent plate for a
//! full one -- and every DupsStatus report after the restart for a mismatch.
struct PropellantBook {
  static constexpr std::size_t kMaxPixels = 4096;  //!< pixel_layout.hpp's default capacity
  std::uint16_t pixels = 0;                        //!< pixels in the table; 0: no book
  std::array<float, kMaxPixels> fuel{};            //!< [-] of a full pixel, in [0, 1]
  std::bitset<kMaxPixels> failed;
  //! Pixels not full or failed (the file's pixel lines).
  std::size_t partial() const noexcept;
  bool same_as(const PropellantBook& o) const noexcept;
};

//! Who keeps a book (the HexSat's pointing controller): fills it on the cycle side.
class BookSource {
 public:
  virtual void write_book(PropellantBook& out) const noexcept = 0;

 protected:
  ~BookSource() = default;
};

struct ParameterSnapshot {
  PersistentState state;
  PropellantBook book;
  std::size_t count = 0;
  std::array<std::uint16_t, ParameterStore::kMaxParameters> ids{};
  std::array<const char*, ParameterStore::kMaxParameters> names{};  //!< into the store's table: it must outlive the snapshot
  std::array<double, ParameterStore::kMaxParameters> values{};
};

//! The persistent parameters of the store and the state (no heap).
void take_snapshot(const ParameterStore& store, const PersistentState& state, ParameterSnapshot& out) noexcept;

//! The file's text into buf (no heap). Returns its length, 0 if buf is too small.
std::size_t format_parameter_file(const ParameterSnapshot& s, const char* mission, char* buf,
                                  std::size_t size) noexcept;

//! CRC-32 (IEEE 802.3, reflected, as zlib's crc32).
std::uint32_t crc32(const char* data, std::size_t size) noexcept;

enum class LoadStatus : std::uint8_t {
  kOk = 0,
  kMissing = 1,
  kUnreadable = 2,
  kBadHeader = 3,
  kBadChecksum = 4,       //!< also a truncated file: the crc32 line is missing or wrong
  kMalformed = 5,
  kWrongMission = 6,
  kParameterMismatch = 7, //!< unknown id, name not matching the id, value out of range
  kForeign = 8,           //!< exists but is not a parameter file: never overwritten
};
const char* describe(LoadStatus s) noexcept;

struct LoadResult {
  LoadStatus status = LoadStatus::kMissing;
  PersistentState state;
  PropellantBook book;
  std::vector<std::pair<std::uint16_t, double>> values;
  std::string detail;  //!< what was wrong, for the log
};

LoadResult parse_parameter_file(const std::string& text, const std::string& mission,
                                const ParameterStore& store);
LoadResult read_parameter_file(const std::string& path, const std::string& mission,
                               const ParameterStore& store);

struct BootLoad {
  LoadStatus main = LoadStatus::kMissing;
  LoadStatus backup = LoadStatus::kMissing;
  std::size_t loaded = 0;             //!< parameters taken from the file (or the backup)
  bool loaded_from_backup = false;    //!< PATH was missing or corrupt, PATH.bak was used
  bool sequence_from_backup = false;
  bool sequence_lost = false;         //!< the main file was corrupt and so was the backup
  std::string detail;
  std::string refusal;                //!< non-empty: PATH or PATH.bak is kForeign (see above)
};

//! Why path or path.bak must not be used as mission's parameter file, or "" if they may be
//! (they are its parameter files, possibly damaged, or absent).
std::string foreign_parameter_file(const std::string& path, const std::string& mission);

//! Boot: applies PATH (or PATH.bak, or defaults) to store, state and book (if given) as
//! described above. With a refusal set, all are the defaults and nothing must be written.
BootLoad load_at_boot(const std::string& path, const std::string& mission, ParameterStore& store,
                      PersistentState& state, PropellantBook* book = nullptr);

//! Atomic replace of path: path.tmp written, fsync, rename, fsync of the directory.
//! 0 on success, else errno.
int write_file_atomically(const std::string& path, const char* data, std::size_t size) noexcept;

class ParameterPersistence final : public Component {
 public:
  ParameterPersistence(const ParameterStore& store, const PersistentState& state,
                       std::string path, std::string mission, EventQueue& events);
  const char* name() const noexcept override { return "parameter_persistence"; }
  //! Background slot of the cycle: hands a changed snapshot over (try_lock, no I/O) and
  //! reports write failures of the service thread as events.
  void run(const CycleContext& ctx) noexcept override;
  //! Start-up: the book is taken from source every interval_s of cycle time (> 0) and
  //! persisted with the rest when it changed. start: the book loaded at boot (it is on
  //! disk already, so an unchanged book is not written again).
  void keep_book(const BookSource& source, double interval_s, const PropellantBook& start) noexcept;
  //! Takes the book now, whatever the interval (shutdown: the next run() hands it over).
  void take_book() noexcept;

  //! Service thread: writes the pending snapshot, if any. True if something was written.
  bool service() noexcept;
  bool pending() noexcept;
  std::uint64_t writes() const noexcept { return writes_.load(std::memory_order_relaxed); }
  std::uint64_t failures() const noexcept { return failures_.load(std::memory_order_relaxed); }
  const std::string& path() const noexcept { return path_; }

 private:
  const ParameterStore& store_;
  const PersistentState& state_;
  std::string path_;
  std::string backup_path_;
  std::string mission_;
  EventQueue& events_;

  // Cycle side
  bool handed_any_ = false;
  std::uint32_t handed_generation_ = 0;
  PersistentState handed_state_;
  std::uint64_t reported_failures_ = 0;
  ParameterSnapshot staging_;
  const BookSource* book_source_ = nullptr;
  double book_interval_s_ = 0.0;
  double book_taken_s_ = 0.0;
  bool book_taken_ = false;
  bool book_dirty_ = false;
  PropellantBook book_now_;
  PropellantBook handed_book_;

  // Shared
  std::mutex mutex_;
  ParameterSnapshot mailbox_;
  bool mailbox_full_ = false;
  std::atomic<std::uint64_t> writes_{0};
  std::atomic<std::uint64_t> failures_{0};
  std::atomic<int> last_errno_{0};

  // Service-thread side
  ParameterSnapshot writing_;
  std::array<char, 131072> text_{};  // a full book of 4096 partial pixels is ~100 kB
};

}  // namespace pixelrig::fsw
