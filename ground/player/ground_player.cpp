// ground_player: replays frames from the ground store onto a CAN interface and/or the
// ground link's DDS topic, keeping each frame's recorded spacing scaled by a speed factor
// (0.1x to 1000x) or as fast as possible, payload untouched. Started by
// `pixelrig_ground replay` (which also marks a replay into fsw, see ground/README.md).
//
//   ground_player --store DIR [--can IFACE] [--dds] [--dry-run] [--source NAME]... [--from S] [--to S]
//                 [--seek S] [--speed X | --asap] [--loop N] [--paused]
//
// Times (--from, --to, --seek, "seek") are seconds from the store's first frame.
// Control, one command per stdin line: pause | resume | step | seek S | speed X|asap | quit
// ("step" while paused sends the next frame and stays paused).
// stdout: ready first_s=<> last_s=<> | progress sent=<n> at=<s> | paused at=<s> | resumed |
//         seeked at=<s> | speed <x> | loop <k> |
//         done sent=<n> skipped=<n> late_median_us=<> late_p99_us=<>
// (late_*: the player's own send time after the due time; the receiver's view is what the
// tests and the benchmark measure.)
// A damaged store is replayed as far as it can be read: every readable frame is sent, and at
// the end each damaged place is said on stderr ("ground_player: DAMAGE: <file>: frames a..b
// (after x s, before y s): n rows unreadable, lost").
// Exit status: 0 done or quit; 1 a send failed or the store is damaged; 2 usage or setup error.
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdarg>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>

#include "link_topics.hpp"
#include "schedule.hpp"
#include "socketcan.hpp"
#include "stop_signals.hpp"
#include "store.hpp"

namespace sc = pixelrig::socketcan;
using pixelrig::ground::Record;
using pixelrig::ground::Schedule;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// Sleeps until the monotonic time due_ns: the kernel's sleep for most of it, then a spin
// for the last spin_ns. The spin margin adapts: it follows twice the worst recent wake-up
// lateness of the sleep (tens of microseconds on a quiet host, milliseconds in a busy VM),
// so that the frame goes out on time without spinning through every gap.
class Waiter {
 public:
  explicit Waiter(std::int64_t min_spin_ns) : min_spin_ns_(min_spin_ns), spin_ns_(min_spin_ns) {}

  void wait_until(std::int64_t due_ns, const std::atomic<bool>& interrupt) {
    while (!interrupt) {
      const std::int64_t now = monotonic_ns();
      const std::int64_t left = due_ns - now;
      if (left <= 0) return;
      if (left > spin_ns_) {
        // At most 20 ms at a time, so that control commands stay responsive.
        const std::int64_t target = now + std::min<std::int64_t>(left - spin_ns_, 20000000);
        timespec ts{static_cast<time_t>(target / 1000000000), static_cast<long>(target % 1000000000)};
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
        const std::int64_t overshoot = monotonic_ns() - target;
        // Worst recent overshoot, decaying by 1/64 per sleep.
        worst_ns_ = std::max(overshoot, worst_ns_ - worst_ns_ / 64);
        spin_ns_ = std::clamp<std::int64_t>(2 * worst_ns_, min_spin_ns_, 5000000);
      }
    }
  }

 private:
  const std::int64_t min_spin_ns_;
  std::int64_t spin_ns_;
  std::int64_t worst_ns_ = 0;
};

struct Commands {
  std::mutex mutex;
  std::deque<std::string> lines;
  std::atomic<bool> pending{false};

  void push(std::string line) {
    std::lock_guard<std::mutex> lock(mutex);
    lines.push_back(std::move(line));
    pending = true;
  }
  bool pop(std::string& line) {
    std::lock_guard<std::mutex> lock(mutex);
    if (lines.empty()) {
      pending = false;
      return false;
    }
    line = std::move(lines.front());
    lines.pop_front();
    pending = !lines.empty();
    return true;
  }
};

