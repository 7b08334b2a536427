// The composition: the plant steps its real dynamics with its sensors and actuators, the
// same scenario and seed give bit-identical runs, faults act when the scenario says, and
// the thruster's output reaches the dynamics. Dynamics from plant_test_scenarios.hpp
// (J4, drag, SRP, Sun/Moon, IGRF, ionosphere); sensors and actuators from the mission files.
#include <gtest/gtest.h>

#include <cmath>

#include "plant/plant.hpp"
#include "plant_test_scenarios.hpp"

namespace pixelrig::plant {
namespace {

TEST(Plant, StepsTheDynamicsAndSamplesTheSensors) {
  Plant plant(test::scenario_for("cubedealps", 2.0), test::dynamics_for("cubedealps"));
  EXPECT_EQ(plant.scenario().step_count(), 20u);
  int gyro = 0, gnss = 0;
  while (!plant.finished()) {
    const SensorReadings r = plant.sample_sensors();
    gyro += r.gyro ? 1 : 0;
    gnss += r.gnss ? 1 : 0;
    ASSERT_TRUE(r.faraday_cup);
    ASSERT_TRUE(r.magnetometer);  // no cage in the loop
    // The gyro reads the true rate to within its noise (1.4e-4 rad/s at 10 Hz).
    EXPECT_LT((r.gyro->rate_rad_s - plant.truth().omega_body_rad_s).norm(), 2e-3);
    plant.advance();
  }
  EXPECT_EQ(plant.finish_reason(), "duration");
  EXPECT_EQ(gyro, 20);
  EXPECT_EQ(gnss, 2);
  EXPECT_NEAR(plant.time_s(), 2.0, 1e-9);
  EXPECT_NEAR(plant.environment().altitude_m, 617e3, 30e3);  // geodetic vs equatorial radius
}

TEST(Plant, FaradayCupSeesTheEnvironmentsIons) {
  Plant plant(test::scenario_for("cubedealps", 100.0), test::dynamics_for("cubedealps"));
  const EnvironmentSample& env = plant.environment();
  ASSERT_GT(env.ion_density_m3, 0.0);  // ~1.2e10 m^-3 near 600 km (H+)
  // Tumbling at 30 deg/s: over 100 s the +x cup looks into the flow about (1 - cos 68 deg)/2
  // of the time; its mean current while looking is near q_e n A v, so it must exceed SN 5.
  double max_a = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const SensorReadings r = plant.sample_sensors();
    max_a = std::max(max_a, r.faraday_cup->current_a[0]);
    plant.advance();
  }
  const double full = 1.602176634e-19 * env.ion_density_m3 * 3.14159265358979323846 * 0.0125 * 0.0125 *
                      env.velocity_relative_eci_m_s.norm();
  EXPECT_GT(max_a, 0.8 * full);
  EXPECT_LT(max_a, full + 6e-9);
}

TEST(Plant, VatThrustReachesTheDynamics) {
  Scenario s = test::scenario_for("cubedealps", 1.0);
  PlantConfig d = test::dynamics_for("cubedealps");
  d.attitude.omega_body_rad_s = Eigen::Vector3d::Zero();
  Plant firing(s, d), idle(s, d);
  const double fuel0 = firing.record().propellant_remaining_kg;
  EXPECT_NEAR(fuel0, 0.080, 1e-15);  // copper: 80 g
  firing.vat()->command({0, VatGrid::kOff}, 0.5, firing.time_s());
  for (int k = 0; k < 10; ++k) {
    firing.sample_sensors();
    idle.sample_sensors();
    firing.advance();
    idle.advance();
    const PlantRecord r = firing.record();
    EXPECT_EQ(r.thruster_firing, k < 5) << k;
    if (k < 5) {
      EXPECT_LT(r.thrust_body_n.x(), 0.0);  // along -x, the plume leaves +x
      EXPECT_NEAR(r.thrust_body_n.norm(), 17.6e-6, 5 * 0.1 * 17.6e-6 / std::sqrt(10.0));
    }
  }
  EXPECT_EQ(firing.vat()->pulses(0), 50u);
  EXPECT_LT(firing.record().propellant_remaining_kg, fuel0);
  // The body rate now differs: the quadrant's torque r x F acted.
  EXPECT_GT((firing.truth().omega_body_rad_s - idle.truth().omega_body_rad_s).norm(), 1e-6);
}

TEST(Plant, SameScenarioAndSeedGiveTheSameRun) {
  Scenario s = test::scenario_for("cubedealps", 3.0, 42);
  s.faults.push_back({FaultType::pixel_failure, "vat_grid", 0.0, 1e300, 10.0, 0, std::nullopt, 20});
  s.faults.push_back({FaultType::noise_burst, "faraday_cup", 1.0, 2.0, 100.0, 0, std::nullopt, 20});
  Plant a(s, test::dynamics_for("cubedealps"));
  Plant b(s, test::dynamics_for("cubedealps"));
  s.seed = 43;
  Plant c(s, test::dynamics_for("cubedealps"));
  bool readings_differ = false;
  for (auto* p : {&a, &b, &c}) p->vat()->command({1, VatGrid::kOff}, 3.0, 0.0);
  while (!a.finished()) {
    const SensorReadings ra = a.sample_sensors();
    const SensorReadings rb = b.sample_sensors();
    const SensorReadings rc = c.sample_sensors();
    EXPECT_EQ(ra.faraday_cup->current_a, rb.faraday_cup->current_a);
    EXPECT_EQ(ra.gyro->rate_rad_s, rb.gyro->rate_rad_s);
    readings_differ = readings_differ || ra.gyro->rate_rad_s != rc.gyro->rate_rad_s;
    a.advance();
    b.advance();
    c.advance();
    EXPECT_EQ(a.truth().position_eci_m, b.truth().position_eci_m);
    EXPECT_EQ(a.truth().q_ib.coeffs(), b.truth().q_ib.coeffs());
    EXPECT_EQ(a.truth().omega_body_rad_s, b.truth().omega_body_rad_s);
  }
  EXPECT_TRUE(readings_differ);
  EXPECT_EQ(a.counters().pixel_failures_injected, 1u);
}

TEST(Plant, FaultsActAtTheirTimes) {
  Scenario s = test::scenario_for("cubedealps", 2.0);
  s.faults.push_back({FaultType::sensor_dropout, "gyro", 0.5, 1.0, 10.0, 0, std::nullopt, 20});
  s.faults.push_back({FaultType::sensor_stuck, "faraday_cup", 1.0, 1.5, 10.0, 0, std::nullopt, 20});
  Plant plant(s, test::dynamics_for("cubedealps"));
  std::optional<FaradayCupReading> before;
  while (!plant.finished()) {
    const double t = plant.time_s();
    const SensorReadings r = plant.sample_sensors();
    const bool dropout = t >= 0.5 - 1e-4 && t < 1.0 - 1e-4;
    EXPECT_EQ(r.gyro.has_value(), !dropout) << t;
    const bool stuck = t >= 1.0 - 1e-4 && t < 1.5 - 1e-4;
    if (stuck) {
      EXPECT_EQ(r.faraday_cup->sequence, before->sequence) << t;
      EXPECT_EQ(r.faraday_cup->current_a, before->current_a) << t;
    } else {
      before = r.faraday_cup;
    }
    plant.advance();
  }
  EXPECT_EQ(plant.sensors().dropped(SensorId::gyro), 5u);
  EXPECT_EQ(plant.sensors().stuck(SensorId::faraday_cup), 5u);
}

TEST(Plant, CageInTheLoopSilencesThePlantsMagnetometer) {
  Scenario s = test::scenario_for("hexsat", 1.0);
  s.cage_in_loop = true;
  Plant plant(s, test::dynamics_for("hexsat"));
  const SensorReadings r = plant.sample_sensors();
  EXPECT_FALSE(r.magnetometer);
  EXPECT_TRUE(r.gyro);
  EXPECT_TRUE(r.solar_array);
  ASSERT_NE(plant.dups(), nullptr);
  ASSERT_NE(plant.magnetorquer(), nullptr);
  EXPECT_EQ(plant.vat(), nullptr);
  // The body field is the cage's target: C_bi B_eci.
  const PlantRecord rec = plant.record();
  EXPECT_NEAR((rec.field_body_t - plant.truth().q_ib.conjugate() * rec.field_eci_t).norm(), 0.0, 1e-18);
  EXPECT_GT(rec.field_eci_t.norm(), 1e-5);  // IGRF at 617 km: 20..50 uT
}

// HexSat's DuPS on its bus (config/missions/hexsat.yaml power.battery: 150 Wh, 120 W out
// of the store at most, eta_d 0.95, 10 W of avionics). The array is turned away from the Sun so
// that the battery alone feeds the loads: its energy falls by (P_DuPS + P_base) dt / eta_d,
// and firings beyond what it can give run at the fraction it can.
PlantConfig hexsat_array_in_the_dark() {
  PlantConfig d = test::dynamics_for("hexsat");
  d.attitude.omega_body_rad_s = Eigen::Vector3d::Zero();
  const Plant probe(test::scenario_for("hexsat", 1.0), d);
  const Eigen::Vector3d away = -probe.environment().sun_direction_eci;
  d.attitude.q_ib = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), away);
  return d;
}

