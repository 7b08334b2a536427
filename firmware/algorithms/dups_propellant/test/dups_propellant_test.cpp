// dups_propellant_test: the side-by-side budget against docs/physics.md section 2's
// "Propellant endurance" figures, and the turn arithmetic against an independent sum over
// the pixels' own thrust directions with the flight direction rotated by Eigen.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <random>

#include "dups_propellant.hpp"
#include "heap_guard.hpp"
#include "hexsat_parameters.hpp"

namespace {

using namespace pixelrig::dups_propellant;
using pixelrig::pixel_scheduler::LayoutStatus;
using pixelrig::pixel_scheduler::LineKind;
using pixelrig::pixel_scheduler::PixelHealth;
using pixelrig::pixel_scheduler::test_support::physics_md_spacecraft;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

std::unique_ptr<PixelTable> plate(double s) {
  auto t = std::make_unique<PixelTable>();
  EXPECT_EQ(t->build(physics_md_spacecraft(s)), LayoutStatus::kOk);
  return t;
}

void empty_side(PixelTable* t, std::size_t side) {
  for (std::size_t i = 0; i < t->size(); ++i) {
    const std::size_t line = t->pixel(i).line;
    if (t->line(line).kind == LineKind::kEdgeHalfSide && line / 2 == side) t->set_fuel_kg(i, 0.0);
  }
}

// The along-track impulse with the body turned by steps x 60 deg, summed pixel by pixel:
// the flight direction rotated into the turned body, each pixel's thrust direction from
// the table.
double brute_force_along_track(const PixelTable& t, const Vector3d& v_hat_b, int steps) {
  const Vector3d v_turned = Eigen::AngleAxisd(-steps * kPi / 3.0, Vector3d::UnitZ()) * v_hat_b;
  double a = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!t.usable(i) || t.line(t.pixel(i).line).kind != LineKind::kEdgeHalfSide) continue;
    a += std::max(0.0, t.thrust_direction_b(i).dot(v_turned)) * t.remaining_impulse_n_s(i);
  }
  return a;
}

TEST(DupsPropellant, AFullPlateHoldsPhysicsMdFigures) {
  // physics.md: 7.6 mN s a pixel, 88 edge pixels and 0.67 N s a side at s = 0.8 m, 4.0 N s
  // on all 528 edge pixels; the figures are given to two digits, so 1 %.
  const auto t = plate(0.8);
  const PropellantBudget b = budget(*t);
  const double j = pixelrig::pixel_scheduler::pixel_impulse_n_s(t->spacecraft());
  EXPECT_NEAR(j, 7.6e-3, 0.01 * 7.6e-3);
  for (const SideBudget& side : b.sides) {
    EXPECT_EQ(side.usable_pixels, 88);
    EXPECT_NEAR(side.impulse_n_s, 0.67, 0.01 * 0.67);
    EXPECT_DOUBLE_EQ(side.half_impulse_n_s[0], side.half_impulse_n_s[1]);
    EXPECT_NEAR(side.propellant_kg, 88 * 0.912e-6, 1e-12);
  }
  EXPECT_NEAR(levelled_impulse_n_s(b), 4.0, 0.01 * 4.0);
  EXPECT_NEAR(b.edge_impulse_n_s, 528 * j, 1e-12);
  EXPECT_NEAR(b.propellant_kg, static_cast<double>(t->size()) * 0.912e-6, 1e-12);
  EXPECT_NEAR(b.facesheet_impulse_n_s, static_cast<double>(t->size() - 528) * j, 1e-12);
}

TEST(DupsPropellant, OneSideAftDeliversAThirdOfThePlateAlongTrack) {
  // Side 3's normal is -x: flying +x, side 3 faces aft, sides 2 and 4 count at cos 60.
  const auto t = plate(0.8);
  const PropellantBudget b = budget(*t);
  const Vector3d v(1, 0, 0);
  EXPECT_EQ(aft_side(v), 3u);
  EXPECT_NEAR(side_alignment(3, v), 1.0, 1e-15);
  EXPECT_NEAR(side_alignment(2, v), 0.5, 1e-15);
  EXPECT_NEAR(side_alignment(0, v), -1.0, 1e-15);
  const double per_side = b.sides[0].impulse_n_s;
  EXPECT_NEAR(along_track_impulse_n_s(b, v), 2.0 * per_side, 1e-12);
  EXPECT_NEAR(along_track_impulse_n_s(b, v) / levelled_impulse_n_s(b), 1.0 / 3.0, 1e-12);
  // A corner aft (flying at 30 deg): two sides at cos 30.
  const Vector3d corner(std::cos(kPi / 6), std::sin(kPi / 6), 0);
  EXPECT_NEAR(along_track_impulse_n_s(b, corner), std::sqrt(3.0) * per_side, 1e-12);
  // Flight out of the plane lowers every cosine (edge pixels thrust in plane).
  const Vector3d tilted(std::cos(0.2), 0, std::sin(0.2));
  EXPECT_NEAR(along_track_impulse_n_s(b, tilted), 2.0 * per_side * std::cos(0.2), 1e-12);
}

