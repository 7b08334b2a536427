// parameter_file: text format with CRC-32, atomic writes, boot loading, the hand-off.
#include "parameter_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <bitset>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace pixelrig::fsw {
namespace {

constexpr const char* kHeaderComment =
    "# pixelrig fsw parameter file: written by fsw, checked by its crc32; do not edit\n";
constexpr std::size_t kMagicLength = 29;  // "# pixelrig fsw parameter file"
constexpr const char* kFormatLine = "format ";

// A text that starts like ours (or is a cut-short start of it: a truncated write is
// damage, not someone else's file). Empty counts: there is nothing in it to lose.
bool starts_like(const std::string& text, const char* start, std::size_t length) noexcept {
  const std::size_t n = text.size() < length ? text.size() : length;
  return text.compare(0, n, start, n) == 0;
}

bool looks_like_parameter_file(const std::string& head) noexcept {
  return starts_like(head, kHeaderComment, kMagicLength) || starts_like(head, kFormatLine, 7);
}


int write_all(int fd, const char* data, std::size_t size) noexcept {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

const char* describe(LoadStatus s) noexcept {
  switch (s) {
    case LoadStatus::kOk: return "ok";
    case LoadStatus::kMissing: return "missing";
    case LoadStatus::kUnreadable: return "unreadable";
    case LoadStatus::kBadHeader: return "bad header";
    case LoadStatus::kBadChecksum: return "bad checksum (corrupt or truncated)";
    case LoadStatus::kMalformed: return "malformed line";
    case LoadStatus::kWrongMission: return "another mission's file";
    case LoadStatus::kParameterMismatch: return "parameter not in the table or out of range";
    case LoadStatus::kForeign: return "not a parameter file";
  }
  return "?";
}

std::uint32_t crc32(const char* data, std::size_t size) noexcept {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= static_cast<std::uint8_t>(data[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::size_t PropellantBook::partial() const noexcept {
  std::size_t n = 0;
  for (std::size_t i = 0; i < pixels && i < kMaxPixels; ++i) n += (fuel[i] < 1.0f || failed[i]) ? 1 : 0;
  return n;
}

bool PropellantBook::same_as(const PropellantBook& o) const noexcept {
  if (pixels != o.pixels) return false;
  for (std::size_t i = 0; i < pixels && i < kMaxPixels; ++i) {
    if (fuel[i] != o.fuel[i] || failed[i] != o.failed[i]) return false;
  }
  return true;
}

void take_snapshot(const ParameterStore& store, const PersistentState& state, ParameterSnapshot& out) noexcept {
  out.state = state;
  out.count = 0;
  for (std::size_t i = 0; i < store.size(); ++i) {
    const ParameterDecl& d = store.decl(i);
    if (!d.persistent) continue;
    out.ids[out.count] = d.id;
    out.names[out.count] = d.name.c_str();
    out.values[out.count] = store.value(i);
    ++out.count;
  }
}

std::size_t format_parameter_file(const ParameterSnapshot& s, const char* mission, char* buf,
                                  std::size_t size) noexcept {
  std::size_t used = 0;
  auto put = [&](const char* fmt_text, auto... args) {
    if (used >= size) return false;
    const int n = std::snprintf(buf + used, size - used, fmt_text, args...);
    if (n < 0 || static_cast<std::size_t>(n) >= size - used) {
      used = size;
      return false;
    }
    used += static_cast<std::size_t>(n);
    return true;
  };
  put("%s", kHeaderComment);
  put("format 2\nmission %s\ntc_sequence %" PRIu32 "\nhall_deorbit %d\n", mission, s.state.tc_sequence,
      s.state.hall_deorbit ? 1 : 0);
  for (std::size_t i = 0; i < s.count; ++i) {
    put("param %u %s %.17g\n", static_cast<unsigned>(s.ids[i]), s.names[i], s.values[i]);
  }
  if (s.book.pixels > 0) {
    put("book %u %zu\n", static_cast<unsigned>(s.book.pixels), s.book.partial());
    for (std::size_t i = 0; i < s.book.pixels && i < PropellantBook::kMaxPixels; ++i) {
      if (s.book.fuel[i] < 1.0f || s.book.failed[i]) {
        put("pixel %zu %.9g %d\n", i, static_cast<double>(s.book.fuel[i]), s.book.failed[i] ? 1 : 0);
      }
    }
  }
  put("end %zu\n", s.count);
  if (used >= size) return 0;
  const std::uint32_t crc = crc32(buf, used);
  if (!put("crc32 %08" PRIx32 "\n", crc)) return 0;
  return used;
}

LoadResult parse_parameter_file(const std::string& text, const std::string& mission,
                                const ParameterStore& store) {
  LoadResult r;
  if (!looks_like_parameter_file(text)) {
    r.status = LoadStatus::kForeign;
    r.detail = "neither the header comment nor a format line at its start";
    return r;
  }
  const std::size_t crc_at = text.rfind("crc32 ");
  if (crc_at == std::string::npos || (crc_at > 0 && text[crc_at - 1] != '\n')) {
    r.status = LoadStatus::kBadChecksum;
    r.detail = "no crc32 line (truncated?)";
    return r;
  }
  unsigned long crc_file = 0;
  {
    const std::string line = text.substr(crc_at + 6);
    char* end = nullptr;
    crc_file = std::strtoul(line.c_str(), &end, 16);
    // Exactly 8 hex digits and the newline: a truncated crc32 line is a bad checksum.
    if (line.size() != 9 || line[8] != '\n' || end != line.c_str() + 8) {
      r.status = LoadStatus::kBadChecksum;
      r.detail = "unreadable crc32 line";
      return r;
    }
  }
  if (crc32(text.data(), crc_at) != static_cast<std::uint32_t>(crc_file)) {
    r.status = LoadStatus::kBadChecksum;
    r.detail = "crc32 does not match the content";
    return r;
  }
  std::istringstream lines(text.substr(0, crc_at));
  std::string line;
  bool have_format = false, have_mission = false, have_sequence = false, have_deorbit = false, have_end = false;
  std::size_t params = 0;
  bool have_book = false;
  std::size_t book_lines = 0, pixel_lines = 0;
  std::bitset<PropellantBook::kMaxPixels> seen;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (have_end) {
      r.status = LoadStatus::kMalformed;
      r.detail = "content after 'end'";
      return r;
    }
    std::istringstream f(line);
    std::string key;
    f >> key;
    if (key == "format") {
      int v = 0;
      if (!(f >> v) || (v != 1 && v != 2)) {
        r.status = LoadStatus::kBadHeader;
        r.detail = "format is not 1 or 2";
        return r;
      }
      have_format = true;
    } else if (key == "mission") {
      std::string m;
      f >> m;
      if (m != mission) {
        r.status = LoadStatus::kWrongMission;
        r.detail = "file of mission '" + m + "', this is " + mission;
        return r;
      }
      have_mission = true;
    } else if (key == "tc_sequence") {
      unsigned long long v = 0;
      if (!(f >> v) || v > 0xFFFFFFFFull) {
        r.status = LoadStatus::kMalformed;
        r.detail = "tc_sequence";
        return r;
      }
      r.state.tc_sequence = static_cast<std::uint32_t>(v);
      have_sequence = true;
    } else if (key == "hall_deorbit") {
      int v = -1;
      if (!(f >> v) || (v != 0 && v != 1)) {
        r.status = LoadStatus::kMalformed;
        r.detail = "hall_deorbit";
        return r;
      }
      r.state.hall_deorbit = v == 1;
      have_deorbit = true;
    } else if (key == "param") {
      unsigned id = 0;
      std::string name, value_text;
      if (!(f >> id >> name >> value_text) || id > 65535) {
        r.status = LoadStatus::kMalformed;
        r.detail = "param line '" + line + "'";
        return r;
      }
      char* end = nullptr;
      const double v = std::strtod(value_text.c_str(), &end);
      if (end == value_text.c_str() || *end != '\0') {
        r.status = LoadStatus::kMalformed;
        r.detail = "param value '" + value_text + "'";
        return r;
      }
      const std::size_t index = store.index_of_id(static_cast<std::uint16_t>(id));
      if (index == ParameterStore::kNotFound || store.decl(index).name != name ||
          store.check(static_cast<std::uint16_t>(id), v) != SetResult::kOk) {
        r.status = LoadStatus::kParameterMismatch;
        r.detail = "param " + std::to_string(id) + " " + name + " " + value_text;
        return r;
      }
      r.values.emplace_back(static_cast<std::uint16_t>(id), v);
      ++params;
    } else if (key == "book") {
      unsigned long pixels = 0;
      if (have_book || !(f >> pixels >> book_lines) || pixels == 0 || pixels > PropellantBook::kMaxPixels ||
          book_lines > pixels) {
        r.status = LoadStatus::kMalformed;
        r.detail = "book line '" + line + "' (one, with 1.." + std::to_string(PropellantBook::kMaxPixels) +
                   " pixels and at most that many pixel lines)";
        return r;
      }
      r.book.pixels = static_cast<std::uint16_t>(pixels);
      r.book.fuel.fill(1.0f);
      have_book = true;
    } else if (key == "pixel") {
      unsigned long pixel = 0;
      std::string fuel_text;
      int failed = -1;
      char* end = nullptr;
      const bool read = have_book && static_cast<bool>(f >> pixel >> fuel_text >> failed);
      const double fuel = read ? std::strtod(fuel_text.c_str(), &end) : -1.0;
      if (!read || pixel >= r.book.pixels || seen[pixel] || end == fuel_text.c_str() || *end != '\0' ||
          !(fuel >= 0.0 && fuel <= 1.0) || (failed != 0 && failed != 1)) {
        r.status = LoadStatus::kMalformed;
        r.detail = "pixel line '" + line + "' (after the book line; a pixel of the book, once, fuel in [0, 1], "
                   "failed 0 or 1)";
        return r;
      }
      seen.set(pixel);
      r.book.fuel[pixel] = static_cast<float>(fuel);
      r.book.failed[pixel] = failed == 1;
      ++pixel_lines;
    } else if (key == "end") {
      if (have_book && pixel_lines != book_lines) {
        r.status = LoadStatus::kMalformed;
        r.detail = "the book announces " + std::to_string(book_lines) + " pixel lines, " +
                   std::to_string(pixel_lines) + " follow";
        return r;
      }
      std::size_t n = 0;
      if (!(f >> n) || n != params) {
        r.status = LoadStatus::kMalformed;
        r.detail = "end count does not match the param lines";
        return r;
      }
      have_end = true;
    } else {
      r.status = LoadStatus::kMalformed;
      r.detail = "unknown line '" + line + "'";
      return r;
    }
  }
  if (!have_format || !have_mission) {
    r.status = LoadStatus::kBadHeader;
    r.detail = "format or mission line missing";
    return r;
  }
  if (!have_sequence || !have_deorbit || !have_end) {
    r.status = LoadStatus::kMalformed;
    r.detail = "tc_sequence, hall_deorbit or end line missing";
    return r;
  }
  r.status = LoadStatus::kOk;
  return r;
}

LoadResult read_parameter_file(const std::string& path, const std::string& mission,
                               const ParameterStore& store) {
  std::ifstream in(path, std::ios::binary);
  LoadResult r;
  if (!in) {
    r.status = ::access(path.c_str(), F_OK) == 0 ? LoadStatus::kUnreadable : LoadStatus::kMissing;
    r.detail = r.status == LoadStatus::kMissing ? "no file" : "cannot be read";
    return r;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_parameter_file(text.str(), mission, store);
}

std::string foreign_parameter_file(const std::string& path, const std::string& mission) {
  for (const std::string& p : {path, path + ".bak"}) {
    std::ifstream in(p, std::ios::binary);
    if (!in) continue;  // absent or unreadable: nothing of someone else's to overwrite
    std::ostringstream text;
    text << in.rdbuf();
    if (!looks_like_parameter_file(text.str())) {
      return p + " exists and is not a parameter file (no '# pixelrig fsw parameter file' "
                 "header, no format line); refusing to overwrite it";
    }
    // The mission line comes before any parameter: an empty table is enough to reach it.
    const LoadResult r = parse_parameter_file(text.str(), mission, ParameterStore(std::vector<ParameterDecl>{}));
    if (r.status == LoadStatus::kWrongMission) {
      return p + " is an intact parameter file of another mission (" + r.detail + "); refusing to overwrite it";
    }
  }
  return "";
}

BootLoad load_at_boot(const std::string& path, const std::string& mission, ParameterStore& store,
                      PersistentState& state, PropellantBook* book) {
  BootLoad b;
  store.reset_to_defaults();
  state = PersistentState{};
  if (book) *book = PropellantBook{};
  b.refusal = foreign_parameter_file(path, mission);
  if (!b.refusal.empty()) {
    b.main = LoadStatus::kForeign;
    b.detail = b.refusal;
    return b;
  }
  const LoadResult main = read_parameter_file(path, mission, store);
  b.main = main.status;
  b.detail = main.detail;
  if (main.status == LoadStatus::kOk) {
    for (const auto& [id, v] : main.values) store.set(id, v);
    b.loaded = main.values.size();
    state = main.state;
    if (book) *book = main.book;
    return b;
  }
  // The backup, if intact, in full: the defaults would throw tuned values away, and the
  // first write would then put the defaults over the backup too.
  const LoadResult backup = read_parameter_file(path + ".bak", mission, store);
  b.backup = backup.status;
  if (backup.status == LoadStatus::kOk) {
    for (const auto& [id, v] : backup.values) store.set(id, v);
    b.loaded = backup.values.size();
    b.loaded_from_backup = true;
    state = backup.state;
    if (book) *book = backup.book;
    b.sequence_from_backup = true;
  } else if (main.status != LoadStatus::kMissing) {
    b.sequence_lost = true;
  }
  return b;
}

int write_file_atomically(const std::string& path, const char* data, std::size_t size) noexcept {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) return errno;
  int err = write_all(fd, data, size);
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && ::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    return err;
  }
  // The rename is durable once the directory is.
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    if (::fsync(dfd) != 0) err = errno;
    ::close(dfd);
  }
  return err;
}

ParameterPersistence::ParameterPersistence(const ParameterStore& store, const PersistentState& state,
                                           std::string path, std::string mission, EventQueue& events)
    : store_(store),
      state_(state),
      path_(std::move(path)),
      backup_path_(path_ + ".bak"),
      mission_(std::move(mission)),
      events_(events) {}

void ParameterPersistence::keep_book(const BookSource& source, double interval_s,
                                     const PropellantBook& start) noexcept {
  book_source_ = &source;
  book_interval_s_ = interval_s > 0.0 ? interval_s : 1.0;
  book_now_ = start;
  handed_book_ = start;
}

void ParameterPersistence::take_book() noexcept {
  if (!book_source_) return;
  book_source_->write_book(book_now_);
  book_dirty_ = !book_now_.same_as(handed_book_);
}

void ParameterPersistence::run(const CycleContext& ctx) noexcept {
  const std::uint64_t failures = failures_.load(std::memory_order_relaxed);
  if (failures != reported_failures_) {
    reported_failures_ = failures;
    events_.emit(EventId::kParametersWriteFailed, last_errno_.load(std::memory_order_relaxed));
  }
  if (book_source_ && (!book_taken_ || ctx.time_s - book_taken_s_ >= book_interval_s_)) {
    take_book();
    book_taken_ = true;
    book_taken_s_ = ctx.time_s;
  }
  if (handed_any_ && store_.generation() == handed_generation_ && state_ == handed_state_ && !book_dirty_) return;
  take_snapshot(store_, state_, staging_);
  staging_.book = book_now_;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // the service thread is copying: next cycle
  mailbox_ = staging_;
  mailbox_full_ = true;
  handed_any_ = true;
  handed_generation_ = store_.generation();
  handed_state_ = state_;
  handed_book_ = book_now_;
  book_dirty_ = false;
}

bool ParameterPersistence::pending() noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  return mailbox_full_;
}

bool ParameterPersistence::service() noexcept {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!mailbox_full_) return false;
    writing_ = mailbox_;
    mailbox_full_ = false;
  }
  const std::size_t n = format_parameter_file(writing_, mission_.c_str(), text_.data(), text_.size());
  int err = n == 0 ? ENOSPC : write_file_atomically(path_, text_.data(), n);
  if (err == 0) err = write_file_atomically(backup_path_, text_.data(), n);
  if (err != 0) {
    last_errno_.store(err, std::memory_order_relaxed);
    failures_.fetch_add(1, std::memory_order_relaxed);
  } else {
    writes_.fetch_add(1, std::memory_order_relaxed);
  }
  return true;
}

}  // namespace pixelrig::fsw
