// The loop's entry points as cage_node uses them: plan_plant_step() (stepped mode's
// sub-steps per plant step, bounded) and set_target() refusing a non-finite target.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <limits>

#include "cage_loop.hpp"
#include "cage_scenario.hpp"

using namespace pixelrig::cage;

TEST(PlanPlantStep, StampDifferenceAtTheControlRate) {
  const PlantStep p = plan_plant_step(1000.1, 1000.0, 0.05, 1e-3);
  EXPECT_EQ(p.substeps, 100);
  EXPECT_NEAR(p.dt_s, 0.1, 1e-9);
  EXPECT_FALSE(p.clamped);
}

TEST(PlanPlantStep, FirstAndNonAdvancingStampsTakeTheFirstStep) {
  EXPECT_EQ(plan_plant_step(1000.0, -1.0, 0.05, 1e-3).substeps, 50);    // the first step
  EXPECT_EQ(plan_plant_step(1000.0, 1000.0, 0.05, 1e-3).substeps, 50);  // unchanged
  EXPECT_EQ(plan_plant_step(900.0, 1000.0, 0.05, 1e-3).substeps, 50);   // backwards
}

TEST(PlanPlantStep, AStampFarAheadIsClampedNotRun) {
  // A day ahead, a new epoch: lround(dt / period) would be 86.4 million periods, or more.
  for (const double stamp_s : {1000.0 + 86400.0, 4294967295.0, 1e300, std::numeric_limits<double>::infinity()}) {
    const PlantStep p = plan_plant_step(stamp_s, 1000.0, 0.05, 1e-3);
    EXPECT_TRUE(p.clamped) << stamp_s;
    EXPECT_EQ(p.substeps, std::lround(kMaxPlantStepS / 1e-3)) << stamp_s;
  }
  // Just within the bound: run as is.
  const PlantStep within = plan_plant_step(1000.0 + kMaxPlantStepS, 1000.0, 0.05, 1e-3);
  EXPECT_FALSE(within.clamped);
  EXPECT_EQ(within.substeps, std::lround(kMaxPlantStepS / 1e-3));
}

TEST(PlanPlantStep, ANonsenseFirstStepRunsOnePeriod) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(plan_plant_step(1000.0, -1.0, 0.0, 1e-3).substeps, 1);
  EXPECT_EQ(plan_plant_step(1000.0, -1.0, -5.0, 1e-3).substeps, 1);
  const PlantStep p = plan_plant_step(1000.0, -1.0, nan, 1e-3);
  EXPECT_EQ(p.substeps, 1);
  EXPECT_TRUE(p.clamped);
  EXPECT_EQ(plan_plant_step(1000.0, -1.0, 1e6, 1e-3).substeps, std::lround(kMaxPlantStepS / 1e-3));
  // Whatever the bound and period, never beyond 1e9 periods nor below one.
  EXPECT_EQ(plan_plant_step(1e300, 0.0, 0.05, 1e-300, 1e300).substeps, 1000000000L);
  EXPECT_EQ(plan_plant_step(1.0, 0.0, 0.05, 1e-3, nan).substeps, 1);
  EXPECT_EQ(plan_plant_step(1.0, 0.0, 0.05, 0.0).substeps, 1);
}

TEST(CageLoop, ANonFiniteTargetIsRefusedAndTheStaleRuleTrips) {
  test::Scenario s(test::default_config());
  double t = 0.0;
  s.loop->start(t);
  const Eigen::Vector3d good(10e-6, -20e-6, 30e-6);
  s.run(t, 0.5, [&](double) { return good; });
  ASSERT_EQ(s.loop->status().state, LoopState::running);
  EXPECT_FALSE(s.loop->set_target({NAN, 0.0, 0.0}, t));
  EXPECT_FALSE(s.loop->set_target({0.0, INFINITY, 0.0}, t));
  EXPECT_EQ(s.loop->status().target_t, good);  // the last target stands
  // Only non-finite targets from here: the controller stays finite, the stale rule trips.
  const double stale_s = s.config.loop.safety.stale_target_s;
  s.run(t, stale_s + 0.1, [&](double) { return Eigen::Vector3d(NAN, NAN, NAN); });
  EXPECT_TRUE(s.loop->controller().integral_a().allFinite());
  EXPECT_TRUE(s.loop->status().faults & kFaultStaleTarget);
  EXPECT_FALSE(s.loop->status().outputs_on);
}

// The keep-alive between plant steps: hold() puts the last command on the supplies again (a
// supply whose watchdog ramped it down is driven as before) and lets no time pass; with the
// outputs off (a fault) it keeps them off.
TEST(CageLoop, HoldSendsTheLastCommandAgainWithoutTimePassing) {
  test::Scenario s(test::default_config());
  double t = 0.0;
  s.loop->start(t);
  const Eigen::Vector3d target(10e-6, -20e-6, 30e-6);
  s.run(t, 0.5, [&](double) { return target; });
  ASSERT_TRUE(s.loop->status().outputs_on);
  const Eigen::Vector3d command = s.loop->status().command_a;
  ASSERT_GT(command.cwiseAbs().maxCoeff(), 0.05);
  const double model_time = s.model.time_s();
  for (int k = 0; k < 3; ++k) s.model.supply(k).set_current_a(0.0);  // as a tripped watchdog leaves them
  s.loop->hold(t);
  EXPECT_EQ(s.model.time_s(), model_time);
  EXPECT_EQ(s.loop->status().command_a, command);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s.model.supply(k).current_setpoint_a(), command[k], 1e-4) << "axis " << k;
    EXPECT_TRUE(s.model.supply(k).output_on());
  }
  s.loop->trip(kFaultStaleTarget, "test");
  s.loop->hold(t);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(s.model.supply(k).current_setpoint_a(), 0.0);
    EXPECT_FALSE(s.model.supply(k).output_on());
  }
}