TEST(DupsPropellant, TurnsMatchAPixelByPixelSumWithTheFlightDirectionRotated) {
  const auto t = plate(0.8);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  for (std::size_t i = 0; i < t->size(); ++i) t->set_fuel_kg(i, fraction(rng) * t->pixel(i).fuel_kg);
  empty_side(t.get(), 1);
  t->set_health(5, PixelHealth::kFailed);  // a failed pixel's fuel is not available
  const PropellantBudget b = budget(*t);
  for (double heading : {0.0, 0.4, 1.3, -2.9}) {
    const Vector3d v(std::cos(heading), std::sin(heading), 0.05);
    const Vector3d v_hat = v.normalized();
    for (int steps = -2; steps <= 3; ++steps) {
      const double expected = brute_force_along_track(*t, v_hat, steps);
      EXPECT_NEAR(along_track_impulse_n_s(b, v_hat, steps), expected, 1e-12 * b.edge_impulse_n_s)
          << "heading " << heading << " steps " << steps;
    }
  }
}

TEST(DupsPropellant, BestTurnBringsTheFullestSideAft) {
  const auto t = plate(0.8);
  const Vector3d v(1, 0, 0);  // side 3 aft
  // A full plate never turns.
  EXPECT_EQ(best_turn(budget(*t), v).steps, 0);
  // Side 3 and its neighbours 2 and 4 spent, side 0 (forward) full: the half turn.
  empty_side(t.get(), 2);
  empty_side(t.get(), 3);
  empty_side(t.get(), 4);
  PropellantBudget b = budget(*t);
  EXPECT_NEAR(along_track_impulse_n_s(b, v), 0.0, 1e-15);
  TurnChoice c = best_turn(b, v);
  EXPECT_EQ(c.steps, 3);
  EXPECT_NEAR(c.impulse_n_s, 2.0 * b.sides[0].impulse_n_s, 1e-12);
  EXPECT_NEAR(c.now_n_s, 0.0, 1e-15);
  // Only side 5 left: turning -2 steps puts side 5 where side 3 is (5 - 2 = 3).
  empty_side(t.get(), 0);
  empty_side(t.get(), 1);
  b = budget(*t);
  c = best_turn(b, v);
  EXPECT_EQ(c.steps, -2);
  EXPECT_NEAR(c.impulse_n_s, b.sides[5].impulse_n_s, 1e-12);
  EXPECT_NEAR(brute_force_along_track(*t, v, c.steps), c.impulse_n_s, 1e-12);
}

TEST(DupsPropellant, ASpentHalfSideShowsInItsHalf) {
  const auto t = plate(0.8);
  for (std::size_t i = 0; i < t->size(); ++i) {
    if (t->pixel(i).line == 0) t->set_fuel_kg(i, 0.0);  // side 0, the +z half
  }
  const PropellantBudget b = budget(*t);
  EXPECT_EQ(b.sides[0].usable_pixels, 44);
  EXPECT_EQ(b.sides[0].half_impulse_n_s[0], 0.0);
  EXPECT_NEAR(b.sides[0].half_impulse_n_s[1], b.sides[1].half_impulse_n_s[1], 1e-15);
}

TEST(DupsPropellant, EnduranceAt250kmIsAboutOneOrbitLevelled) {
  // physics.md: about 3.7 N s of drag per orbit edge-on at 250 km, and the plate's 4.0 N s:
  // about one orbit, and only if levelled. Period of a 250 km circular orbit.
  const double r = 6378.137e3 + 250e3, mu = 3.986004418e14;
  const double period = 2 * kPi * std::sqrt(r * r * r / mu);
  const double drag = 3.7 / period;
  const auto t = plate(0.8);
  const PropellantBudget b = budget(*t);
  const double levelled = endurance_s(levelled_impulse_n_s(b), drag) / period;
  const double unlevelled = endurance_s(along_track_impulse_n_s(b, Vector3d(1, 0, 0)), drag) / period;
  EXPECT_NEAR(levelled, 4.0 / 3.7, 0.02);
  EXPECT_NEAR(unlevelled, levelled / 3.0, 1e-9);
}

TEST(DupsPropellant, EnduranceEdgeCases) {
  EXPECT_EQ(endurance_s(0.0, 1e-3), 0.0);
  EXPECT_EQ(endurance_s(-1.0, 1e-3), 0.0);
  EXPECT_EQ(endurance_s(std::nan(""), 1e-3), 0.0);
  EXPECT_TRUE(std::isinf(endurance_s(1.0, 0.0)));
  EXPECT_TRUE(std::isinf(endurance_s(1.0, std::nan(""))));
  EXPECT_DOUBLE_EQ(endurance_s(2.0, 1e-3), 2000.0);
}

TEST(DupsPropellant, NoHeap) {
  const auto t = plate(1.2);
  pixelrig::testing::HeapGuard guard;
  const PropellantBudget b = budget(*t);
  const TurnChoice c = best_turn(b, Vector3d(0, 1, 0));
  EXPECT_EQ(c.steps, 0);
  EXPECT_GT(endurance_s(c.impulse_n_s, 1e-3), 0.0);
}

}  // namespace
