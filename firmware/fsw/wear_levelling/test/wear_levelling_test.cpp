// wear_levelling: the trigger's hysteresis and conditions, the yaw flown through a turn and
// held after it, and the cycle's calls free of the heap.
#include "wear_levelling.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "heap_guard.hpp"

namespace {
using pixelrig::dups_propellant::TurnChoice;
using pixelrig::fsw::WearLevelling;
using pixelrig::fsw::WearLevellingConfig;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

WearLevellingConfig config() {
  WearLevellingConfig c{};
  c.enabled = true;
  c.check_interval_s = 60.0;
  c.min_gain = 0.1;
  c.min_gain_n_s = 0.01;
  c.max_error_rad = 5.0 * kDeg;
  c.limits = {0.1 * kDeg, 0.001 * kDeg};  // 60 deg in 700 s (yaw_turn.hpp)
  return c;
}
WearLevelling levelling(WearLevellingConfig c = config()) {
  WearLevelling w;
  EXPECT_TRUE(w.init(c));
  return w;
}
TurnChoice choice(int steps, double impulse, double now) { return TurnChoice{steps, impulse, now}; }
constexpr double kLevelled = 4.0;  // [N s] a full s = 0.8 m plate's edge pixels

TEST(WearLevelling, AFullPlateNeverTurns) {
  WearLevelling w = levelling();
  // best_turn's tie rule gives 0 steps on a level plate: nothing to gain.
  EXPECT_FALSE(w.check(0.0, choice(0, 1.34, 1.34), kLevelled, 0.0).turn);
  EXPECT_FALSE(w.turning());
  EXPECT_EQ(w.yaw(10.0).angle_rad, 0.0);
}

TEST(WearLevelling, TheHysteresisIsAFractionOfTheImpulseLeft) {
  WearLevelling below = levelling();
  EXPECT_FALSE(below.check(0.0, choice(1, 1.39, 1.0), kLevelled, 0.0).turn);  // 0.39 < 10 % of 4 N s
  WearLevelling above = levelling();
  const auto d = above.check(0.0, choice(1, 1.41, 1.0), kLevelled, 0.0);
  EXPECT_TRUE(d.turn);
  EXPECT_EQ(d.steps, 1);
  EXPECT_NEAR(d.gain_n_s, 0.41, 1e-12);
  EXPECT_NEAR(d.duration_s, 700.0, 1e-6);
  EXPECT_EQ(above.turns(), 1u);
  // Late in the plate's life the same fraction is a smaller gain: 0.05 of 0.4 N s left.
  WearLevelling late = levelling();
  EXPECT_TRUE(late.check(0.0, choice(-1, 0.30, 0.25), 0.4, 0.0).turn);
  // A nearly empty plate: a large fraction, but of crumbs (below min_gain_n_s).
  WearLevelling crumbs = levelling();
  EXPECT_FALSE(crumbs.check(0.0, choice(1, 0.012, 0.004), 0.03, 0.0).turn);
}

TEST(WearLevelling, NoTurnIsStartedAboveTheAttitudeErrorBound) {
  WearLevelling w = levelling();
  EXPECT_FALSE(w.check(0.0, choice(2, 2.0, 1.0), kLevelled, 5.1 * kDeg).turn);
  EXPECT_FALSE(w.check(30.0, choice(2, 2.0, 1.0), kLevelled, 0.1 * kDeg).turn) << "checked again before the interval";
  EXPECT_FALSE(w.check_due(59.9));
  EXPECT_TRUE(w.check_due(60.0));
  EXPECT_TRUE(w.check(60.0, choice(2, 2.0, 1.0), kLevelled, 0.1 * kDeg).turn);
}

TEST(WearLevelling, TheYawFollowsTheProfileAndIsHeldAfterIt) {
  WearLevelling w = levelling();
  ASSERT_TRUE(w.check(100.0, choice(-1, 2.0, 1.0), kLevelled, 0.0).turn);
  EXPECT_TRUE(w.turning());
  EXPECT_FALSE(w.check_due(500.0)) << "no check while a turn is flown";
  EXPECT_EQ(w.yaw(100.0).angle_rad, 0.0);
  const auto mid = w.yaw(450.0);  // half way: -30 deg at the peak rate
  EXPECT_NEAR(mid.angle_rad, -30.0 * kDeg, 1e-9);
  EXPECT_NEAR(mid.rate_rad_s, -0.1 * kDeg, 1e-12);
  const auto end = w.yaw(800.0);
  EXPECT_NEAR(end.angle_rad, -60.0 * kDeg, 1e-9);
  EXPECT_EQ(end.rate_rad_s, 0.0);
  EXPECT_FALSE(w.turning());
  EXPECT_NEAR(w.offset_rad(), -60.0 * kDeg, 1e-12);
  EXPECT_NEAR(w.yaw(5000.0).angle_rad, -60.0 * kDeg, 1e-12);
  EXPECT_TRUE(w.check_due(800.0));
}

TEST(WearLevelling, SettlingMidTurnTakesTheTurnAsDoneAndTheOffsetStaysWrapped) {
  WearLevelling w = levelling();
  double t = 0.0;
  for (int i = 0; i < 3; ++i) {  // 3 x 180 deg
    ASSERT_TRUE(w.check(t, choice(3, 2.0, 1.0), kLevelled, 0.0).turn);
    w.yaw(t + 10.0);
    w.settle();
    EXPECT_FALSE(w.turning());
    EXPECT_GT(w.offset_rad(), -kPi);
    EXPECT_LE(w.offset_rad(), kPi);
    t += 100.0;
  }
  EXPECT_NEAR(std::abs(w.offset_rad()), kPi, 1e-9);  // 540 deg is 180 deg
  EXPECT_EQ(w.turns(), 3u);
}

TEST(WearLevelling, DisabledOrRefusedConfigurationsNeverTurn) {
  WearLevellingConfig off = config();
  off.enabled = false;
  WearLevelling w = levelling(off);
  EXPECT_FALSE(w.check_due(0.0));
  EXPECT_FALSE(w.check(0.0, choice(3, 4.0, 1.0), kLevelled, 0.0).turn);
  for (auto bad : {&WearLevellingConfig::check_interval_s, &WearLevellingConfig::max_error_rad}) {
    WearLevellingConfig c = config();
    c.*bad = 0.0;
    WearLevelling r;
    EXPECT_FALSE(r.init(c));
    EXPECT_FALSE(r.check(0.0, choice(3, 4.0, 1.0), kLevelled, 0.0).turn);
  }
  WearLevellingConfig nan_gain = config();
  nan_gain.min_gain = std::nan("");
  EXPECT_FALSE(WearLevelling{}.init(nan_gain));
  WearLevellingConfig no_rate = config();
  no_rate.limits.max_rate_rad_s = 0.0;
  EXPECT_FALSE(WearLevelling{}.init(no_rate));
}

TEST(WearLevelling, ANanChoiceNeverTurns) {
  WearLevelling w = levelling();
  EXPECT_FALSE(w.check(0.0, choice(1, std::nan(""), 1.0), kLevelled, 0.0).turn);
  WearLevelling l = levelling();
  EXPECT_FALSE(l.check(0.0, choice(1, 2.0, 1.0), std::nan(""), 0.0).turn);
  WearLevelling e = levelling();
  EXPECT_FALSE(e.check(0.0, choice(1, 2.0, 1.0), kLevelled, std::nan("")).turn);
}

TEST(WearLevelling, NoHeapInTheCycle) {
  WearLevelling w = levelling();
  pixelrig::testing::HeapGuard guard;
  w.check(0.0, choice(1, 2.0, 1.0), kLevelled, 0.0);
  w.yaw(300.0);
  w.settle();
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
