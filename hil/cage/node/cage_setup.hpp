// What cage_node and cage_calibrate share: building the backend named on the command line.
//   model     the cage model (default; no lab hardware)
//   scpi_sim  the model's supplies served as simulated SCPI instruments on 127.0.0.1,
//             driven through the SCPI driver (the lab path, minus the lab)
//   bench     the lab as a process of its own (cage_bench, bench/cage_bench.hpp) on
//             127.0.0.1:bench_port .. +3: the supplies through the SCPI driver, the
//             magnetometer by MEAS:FIELD?, and, with a stepped bench, SIM:ADV each period
#pragma once

#include <cstdio>
#include <memory>
#include <mutex>
#include <string>

#include "cage_config.hpp"
#include "model_backend.hpp"
#include "scpi_backend.hpp"
#include "simulated_instrument.hpp"

namespace pixelrig::cage {

// The bench backend's loop runs over SCPI at the config's bench.rate_hz (cage_config.hpp),
// calibration included; the other backends at controller.rate_hz.
inline void use_backend_rate(const std::string& backend_name, CageConfig& config) {
  if (backend_name != "bench") return;
  config.loop.controller.period_s = 1.0 / config.bench.rate_hz;
  config.calibration.period_s = config.loop.controller.period_s;
}

struct CageRig {
  explicit CageRig(const CageConfig& c) : model(c.model) {}
  // False with error when the backend name is unknown or an instrument does not start.
  bool open(const std::string& backend_name, std::string& error) {
    if (backend_name == "model") {
      backend = std::make_unique<ModelBackend>(model);
      return true;
    }
    if (backend_name == "scpi_sim") {
      std::array<ScpiEndpoint, 3> endpoints;
      for (std::size_t k = 0; k < 3; ++k) {
        instruments[k] = std::make_unique<SimulatedScpiSupply>(model.supply(static_cast<int>(k)), mutex);
        if (!instruments[k]->start()) {
          error = "simulated SCPI instrument: " + instruments[k]->error();
          return false;
        }
        endpoints[k].port = instruments[k]->port();
      }
      backend = std::make_unique<ScpiBackend>(
          endpoints,
          [this] {
            std::lock_guard<std::mutex> lock(mutex);
            return Eigen::Vector3d(model.magnetometer_t());
          },
          [this](double dt_s) {
            std::lock_guard<std::mutex> lock(mutex);
            model.advance(dt_s);
          });
      return true;
    }
    if (backend_name == "bench") return open_bench(error);
    error = "unknown backend '" + backend_name + "' (model | scpi_sim | bench)";
    return false;
  }
  // The bench backend: cage_bench's first port, and whether its physics wait for SIM:ADV
  // (the stepped clock) or run on their own (realtime).
  std::uint16_t bench_port = 0;
  bool bench_stepped = true;

  CageModel model;
  std::mutex mutex;
  std::array<std::unique_ptr<SimulatedScpiSupply>, 3> instruments;
  std::unique_ptr<CageBackend> backend;

 private:
  bool open_bench(std::string& error) {
    if (bench_port == 0 || bench_port > 65532) {
      error = "backend bench: ~bench_port must be cage_bench's first port (1 .. 65532), got " +
              std::to_string(bench_port);
      return false;
    }
    // A second per answer, not a lab's 50 ms: the bench's instruments are processes on a
    // machine shared with the whole rig (a TCG VM in CI), and with the stepped clock a late
    // answer only delays the step, while a timeout drops the connection for the reconnect
    // interval and the loop's supply-silent rule, counted in control periods, would trip in
    // a fraction of a second of wall time.
    constexpr int kBenchTimeoutMs = 1000;
    std::array<ScpiEndpoint, 3> endpoints;
    for (std::size_t k = 0; k < 3; ++k) {
      endpoints[k].port = static_cast<std::uint16_t>(bench_port + k);
      endpoints[k].timeout_ms = kBenchTimeoutMs;
    }
    ScpiEndpoint bench;
    bench.port = static_cast<std::uint16_t>(bench_port + 3);
    bench.timeout_ms = kBenchTimeoutMs;
    bench_client = std::make_unique<ScpiClient>(bench);
    std::string idn;
    if (!bench_client->query("*IDN?", idn) || idn.rfind("pixelrig,simulated-cage-bench", 0) != 0) {
      error = "backend bench: no cage bench answers on 127.0.0.1:" + std::to_string(bench.port) +
              (idn.empty() ? " (" + bench_client->last_error() + ")" : " (it says '" + idn + "')");
      return false;
    }
    // A reading that does not come keeps the last one: the loop's supply-timeout rule, not
    // the magnetometer, is what notices a lab gone silent.
    std::function<void(double)> advance;
    if (bench_stepped) {
      advance = [this](double dt_s) {
        char line[48];
        std::snprintf(line, sizeof line, "SIM:ADV %.9g", dt_s);
        bench_client->write(line);  // written, not awaited: the next query is answered after it
      };
    }
    backend = std::make_unique<ScpiBackend>(
        endpoints,
        [this] {
          std::string reply;
          double b[3];
          if (bench_client->query("MEAS:FIELD?", reply) && parse_field_reply(reply, b)) last_field_t = {b[0], b[1], b[2]};
          return last_field_t;
        },
        advance);
    return true;
  }
  std::unique_ptr<ScpiClient> bench_client;
  Eigen::Vector3d last_field_t = Eigen::Vector3d::Zero();
};

}  // namespace pixelrig::cage
