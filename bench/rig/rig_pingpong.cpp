// rig_pingpong: the raw stepped ping-pong on a CAN interface, the ceiling the full rig's
// stepped loop is measured against (./pixelrig bench rig). Two processes:
//   rig_pingpong answer -i vcan0              answers every StepTick(k) with StepAck(k, 1)
//   rig_pingpong drive  -i vcan0 --steps N    sends StepTick(k), waits for StepAck(k), N times
// The same frames (msgs/pixelrig.dbc, the generated structs) and the same socketcan library
// as sim_bridge and fsw, and nothing else: no plant, no sensors, no flight software. drive
// prints one JSON line: steps, seconds, steps per second, and the round-trip median/p99.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "pixelrig_messages.hpp"
#include "socketcan.hpp"

namespace {

using pixelrig::msgs::StepAck;
using pixelrig::msgs::StepTick;
namespace socketcan = pixelrig::socketcan;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int usage() {
  std::fprintf(stderr,
               "usage: rig_pingpong answer [-i IFACE]\n"
               "       rig_pingpong drive [-i IFACE] [--steps N] [--timeout-ms T]\n");
  return 2;
}

socketcan::Frame frame_of(std::uint32_t id, std::uint8_t length, const std::uint8_t* data) {
  socketcan::Frame f;
  f.id = id;
  f.length = length;
  std::memcpy(f.data.data(), data, length);
  return f;
}

int answer(socketcan::Socket& bus) {
  std::uint64_t answered = 0;
  while (!g_stop) {
    socketcan::Frame f;
    const socketcan::Error e = bus.receive(f, 200);
    if (e == socketcan::Error::timeout) continue;
    if (e != socketcan::Error::none) {
      std::fprintf(stderr, "rig_pingpong: receive: %s\n", socketcan::describe(e));
      return 3;
    }
    StepTick tick;
    if (f.id != StepTick::frame_id || !tick.unpack(f.data.data(), f.length)) continue;
    StepAck ack;
    ack.step = tick.step;
    ack.participant = 1;
    std::uint8_t data[StepAck::length];
    if (!ack.pack(data)) return 4;
    if (bus.send(frame_of(StepAck::frame_id, StepAck::length, data), 100) != socketcan::Error::none) return 3;
    ++answered;
  }
  std::fprintf(stderr, "rig_pingpong: answered %llu ticks\n", static_cast<unsigned long long>(answered));
  return 0;
}

int drive(socketcan::Socket& bus, std::uint64_t steps, int timeout_ms) {
  std::vector<double> rtt_us;
  rtt_us.reserve(steps);
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < steps && !g_stop; ++k) {
    StepTick tick;
    tick.step = static_cast<double>(k);
    tick.sim_time_s = static_cast<double>(k) * 0.1;
    std::uint8_t data[StepTick::length];
    if (!tick.pack(data)) return 4;
    const auto t0 = std::chrono::steady_clock::now();
    if (bus.send(frame_of(StepTick::frame_id, StepTick::length, data), 100) != socketcan::Error::none) return 3;
    for (;;) {
      socketcan::Frame f;
      const socketcan::Error e = bus.receive(f, timeout_ms);
      if (e == socketcan::Error::timeout) {
        std::fprintf(stderr, "rig_pingpong: no StepAck for step %llu within %d ms\n",
                     static_cast<unsigned long long>(k), timeout_ms);
        return 5;
      }
      if (e != socketcan::Error::none) return 3;
      StepAck ack;
      if (f.id == StepAck::frame_id && ack.unpack(f.data.data(), f.length) &&
          static_cast<std::uint64_t>(ack.step) == k) {
        break;
      }
    }
    rtt_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::sort(rtt_us.begin(), rtt_us.end());
  const auto at = [&](double q) { return rtt_us.empty() ? 0.0 : rtt_us[static_cast<std::size_t>(q * static_cast<double>(rtt_us.size() - 1))]; };
  std::printf("{\"steps\": %zu, \"seconds\": %.6f, \"steps_per_s\": %.1f, \"rtt_median_us\": %.1f, \"rtt_p99_us\": %.1f}\n",
              rtt_us.size(), seconds, static_cast<double>(rtt_us.size()) / seconds, at(0.5), at(0.99));
  return g_stop ? 5 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string role = argv[1];
  std::string interface = "vcan0";
  std::uint64_t steps = 20000;
  int timeout_ms = 2000;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "-i" || a == "--interface") && i + 1 < argc) {
      interface = argv[++i];
    } else if (a == "--steps" && i + 1 < argc) {
      steps = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--timeout-ms" && i + 1 < argc) {
      timeout_ms = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "rig_pingpong: unknown option '%s'\n", a.c_str());
      return usage();
    }
  }
  if (role != "answer" && role != "drive") return usage();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  socketcan::Socket bus;
  const socketcan::Filter filter{role == "answer" ? StepTick::frame_id : StepAck::frame_id, 0x7FF, false};
  if (const socketcan::Error e = bus.open(interface.c_str(), &filter, 1, socketcan::Options{}); e != socketcan::Error::none) {
    std::fprintf(stderr, "rig_pingpong: cannot open %s: %s\n", interface.c_str(), socketcan::describe(e));
    return 3;
  }
  return role == "answer" ? answer(bus) : drive(bus, steps, timeout_ms);
}
