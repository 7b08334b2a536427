// battery_test: the store's energy bookkeeping against hand-computed steps, its limits
// (capacity, charge and discharge power, empty), and the mission section's checks.
#include "power/battery.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

namespace pixelrig::plant {
namespace {

// 10 Wh, half full, eta_c 0.95, eta_d 0.9, 10 W of avionics, 50 W in, 60 W out at most.
BatteryConfig config() {
  BatteryConfig c;
  c.capacity_j = 36000.0;
  c.initial_state_of_charge = 0.5;
  c.max_charge_w = 50.0;
  c.max_discharge_w = 60.0;
  c.charge_efficiency = 0.95;
  c.discharge_efficiency = 0.9;
  c.base_load_w = 10.0;
  c.bus_voltage_v = 28.0;
  return c;
}

constexpr double kJ = 1e-9;  // [J] tolerance: the arithmetic is exact to rounding

TEST(Battery, DischargingPaysTheLoadsAndItsOwnLoss) {
  Battery b(config());
  EXPECT_DOUBLE_EQ(b.state_of_charge(), 0.5);
  b.step(/*array_w=*/0.0, /*load_w=*/35.0, /*dt_s=*/10.0);
  // 45 W for 10 s out of the store at eta_d 0.9: 500 J drawn.
  EXPECT_NEAR(b.energy_j(), 18000.0 - 500.0, kJ);
  EXPECT_NEAR(b.power_w(), -50.0, 1e-12);
  EXPECT_EQ(b.unmet_j(), 0.0);
}

TEST(Battery, DischargeIsLimitedAndTheRestIsUnmet) {
  Battery b(config());
  b.step(0.0, 80.0, 10.0);  // 90 W wanted, 60 W given
  EXPECT_NEAR(b.energy_j(), 18000.0 - 60.0 * 10.0 / 0.9, kJ);
  EXPECT_NEAR(b.unmet_j(), 300.0, kJ);
}

TEST(Battery, ChargingIsLimitedAndTheRestShunted) {
  Battery b(config());
  b.step(/*array_w=*/100.0, /*load_w=*/0.0, 10.0);  // 90 W spare, 50 W into the charger
  EXPECT_NEAR(b.energy_j(), 18000.0 + 50.0 * 0.95 * 10.0, kJ);
  EXPECT_NEAR(b.power_w(), 47.5, 1e-12);
  EXPECT_NEAR(b.shunted_j(), 400.0, kJ);
}

TEST(Battery, AFullStoreTakesNothing) {
  BatteryConfig c = config();
  c.initial_state_of_charge = 1.0;
  Battery b(c);
  b.step(100.0, 0.0, 10.0);
  EXPECT_DOUBLE_EQ(b.state_of_charge(), 1.0);
  EXPECT_DOUBLE_EQ(b.power_w(), 0.0);
  EXPECT_NEAR(b.shunted_j(), 900.0, kJ);
}

TEST(Battery, ChargingStopsAtTheCapacity) {
  BatteryConfig c = config();
  c.initial_state_of_charge = 1.0 - 100.0 / 36000.0;  // 100 J short of full
  Battery b(c);
  b.step(100.0, 0.0, 10.0);
  EXPECT_NEAR(b.energy_j(), 36000.0, kJ);
  EXPECT_NEAR(b.shunted_j(), 900.0 - 100.0 / 0.95, kJ);
}

TEST(Battery, AnEmptyStoreGivesNothingAndTheLoadIsUnmet) {
  BatteryConfig c = config();
  c.initial_state_of_charge = 0.0;
  Battery b(c);
  EXPECT_DOUBLE_EQ(b.available_w(0.0, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(b.available_w(30.0, 0.1), 20.0);  // the array less the avionics
  b.step(0.0, 0.0, 10.0);
  EXPECT_DOUBLE_EQ(b.energy_j(), 0.0);
  EXPECT_NEAR(b.unmet_j(), 100.0, kJ);  // the avionics' 10 W for 10 s
}

TEST(Battery, AvailablePowerIsTheArrayLessTheAvionicsPlusWhatTheStoreCanGive) {
  Battery b(config());
  EXPECT_DOUBLE_EQ(b.available_w(0.0, 0.1), 50.0);     // 60 W out, 10 W to the avionics
  EXPECT_DOUBLE_EQ(b.available_w(200.0, 0.1), 250.0);
  BatteryConfig c = config();
  c.initial_state_of_charge = 100.0 / 36000.0;          // 100 J left: 9 W over 10 s
  Battery low(c);
  EXPECT_NEAR(low.available_w(0.0, 10.0), 0.0, 1e-12);  // 9 W < the avionics' 10 W
  EXPECT_NEAR(low.available_w(20.0, 10.0), 19.0, 1e-12);
}

TEST(Battery, AStepWithinTheAvailablePowerLeavesNothingUnmet) {
  Battery b(config());
  const double dt = 0.1;
  for (int k = 0; k < 1000; ++k) {
    const double array = k < 500 ? 0.0 : 80.0;
    b.step(array, b.available_w(array, dt), dt);
  }
  EXPECT_EQ(b.unmet_j(), 0.0);  // exactly: a criterion judges "no load unpowered" by it
  EXPECT_GT(b.energy_j(), 0.0);
}

ConfigNode mission(const std::string& battery) {
  return ConfigNode(YAML::Load("power:\n  battery:\n" + battery), "");
}

const char* kSection =
    "    capacity_wh: 100.0\n    initial_state_of_charge: 0.8\n    max_charge_w: 100.0\n"
    "    max_discharge_w: 80.0\n    charge_efficiency: 0.95\n    discharge_efficiency: 0.95\n"
    "    base_load_w: 10.0\n    bus_voltage_v: 28.0\n    status_rate_hz: 1.0\n";

TEST(BatteryConfig, ReadsTheMissionSectionInSiUnits) {
  const BatteryConfig c = load_battery_config(mission(kSection));
  EXPECT_DOUBLE_EQ(c.capacity_j, 360000.0);
  EXPECT_DOUBLE_EQ(c.initial_state_of_charge, 0.8);
  EXPECT_DOUBLE_EQ(c.max_discharge_w, 80.0);
}

TEST(BatteryConfig, NamesTheFieldThatIsWrong) {
  std::string bad = kSection;
  bad.replace(bad.find("0.8"), 3, "1.5");
  try {
    load_battery_config(mission(bad));
    FAIL() << "accepted a state of charge of 1.5";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("power.battery.initial_state_of_charge"), std::string::npos) << e.what();
  }
  std::string big = kSection;
  big.replace(big.find("max_charge_w: 100.0"), 19, "max_charge_w: 2000.0");
  EXPECT_THROW(load_battery_config(mission(big)), ConfigError);
}

}  // namespace
}  // namespace pixelrig::plant