TEST(Plant, TheBatteryFeedsTheDupsWhenTheArrayGivesNothing) {
  Plant plant(test::scenario_for("hexsat", 1.0), hexsat_array_in_the_dark());
  ASSERT_NE(plant.battery(), nullptr);
  ASSERT_DOUBLE_EQ(plant.record().solar_array_power_w, 0.0);
  const double e0 = plant.battery()->energy_j();
  EXPECT_NEAR(e0, 0.8 * 150.0 * 3600.0, 1e-6);
  ASSERT_EQ(plant.command_dups(11, 20.0, 10.0), DupsCommandResult::accepted);
  double impulse_n_s = 0.0;
  for (int k = 0; k < 10; ++k) {
    plant.sample_sensors();
    plant.advance();
    impulse_n_s += plant.last_actuator_output().force_body_n.norm() * 0.1;
  }
  EXPECT_NEAR(plant.battery()->energy_j(), e0 - (20.0 + 10.0) * 1.0 / 0.95, 1e-6);
  EXPECT_NEAR(impulse_n_s, 11.65e-6 * 20.0 * 1.0, 1e-12);  // full thrust: 20 W < 110 W
  EXPECT_DOUBLE_EQ(plant.totals().dups_power_limited_s, 0.0);
  EXPECT_LT(plant.record().battery_power_w, 0.0);
}

