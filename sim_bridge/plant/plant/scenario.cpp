// scenario: the scenario file -> Scenario, every field checked, errors naming it.
#include "plant/scenario.hpp"

#include <cmath>
#include <filesystem>

#include "sensors/sensor_suite.hpp"

namespace pixelrig::plant {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kMaxSteps = 1e12;  // the most steps a scenario may take

struct FaultName {
  const char* name;
  FaultType type;
};
constexpr FaultName kFaultNames[] = {
    {"sensor_stuck", FaultType::sensor_stuck},       {"sensor_dropout", FaultType::sensor_dropout},
    {"noise_burst", FaultType::noise_burst},         {"pixel_failure", FaultType::pixel_failure},
    {"thruster_failure", FaultType::thruster_failure}, {"bus_garbage", FaultType::bus_garbage},
    {"frame_loss", FaultType::frame_loss},           {"error_frames", FaultType::error_frames},
    {"step_tick", FaultType::step_tick},
};

FaultSpec read_fault(const ConfigNode& f, double duration_s) {
  FaultSpec s;
  const std::string type = f.text("type");
  bool known = false;
  for (const auto& n : kFaultNames) {
    if (type == n.name) {
      s.type = n.type;
      known = true;
    }
  }
  if (!known) {
    f.fail("type", "unknown fault '" + type + "' (sensor_stuck, sensor_dropout, noise_burst, "
                   "pixel_failure, thruster_failure, bus_garbage, frame_loss, error_frames, step_tick)");
  }
  s.start_s = f.number("start_s", Range::closed(0.0, duration_s));
  if (f.has_value("duration_s")) {
    s.end_s = s.start_s + f.number("duration_s", Range::positive(1e10));
  }
  switch (s.type) {
    case FaultType::sensor_stuck:
    case FaultType::sensor_dropout:
    case FaultType::noise_burst:
    case FaultType::frame_loss:
      s.target = f.text("target");
      if (!sensor_from_name(s.target)) {
        f.fail("target", "'" + s.target + "' is not a sensor (faraday_cup, gyro, sun_sensor, "
                         "solar_array, gnss, magnetometer)");
      }
      if (s.type == FaultType::noise_burst) {
        s.noise_scale = f.number_or("noise_scale", 10.0, Range::non_negative(1e6));
      }
      if (s.type == FaultType::frame_loss) s.probability = f.number("probability", Range::positive(1.0));
      break;
    case FaultType::pixel_failure:
      s.target = f.text("target");
      if (s.target != "vat_grid" && s.target != "dups_grid") {
        f.fail("target", "must be vat_grid or dups_grid, got '" + s.target + "'");
      }
      s.face = static_cast<std::size_t>(f.has_value("face") ? f.whole("face", 0, 1) : 0);
      if (f.has_value("pixel")) {
        if (f.child("pixel").yaml().IsScalar() && f.child("pixel").yaml().Scalar() == "random") {
          s.pixel.reset();
        } else {
          s.pixel = static_cast<std::size_t>(f.whole("pixel", 0, 4095));
        }
      }
      break;
    case FaultType::thruster_failure:
      s.target = f.text("target");
      if (s.target != "hall_thruster") f.fail("target", "must be hall_thruster, got '" + s.target + "'");
      break;
    case FaultType::bus_garbage:
      s.target = f.text_or("target", "bus");
      if (s.target != "bus") f.fail("target", "must be bus, got '" + s.target + "'");
      s.frames_per_step = static_cast<std::size_t>(
          f.has_value("frames_per_step") ? f.whole("frames_per_step", 1, 1000) : 20);
      break;
    case FaultType::error_frames: {
      s.target = f.text_or("target", "bus");
      if (s.target != "bus") f.fail("target", "must be bus, got '" + s.target + "'");
      s.frames_per_step = static_cast<std::size_t>(
          f.has_value("frames_per_step") ? f.whole("frames_per_step", 1, 1000) : 1);
      const std::string error = f.text_or("error", "protocol");
      if (error == "protocol") {
        s.bus_error = BusError::protocol;
      } else if (error == "controller") {
        s.bus_error = BusError::controller;
      } else if (error == "bus_off") {
        s.bus_error = BusError::bus_off;
      } else {
        f.fail("error", "must be protocol, controller or bus_off, got '" + error + "'");
      }
      break;
    }
    case FaultType::step_tick: {
      s.target = f.text_or("target", "bus");
      if (s.target != "bus") f.fail("target", "must be bus, got '" + s.target + "'");
      const std::string tick = f.text("tick");
      if (tick == "duplicate") {
        s.tick = TickFault::duplicate;
      } else if (tick == "stale") {
        s.tick = TickFault::stale;
      } else {
        f.fail("tick", "must be duplicate or stale, got '" + tick + "'");
      }
      break;
    }
  }
  return s;
}

ScriptedCommand read_command(const ConfigNode& c) {
  ScriptedCommand s;
  s.time_s = c.number("time_s", Range::non_negative(1e10));
  int kinds = 0;
  if (c.has_value("vat_grid")) {
    const ConfigNode v = c.child("vat_grid");
    s.kind = ScriptedCommand::Kind::vat_grid;
    s.quadrant = {static_cast<std::uint8_t>(v.whole("quadrant_face1", 0, 4)),
                  static_cast<std::uint8_t>(v.has_value("quadrant_face2") ? v.whole("quadrant_face2", 0, 4) : 4)};
    s.duration_s = v.number("fire_duration_s", Range::non_negative(655.35));
    ++kinds;
  }
  if (c.has_value("dups_grid")) {
    const ConfigNode d = c.child("dups_grid");
    s.kind = ScriptedCommand::Kind::dups_grid;
    s.pixel = static_cast<std::size_t>(d.whole("pixel", 0, 4095));
    s.power_w = d.number("power_w", Range::non_negative(1310.7));
    s.duration_s = d.number("duration_s", Range::non_negative(65.535));
    ++kinds;
  }
  if (c.has_value("hall_thruster")) {
    const ConfigNode h = c.child("hall_thruster");
    s.kind = ScriptedCommand::Kind::hall_thruster;
    s.enable = h.flag("enable");
    s.power_w = h.number_or("power_w", 100.0, Range::non_negative(150.0));
    s.duration_s = h.number_or("burn_duration_s", 0.0, Range::non_negative(6553.5));
    ++kinds;
  }
  if (c.has_value("magnetorquer")) {
    const ConfigNode m = c.child("magnetorquer");
    s.kind = ScriptedCommand::Kind::magnetorquer;
    s.dipole_am2 = m.vector3("dipole_am2", Range::closed(-3.2767, 3.2767));
    ++kinds;
  }
  if (kinds != 1) {
    c.fail_here("must name exactly one of vat_grid, dups_grid, hall_thruster, magnetorquer");
  }
  return s;
}

}  // namespace

