// cage_bench: the cage's lab as a process of its own (bench/cage_bench.hpp): the cage
// model behind three simulated SCPI supplies, each with its I/O watchdog armed, and the
// bench instrument (field, simulated time) on the next port, all on 127.0.0.1. It outlives
// cage_node as a lab's hardware outlives its controller; the campaign's cage_node restart
// kills the controller against it.
//   cage_bench [--config config/cage/cage.yaml] [--port N] [--clock stepped|realtime]
// --port: the first of four consecutive ports (0, the default: any free four). Prints
//   cage_bench: ready supplies=P,P+1,P+2 bench=P+3 clock=stepped watchdog=0.5s,2A/s
// then one line per thing a supply's watchdog did, stamped with CLOCK_MONOTONIC (the
// campaign runner's time.monotonic()):
//   cage_bench: t=12345.678901 supply x: watchdog tripped: ...
// Runs until SIGINT or SIGTERM. A refused option or configuration: one line, exit 2.
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

#include "cage_bench.hpp"
#include "cage_config.hpp"

using namespace pixelrig::cage;

namespace {

constexpr const char* kUsage = "--config PATH, --port N (0: any four free), --clock stepped|realtime";

int refuse(const std::string& what) {
  std::fprintf(stderr, "cage_bench: %s\n", what.c_str());
  return 2;
}

double monotonic_s() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = PIXELRIG_CAGE_CONFIG, port_text = "0", clock = "stepped";
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a != "--config" && a != "--port" && a != "--clock") return refuse(a + ": unknown option (" + kUsage + ")");
    if (k + 1 >= argc) return refuse(a + ": needs a value (" + kUsage + ")");
    (a == "--config" ? config_path : a == "--port" ? port_text : clock) = argv[++k];
  }
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (port_text.empty() || *end != '\0' || port < 0 || port > 65532)
    return refuse("--port " + port_text + ": not a port for four consecutive ones (0 .. 65532)");
  if (clock != "stepped" && clock != "realtime") return refuse("--clock " + clock + ": stepped or realtime");
  CageConfig config;
  std::string error;
  if (!load_cage_config(config_path, config, error)) return refuse(error);

  // The stop signals are taken by sigwait below, on this thread only: blocked before the
  // serving threads start, so that they inherit the mask.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);

  CageBench bench(config.model, config.bench.watchdog,
                  clock == "stepped" ? CageBench::Clock::stepped : CageBench::Clock::realtime);
  std::mutex out;
  bench.set_log([&out](const std::string& line) {
    std::lock_guard<std::mutex> lock(out);
    std::printf("cage_bench: t=%.6f %s\n", monotonic_s(), line.c_str());
    std::fflush(stdout);
  });
  if (!bench.start(static_cast<std::uint16_t>(port), error)) {
    std::fprintf(stderr, "cage_bench: %s\n", error.c_str());
    return 1;
  }
  {
    std::lock_guard<std::mutex> lock(out);
    const unsigned base = bench.base_port();
    std::printf("cage_bench: ready supplies=%u,%u,%u bench=%u clock=%s watchdog=%gs,%gA/s\n", base, base + 1,
                base + 2, static_cast<unsigned>(bench.bench_port()), clock.c_str(), config.bench.watchdog.delay_s,
                config.bench.watchdog.ramp_a_per_s);
    std::fflush(stdout);
  }
  int sig = 0;
  sigwait(&stop, &sig);
  bench.stop();
  std::printf("cage_bench: stopped (%s) at simulated t = %.3f s\n", sig == SIGINT ? "SIGINT" : "SIGTERM",
              bench.time_s());
  return 0;
}
