// cage_calibrate: identifies K and the ambient field (calibration/) on the chosen backend,
// writes the calibration file cage_node loads, and reports the residual.
//   cage_calibrate [--config config/cage/cage.yaml] [--output .pixelrig/cage/calibration.yaml]
//                  [--backend model|scpi_sim|bench --bench-port N]
// --backend bench calibrates a running cage_bench (its first port), as a lab calibrates its
// cage before a campaign; the loop's rate is then the config's bench.rate_hz.
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "cage_setup.hpp"

using namespace pixelrig::cage;

namespace {

constexpr const char* kUsage = "--config PATH, --output PATH, --backend model|scpi_sim|bench, --bench-port N";

// A refused command line or input: one line naming it, exit 2 (nothing was calibrated).
int refuse(const std::string& what) {
  std::fprintf(stderr, "cage_calibrate: %s\n", what.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = PIXELRIG_CAGE_CONFIG;
  std::string output = PIXELRIG_CAGE_CALIBRATION;
  std::string backend_name = "model", bench_port_text;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a != "--config" && a != "--output" && a != "--backend" && a != "--bench-port") {
      return refuse(a + ": unknown option (" + kUsage + ")");
    }
    if (k + 1 >= argc) return refuse(a + ": needs a value (" + kUsage + ")");
    (a == "--config" ? config_path : a == "--output" ? output : a == "--backend" ? backend_name : bench_port_text) =
        argv[++k];
  }
  // Everything that can be refused is refused before the calibration runs (minutes on a
  // real cage, with the coils energised).
  if (backend_name != "model" && backend_name != "scpi_sim" && backend_name != "bench") {
    return refuse("--backend " + backend_name + ": unknown backend (model | scpi_sim | bench)");
  }
  long bench_port = 0;
  if (backend_name == "bench" || !bench_port_text.empty()) {
    char* end = nullptr;
    bench_port = std::strtol(bench_port_text.c_str(), &end, 10);
    if (backend_name != "bench") return refuse("--bench-port: only with --backend bench");
    if (bench_port_text.empty() || *end != '\0' || bench_port < 1 || bench_port > 65532)
      return refuse("--bench-port " + bench_port_text + ": cage_bench's first port (1 .. 65532) is needed");
  }
  struct stat st {};
  if (::stat(output.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    return refuse("--output " + output + ": is a directory; give the calibration file's path");
  }
  CageConfig config;
  std::string error;
  if (!load_cage_config(config_path, config, error)) return refuse(error);
  use_backend_rate(backend_name, config);
  CageRig rig(config);
  rig.bench_port = static_cast<std::uint16_t>(bench_port);
  CalibrationResult r;
  if (!rig.open(backend_name, error) ||
      !run_calibration(*rig.backend, config.calibration, config.loop.safety.max_voltage_v, r, error)) {
    std::fprintf(stderr, "cage_calibrate: %s\n", error.c_str());
    return 1;
  }
  if (!write_calibration(output, r, error)) {
    std::fprintf(stderr, "cage_calibrate: %s\n", error.c_str());
    return 1;
  }
  std::printf("cage calibration (%s, %d steps of %.3f A) -> %s\n", backend_name.c_str(), r.steps,
              config.calibration.step_current_a, output.c_str());
  std::printf("K [uT/A]:\n");
  for (int row = 0; row < 3; ++row)
    std::printf("  %10.5f %10.5f %10.5f\n", r.gain_t_per_a(row, 0) * 1e6, r.gain_t_per_a(row, 1) * 1e6,
                r.gain_t_per_a(row, 2) * 1e6);
  std::printf("ambient [uT]: %.4f %.4f %.4f\n", r.ambient_t[0] * 1e6, r.ambient_t[1] * 1e6, r.ambient_t[2] * 1e6);
  std::printf("residual RMS: %.3f nT\n", r.residual_rms_t * 1e9);
  if (backend_name == "bench") return 0;  // the truth is in another process
  // The model knows the truth: say how close the calibration came.
  const Eigen::Matrix3d k = rig.model.measured_gain_t_per_a();
  const Eigen::Vector3d b = rig.model.measured_ambient_t();
  std::printf("against the model's truth: K error %.4f %%, ambient error %.4f %%\n",
              (r.gain_t_per_a - k).norm() / k.norm() * 100.0, (r.ambient_t - b).norm() / b.norm() * 100.0);
  return 0;
}