const char* fault_type_name(FaultType type) {
  for (const auto& n : kFaultNames) {
    if (n.type == type) return n.name;
  }
  return "?";
}

std::uint64_t Scenario::step_count() const {
  return static_cast<std::uint64_t>(std::llround(duration_s / step_s));
}

Scenario load_scenario(const ConfigNode& root, const std::string& base_dir) {
  if (!root.is_map()) root.fail_here("a scenario file must be a mapping");
  Scenario s;
  s.name = root.text("name");
  s.mission = root.text("mission");
  if (s.mission != "cubedealps" && s.mission != "hexsat" && s.mission != "pogsat") {
    root.fail("mission", "must be cubedealps, hexsat or pogsat, got '" + s.mission + "'");
  }
  const std::filesystem::path base(base_dir);
  s.mission_file = root.has_value("mission_file")
                       ? (base / root.text("mission_file")).lexically_normal().string()
                       : (base / ".." / "missions" / (s.mission + ".yaml")).lexically_normal().string();
  if (root.has_value("epoch_utc")) s.epoch_utc = root.text("epoch_utc");
  s.duration_s = root.number("duration_s", Range::positive(1e10));
  s.step_s = root.number("step_s", Range::positive(60.0));
  const double steps = s.duration_s / s.step_s;
  // step_count() is a uint64 of llround: a step of 1e-300 s made 1e301 steps of it, reported
  // as 9.2e18 and valid. More than kMaxSteps (months of wall time at any speed) is a typo.
  if (steps > kMaxSteps) {
    root.fail("step_s", format_number(s.step_s) + " s makes " + format_number(steps) + " steps of duration_s " +
                            format_number(s.duration_s) + " s, more than " + format_number(kMaxSteps));
  }
  if (std::abs(steps - std::round(steps)) > 1e-6 * std::max(1.0, steps)) {
    root.fail("duration_s", "must be a whole number of steps of step_s");
  }
  // The tolerance above is absolute below one step: duration_s 1e-9 with step_s 60 passed as
  // "0 steps" and ran nothing, reported as a finished run (found by fuzz_plant_config).
  if (s.step_count() < 1) root.fail("duration_s", "must be at least one step_s");
  s.seed = root.whole("seed", 0, (std::uint64_t{1} << 53));
  if (root.has_value("stop_altitude_km")) {
    s.stop_altitude_km = root.number("stop_altitude_km", Range::non_negative(40000.0));
  }
  if (root.has_value("initial_orbit")) {
    const ConfigNode o = root.child("initial_orbit");
    ScenarioOrbit orbit;
    orbit.altitude_km = o.number("altitude_km", Range::closed(100.0, 40000.0));
    orbit.eccentricity = o.number_or("eccentricity", 0.0, Range::closed(0.0, 0.5));
    orbit.inclination_deg = o.number("inclination_deg", Range::closed(0.0, 180.0));
    orbit.raan_deg = o.number_or("raan_deg", 0.0, Range::closed(-360.0, 360.0));
    orbit.argument_of_perigee_deg =
        o.number_or("argument_of_perigee_deg", 0.0, Range::closed(-360.0, 360.0));
    orbit.true_anomaly_deg = o.number_or("true_anomaly_deg", 0.0, Range::closed(-360.0, 360.0));
    s.initial_orbit = orbit;
  }
  if (root.has_value("initial_attitude")) {
    const ConfigNode a = root.child("initial_attitude");
    ScenarioAttitude att;
    const ConfigNode q = a.child("q_ib_wxyz");
    if (!q.is_sequence() || q.size() != 4) q.fail_here("must be a list of 4 numbers (w, x, y, z)");
    double c[4];
    for (std::size_t i = 0; i < 4; ++i) c[i] = q.at(i).as_number(Range::closed(-1.0, 1.0));
    const double norm = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);
    if (std::abs(norm - 1.0) > 1e-6) q.fail_here("must have unit norm, got " + format_number(norm));
    att.q_ib = Eigen::Quaterniond(c[0], c[1], c[2], c[3]).normalized();  // scalar first
    const double rate = a.number_or("rate_deg_s", 0.0, Range::non_negative(3600.0)) * kDeg;
    if (rate > 0.0) {
      const Eigen::Vector3d axis = a.vector3("rate_axis_body", Range::closed(-1e3, 1e3));
      if (!(axis.norm() > 0.0)) a.fail("rate_axis_body", "must not be zero");
      att.omega_body_rad_s = rate * axis.normalized();
    }
    s.initial_attitude = att;
  }
  if (root.has_value("loop")) s.cage_in_loop = root.child("loop").flag_or("cage", false);
  if (root.has_value("standalone")) {
    const ConfigNode st = root.child("standalone");
    s.controller = st.text_or("controller", "none");
    if (s.controller != "none" && s.controller != "cubedealps_vat") {
      st.fail("controller", "must be none or cubedealps_vat, got '" + s.controller + "'");
    }
    if (s.controller == "cubedealps_vat" && s.mission != "cubedealps") {
      st.fail("controller", "cubedealps_vat needs mission cubedealps");
    }
    s.controller_fire_duration_s =
        st.number_or("fire_duration_s", 0.5, Range::positive(655.35));
  }
  if (root.has_value("output")) {
    s.output_interval_s = root.child("output").number_or("interval_s", 1.0, Range::positive(1e7));
    const double k = s.output_interval_s / s.step_s;
    if (std::abs(k - std::round(k)) > 1e-6 * std::max(1.0, k) || k < 0.5) {
      root.child("output").fail("interval_s", "must be a whole number of steps of step_s");
    }
  }
  if (root.has_value("faults")) {
    const ConfigNode f = root.child("faults");
    if (!f.is_sequence()) f.fail_here("must be a list");
    for (std::size_t i = 0; i < f.size(); ++i) s.faults.push_back(read_fault(f.at(i), s.duration_s));
  }
  if (root.has_value("commands")) {
    const ConfigNode c = root.child("commands");
    if (!c.is_sequence()) c.fail_here("must be a list");
    for (std::size_t i = 0; i < c.size(); ++i) s.commands.push_back(read_command(c.at(i)));
  }
  if (root.has("criteria")) s.criteria = root.yaml()["criteria"];
  return s;
}

Scenario load_scenario_file(const std::string& path) {
  const ConfigNode root = ConfigNode::load_file(path);
  try {
    Scenario s = load_scenario(root, std::filesystem::path(path).parent_path().string());
    s.file = path;
    return s;
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

}  // namespace pixelrig::plant