// Reads stdin line by line with read(2) (stdio's buffering would hide lines from poll()).
// Returns 1 with a line, 0 on timeout, -1 at end of input.
int read_line(std::string& pending, std::string& line, int timeout_ms) {
  while (true) {
    const std::size_t nl = pending.find('\n');
    if (nl != std::string::npos) {
      line = pending.substr(0, nl);
      pending.erase(0, nl + 1);
      return 1;
    }
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready == 0) return 0;
    if (ready < 0) return errno == EINTR ? 0 : -1;
    char buffer[4096];
    const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
    if (n <= 0) {
      if (!pending.empty()) {
        line.swap(pending);
        pending.clear();
        return 1;
      }
      return -1;
    }
    pending.append(buffer, static_cast<std::size_t>(n));
  }
}

void read_commands(Commands& commands) {
  std::string pending, text;
  while (!g_stop) {
    const int got = read_line(pending, text, 100);
    if (got < 0) return;  // end of input: keep playing
    if (got == 0) continue;
    while (!text.empty() && (text.back() == '\r' || text.back() == ' ')) text.pop_back();
    if (!text.empty()) commands.push(text);
  }
}

void say(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void say(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  std::vfprintf(stdout, fmt, args);
  va_end(args);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

void usage(FILE* to) {
  std::fputs(
      "usage: ground_player --store DIR [--can IFACE] [--dds] [options]\n"
      "  --can IFACE        replay onto this CAN interface\n"
      "  --dds              replay onto the DDS topic (--dds-topic, default downlink), marked REPLAYED\n"
      "  --dry-run          send nowhere: read and pace the store as a replay would (checks it)\n"
      "  --dds-wait-readers N  before the first frame, wait for N matched DDS readers (up to\n"
      "                     --dds-wait-s, default 10): frames sent before a reader matched are lost\n"
      "  --source NAME      replay only frames of this source (repeatable; default: the store's\n"
      "                     only source; a store with several needs a choice)\n"
      "  --from S, --to S   the range, in seconds from the store's first frame (default: all)\n"
      "  --seek S           start at S (within the range) instead of its start\n"
      "  --speed X          speed factor, 0.1 to 1000 (default 1)\n"
      "  --asap             as fast as possible\n"
      "  --loop N           play the range N times (0: until stopped; default 1)\n"
      "  --paused           start paused (then 'resume' or 'step' on stdin)\n"
      "  --spin-us US       busy-wait at least the last US microseconds before a frame (default 50;\n"
      "                     more when sleeps wake up late, up to 5 ms)\n"
      "  --rt-priority P    SCHED_FIFO priority P for the sending thread (default 0: off)\n"
      "  --progress         a progress line every 0.5 s\n"
      "  --domain D, --profile FILE   DDS domain and Fast DDS profile (see ground/README.md)\n"
      "stdin commands: pause | resume | step | seek S | speed X|asap | quit\n",
      to);
}

bool parse_seconds(const char* text, double& value) {
  char* end = nullptr;
  value = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(value);
}

}  // namespace

int main(int argc, char** argv) {
  std::string store_path, interface;
  bool use_dds = false, start_paused = false, progress = false, dry_run = false;
  pixelrig::ground::LinkTopic dds_topic = pixelrig::ground::LinkTopic::downlink;
  std::vector<std::string> sources;
  double from_s = -1e300, to_s = 1e300, seek_s = std::nan(""), speed = 1.0;
  long loops = 1;
  int rt_priority = 0, dds_wait_readers = 0;
  double dds_wait_s = 10.0;
  std::int64_t spin_ns = 50000;
  pixelrig::ground::ParticipantOptions dds_options;
  dds_options.participant_name = "ground_player";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "ground_player: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    auto seconds = [&](double& out) {
      const char* text = value();
      if (!parse_seconds(text, out)) {
        std::fprintf(stderr, "ground_player: %s wants seconds, got '%s'\n", a.c_str(), text);
        std::exit(2);
      }
    };
    if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    } else if (a == "--store") {
      store_path = value();
    } else if (a == "--can") {
      interface = value();
    } else if (a == "--dds") {
      use_dds = true;
    } else if (a == "--dry-run") {
      dry_run = true;
    } else if (a == "--dds-topic") {
      if (!pixelrig::ground::parse_topic(value(), dds_topic)) {
        std::fprintf(stderr, "ground_player: --dds-topic must be downlink or uplink\n");
        return 2;
      }
    } else if (a == "--dds-wait-readers") {
      dds_wait_readers = std::atoi(value());
    } else if (a == "--dds-wait-s") {
      dds_wait_s = std::atof(value());
    } else if (a == "--source") {
      sources.emplace_back(value());
    } else if (a == "--from") {
      seconds(from_s);
    } else if (a == "--to") {
      seconds(to_s);
    } else if (a == "--seek") {
      seconds(seek_s);
    } else if (a == "--speed") {
      seconds(speed);
      if (speed == 0.0 || !Schedule::valid_speed(speed)) {
        std::fprintf(stderr, "ground_player: --speed must be between 0.1 and 1000 (or --asap)\n");
        return 2;
      }
    } else if (a == "--asap") {
      speed = 0.0;
    } else if (a == "--loop") {
      loops = std::atol(value());
      if (loops < 0) {
        std::fprintf(stderr, "ground_player: --loop must be >= 0\n");
        return 2;
      }
    } else if (a == "--paused") {
      start_paused = true;
    } else if (a == "--spin-us") {
      spin_ns = static_cast<std::int64_t>(std::atof(value()) * 1000.0);
    } else if (a == "--rt-priority") {
      rt_priority = std::atoi(value());
    } else if (a == "--progress") {
      progress = true;
    } else if (a == "--domain") {
      dds_options.domain = std::atoi(value());
    } else if (a == "--profile") {
      dds_options.profile_path = value();
    } else {
      std::fprintf(stderr, "ground_player: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (store_path.empty() || (interface.empty() && !use_dds && !dry_run)) {
    std::fprintf(stderr,
                 "ground_player: give --store DIR and at least one of --can IFACE, --dds, --dry-run (see --help)\n");
    return 2;
  }
  if (from_s > to_s) {
    std::fprintf(stderr, "ground_player: --from is after --to\n");
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  std::string error;
  pixelrig::ground::StoreCursor cursor;
  if (!cursor.open(store_path, error)) {
    std::fprintf(stderr, "ground_player: %s\n", error.c_str());
    return 2;
  }
  if (sources.empty()) {
    if (cursor.sources().size() > 1) {
      std::string names;
      for (const std::string& s : cursor.sources()) names += " --source " + s;
      std::fprintf(stderr,
                   "ground_player: the store has %zu sources; choose what to replay:%s (one or more)\n",
                   cursor.sources().size(), names.c_str());
      return 2;
    }
    sources = cursor.sources();
  }
  const std::int64_t origin = cursor.first_ns();
  auto to_ns = [&](double s) -> std::int64_t {
    if (s <= -1e299) return INT64_MIN;
    if (s >= 1e299) return INT64_MAX;
    // Beyond what 64-bit ns hold (about 292 years): the range's open end.
    const double ns = static_cast<double>(origin) + s * 1e9;
    if (ns >= 9.2e18) return INT64_MAX;
    if (ns <= -9.2e18) return INT64_MIN;
    return origin + static_cast<std::int64_t>(std::llround(s * 1e9));
  };
  auto to_s_rel = [&](std::int64_t ns) { return static_cast<double>(ns - origin) * 1e-9; };
  const std::int64_t range_from = to_ns(from_s), range_to = to_ns(to_s);
  std::int64_t start_at = range_from;
  if (!std::isnan(seek_s)) start_at = std::max(range_from, to_ns(seek_s));

  sc::Socket can;
  if (!interface.empty()) {
    sc::Options o;
    o.report_error_frames = false;
    const sc::Filter none{0x1FFFFFFF, 0x1FFFFFFF, true};  // send only
    if (sc::Error e = can.open(interface.c_str(), &none, 1, o); e != sc::Error::none) {
      std::fprintf(stderr, "ground_player: %s: %s\n", interface.c_str(), sc::describe(e));
      return 2;
    }
  }
  std::unique_ptr<pixelrig::ground::DdsLink> link;
  eprosima::fastdds::dds::DataWriter* writer = nullptr;
  if (use_dds) {
    link = std::make_unique<pixelrig::ground::DdsLink>();
    if (!link->open(dds_options, error) || (writer = link->writer(dds_topic, error)) == nullptr) {
      std::fprintf(stderr, "ground_player: %s\n", error.c_str());
      return 2;
    }
  }
  if (writer != nullptr && dds_wait_readers > 0) {
    // Volatile topic: frames written before a reader has matched never reach it.
    const int matched = pixelrig::ground::wait_for_readers(writer, dds_wait_readers, dds_wait_s, &g_stop);
    if (matched < dds_wait_readers) {
      std::fprintf(stderr, "ground_player: only %d DDS reader(s) after %.1f s; replaying anyway\n", matched,
                   dds_wait_s);
    }
  }
  if (rt_priority > 0) {
    sched_param param{};
    param.sched_priority = rt_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      std::fprintf(stderr, "ground_player: --rt-priority: %s (going on without)\n", std::strerror(errno));
    }
    mlockall(MCL_CURRENT | MCL_FUTURE);
  }

  Commands commands;
  {
    const pixelrig::ground::StopSignalsBlocked in_the_reader;  // stop_signals.hpp
    std::thread reader([&] { read_commands(commands); });
    reader.detach();
  }

  if (!cursor.start(start_at, range_to, sources, error)) {
    std::fprintf(stderr, "ground_player: %s\n", error.c_str());
    return 2;
  }
  say("ready first_s=%.9f last_s=%.9f", to_s_rel(std::max(range_from, cursor.first_ns())),
      to_s_rel(std::min(range_to, cursor.last_ns())));

  Schedule schedule;
  Waiter waiter(spin_ns);
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // 1 ns: no 50 us default slack on each sleep
  // The player's own lateness, per microsecond up to 100 ms (then the last bucket).
  std::vector<std::uint64_t> late_us(100001, 0);
  std::uint64_t sent = 0, skipped = 0, dds_sequence = 0;
  long loop = 1;
  int rc = 0;
  Record record;
  bool have = cursor.next(record, error);
  bool anchored = false;
  int steps = 0;  // single steps asked for and not yet sent
  std::int64_t last_sent_ns = start_at == INT64_MIN ? origin : start_at;
  std::int64_t next_progress = monotonic_ns();
  if (start_paused) schedule.pause(monotonic_ns());
  pixelrig::ground::LinkFrame sample;

  while (!g_stop) {
    std::string command;
    while (commands.pop(command)) {
      const std::int64_t now = monotonic_ns();
      double value = 0;
      if (command == "pause") {
        schedule.pause(now);
        say("paused at=%.6f", to_s_rel(last_sent_ns));
      } else if (command == "resume") {
        // After a seek or single steps the schedule starts again from the next frame.
        schedule.resume(now);
        if (have && (!anchored || steps < 0)) {
          schedule.start(record.t_ns, now, speed);
          anchored = true;
        }
        steps = 0;
        say("resumed");
      } else if (command == "step") {
        if (!schedule.paused()) schedule.pause(now);
        steps = std::max(steps, 0) + 1;
      } else if (command.rfind("seek ", 0) == 0 && parse_seconds(command.c_str() + 5, value)) {
        const std::int64_t at = std::clamp(to_ns(value), range_from, range_to);
        if (!cursor.start(at, range_to, sources, error)) {
          std::fprintf(stderr, "ground_player: seek: %s\n", error.c_str());
        }
        have = cursor.next(record, error);
        anchored = false;
        last_sent_ns = at;
        say("seeked at=%.6f", to_s_rel(at));
      } else if (command.rfind("speed ", 0) == 0) {
        const std::string v = command.substr(6);
        if (v == "asap") {
          value = 0.0;
        } else if (!parse_seconds(v.c_str(), value) || value == 0.0) {
          value = -1.0;
        }
        if (!Schedule::valid_speed(value)) {
          std::fprintf(stderr, "ground_player: speed must be 0.1 to 1000 or asap\n");
        } else {
          speed = value;
          if (have) schedule.set_speed(value, record.t_ns, now);
          say("speed %g", value);
        }
      } else if (command == "quit") {
        g_stop = true;
      } else {
        std::fprintf(stderr, "ground_player: unknown command '%s' (pause, resume, step, seek S, speed X, quit)\n",
                     command.c_str());
      }
    }
    if (g_stop) break;
    if (!have) {
      if (loops == 0 || loop < loops) {
        ++loop;
        if (!cursor.start(range_from, range_to, sources, error)) break;
        have = cursor.next(record, error);
        anchored = false;
        say("loop %ld", loop);
        if (!have) break;
        continue;
      }
      break;
    }
    if (schedule.paused() && steps <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    std::int64_t due = monotonic_ns();
    if (steps > 0) {
      // One frame now, then paused again; steps < 0 remembers that the schedule must be
      // re-anchored at the next resume.
      steps = steps == 1 ? -1 : steps - 1;
    } else {
      if (!anchored) {
        schedule.start(record.t_ns, monotonic_ns(), speed);
        anchored = true;
      }
      due = schedule.due(record.t_ns);
      waiter.wait_until(due, commands.pending);
      if (commands.pending) continue;  // a command first; this frame's due time is kept
    }
    const std::int64_t now = monotonic_ns();
    // Classic data/remote frames only: error frames and CAN FD cannot be sent on this bus.
    const bool sendable = (record.flags & (pixelrig::ground::kFlagError | pixelrig::ground::kFlagFd)) == 0;
    if (sendable) {
      if (can.is_open()) {
        sc::Frame f;
        f.id = record.can_id;
        f.extended = (record.flags & pixelrig::ground::kFlagExtended) != 0;
        f.remote = (record.flags & pixelrig::ground::kFlagRemote) != 0;
        f.length = f.remote ? record.dlc : record.size;
        f.data = record.data;
        const sc::Error e = can.send(f, 100);
        if (e != sc::Error::none) {
          std::fprintf(stderr, "ground_player: %s: send failed: %s\n", interface.c_str(), sc::describe(e));
          rc = 1;
        }
      }
      if (writer != nullptr && (record.flags & (pixelrig::ground::kFlagExtended | pixelrig::ground::kFlagRemote)) == 0) {
        pixelrig::ground::fill_link_frame(sample, record.can_id, record.size, record.data.data(),
                                          static_cast<std::uint64_t>(record.t_ns), ++dds_sequence,
                                          pixelrig::ground::FLAG_REPLAYED);
        if (!writer->write(&sample)) {
          std::fprintf(stderr, "ground_player: DDS write failed\n");
          rc = 1;
        }
      }
      ++sent;
      late_us[static_cast<std::size_t>(std::clamp<std::int64_t>((now - due) / 1000, 0, 100000))]++;
    } else {
      ++skipped;
    }
    last_sent_ns = record.t_ns;
    have = cursor.next(record, error);
    if (progress && now >= next_progress) {
      say("progress sent=%llu at=%.6f", static_cast<unsigned long long>(sent), to_s_rel(last_sent_ns));
      next_progress = now + 500000000;
    }
  }
  if (writer != nullptr) writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  double median_us = 0, p99_us = 0;
  if (sent > 0) {
    std::uint64_t seen = 0;
    bool have_median = false;
    for (std::size_t us = 0; us < late_us.size(); ++us) {
      seen += late_us[us];
      if (!have_median && seen * 2 >= sent) {
        median_us = static_cast<double>(us);
        have_median = true;
      }
      if (seen * 100 >= sent * 99) {
        p99_us = static_cast<double>(us);
        break;
      }
    }
  }
  say("done sent=%llu skipped=%llu late_median_us=%.1f late_p99_us=%.1f", static_cast<unsigned long long>(sent),
      static_cast<unsigned long long>(skipped), median_us, p99_us);
  link.reset();  // the DDS participant's shared memory is released here
  std::int64_t lost = 0;
  bool lost_unknown = false;
  for (const pixelrig::ground::StoreDamage& d : cursor.damage()) {
    std::fprintf(stderr, "ground_player: DAMAGE: %s\n", d.describe(origin).c_str());
    if (d.first_id != 0 || d.rows_lost != 0) {
      lost_unknown = lost_unknown || d.rows_lost < 0;
      lost += std::max<std::int64_t>(0, d.rows_lost);
    }
  }
  if (!cursor.damage().empty()) {
    std::fprintf(stderr, "ground_player: %zu damaged place(s) in the store: %lld rows lost%s; every readable frame was "
                 "replayed\n", cursor.damage().size(), static_cast<long long>(lost),
                 lost_unknown ? " and more (how many is unknown)" : "");
    rc = 1;
  }
  return rc;     // (the stdin reader thread is detached: exit ends it)
}
