// pixel_scheduler_mission_test (host only: needs yaml-cpp): config/missions/hexsat.yaml
// holds docs/physics.md section 2's figures, the loader names the field it refuses, and the
// mission's scheduler meets a drag-compensation-plus-attitude demand within its limits.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "dups_capability.hpp"
#include "hexsat_parameters.hpp"
#include "pixel_scheduler_config.hpp"

namespace {

using namespace pixelrig::pixel_scheduler;

const std::string kMission = std::string(PIXELRIG_CONFIG_DIR) + "/missions/hexsat.yaml";

TEST(PixelSchedulerMission, YamlHoldsThePhysicsMdFigures) {
  const SchedulerConfig c = load_config_file(kMission);
  const SpacecraftConfig want = test_support::physics_md_spacecraft(c.spacecraft.side_length_m);
  EXPECT_EQ(c.spacecraft.side_length_m, 0.55);
  EXPECT_DOUBLE_EQ(c.spacecraft.thickness_m, want.thickness_m);
  EXPECT_DOUBLE_EQ(c.spacecraft.plate_density_kg_m3, want.plate_density_kg_m3);
  EXPECT_DOUBLE_EQ(c.spacecraft.solar_array_efficiency, want.solar_array_efficiency);
  EXPECT_DOUBLE_EQ(c.spacecraft.solar_flux_w_m2, want.solar_flux_w_m2);
  EXPECT_DOUBLE_EQ(c.spacecraft.pixel_mass_kg, want.pixel_mass_kg);
  EXPECT_DOUBLE_EQ(c.spacecraft.pixel_radius_m, want.pixel_radius_m);
  EXPECT_DOUBLE_EQ(c.spacecraft.thrust_to_power_n_w, want.thrust_to_power_n_w);
  EXPECT_DOUBLE_EQ(c.spacecraft.mass_flow_per_power_kg_s_w, want.mass_flow_per_power_kg_s_w);
  EXPECT_EQ(c.in_plane_mode, InPlaneMode::kTwoSideExact);
  EXPECT_GE(c.max_simultaneous_pixels, 4u);  // a pure 3-axis torque needs 4
  // "Small": below a fifth of the edge-on drag at 250 km (~0.7 mN, docs/physics.md section 2).
  EXPECT_GT(c.in_plane_force_slack_n, 0.0);
  EXPECT_LE(c.in_plane_force_slack_n, 1.4e-4);
}

// Loads the mission file with one field replaced (or removed) and returns the error.
std::string error_with(const std::string& section, const std::string& key,
                       const std::string* value) {
  YAML::Node mission = YAML::LoadFile(kMission);
  if (value) {
    mission[section][key] = YAML::Load(*value);
  } else {
    mission[section].remove(key);
  }
  try {
    load_config(mission);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PixelSchedulerMission, ErrorsNameTheField) {
  const std::string zero = "0", big = "3.0", word = "sideways", frac = "2.5", text = "heavy";
  EXPECT_NE(error_with("pixel_scheduler", "max_simultaneous_pixels", &zero)
                .find("pixel_scheduler.max_simultaneous_pixels"), std::string::npos);
  EXPECT_NE(error_with("pixel_scheduler", "max_simultaneous_pixels", &frac).find("whole"),
            std::string::npos);
  EXPECT_NE(error_with("spacecraft", "side_length_m", &big).find("spacecraft.side_length_m"),
            std::string::npos);
  EXPECT_NE(error_with("pixel_scheduler", "in_plane_mode", &word).find("in_plane_mode"),
            std::string::npos);
  EXPECT_NE(error_with("spacecraft", "pixel_mass_kg", &text).find("spacecraft.pixel_mass_kg"),
            std::string::npos);
  const std::string negative = "-1e-4";
  EXPECT_NE(error_with("pixel_scheduler", "in_plane_force_slack_n", &negative)
                .find("pixel_scheduler.in_plane_force_slack_n: must be in [0, 1] N, got -0.0001"),
            std::string::npos);
  const std::string missing = error_with("spacecraft", "thrust_to_power_n_w", nullptr);
  EXPECT_NE(missing.find("spacecraft.thrust_to_power_n_w: missing"), std::string::npos) << missing;
  EXPECT_THROW(load_config_file("/nonexistent/hexsat.yaml"), ConfigError);
}

TEST(PixelSchedulerMission, MeetsDragCompensationAndAttitudeDemand) {
  // Edge-on at 250 km the drag on a 0.55 m HexSat is of order 0.1 mN (Eq. 18): compensate
  // it along the flight direction (+x) while holding a small 3-axis torque, at P_peak.
  const SchedulerConfig c = load_config_file(kMission);
  auto sched = std::make_unique<PixelScheduler>();
  ASSERT_EQ(sched->init(c), InitStatus::kOk);
  const double p_peak = peak_power_w(c.spacecraft);
  for (int n = 0; n < 50; ++n) {
    const Schedule& out = sched->schedule(
        Demand{Eigen::Vector3d(1e-4, 0, 0), Eigen::Vector3d(2e-6, -1e-6, 5e-6), p_peak, 1.0});
    ASSERT_TRUE(out.status.demand_met) << n;
    EXPECT_LE(out.count, c.max_simultaneous_pixels);
    EXPECT_LE(out.status.power_w, p_peak);
  }
}

}  // namespace
