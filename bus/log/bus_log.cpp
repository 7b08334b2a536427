// bus_log: the rig's log of every frame on one CAN interface, in candump -L's format
// (can-utils), byte for byte what `candump -L IFACE,#FFFFFFFF` writes:
//
//   bus_log IFACE [--period-ms N] [--receive-buffer BYTES]  > bus.log
//
//   (1798098755.278079) vcan0 123#1122334455667788      an 11-bit frame
//   (1798098755.278102) vcan0 12345678#00               a 29-bit frame
//   (1798098755.278130) vcan0 123#R3                    a remote frame, its DLC if not 0
//   (1798098755.278164) vcan0 20000040#0000000000000000 an error frame (CAN_ERR_FLAG | class)
//
// Why not candump: candump wakes for every frame, and under the VM's TCG a wake-up is
// dear: in a campaign run it used as much CPU as fsw (1.4 ms per step). bus_log sleeps
// --period-ms (default 20) and then drains what the socket holds with recvmmsg, so its
// cost follows time, not traffic. The kernel keeps each frame's receive time, so the times
// are the frames' own, not the drain's.
//
// The receive buffer (--receive-buffer, default 8 MiB: some 20,000 frames) holds the frames
// between drains. A frame the kernel dropped for lack of room is counted (SO_RXQ_OVFL): the
// log is then incomplete, and bus_log says so on stderr and exits 1. On SIGINT or SIGTERM it
// drains until the bus has been quiet for 100 ms (frames still on their way from a sender
// that just stopped), writes the last lines and ends.
//
// stderr, at the end: "bus_log: IFACE: N frames, D dropped". Exit status: 0 complete; 1
// frames were dropped or a write failed; 2 usage or setup error.
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "socketcan.hpp"

namespace sc = pixelrig::socketcan;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

constexpr char kHex[] = "0123456789ABCDEF";

// One line as candump -L prints it (can-utils lib.c, sprint_canframe; "%010ld.%06ld").
std::size_t format_line(const sc::Frame& f, const char* interface, char* out) {
  const std::uint64_t us = f.timestamp_ns / 1000u;
  int n = std::snprintf(out, 64, "(%010llu.%06llu) %s ", static_cast<unsigned long long>(us / 1000000u),
                        static_cast<unsigned long long>(us % 1000000u), interface);
  char* p = out + n;
  const bool long_id = f.error || f.extended;
  const std::uint32_t id = f.error ? (f.id | 0x20000000u) : f.id;
  for (int shift = long_id ? 28 : 8; shift >= 0; shift -= 4) *p++ = kHex[(id >> shift) & 0xF];
  *p++ = '#';
  if (f.remote) {
    *p++ = 'R';
    if (f.length > 0 && f.length <= 8) *p++ = kHex[f.length];
  } else {
    for (std::size_t i = 0; i < f.length; ++i) {
      *p++ = kHex[f.data[i] >> 4];
      *p++ = kHex[f.data[i] & 0xF];
    }
  }
  *p++ = '\n';
  return static_cast<std::size_t>(p - out);
}

void usage(FILE* to) {
  std::fprintf(to,
               "usage: bus_log IFACE [--period-ms N] [--receive-buffer BYTES] > bus.log\n"
               "  every frame on IFACE (error frames too) in candump -L's format, drained every\n"
               "  N ms (default 20) from a receive buffer of BYTES (default 8388608); exit 1 if\n"
               "  the kernel dropped any frame\n");
}

bool parse_int(const char* text, long lo, long hi, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string interface;
  long period_ms = 20, buffer_bytes = 8L << 20;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    } else if ((a == "--period-ms" || a == "--receive-buffer") && i + 1 < argc) {
      long& target = a == "--period-ms" ? period_ms : buffer_bytes;
      const bool ok = a == "--period-ms" ? parse_int(argv[i + 1], 1, 1000, target)
                                         : parse_int(argv[i + 1], 1024, 1L << 30, target);
      if (!ok) {
        std::fprintf(stderr, "bus_log: %s '%s': not a number in %s\n", a.c_str(), argv[i + 1],
                     a == "--period-ms" ? "1..1000" : "1024..1073741824");
        return 2;
      }
      ++i;
    } else if (!a.empty() && a[0] != '-' && interface.empty()) {
      interface = a;
    } else {
      std::fprintf(stderr, "bus_log: unexpected argument '%s'\n", a.c_str());
      usage(stderr);
      return 2;
    }
  }
  if (interface.empty()) {
    usage(stderr);
    return 2;
  }

  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  sc::Socket bus;
  sc::Options options;
  options.receive_buffer_bytes = static_cast<int>(buffer_bytes);
  options.report_error_frames = true;
  options.count_drops = true;
  if (const sc::Error e = bus.open(interface.c_str(), nullptr, 0, options); e != sc::Error::none) {
    std::fprintf(stderr, "bus_log: %s: %s\n", interface.c_str(), sc::describe(e));
    return 2;
  }
  static char out_buffer[1 << 20];
  std::setvbuf(stdout, out_buffer, _IOFBF, sizeof out_buffer);

  std::uint64_t frames = 0;
  bool write_failed = false;
  std::array<sc::Frame, 256> batch;
  char line[80];
  // Drains the socket; how many frames it held.
  const auto drain = [&]() -> std::size_t {
    std::size_t total = 0;
    for (;;) {
      sc::Error e = sc::Error::none;
      const std::size_t n = bus.receive_batch(batch.data(), batch.size(), e);
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t len = format_line(batch[i], interface.c_str(), line);
        write_failed |= std::fwrite(line, 1, len, stdout) != len;
      }
      total += n;
      if (e != sc::Error::none) {
        std::fprintf(stderr, "bus_log: %s: %s\n", interface.c_str(), sc::describe(e));
        break;
      }
      if (n < batch.size()) break;
    }
    frames += total;
    // Each drain's lines reach the file at once: a reader of the log (the rig) sees the bus
    // at most one period late, and a kill -9 loses at most one period.
    write_failed |= std::fflush(stdout) != 0;
    return total;
  };

  const auto period = std::chrono::milliseconds(period_ms);
  while (!g_stop) {
    std::this_thread::sleep_for(period);
    drain();
  }
  // Stopped: what is still on its way from a sender that just ended arrives within
  // microseconds; 100 ms of a quiet socket means it has all come.
  auto quiet_since = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - quiet_since < std::chrono::milliseconds(100)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (drain() > 0) quiet_since = std::chrono::steady_clock::now();
  }
  const std::uint32_t dropped = bus.dropped();
  std::fprintf(stderr, "bus_log: %s: %llu frames, %u dropped%s\n", interface.c_str(),
               static_cast<unsigned long long>(frames), dropped,
               dropped > 0 ? " (the receive buffer was full: the log is incomplete)" : "");
  if (write_failed) std::fprintf(stderr, "bus_log: writing the log failed: %s\n", std::strerror(errno));
  return dropped > 0 || write_failed ? 1 : 0;
}
