// pixel_scheduler_config: mission YAML -> SpacecraftConfig, SchedulerConfig, range-checked.
#include "pixel_scheduler_config.hpp"

#include <cmath>
#include <sstream>

namespace pixelrig::pixel_scheduler {
namespace {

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

SpacecraftConfig load_spacecraft_config(const YAML::Node& mission) {
  const std::string sp = "spacecraft";
  const YAML::Node n = child(mission, "(mission)", sp);
  SpacecraftConfig sc{};
  // Ranges: physical plausibility, and the pixel table's capacity for the side length.
  sc.side_length_m = ranged(n, sp, "side_length_m", 0.05, 2.0, false, "m");
  sc.thickness_m = ranged(n, sp, "thickness_m", 0.0, 0.5, true, "m");
  sc.plate_density_kg_m3 = ranged(n, sp, "plate_density_kg_m3", 0.0, 2.0e4, true, "kg/m^3");
  sc.solar_array_efficiency = ranged(n, sp, "solar_array_efficiency", 0.0, 1.0, true, "");
  sc.solar_flux_w_m2 = ranged(n, sp, "solar_flux_w_m2", 0.0, 1.0e4, true, "W/m^2");
  sc.pixel_mass_kg = ranged(n, sp, "pixel_mass_kg", 0.0, 1.0e-3, true, "kg");
  sc.pixel_radius_m = ranged(n, sp, "pixel_radius_m", 0.0, 0.05, true, "m");
  sc.thrust_to_power_n_w = ranged(n, sp, "thrust_to_power_n_w", 0.0, 1.0e-2, true, "N/W");
  sc.mass_flow_per_power_kg_s_w =
      ranged(n, sp, "mass_flow_per_power_kg_s_w", 0.0, 1.0e-6, true, "kg/(s W)");
  if (edge_pixels_per_half_side(sc.side_length_m, sc.pixel_radius_m) == 0) {
    fail("spacecraft.side_length_m", "holds no pixel on a half-side (s < 4 R_pixel)");
  }
  if (total_pixels(sc.side_length_m, sc.pixel_radius_m) > kMaxPixels) {
    fail("spacecraft.side_length_m",
         "needs " + std::to_string(total_pixels(sc.side_length_m, sc.pixel_radius_m)) +
             " pixels, more than the table's " + std::to_string(kMaxPixels));
  }
  return sc;
}

SchedulerConfig load_config(const YAML::Node& mission) {
  SchedulerConfig c{};
  c.spacecraft = load_spacecraft_config(mission);
  const std::string ps = "pixel_scheduler";
  const YAML::Node n = child(mission, "(mission)", ps);
  const double simultaneous = ranged(n, ps, "max_simultaneous_pixels", 1.0,
                                     static_cast<double>(kMaxFirings), false, "pixels");
  if (simultaneous != std::floor(simultaneous)) {
    fail(ps + ".max_simultaneous_pixels", "must be a whole number, got " + fmt(simultaneous));
  }
  c.max_simultaneous_pixels = static_cast<std::size_t>(simultaneous);
  c.pixel_power_max_w = ranged(n, ps, "pixel_power_max_w", 0.0, 1.0e5, true, "W");
  const YAML::Node mode_node = child(n, ps, "in_plane_mode");
  const std::string mode = mode_node.IsScalar() ? mode_node.Scalar() : "";
  if (mode == "two_side_exact") {
    c.in_plane_mode = InPlaneMode::kTwoSideExact;
  } else if (mode == "single_side") {
    c.in_plane_mode = InPlaneMode::kSingleSide;
  } else {
    fail(ps + ".in_plane_mode", "must be two_side_exact or single_side, got '" + mode + "'");
  }
  c.delivery_tolerance = ranged(n, ps, "delivery_tolerance", 0.0, 0.1, true, "");
  c.in_plane_force_slack_n = ranged(n, ps, "in_plane_force_slack_n", 0.0, 1.0, false, "N");
  return c;
}

SchedulerConfig load_config_file(const std::string& path) {
  try {
    return load_config(YAML::LoadFile(path));
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

}  // namespace pixelrig::pixel_scheduler
