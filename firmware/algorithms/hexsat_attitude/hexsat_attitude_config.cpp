// hexsat_attitude_config: mission YAML -> HexsatAttitudeConfig, range-checked.
#include "hexsat_attitude_config.hpp"

#include <cmath>
#include <sstream>

namespace pixelrig::hexsat_attitude {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw ConfigError(field + ": " + what);
}

YAML::Node child(const YAML::Node& parent, const std::string& path, const std::string& key) {
  if (!parent.IsMap()) fail(path, "must be a mapping");
  YAML::Node node = parent[key];
  if (!node) fail(path + "." + key, "missing");
  return node;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A finite number in (lo, hi] (lo_open) or [lo, hi].
double ranged(const YAML::Node& parent, const std::string& path, const std::string& key,
              double lo, double hi, bool lo_open, const std::string& unit) {
  const std::string field = path + "." + key;
  const YAML::Node node = child(parent, path, key);
  if (!node.IsScalar()) fail(field, "must be a number");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(field, "must be a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v) || (lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
    fail(field, "must be in " + std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) +
                    "] " + unit + ", got " + fmt(v));
  }
  return v;
}

}  // namespace

HexsatAttitudeConfig load_config(const YAML::Node& mission) {
  HexsatAttitudeConfig c{};
  c.spacecraft = pixel_scheduler::load_spacecraft_config(mission);

  const std::string sp = "spacecraft", ea = "earth", ha = "hexsat_attitude";
  const YAML::Node spacecraft = child(mission, "(mission)", sp);
  const YAML::Node earth = child(mission, "(mission)", ea);
  c.orbit.earth_mu_m3_s2 =
      ranged(earth, ea, "gravitational_parameter_m3_s2", 3.9e14, 4.1e14, false, "m^3/s^2");
  c.orbit.earth_radius_m = ranged(earth, ea, "radius_m", 6.3e6, 6.4e6, false, "m");
  const double perigee_km = ranged(spacecraft, sp, "orbit_perigee_altitude_km", 100.0, 1.0e5,
                                   false, "km");
  c.orbit.eccentricity = ranged(spacecraft, sp, "orbit_eccentricity", 0.0, 0.9, false, "");
  c.orbit.semi_major_axis_m =
      (c.orbit.earth_radius_m + 1e3 * perigee_km) / (1.0 - c.orbit.eccentricity);

  const YAML::Node n = child(mission, "(mission)", ha);
  c.controller.natural_frequency_rad_s =
      ranged(n, ha, "controller_natural_frequency_rad_s", 0.0, 10.0, true, "rad/s");
  c.controller.damping_ratio = ranged(n, ha, "controller_damping_ratio", 0.0, 10.0, true, "");
  c.controller.attitude_deadband_rad =
      ranged(n, ha, "controller_attitude_deadband_deg", 0.0, 5.0, false, "deg") * kPi / 180.0;
  c.rate_filter_time_constant_s = ranged(n, ha, "controller_rate_filter_s", 0.0, 20.0, false, "s");
  c.tracking_half_window_rad =
      ranged(n, ha, "tracking_half_window_deg", 0.0, 30.0, true, "deg") * kPi / 180.0;
  c.duty_cycle = ranged(n, ha, "duty_cycle", 0.0, 1.0, true, "");
  const double steps = ranged(n, ha, "energy_integration_steps", 2.0, 1.0e6, false, "");
  if (steps != std::floor(steps) || std::fmod(steps, 2.0) != 0.0) {
    fail(ha + ".energy_integration_steps", "must be an even whole number, got " + fmt(steps));
  }
  c.energy_integration_steps = static_cast<std::size_t>(steps);
  return c;
}

HexsatAttitudeConfig load_config_file(const std::string& path) {
  try {
    return load_config(YAML::LoadFile(path));
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

}  // namespace pixelrig::hexsat_attitude
