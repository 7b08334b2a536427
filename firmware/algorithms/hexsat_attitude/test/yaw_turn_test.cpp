// yaw_turn_test: yawed() against finite differences of its own attitude and rate along a
// reference with a time-varying rate (so every term of omegadot' is exercised), and the
// yaw profile against its limits, its duration in closed form and the integral of its rate.
#include "yaw_turn.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "heap_guard.hpp"

namespace {

using namespace pixelrig::hexsat_attitude;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A reference turning about a fixed axis u (body = inertial axis u) at rate b + a t: its body
// rate is (b + a t) u and its acceleration a u, exactly.
AttitudeReference spin(double t) {
  const Vector3d u = Vector3d(1.0, 0.5, -0.3).normalized();
  const double a = 2e-6, b = 1e-3;
  AttitudeReference r{};
  r.q_ib = Quaterniond(Eigen::AngleAxisd(b * t + 0.5 * a * t * t, u));
  r.omega_b_rad_s = (b + a * t) * u;
  r.omega_dot_b_rad_s2 = a * u;
  return r;
}

YawTurn wear_levelling_turn() {
  YawTurn turn;
  EXPECT_TRUE(turn.plan(0.3, 60.0 * kDeg, 10.0, {0.1 * kDeg, 0.001 * kDeg}));
  return turn;
}

AttitudeReference turned(const YawTurn& turn, double t) { return yawed(spin(t), turn.at(t)); }

// omega_b from q_ib: qdot = 1/2 q (0, omega_b), central differences.
Vector3d rate_from_attitude(const YawTurn& turn, double t, double h) {
  const Quaterniond plus = turned(turn, t + h).q_ib, minus = turned(turn, t - h).q_ib;
  // Same hemisphere (yawed normalises; the sign of a quaternion is free).
  const double sign = plus.coeffs().dot(minus.coeffs()) < 0.0 ? -1.0 : 1.0;
  Quaterniond qdot;
  qdot.coeffs() = (sign * plus.coeffs() - minus.coeffs()) / (2.0 * h);
  Quaterniond q = turned(turn, t).q_ib;
  if (q.coeffs().dot(minus.coeffs()) < 0.0) q.coeffs() *= -1.0;
  return 2.0 * (q.conjugate() * qdot).vec();
}

TEST(YawTurn, TurnedReferenceMatchesFiniteDifferences) {
  const YawTurn turn = wear_levelling_turn();
  // One time in each phase (accelerating, coasting, decelerating) and after the turn, away
  // from the switches where psiddot jumps.
  for (double t : {50.0, 300.0, 650.0, 800.0}) {
    const AttitudeReference r = turned(turn, t);
    EXPECT_LT((rate_from_attitude(turn, t, 1e-2) - r.omega_b_rad_s).norm(), 1e-11) << "t = " << t;
    const double h = 1e-2;
    const Vector3d omega_dot_fd = (turned(turn, t + h).omega_b_rad_s - turned(turn, t - h).omega_b_rad_s) / (2 * h);
    EXPECT_LT((omega_dot_fd - r.omega_dot_b_rad_s2).norm(), 1e-12) << "t = " << t;
    // The transport term is what this resolves: without it the error is psidot x omega, here
    // up to 1.7e-6 rad/s^2, five orders above the tolerance.
    const YawState y = turn.at(t);
    const Eigen::Matrix3d c_t = Eigen::AngleAxisd(y.angle_rad, Vector3d::UnitZ()).toRotationMatrix().transpose();
    const Vector3d without = c_t * spin(t).omega_dot_b_rad_s2 + y.accel_rad_s2 * Vector3d::UnitZ();
    if (std::abs(y.rate_rad_s) > 0.0) {
      EXPECT_GT((omega_dot_fd - without).norm(), 1e-7) << "t = " << t;
    }
  }
}

TEST(YawTurn, NoYawLeavesTheReferenceAsItWas) {
  const AttitudeReference r = spin(42.0);
  const AttitudeReference same = yawed(r, {0.0, 0.0, 0.0});
  EXPECT_LT(std::abs(std::abs(same.q_ib.coeffs().dot(r.q_ib.coeffs())) - 1.0), 1e-15);
  EXPECT_LT((same.omega_b_rad_s - r.omega_b_rad_s).norm(), 1e-18);
  EXPECT_LT((same.omega_dot_b_rad_s2 - r.omega_dot_b_rad_s2).norm(), 1e-18);
  // A quarter turn maps body x onto the old body y: the same inertial direction.
  const AttitudeReference q = yawed(r, {90.0 * kDeg, 0.0, 0.0});
  EXPECT_LT(((q.q_ib * Vector3d::UnitX()) - (r.q_ib * Vector3d::UnitY())).norm(), 1e-15);
}

TEST(YawTurn, SixtyDegreesTakeSevenHundredSecondsWithinTheLimits) {
  const YawTurn turn = wear_levelling_turn();
  // v / a = 100 s of ramp each way covering 5 deg each, 50 deg coasting at 0.1 deg/s.
  EXPECT_NEAR(turn.end_s() - turn.start_s(), 700.0, 1e-9);
  EXPECT_NEAR(turn.target_rad(), 0.3 + 60.0 * kDeg, 1e-15);
  double angle = 0.3, worst_rate = 0.0;
  const double dt = 0.01;
  for (double t = 0.0; t < 720.0; t += dt) {
    const YawState y = turn.at(t + 0.5 * dt);  // midpoint rule
    angle += y.rate_rad_s * dt;
    worst_rate = std::max(worst_rate, std::abs(y.rate_rad_s));
    EXPECT_LE(std::abs(y.accel_rad_s2), 0.001 * kDeg + 1e-18);
  }
  EXPECT_NEAR(worst_rate, 0.1 * kDeg, 1e-15);
  EXPECT_NEAR(angle, turn.target_rad(), 1e-9);
  EXPECT_NEAR(turn.at(5.0).angle_rad, 0.3, 1e-15);
  EXPECT_EQ(turn.at(5.0).rate_rad_s, 0.0);
  EXPECT_NEAR(turn.at(2000.0).angle_rad, turn.target_rad(), 1e-15);
  EXPECT_EQ(turn.at(2000.0).rate_rad_s, 0.0);
  // Continuous at the phase switches: 2e-9 s at the peak rate move it 3.5e-12 rad.
  for (double t : {110.0, 610.0, 710.0}) {
    EXPECT_NEAR(turn.at(t - 1e-9).angle_rad, turn.at(t + 1e-9).angle_rad, 1e-11) << t;
    EXPECT_NEAR(turn.at(t - 1e-9).rate_rad_s, turn.at(t + 1e-9).rate_rad_s, 1e-12) << t;
  }
}

TEST(YawTurn, AShortTurnNeverReachesTheRateLimitAndANegativeOneMirrors) {
  YawTurn turn;
  // v^2 / a = 10 deg: 4 deg is a triangle of 2 x sqrt(4 / 0.001) s = 126.5 s.
  ASSERT_TRUE(turn.plan(0.0, -4.0 * kDeg, 0.0, {0.1 * kDeg, 0.001 * kDeg}));
  EXPECT_NEAR(turn.end_s(), 2.0 * std::sqrt(4000.0), 1e-9);
  const YawState mid = turn.at(0.5 * turn.end_s());
  EXPECT_NEAR(mid.angle_rad, -2.0 * kDeg, 1e-12);
  EXPECT_NEAR(mid.rate_rad_s, -0.001 * kDeg * std::sqrt(4000.0), 1e-12);
  EXPECT_GT(std::abs(mid.rate_rad_s), 0.0);
  EXPECT_LT(std::abs(mid.rate_rad_s), 0.1 * kDeg);
  EXPECT_NEAR(turn.at(1e4).angle_rad, -4.0 * kDeg, 1e-15);
}

TEST(YawTurn, RefusesLimitsThatAreNotPositive) {
  YawTurn turn;
  EXPECT_FALSE(turn.plan(0.0, 1.0, 0.0, {0.0, 1.0}));
  EXPECT_FALSE(turn.plan(0.0, 1.0, 0.0, {1.0, -1.0}));
  EXPECT_FALSE(turn.plan(0.0, std::nan(""), 0.0, {1.0, 1.0}));
  EXPECT_FALSE(turn.plan(0.0, 1.0, INFINITY, {1.0, 1.0}));
}

TEST(YawTurn, NoHeap) {
  const YawTurn turn = wear_levelling_turn();
  pixelrig::testing::HeapGuard guard;
  const AttitudeReference r = turned(turn, 123.0);
  EXPECT_GT(r.omega_b_rad_s.norm(), 0.0);
}

}  // namespace
