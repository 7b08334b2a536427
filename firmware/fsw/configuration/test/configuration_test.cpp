// configuration unit tests: the command line's rules and messages; the three shipped
// missions load; every configuration error names its file and field (fsw's own file, the
// mission's fsw section, an algorithm's section, the parameter table).
#include "configuration.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <string>

namespace fsw = pixelrig::fsw;

namespace {

const std::string kConfig = PIXELRIG_CONFIG_DIR;

fsw::CommandLine cl_for(const std::string& mission, const std::string& path = "") {
  fsw::CommandLine cl;
  cl.mission = mission;
  cl.config_path = path.empty() ? kConfig + "/missions/" + mission + ".yaml" : path;
  cl.fsw_config_path = kConfig + "/fsw/fsw.yaml";
  cl.key_file = kConfig + "/fsw/development.key";
  cl.params_file = "/tmp/unused.params";
  return cl;
}

std::string usage_error(const std::vector<std::string>& args) {
  try {
    fsw::parse_command_line(args);
  } catch (const fsw::UsageError& e) {
    return e.what();
  }
  return "";
}

// Writes `edit`ed copies of a mission file and fsw.yaml into a temp dir; returns the
// loader's error ("" if it loaded).
std::string config_error(const std::string& mission, const std::function<void(YAML::Node&)>& edit_mission,
                         const std::function<void(YAML::Node&)>& edit_fsw = nullptr,
                         const std::function<void(YAML::Node&)>& edit_geomagnetic = nullptr,
                         const std::string& mission_text_appended = "") {
  char tmpl[] = "/tmp/fsw-config-XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  YAML::Node m = YAML::LoadFile(kConfig + "/missions/" + mission + ".yaml");
  edit_mission(m);
  std::ofstream(dir + "/mission.yaml") << m << "\n" << mission_text_appended;
  YAML::Node f = YAML::LoadFile(kConfig + "/fsw/fsw.yaml");
  if (edit_fsw) edit_fsw(f);
  f["parameter_table"] = kConfig + "/fsw/parameters.yaml";
  f["geomagnetic_model"] = kConfig + "/fsw/geomagnetic.yaml";
  if (edit_geomagnetic) {
    YAML::Node g = YAML::LoadFile(kConfig + "/fsw/geomagnetic.yaml");
    edit_geomagnetic(g);
    std::ofstream(dir + "/geomagnetic.yaml") << g;
    f["geomagnetic_model"] = dir + "/geomagnetic.yaml";
  }
  std::ofstream(dir + "/fsw.yaml") << f;
  fsw::CommandLine cl = cl_for(mission, dir + "/mission.yaml");
  cl.fsw_config_path = dir + "/fsw.yaml";
  try {
    fsw::load_config(cl);
  } catch (const fsw::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ConfigurationCommandLine, RulesAndMessages) {
  const fsw::CommandLine cl = fsw::parse_command_line(
      {"--mission", "pogsat", "--config", "m.yaml", "--params-file", "p", "--key-file", "k", "--clock", "realtime",
       "--interface", "vcan1", "--replay-input"});
  EXPECT_EQ(cl.mission, "pogsat");
  EXPECT_EQ(cl.clock, fsw::ClockKind::kRealtime);
  EXPECT_EQ(cl.interface, "vcan1");
  EXPECT_TRUE(cl.replay_input);
  EXPECT_EQ(usage_error({"--config", "m.yaml"}), "--mission is required (cubedealps, hexsat, pogsat)");
  EXPECT_EQ(usage_error({"--mission", "marsat"}), "--mission marsat: not a mission (cubedealps, hexsat, pogsat)");
  EXPECT_EQ(usage_error({"--mission", "hexsat", "--clock", "fast"}), "--clock fast: must be stepped or realtime");
  EXPECT_EQ(usage_error({"--mission", "hexsat", "--warp"}), "unknown option '--warp'");
  EXPECT_EQ(usage_error({"--mission", "hexsat", "--config"}), "--config needs a value");
  EXPECT_EQ(usage_error({"--mission", "hexsat", "--config", "m", "--key-file", "k"}), "--params-file is required");
  EXPECT_TRUE(fsw::parse_command_line({"--help"}).help);
}

TEST(ConfigurationMissions, TheShippedMissionsLoad) {
  const fsw::FswConfig c = fsw::load_config(cl_for("cubedealps"));
  EXPECT_EQ(c.mission, fsw::Mission::kCubeDeAlps);
  EXPECT_TRUE(c.firing && c.selector);
  EXPECT_FALSE(c.bdot || c.hall || c.dups);
  EXPECT_EQ(c.limits.cup_faces, 1);
  EXPECT_EQ(c.modes.after_boot, fsw::Mode::kSafe);
  EXPECT_DOUBLE_EQ(c.executive.base_rate_hz, 10.0);
  EXPECT_EQ(c.housekeeping_divisor, 10u);
  const fsw::FswConfig h = fsw::load_config(cl_for("hexsat"));
  EXPECT_TRUE(h.bdot && h.dups);
  EXPECT_EQ(h.modes.after_detumble, fsw::Mode::kNadirPointing);
  EXPECT_EQ(h.dups->target_count, 2u);
  EXPECT_TRUE(h.dups->wear_levelling.enabled);
  EXPECT_NEAR(h.dups->wear_levelling.limits.max_rate_rad_s, 0.1 * 3.14159265358979323846 / 180.0, 1e-15);
  double days = 0;
  ASSERT_TRUE(fsw::parse_utc("2026-01-01T00:00:00Z", days));  // the plant's orbit.epoch_utc
  EXPECT_DOUBLE_EQ(h.dups->epoch_days_utc, days);
  const fsw::FswConfig p = fsw::load_config(cl_for("pogsat"));
  EXPECT_TRUE(p.bdot && p.hall);
  EXPECT_EQ(p.modes.after_boot, fsw::Mode::kDetumble);
  EXPECT_EQ(p.parameters.size(), 12u);
}

TEST(ConfigurationMissions, EpochOverrideAndParsing) {
  fsw::CommandLine cl = cl_for("hexsat");
  cl.epoch_utc = "2027-06-01T12:00:00Z";
  double days = 0;
  ASSERT_TRUE(fsw::parse_utc(cl.epoch_utc, days));
  EXPECT_DOUBLE_EQ(fsw::load_config(cl).dups->epoch_days_utc, days);
  cl.epoch_utc = "yesterday";
  try {
    fsw::load_config(cl);
    FAIL();
  } catch (const fsw::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--epoch-utc: value: 'yesterday' is not"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fsw::parse_utc("2026-01-01T00:00:00", days));  // no Z
  EXPECT_FALSE(fsw::parse_utc("2026-13-01T00:00:00Z", days));
}

TEST(ConfigurationErrors, NameTheFileAndTheField) {
  auto has = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  std::string e = config_error("pogsat", [](YAML::Node& m) { m["fsw"]["mission"] = "hexsat"; });
  EXPECT_TRUE(has(e, "mission.yaml: fsw.mission: is 'hexsat' but --mission says 'pogsat'")) << e;
  e = config_error("pogsat", [](YAML::Node& m) { m["fsw"]["modes"]["after_boot"] = "vat_deorbit"; });
  EXPECT_TRUE(has(e, "fsw.modes.after_boot: 'vat_deorbit' is not a mode this mission flies")) << e;
  e = config_error("pogsat", [](YAML::Node& m) { m["fsw"]["modes"]["after_boot"] = "warp"; });
  EXPECT_TRUE(has(e, "fsw.modes.after_boot: unknown mode 'warp'")) << e;
  e = config_error("pogsat", [](YAML::Node& m) { m["fsw"].remove("modes"); });
  EXPECT_TRUE(has(e, "fsw.modes: missing")) << e;
  e = config_error("pogsat", [](YAML::Node& m) { m["fsw"]["bdot"]["max_dipole_am2"] = std::vector<double>{1, 1}; });
  EXPECT_TRUE(has(e, "mission.yaml: fsw.bdot.max_dipole_am2")) << e;
  e = config_error("cubedealps", [](YAML::Node& m) { m["faraday_cup"]["noise_current_a"] = -1.0; });
  EXPECT_TRUE(has(e, "mission.yaml: faraday_cup.noise_current_a")) << e;
  e = config_error("hexsat", [](YAML::Node& m) { m["fsw"]["drag"]["temperature_k"] = "high"; });
  EXPECT_TRUE(has(e, "fsw.drag.temperature_k: must be a number, got 'high'")) << e;
  e = config_error("hexsat", [](YAML::Node& m) { m["fsw"]["navigation"]["epoch_utc"] = "soon"; });
  EXPECT_TRUE(has(e, "fsw.navigation.epoch_utc: 'soon' is not")) << e;
  e = config_error("hexsat", [](YAML::Node& m) { m["fsw"]["wear_levelling"]["enabled"] = 1; });
  EXPECT_TRUE(has(e, "fsw.wear_levelling.enabled: must be true or false, got '1'")) << e;
  e = config_error("hexsat", [](YAML::Node& m) { m["fsw"]["wear_levelling"]["max_rate_deg_s"] = 0.0; });
  EXPECT_TRUE(has(e, "fsw.wear_levelling.max_rate_deg_s: must be in [")) << e;
  e = config_error("pogsat", [](YAML::Node&) {}, [](YAML::Node& f) { f["executive"]["base_rate_hz"] = 0.0; });
  EXPECT_TRUE(has(e, "fsw.yaml: executive.base_rate_hz: must be in [0.1, 1000], got 0")) << e;
  e = config_error("pogsat", [](YAML::Node&) {}, [](YAML::Node& f) { f["inputs"]["max_age_s"].remove("gnss"); });
  EXPECT_TRUE(has(e, "fsw.yaml: inputs.max_age_s.gnss: missing")) << e;
  e = config_error("pogsat", [](YAML::Node& m) { m["hall_gating"]["thruster"]["power_w"] = 500.0; });
  EXPECT_TRUE(has(e, "power_w")) << e;  // the gate's own check, or the parameter's range
  EXPECT_EQ(config_error("pogsat", [](YAML::Node&) {}), "");
}

// Probe 9: a NaN or absurd geomagnetic epoch used to be flown (the field extrapolated from
// it); a key written twice was read first-wins here and last-wins by the Python tools.
TEST(ConfigurationErrors, NonFiniteEpochsAndDuplicateKeysAreRefused) {
  auto has = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  const auto none = [](YAML::Node&) {};
  for (const char* epoch : {".nan", "-1e300", "1e400", ".inf", "3000"}) {
    const std::string e = config_error("hexsat", none, nullptr,
                                       [&](YAML::Node& g) { g["geomagnetic"]["epoch_year"] = epoch; });
    EXPECT_TRUE(has(e, "/geomagnetic.yaml: geomagnetic.epoch_year: must be a finite ")) << e;
    EXPECT_FALSE(has(e, "geomagnetic.yaml: /")) << "the file named once: " << e;
  }
  EXPECT_EQ(config_error("hexsat", none, nullptr, [](YAML::Node&) {}), "");
  // The shipped mission with a second `orbit:` appended: refused with both lines.
  std::string e = config_error("pogsat", none, nullptr, nullptr, "orbit: {altitude_km: 1}\n");
  EXPECT_TRUE(has(e, "mission.yaml: not valid YAML: ")) << e;
  EXPECT_TRUE(has(e, "duplicate key 'orbit' (first at line ")) << e;
  e = config_error("pogsat", none, nullptr, nullptr, "extra:\n  a: 1\n  a: 2\n");
  EXPECT_TRUE(has(e, "duplicate key 'a'")) << e;
}
