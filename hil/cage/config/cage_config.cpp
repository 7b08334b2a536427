#include "cage_config.hpp"

#include <sys/stat.h>

#include <yaml-cpp/yaml.h>

#include <stdexcept>

namespace pixelrig::cage {

namespace {
struct Reader {
  YAML::Node root;
  YAML::Node at(const std::string& path) const {
    YAML::Node n = YAML::Clone(root);
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = path.find('.', start);
      const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      // yaml-cpp's own errors name no field (a scalar where a section belongs, a list where
      // a number belongs: "bad conversion" at line 1): each is turned into one that does
      // (found by tests/fuzz/targets/cage_config).
      try {
        n = n[key];
      } catch (const YAML::Exception&) {
        throw std::runtime_error(path + ": " + path.substr(0, start == 0 ? 0 : start - 1) + " is not a section");
      }
      if (!n) throw std::runtime_error(path + ": missing");
      if (dot == std::string::npos) return n;
      start = dot + 1;
    }
  }
  static double element(const YAML::Node& n, const std::string& path) {
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(path + ": not a number");
    }
  }
  std::string text(const std::string& path) const {
    try {
      return at(path).as<std::string>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(path + ": not text");
    }
  }
  double number(const std::string& path, double lo, double hi) const {
    double v = 0.0;
    try {
      v = at(path).as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(path + ": not a number");
    }
    if (!(v >= lo && v <= hi))
      throw std::runtime_error(path + ": " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "]");
    return v;
  }
  Eigen::Vector3d vector(const std::string& path, double lo, double hi) const {
    const YAML::Node n = at(path);
    if (!n.IsSequence() || n.size() != 3) throw std::runtime_error(path + ": expected 3 values");
    Eigen::Vector3d v;
    for (std::size_t k = 0; k < 3; ++k) {
      v[static_cast<int>(k)] = element(n[k], path + "[" + std::to_string(k) + "]");
      if (!(v[static_cast<int>(k)] >= lo && v[static_cast<int>(k)] <= hi))
        throw std::runtime_error(path + "[" + std::to_string(k) + "]: outside [" + std::to_string(lo) + ", " +
                                 std::to_string(hi) + "]");
    }
    return v;
  }
  Eigen::Matrix3d matrix(const std::string& path, double lo, double hi) const {
    const YAML::Node n = at(path);
    if (!n.IsSequence() || n.size() != 3) throw std::runtime_error(path + ": expected 3 rows of 3");
    Eigen::Matrix3d m;
    for (std::size_t r = 0; r < 3; ++r) {
      if (n[r].size() != 3) throw std::runtime_error(path + ": expected 3 rows of 3");
      for (std::size_t c = 0; c < 3; ++c) {
        const double v = element(n[r][c], path + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
        if (!(v >= lo && v <= hi)) throw std::runtime_error(path + ": element outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        m(static_cast<int>(r), static_cast<int>(c)) = v;
      }
    }
    return m;
  }
};
}  // namespace

bool load_cage_config(const std::string& path, CageConfig& c, std::string& error) {
  // yaml-cpp names neither a missing file ("bad file") nor a folder ("basic_filebuf::underflow")
  // in words a user can act on.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    error = path + ": no such file";
    return false;
  }
  if (S_ISDIR(st.st_mode)) {
    error = path + ": is a directory, not a cage configuration file";
    return false;
  }
  try {
    Reader r{YAML::LoadFile(path)};
    SquareCoilPair pair;
    pair.side_m = r.number("coils.side_m", 0.05, 10.0);
    pair.turns = static_cast<int>(r.number("coils.turns", 1, 10000));
    pair.spacing_m = r.number("coils.spacing_m", 0.01, 10.0);
    pair.resistance_ohm = r.number("coils.resistance_ohm", 0.01, 1000.0);
    pair.inductance_h = r.number("coils.inductance_h", 1e-6, 10.0);
    c.model.coils = {pair, pair, pair};
    c.model.coupling = r.matrix("coils.coupling", -1.5, 1.5);
    c.model.thermal.heat_capacity_j_per_k = r.number("coils.heat_capacity_j_per_k", 1.0, 1e7);
    c.model.thermal.thermal_resistance_k_per_w = r.number("coils.thermal_resistance_k_per_w", 1e-3, 100.0);
    c.model.thermal.room_temperature_c = r.number("coils.room_temperature_c", -20.0, 50.0);
    c.model.ambient_t = r.vector("ambient_t", -1e-4, 1e-4);
    c.model.supply.max_voltage_v = r.number("supply.max_voltage_v", 0.1, 1000.0);
    c.model.supply.max_current_a = r.number("supply.max_current_a", 0.01, 100.0);
    c.model.supply.current_resolution_a = r.number("supply.current_resolution_a", 1e-7, 0.1);
    c.model.supply.voltage_resolution_v = r.number("supply.voltage_resolution_v", 1e-6, 1.0);
    c.model.supply.regulator_bandwidth_hz = r.number("supply.regulator_bandwidth_hz", 1.0, 1e4);
    c.model.supply.polarity_switch_time_s = r.number("supply.polarity_switch_time_s", 0.0, 1.0);
    c.model.magnetometer.noise_rms_t = r.number("magnetometer.noise_rms_t", 0.0, 1e-5);
    c.model.magnetometer.bias_t = r.vector("magnetometer.bias_t", -1e-5, 1e-5);
    c.model.magnetometer.misalignment = r.matrix("magnetometer.misalignment", -0.1, 0.1);
    c.model.magnetometer.rate_hz = r.number("magnetometer.rate_hz", 1.0, 1e5);
    c.model.magnetometer.seed = static_cast<std::uint64_t>(r.number("magnetometer.seed", 0, 4294967295.0));
    c.model.substep_s = r.number("model_substep_s", 1e-6, 1e-3);
    c.loop.controller.kp = r.number("controller.kp", 0.0, 10.0);
    c.loop.controller.ki_per_s = r.number("controller.ki_per_s", 0.0, 1e4);
    c.loop.controller.period_s = 1.0 / r.number("controller.rate_hz", 1.0, 1e5);
    c.loop.ambient_estimate_s = r.number("controller.ambient_estimate_s", 0.0, 60.0);
    SafetyParameters& s = c.loop.safety;
    s.max_current_a = r.number("safety.max_current_a", 0.0, c.model.supply.max_current_a);
    s.max_voltage_v = r.number("safety.max_voltage_v", 0.0, c.model.supply.max_voltage_v);
    s.stale_target_s = r.number("safety.stale_target_s", 1e-3, 60.0);
    s.supply_timeout_s = r.number("safety.supply_timeout_s", 1e-3, 60.0);
    s.derate_start_c = r.number("safety.derate_start_c", 0.0, 200.0);
    s.shutdown_c = r.number("safety.shutdown_c", s.derate_start_c + 1.0, 250.0);
    s.thermal = c.model.thermal;
    s.resistance_ohm = {pair.resistance_ohm, pair.resistance_ohm, pair.resistance_ohm};
    c.calibration.step_current_a = r.number("calibration.step_current_a", 0.01, s.max_current_a / 1.0);
    c.calibration.settle_s = r.number("calibration.settle_s", 0.0, 60.0);
    c.calibration.average_s = r.number("calibration.average_s", 1e-3, 600.0);
    c.calibration.period_s = c.loop.controller.period_s;
    c.node.can_interface = r.text("node.can_interface");
    c.node.magnetometer_frame_hz = r.number("node.magnetometer_frame_hz", 0.1, 1000.0);
    c.node.status_hz = r.number("node.status_hz", 0.1, 1000.0);
    c.bench.rate_hz = r.number("bench.rate_hz", 1.0, 1e4);
    c.bench.watchdog.enabled = true;
    c.bench.watchdog.delay_s = r.number("bench.watchdog_delay_s", 0.01, 60.0);
    c.bench.watchdog.ramp_a_per_s = r.number("bench.watchdog_ramp_a_per_s", 0.01, 1000.0);
  } catch (const std::exception& e) {
    error = path + ": " + e.what();
    return false;
  }
  return true;
}

}  // namespace pixelrig::cage