TEST(Plant, FiringsBeyondTheBusRunAtTheFractionItCanGive) {
  Plant plant(test::scenario_for("hexsat", 1.0), hexsat_array_in_the_dark());
  for (std::size_t i = 0; i < 7; ++i) {
    ASSERT_EQ(plant.command_dups(100 + i, 100.0, 10.0), DupsCommandResult::accepted);
  }
  plant.sample_sensors();
  const double fuel0 = plant.dups()->fuel_remaining_kg();
  plant.advance();
  // 700 W commanded, 120 W from the store less 10 W of avionics: each pixel at 110/700.
  const double fraction = 110.0 / 700.0;
  EXPECT_NEAR(plant.last_actuator_output().mass_flow_kg_s, 1.4e-9 * 700.0 * fraction, 1e-18);
  EXPECT_NEAR(fuel0 - plant.dups()->fuel_remaining_kg(), 1.4e-9 * 110.0 * 0.1, 1e-18);
  EXPECT_NEAR(plant.battery()->power_w(), -120.0 / 0.95, 1e-9);  // the store pays its loss
  EXPECT_DOUBLE_EQ(plant.totals().dups_power_limited_s, 0.1);
  EXPECT_NEAR(plant.battery()->unmet_j(), 0.0, 1e-9);
}

TEST(Plant, HallBurnAndItsPropellant) {
  Scenario s = test::scenario_for("pogsat", 10.0);
  Plant plant(s, test::dynamics_for("pogsat"));
  ASSERT_NE(plant.hall(), nullptr);
  plant.hall()->command(true, 100.0, 5.0, 0.0);
  while (!plant.finished()) {
    plant.sample_sensors();
    plant.advance();
  }
  EXPECT_NEAR(plant.hall()->firing_time_s(), 5.0, 1e-9);
  EXPECT_NEAR(plant.hall()->anode_used_kg(), 7e-3 / (9.80665 * 1000.0) * 5.0, 1e-15);
  EXPECT_NEAR(plant.record().propellant_remaining_kg, 1.0 - 7e-3 / (9.80665 * 1000.0) * 5.0, 1e-12);
  // Mass follows the propellant (anode + cathode flow).
  EXPECT_NEAR(plant.truth().mass_kg, 1.2 - (7e-3 / (9.80665 * 1000.0) + 1e-7) * 5.0, 1e-12);
}

}  // namespace
}  // namespace pixelrig::plant
