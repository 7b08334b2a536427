// The supply model and its watchdog: constant-current regulation to the set-point, set-point resolution,
// current and voltage limits (the R-L ramp is voltage-limited: di/dt <= (V - R i) / L),
// polarity switching through the relay, output off.
#include <gtest/gtest.h>

#include <cmath>

#include "power_supply.hpp"
#include "supply_watchdog.hpp"

using namespace pixelrig::cage;

namespace {
void run(PowerSupplyModel& s, double seconds) {
  for (int k = 0; k < static_cast<int>(seconds / 1e-4); ++k) s.advance(1e-4);
}
}  // namespace

TEST(PowerSupply, RegulatesToQuantisedSetPoint) {
  PowerSupplyModel s(PowerSupplyLimits{}, SquareCoilPair{});
  s.set_output(true);
  s.set_current_a(0.123456);
  run(s, 0.1);
  EXPECT_NEAR(s.current_setpoint_a(), 0.1235, 1e-12);
  EXPECT_NEAR(s.coil_current_a(), 0.1235, 1e-6);
  EXPECT_NEAR(s.coil_voltage_v(), 0.1235 * 4.0, 1e-4);
}

TEST(PowerSupply, CurrentAndVoltageLimits) {
  PowerSupplyLimits lim;
  PowerSupplyModel s(lim, SquareCoilPair{});
  s.set_output(true);
  s.set_current_a(10.0);
  EXPECT_DOUBLE_EQ(s.current_setpoint_a(), lim.max_current_a);
  s.set_voltage_limit_v(5.0);  // compliance: at most 5 V / 4 ohm = 1.25 A
  run(s, 0.5);
  EXPECT_NEAR(s.coil_current_a(), 1.25, 1e-3);
  EXPECT_LE(s.coil_voltage_v(), 5.0 + 1e-9);
  s.set_voltage_limit_v(100.0);
  EXPECT_DOUBLE_EQ(s.voltage_limit_v(), lim.max_voltage_v);
}

TEST(PowerSupply, PolaritySwitchingAndOutputOff) {
  PowerSupplyModel s(PowerSupplyLimits{}, SquareCoilPair{});
  s.set_output(true);
  s.set_current_a(1.0);
  run(s, 0.1);
  EXPECT_NEAR(s.coil_current_a(), 1.0, 1e-4);
  s.set_current_a(-0.5);
  run(s, 0.002);  // relay still moving: output open, current decaying, still positive
  EXPECT_GT(s.coil_current_a(), 0.0);
  EXPECT_DOUBLE_EQ(s.coil_voltage_v(), 0.0);
  run(s, 0.2);
  EXPECT_NEAR(s.coil_current_a(), -0.5, 1e-4);
  s.set_output(false);
  run(s, 0.2);
  EXPECT_NEAR(s.coil_current_a(), 0.0, 1e-6);
}

// ---------------------------------------------------------------------------------------
// SupplyWatchdog: the supply's own protection against losing its controller.

namespace {
SupplyWatchdog armed() {
  SupplyWatchdog w;
  EXPECT_TRUE(w.configure({true, 0.5, 2.0}));  // trips after 0.5 s of silence, ramps 2 A/s
  return w;
}
}  // namespace

TEST(SupplyWatchdog, SilenceTripsItThenTheSetPointRampsToZeroAndTheOutputOpens) {
  SupplyWatchdog w = armed();
  w.on_command(10.0);
  auto a = w.update(10.5, 2.0);  // exactly the delay: not yet
  EXPECT_FALSE(a.tripped_now);
  EXPECT_DOUBLE_EQ(a.current_a, 2.0);
  a = w.update(10.6, 2.0);
  EXPECT_TRUE(a.tripped_now);
  EXPECT_TRUE(w.tripped());
  EXPECT_DOUBLE_EQ(w.tripped_at_s(), 10.6);
  EXPECT_DOUBLE_EQ(a.current_a, 2.0);  // the ramp starts at the trip
  EXPECT_FALSE(a.open_output);
  a = w.update(11.1, 2.0);
  EXPECT_NEAR(a.current_a, 1.0, 1e-12);  // 2 A/s for 0.5 s
  EXPECT_FALSE(a.open_output);
  a = w.update(11.6, 2.0);
  EXPECT_DOUBLE_EQ(a.current_a, 0.0);
  EXPECT_TRUE(a.open_output);
  EXPECT_EQ(w.trips(), 1u);
}

TEST(SupplyWatchdog, OnlyOutputOnClearsATrip) {
  SupplyWatchdog w = armed();
  w.on_command(0.0);
  ASSERT_TRUE(w.update(1.0, 1.5).tripped_now);
  w.on_command(1.2);  // a controller back, setting a current: the ramp goes on from 1.5 A
  auto a = w.update(1.5, 3.0);
  EXPECT_TRUE(w.tripped());
  EXPECT_NEAR(a.current_a, 0.5, 1e-12);
  w.on_output_on(1.6);
  a = w.update(1.7, 3.0);
  EXPECT_FALSE(w.tripped());
  EXPECT_DOUBLE_EQ(a.current_a, 3.0);
  EXPECT_FALSE(a.open_output);
  // Silent again: a second trip, ramping from what was set then.
  a = w.update(2.2, 3.0);
  EXPECT_TRUE(a.tripped_now);
  EXPECT_EQ(w.trips(), 2u);
  EXPECT_NEAR(w.update(2.7, 3.0).current_a, 2.0, 1e-12);
}

TEST(SupplyWatchdog, NeverTripsDisabledOrBeforeItsFirstCommand) {
  SupplyWatchdog off;
  off.on_command(0.0);
  EXPECT_FALSE(off.update(100.0, 2.0).tripped_now);
  EXPECT_DOUBLE_EQ(off.update(100.0, 2.0).current_a, 2.0);
  SupplyWatchdog never_commanded = armed();
  EXPECT_FALSE(never_commanded.update(100.0, 0.0).tripped_now);
  EXPECT_FALSE(never_commanded.tripped());
}

TEST(SupplyWatchdog, RefusesADelayOrRampThatIsNotPositive) {
  SupplyWatchdog w = armed();
  for (const SupplyWatchdogSettings& bad : {SupplyWatchdogSettings{true, 0.0, 2.0}, SupplyWatchdogSettings{true, -1.0, 2.0},
                                            SupplyWatchdogSettings{true, std::nan(""), 2.0},
                                            SupplyWatchdogSettings{true, 0.5, 0.0},
                                            SupplyWatchdogSettings{true, 0.5, INFINITY}}) {
    EXPECT_FALSE(w.configure(bad));
  }
  EXPECT_DOUBLE_EQ(w.settings().delay_s, 0.5);  // unchanged
  EXPECT_DOUBLE_EQ(w.settings().ramp_a_per_s, 2.0);
}
