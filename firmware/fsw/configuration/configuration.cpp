// configuration: command line, fsw.yaml and the mission file -> FswConfig.
#include "configuration.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "bdot_config.hpp"
#include "free_molecular_drag.hpp"
#include "faraday_cup_config.hpp"
#include "geomagnetic_config.hpp"
#include "hall_gating_config.hpp"
#include "hexsat_attitude_config.hpp"
#include "navigation.hpp"
#include "pixel_scheduler_config.hpp"
#include "quadrant_selector_config.hpp"
#include "yaml_file.hpp"

namespace pixelrig::fsw {
namespace {

constexpr double kDeg = navigation::kPi / 180.0;

const char* kUsage =
    "usage: fsw --mission cubedealps|hexsat|pogsat --config MISSION.yaml\n"
    "           --params-file PATH --key-file PATH\n"
    "           [--interface IFACE] [--clock stepped|realtime] [--fsw-config PATH]\n"
    "           [--epoch-utc YYYY-MM-DDThh:mm:ssZ] [--replay-input] [--realtime-priority N]\n"
    "           [--boot-count-file PATH] [--check-config]\n"
    "       fsw --list-parameters | --list-events | --help | --version\n"
    "\n"
    "  --mission NAME      the mission flown; must match the mission file's fsw.mission\n"
    "  --config PATH       the mission file (config/missions/<mission>.yaml)\n"
    "  --params-file PATH  persisted parameters and state (created if missing; PATH.bak beside)\n"
    "  --key-file PATH     the mission key: 64 hex digits ('#' comments allowed)\n"
    "  --interface IFACE   CAN interface (default vcan0)\n"
    "  --clock KIND        stepped (default): one cycle per StepTick; realtime: monotonic clock\n"
    "  --fsw-config PATH   fsw's own configuration (default: <mission dir>/../fsw/fsw.yaml)\n"
    "  --epoch-utc TIME    UTC of clock time 0 (HexSat navigation); default fsw.navigation.epoch_utc\n"
    "  --replay-input      start with replay_input = 1 (sensor input replayed from a recording)\n"
    "  --realtime-priority N  run the cycle under SCHED_FIFO priority N (1..99) with memory\n"
    "                      locked, as on the flight computer (needs CAP_SYS_NICE)\n"
    "  --boot-count-file PATH  the target's boot counter: reported in BuildInfo, set to 0 once\n"
    "                      this build ran boot.healthy_cycles trusted cycles (missing: 0)\n"
    "  --check-config      read and check every file, print a summary, exit (no bus needed)\n"
    "  --list-parameters   print the parameter table; --list-events: the event table\n"
    "\n"
    "Exit status: 0 stopped by SIGINT/SIGTERM, 2 wrong option or configuration, 3 the bus cannot\n"
    "be used, 4 internal error.\n";

[[noreturn]] void fail(const std::string& file, const std::string& field, const std::string& what) {
  throw ConfigError(file + ": " + field + ": " + what);
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A small checked reader over one YAML file.
struct Reader {
  std::string file;
  YAML::Node node(const YAML::Node& parent, const std::string& path, const std::string& key) const {
    if (!parent || !parent.IsMap()) fail(file, path, "must be a mapping");
    YAML::Node n = parent[key];
    if (!n) fail(file, path.empty() ? key : path + "." + key, "missing");
    return n;
  }
  double number(const YAML::Node& parent, const std::string& path, const std::string& key, double lo,
                double hi) const {
    const std::string field = path.empty() ? key : path + "." + key;
    const YAML::Node n = node(parent, path, key);
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(file, field, "must be a number, got '" + (n.IsScalar() ? n.Scalar() : std::string("a structure")) + "'");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      fail(file, field, "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
    }
    return v;
  }
  std::uint32_t integer(const YAML::Node& parent, const std::string& path, const std::string& key, double lo,
                        double hi) const {
    const double v = number(parent, path, key, lo, hi);
    if (v != std::floor(v)) fail(file, path + "." + key, "must be an integer, got " + fmt(v));
    return static_cast<std::uint32_t>(v);
  }
  std::string text(const YAML::Node& parent, const std::string& path, const std::string& key) const {
    const YAML::Node n = node(parent, path, key);
    if (!n.IsScalar()) fail(file, path + "." + key, "must be a string");
    return n.Scalar();
  }
  //! YAML's true or false, nothing else (a 1 or "yes" is refused: a switch is read as typed).
  bool flag(const YAML::Node& parent, const std::string& path, const std::string& key) const {
    const YAML::Node n = node(parent, path, key);
    if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) return n.Scalar() == "true";
    fail(file, path + "." + key, "must be true or false, got '" + (n.IsScalar() ? n.Scalar() : std::string("a structure")) + "'");
  }
};

YAML::Node load_yaml(const std::string& path, const char* what) {
  try {
    return load_yaml_file(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot read the " + std::string(what));
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
}

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string beside(const std::string& file, const std::string& name) {
  return name.empty() || name[0] == '/' ? name : directory_of(file) + "/" + name;
}

Mode mode_named(const Reader& r, const std::string& field, const std::string& name, const ModeConfig& m) {
  for (std::size_t i = 0; i < kModeCount; ++i) {
    const auto mode = static_cast<Mode>(i);
    if (name == mode_name(mode)) {
      if (!m.available[i] || mode == Mode::kBoot) {
        fail(r.file, field, "'" + name + "' is not a mode this mission flies");
      }
      return mode;
    }
  }
  fail(r.file, field, "unknown mode '" + name + "' (safe, detumble, vat_deorbit, nadir_pointing, "
                      "ground_tracking, orbit_lowering, station_keeping, hall_deorbit, drag_comp_exhausted)");
}

// The algorithm loaders throw their own error types (all std::runtime_error); the message
// names the field, the file is added here.
template <class F>
auto module_config(const std::string& file, F&& load) -> decltype(load()) {
  try {
    return load();
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw ConfigError(what.rfind(file + ": ", 0) == 0 ? what : file + ": " + what);  // once, not twice
  }
}

void load_fsw_file(const std::string& path, FswConfig& c) {
  const YAML::Node root = load_yaml(path, "fsw configuration");
  const Reader r{path};
  const YAML::Node ex = r.node(root, "", "executive");
  c.executive.base_rate_hz = r.number(ex, "executive", "base_rate_hz", 0.1, 1000.0);
  const YAML::Node groups = r.node(ex, "executive", "rate_groups");
  c.control_divisor = r.integer(groups, "executive.rate_groups", "control", 1, 1);
  c.housekeeping_divisor = r.integer(groups, "executive.rate_groups", "housekeeping", 1, 10000);
  c.identity_divisor = r.integer(groups, "executive.rate_groups", "identity", 1, 100000);
  c.executive.max_frames_per_cycle = r.integer(ex, "executive", "max_frames_per_cycle", 16,
                                               static_cast<double>(Executive::kMaxInputFrames));
  c.executive.max_step_gap = r.integer(ex, "executive", "max_step_gap", 1, 1e6);
  c.executive.idle_poll_ms = static_cast<int>(r.integer(ex, "executive", "idle_poll_ms", 1, 1000));
  c.executive.ack_send_timeout_ms = static_cast<int>(r.integer(ex, "executive", "ack_send_timeout_ms", 0, 100));
  c.receive_buffer_bytes = static_cast<int>(r.integer(ex, "executive", "receive_buffer_bytes", 0, 64 << 20));

  const YAML::Node boot = r.node(root, "", "boot");
  c.healthy_cycles = r.integer(boot, "boot", "healthy_cycles", 1, 1e7);

  const YAML::Node sv = r.node(root, "", "service");
  c.service_poll_ms = static_cast<int>(r.integer(sv, "service", "poll_interval_ms", 1, 10000));
  const YAML::Node tm = r.node(root, "", "telemetry");
  c.events_per_cycle = r.integer(tm, "telemetry", "events_per_cycle", 1, 16);
  const YAML::Node tc = r.node(root, "", "telecommand");
  c.telecommand.key_id = static_cast<std::uint8_t>(r.integer(tc, "telecommand", "key_id", 0, 255));
  c.telecommand.assembly_timeout_s = r.number(tc, "telecommand", "assembly_timeout_s", 0.01, 60.0);

  const YAML::Node in = r.node(root, "", "inputs");
  const YAML::Node age = r.node(in, "inputs", "max_age_s");
  const std::string a = "inputs.max_age_s";
  BusInputLimits& l = c.limits;
  l.max_age_s[static_cast<std::size_t>(Sensor::kGyro)] = r.number(age, a, "gyro", 0.01, 60);
  l.max_age_s[static_cast<std::size_t>(Sensor::kCupFace1)] = r.number(age, a, "faraday_cup", 0.01, 60);
  l.max_age_s[static_cast<std::size_t>(Sensor::kCupFace2)] = l.max_age_s[static_cast<std::size_t>(Sensor::kCupFace1)];
  l.max_age_s[static_cast<std::size_t>(Sensor::kMagnetometer)] = r.number(age, a, "magnetometer", 0.01, 60);
  l.max_age_s[static_cast<std::size_t>(Sensor::kSunSensor)] = r.number(age, a, "sun_sensor", 0.01, 60);
  l.max_age_s[static_cast<std::size_t>(Sensor::kSolarArray)] = r.number(age, a, "solar_array", 0.01, 60);
  l.max_age_s[static_cast<std::size_t>(Sensor::kGnss)] = r.number(age, a, "gnss", 0.01, 600);
  l.max_age_s[static_cast<std::size_t>(Sensor::kBattery)] = r.number(age, a, "battery", 0.01, 600);
  l.max_frame_age_s = r.number(in, "inputs", "max_frame_age_s", 0.01, 60);
  l.gyro_max_rate_rad_s = r.number(in, "inputs", "gyro_max_rate_rad_s", 0.01, 2.5);
  l.field_min_t = 1e-9 * r.number(in, "inputs", "field_min_nt", 0, 131000);
  l.field_max_t = 1e-9 * r.number(in, "inputs", "field_max_nt", 0, 1e6);
  if (!(l.field_min_t < l.field_max_t)) fail(path, "inputs.field_max_nt", "must be above field_min_nt");
  l.sun_norm_tolerance = r.number(in, "inputs", "sun_norm_tolerance", 0.0, 1.0);
  l.array_max_power_w = r.number(in, "inputs", "array_max_power_w", 0.0, 1300.0);
  l.battery_max_power_w = r.number(in, "inputs", "battery_max_power_w", 0.0, 1600.0);
  const double re = 6378137.0;
  l.gnss_min_radius_m = re + 1e3 * r.number(in, "inputs", "gnss_min_altitude_km", -500, 40000);
  l.gnss_max_radius_m = re + 1e3 * r.number(in, "inputs", "gnss_max_altitude_km", -500, 40000);
  if (!(l.gnss_min_radius_m < l.gnss_max_radius_m)) fail(path, "inputs.gnss_max_altitude_km", "must be above the minimum");
  l.gnss_min_speed_m_s = r.number(in, "inputs", "gnss_min_speed_m_s", 0, 20000);
  l.gnss_max_speed_m_s = r.number(in, "inputs", "gnss_max_speed_m_s", 0, 20000);
  if (!(l.gnss_min_speed_m_s < l.gnss_max_speed_m_s)) fail(path, "inputs.gnss_max_speed_m_s", "must be above the minimum");
  l.thruster_status_max_age_s = r.number(in, "inputs", "thruster_status_max_age_s", 0.01, 600);
}

// A scalar naming another field of the file ("orbit.epoch_utc") resolves to that field
// (up to 4 hops); anything else is itself.
YAML::Node resolve(const YAML::Node& root, YAML::Node value) {
  for (int hop = 0; hop < 4 && value.IsScalar(); ++hop) {
    const std::string name = value.Scalar();
    if (name.find('.') == std::string::npos || name.find_first_of(" :") != std::string::npos) break;
    YAML::Node n;
    n.reset(root);
    std::istringstream parts(name);
    std::string key;
    bool found = true;
    while (std::getline(parts, key, '.')) {
      if (!n.IsMap() || !n[key]) {
        found = false;
        break;
      }
      YAML::Node next = n[key];
      n.reset(next);
    }
    if (!found) break;
    value.reset(n);
  }
  return value;
}

void load_dups(const std::string& file, const YAML::Node& mission, const YAML::Node& fsw,
               const std::string& geomagnetic_path, const std::string& epoch_override, FswConfig& c) {
  const Reader r{file};
  auto d = std::make_shared<DupsPointingConfig>();
  d->scheduler = module_config(file, [&] { return pixel_scheduler::load_config(mission); });
  d->attitude = module_config(file, [&] { return hexsat_attitude::load_config(mission); });
  const YAML::Node nav = r.node(fsw, "fsw", "navigation");
  // epoch_utc and tt_minus_utc_s: a value, or the name of the field holding it (e.g.
  // orbit.epoch_utc: the plant's epoch stays the one source).
  const YAML::Node epoch_node = resolve(mission, r.node(nav, "fsw.navigation", "epoch_utc"));
  const std::string epoch = !epoch_override.empty() ? epoch_override
                                                    : (epoch_node.IsScalar() ? epoch_node.Scalar() : std::string());
  if (!parse_utc(epoch, d->epoch_days_utc)) {
    fail(epoch_override.empty() ? file : std::string("--epoch-utc"),
         epoch_override.empty() ? "fsw.navigation.epoch_utc" : "value",
         "'" + epoch + "' is not YYYY-MM-DDThh:mm:ss[.fff]Z (UTC, 1901..2099)");
  }
  {
    YAML::Node holder;
    holder["tt_minus_utc_s"] = resolve(mission, r.node(nav, "fsw.navigation", "tt_minus_utc_s"));
    d->tt_minus_utc_s = r.number(holder, "fsw.navigation", "tt_minus_utc_s", 32.184, 120.0);
  }
  d->estimator.filter_gain = r.number(nav, "fsw.navigation", "attitude_filter_gain", 0.001, 1.0);
  d->estimator.min_vector_angle_rad = kDeg * r.number(nav, "fsw.navigation", "min_vector_angle_deg", 0.1, 90.0);
  d->estimator.max_unaided_s = r.number(nav, "fsw.navigation", "max_unaided_s", 1.0, 1e6);
  d->field = module_config(geomagnetic_path, [&] { return navigation::load_geomagnetic_model(geomagnetic_path); });

  const YAML::Node drag = r.node(fsw, "fsw", "drag");
  d->drag.temperature_k = r.number(drag, "fsw.drag", "temperature_k", 100.0, 3000.0);
  d->drag.mean_molecular_mass_kg =
      free_molecular_drag::kAtomicMassKg * r.number(drag, "fsw.drag", "mean_molecular_mass_amu", 1.0, 50.0);
  d->drag.wall_temperature_k = r.number(drag, "fsw.drag", "wall_temperature_k", 1.0, 1000.0);
  d->drag.accommodation = r.number(drag, "fsw.drag", "accommodation_coefficient", 0.0, 1.0);
  d->drag.bulge_exponent = r.number(drag, "fsw.drag", "bulge_exponent", 2.0, 6.0);
  d->drag.catch_up_time_s = r.number(drag, "fsw.drag", "catch_up_time_s", 1.0, 1e5);
  d->drag.max_demand_ratio = r.number(drag, "fsw.drag", "max_demand_ratio", 1.0, 10.0);
  // HkPower.owed_impulse_n_s carries at most 65.535 N s: a cap within it never saturates.
  d->drag.max_owed_n_s = r.number(drag, "fsw.drag", "max_owed_n_s", 0.0, 65.5);

  const YAML::Node pw = r.node(fsw, "fsw", "power");
  d->power.battery_share_w = r.number(pw, "fsw.power", "battery_share_w", 0.0, 1600.0);
  d->power.battery_reserve_pct = r.number(pw, "fsw.power", "battery_reserve_pct", 0.0, 100.0);

  const YAML::Node prop = r.node(fsw, "fsw", "propellant");
  d->propellant.mismatch_pct = r.number(prop, "fsw.propellant", "mismatch_pct", 0.0, 100.0);
  d->propellant.exhausted_below_n_s = r.number(prop, "fsw.propellant", "exhausted_below_n_s", 0.0, 100.0);
  d->propellant.drag_average_s = r.number(prop, "fsw.propellant", "drag_average_s", 1.0, 1e6);

  const YAML::Node wl = r.node(fsw, "fsw", "wear_levelling");
  d->wear_levelling.enabled = r.flag(wl, "fsw.wear_levelling", "enabled");
  d->wear_levelling.check_interval_s = r.number(wl, "fsw.wear_levelling", "check_interval_s", 0.1, 1e5);
  d->wear_levelling.min_gain = r.number(wl, "fsw.wear_levelling", "min_gain", 0.0, 10.0);
  d->wear_levelling.min_gain_n_s = r.number(wl, "fsw.wear_levelling", "min_gain_n_s", 0.0, 100.0);
  d->wear_levelling.max_error_rad = kDeg * r.number(wl, "fsw.wear_levelling", "max_error_deg", 0.01, 90.0);
  d->wear_levelling.limits.max_rate_rad_s = kDeg * r.number(wl, "fsw.wear_levelling", "max_rate_deg_s", 1e-4, 10.0);
  d->wear_levelling.limits.max_accel_rad_s2 =
      kDeg * r.number(wl, "fsw.wear_levelling", "max_accel_deg_s2", 1e-6, 1.0);

  const YAML::Node gt = r.node(fsw, "fsw", "ground_tracking");
  d->agt_margin_rad = kDeg * r.number(gt, "fsw.ground_tracking", "margin_deg", 0.0, 30.0);
  d->max_cross_track_rad = kDeg * r.number(gt, "fsw.ground_tracking", "max_cross_track_deg", 0.0, 90.0);
  const YAML::Node targets = r.node(gt, "fsw.ground_tracking", "targets");
  if (!targets.IsSequence() || targets.size() > DupsPointingConfig::kMaxTargets) {
    fail(file, "fsw.ground_tracking.targets",
         "must be a list of at most " + std::to_string(DupsPointingConfig::kMaxTargets) + " targets");
  }
  d->target_count = targets.size();
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const std::string p = "fsw.ground_tracking.targets[" + std::to_string(i) + "]";
    d->targets[i].latitude_rad = kDeg * r.number(targets[i], p, "latitude_deg", -90, 90);
    d->targets[i].longitude_rad = kDeg * r.number(targets[i], p, "longitude_deg", -180, 360);
  }
  c.dups = d;
}

}  // namespace

const char* usage_text() noexcept { return kUsage; }

bool parse_utc(const std::string& text, double& days_utc) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double s = 0.0;
  char tail[8] = {};
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%7s", &y, &mo, &d, &h, &mi, &s, tail) != 7) return false;
  if (std::string(tail) != "Z" || y < 1901 || y > 2099 || mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 ||
      mi > 59 || s < 0 || s >= 61) {
    return false;
  }
  days_utc = navigation::days_since_j2000(y, mo, d, h, mi, s);
  return true;
}

CommandLine parse_command_line(const std::vector<std::string>& args) {
  CommandLine cl;
  auto value = [&](std::size_t& i) -> std::string {
    if (i + 1 >= args.size() || args[i + 1].rfind("--", 0) == 0) throw UsageError(args[i] + " needs a value");
    return args[++i];
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--mission") {
      cl.mission = value(i);
      if (cl.mission != "cubedealps" && cl.mission != "hexsat" && cl.mission != "pogsat") {
        throw UsageError("--mission " + cl.mission + ": not a mission (cubedealps, hexsat, pogsat)");
      }
    } else if (a == "--config") {
      cl.config_path = value(i);
    } else if (a == "--interface") {
      cl.interface = value(i);
    } else if (a == "--clock") {
      const std::string k = value(i);
      if (k == "stepped") {
        cl.clock = ClockKind::kStepped;
      } else if (k == "realtime") {
        cl.clock = ClockKind::kRealtime;
      } else {
        throw UsageError("--clock " + k + ": must be stepped or realtime");
      }
    } else if (a == "--params-file") {
      cl.params_file = value(i);
    } else if (a == "--key-file") {
      cl.key_file = value(i);
    } else if (a == "--fsw-config") {
      cl.fsw_config_path = value(i);
    } else if (a == "--epoch-utc") {
      cl.epoch_utc = value(i);
    } else if (a == "--replay-input") {
      cl.replay_input = true;
    } else if (a == "--realtime-priority") {
      const std::string v = value(i);
      char* end = nullptr;
      const long p = std::strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || p < 1 || p > 99) {
        throw UsageError("--realtime-priority " + v + ": must be an integer in [1, 99]");
      }
      cl.realtime_priority = static_cast<int>(p);
    } else if (a == "--boot-count-file") {
      cl.boot_count_file = value(i);
    } else if (a == "--check-config") {
      cl.check_config = true;
    } else if (a == "--list-parameters") {
      cl.list_parameters = true;
    } else if (a == "--list-events") {
      cl.list_events = true;
    } else if (a == "--help" || a == "-h") {
      cl.help = true;
    } else if (a == "--version") {
      cl.version = true;
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
  if (cl.help || cl.version || cl.list_events) return cl;
  if (cl.mission.empty()) throw UsageError("--mission is required (cubedealps, hexsat, pogsat)");
  if (cl.config_path.empty()) throw UsageError("--config is required (the mission file)");
  if (cl.list_parameters) return cl;
  if (cl.params_file.empty() && !cl.check_config) throw UsageError("--params-file is required");
  if (cl.key_file.empty()) throw UsageError("--key-file is required");
  return cl;
}

FswConfig load_config(const CommandLine& cl) {
  FswConfig c{};
  const std::string& file = cl.config_path;
  const YAML::Node mission = load_yaml(file, "mission file");
  const Reader r{file};
  const YAML::Node fsw = r.node(mission, "", "fsw");
  c.mission_name = r.text(fsw, "fsw", "mission");
  if (c.mission_name == "cubedealps") {
    c.mission = Mission::kCubeDeAlps;
  } else if (c.mission_name == "hexsat") {
    c.mission = Mission::kHexSat;
  } else if (c.mission_name == "pogsat") {
    c.mission = Mission::kPogSat;
  } else {
    fail(file, "fsw.mission", "'" + c.mission_name + "' is not a mission (cubedealps, hexsat, pogsat)");
  }
  if (!cl.mission.empty() && cl.mission != c.mission_name) {
    fail(file, "fsw.mission", "is '" + c.mission_name + "' but --mission says '" + cl.mission + "'");
  }

  c.fsw_config_path = cl.fsw_config_path.empty() ? directory_of(file) + "/../fsw/fsw.yaml" : cl.fsw_config_path;
  load_fsw_file(c.fsw_config_path, c);
  c.executive.clock = cl.clock;
  const YAML::Node fsw_root = load_yaml(c.fsw_config_path, "fsw configuration");
  const Reader fr{c.fsw_config_path};
  const std::string table = beside(c.fsw_config_path, fr.text(fsw_root, "", "parameter_table"));
  const std::string geomagnetic = beside(c.fsw_config_path, fr.text(fsw_root, "", "geomagnetic_model"));
  c.parameters = module_config(table, [&] { return load_table_file(table, mission); });

  // Mission-specific controllers.
  bool hall_from_array = false;
  std::uint8_t cup_faces = 0;
  if (c.mission == Mission::kCubeDeAlps) {
    const faraday_cup::Config fc = module_config(file, [&] { return faraday_cup::load_config(mission); });
    c.firing = fc.firing;
    c.selector = module_config(file, [&] { return quadrant_selector::load_config(mission); });
    cup_faces = static_cast<std::uint8_t>(faraday_cup::face_count(fc.firing.layout));
    c.limits.cup_min_current_a = fc.firing.min_current_a;
    c.limits.cup_max_current_a = fc.firing.max_current_a;
  }
  if (c.mission == Mission::kPogSat) {
    c.hall = module_config(file, [&] { return hall_gating::load_config(mission); });
    hall_from_array = c.hall->sun.source == hall_gating::SunSource::kArrayPower;
  }
  if (c.mission == Mission::kHexSat || c.mission == Mission::kPogSat) {
    c.bdot = module_config(file, [&] { return bdot::load_config(mission); });
  }
  if (c.mission == Mission::kHexSat) load_dups(file, mission, fsw, geomagnetic, cl.epoch_utc, c);
  c.limits.cup_faces = cup_faces;

  c.modes = default_mode_config(c.mission, cup_faces == 0 ? 1 : cup_faces, hall_from_array);
  const YAML::Node modes = r.node(fsw, "fsw", "modes");
  c.modes.boot_duration_s = r.number(modes, "fsw.modes", "boot_duration_s", 0.0, 600.0);
  c.modes.after_boot = mode_named(r, "fsw.modes.after_boot", r.text(modes, "fsw.modes", "after_boot"), c.modes);
  if (modes["after_detumble"]) {
    c.modes.after_detumble =
        mode_named(r, "fsw.modes.after_detumble", r.text(modes, "fsw.modes", "after_detumble"), c.modes);
  }
  return c;
}

}  // namespace pixelrig::fsw
