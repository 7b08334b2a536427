// propellant_account_test: the reconciliation bound (quantisation + lead + mismatch_pct),
// one flag per pixel, the drag average's time constant, and the summary's endurance
// against docs/physics.md section 2's 250 km figures.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "heap_guard.hpp"
#include "hexsat_parameters.hpp"
#include "propellant_account.hpp"

namespace {

using namespace pixelrig;
using pixel_scheduler::Firing;
using pixel_scheduler::PixelTable;
using pixel_scheduler::test_support::physics_md_spacecraft;
using Eigen::Vector3d;

constexpr double kPixelKg = 0.912e-6;
constexpr double kMdot = 1.4e-9;

fsw::PropellantAccount account(double mismatch_pct = 1.0) {
  fsw::PropellantAccount a;
  EXPECT_TRUE(a.init({mismatch_pct, 0.01, 5400.0}, kPixelKg, kMdot));
  return a;
}

TEST(PropellantAccount, RefusesFiguresOutOfRange) {
  fsw::PropellantAccount a;
  EXPECT_FALSE(a.init({-1.0, 0.01, 5400.0}, kPixelKg, kMdot));
  EXPECT_FALSE(a.init({1.0, -0.01, 5400.0}, kPixelKg, kMdot));
  EXPECT_FALSE(a.init({1.0, 0.01, 0.0}, kPixelKg, kMdot));
  EXPECT_FALSE(a.init({std::nan(""), 0.01, 5400.0}, kPixelKg, kMdot));
  EXPECT_FALSE(a.init({1.0, 0.01, 5400.0}, 0.0, kMdot));
  EXPECT_FALSE(a.init({1.0, 0.01, 5400.0}, kPixelKg, std::nan("")));
  EXPECT_TRUE(a.init({0.0, 0.0, 1.0}, kPixelKg, kMdot));
}

TEST(PropellantAccount, AReportWithinQuantisationAndMismatchPctAgrees) {
  fsw::PropellantAccount a = account(1.0);
  const double bound = (0.1 + 1.0) / 100.0 * kPixelKg;
  const fsw::Reconciliation inside = a.reconcile(7, 0.5 * kPixelKg, 0.5 * kPixelKg + 0.99 * bound);
  EXPECT_FALSE(inside.mismatch);
  EXPECT_NEAR(inside.bound_kg, bound, 1e-18);
  const fsw::Reconciliation below = a.reconcile(7, 0.5 * kPixelKg, 0.5 * kPixelKg - 0.99 * bound);
  EXPECT_FALSE(below.mismatch);
  const fsw::Reconciliation outside = a.reconcile(7, 0.5 * kPixelKg, 0.5 * kPixelKg - 1.01 * bound);
  EXPECT_TRUE(outside.mismatch);
  EXPECT_TRUE(outside.first_for_pixel);
  EXPECT_LT(outside.difference_kg, 0.0);
  EXPECT_EQ(a.mismatches(), 1u);
}

TEST(PropellantAccount, WhatFswCommandedInTheLastThreeCyclesWidensTheBound) {
  fsw::PropellantAccount a = account(0.0);
  // 10 W for 0.1 s: 1.4e-9 kg, 0.15 % of a pixel, more than the 0.1 % quantum.
  const Firing f{42, 10.0, 0.1};
  const double commanded = kMdot * 10.0 * 0.1;
  a.record_cycle(&f, 1);
  EXPECT_NEAR(a.recent_kg(42), commanded, 1e-21);
  EXPECT_EQ(a.recent_kg(41), 0.0);
  const double booked = 0.8 * kPixelKg;
  // The plant has not burnt it yet: the report is that much above the book.
  EXPECT_FALSE(a.reconcile(42, booked, booked + commanded).mismatch);
  // Two more cycles without firing: still within the lead.
  a.record_cycle(nullptr, 0);
  a.record_cycle(nullptr, 0);
  EXPECT_FALSE(a.reconcile(42, booked, booked + commanded).mismatch);
  // A fourth cycle: the firing has left the lead, and the same report is a mismatch.
  a.record_cycle(nullptr, 0);
  EXPECT_EQ(a.recent_kg(42), 0.0);
  EXPECT_TRUE(a.reconcile(42, booked, booked + commanded).mismatch);
}

TEST(PropellantAccount, OnlyTheFirstMismatchOfAPixelIsFlagged) {
  fsw::PropellantAccount a = account(0.0);
  EXPECT_TRUE(a.reconcile(3, kPixelKg, 0.0).first_for_pixel);
  const fsw::Reconciliation again = a.reconcile(3, kPixelKg, 0.0);
  EXPECT_TRUE(again.mismatch);
  EXPECT_FALSE(again.first_for_pixel);
  EXPECT_TRUE(a.reconcile(4, kPixelKg, 0.0).first_for_pixel);
  EXPECT_EQ(a.mismatches(), 3u);
  EXPECT_TRUE(a.reconcile(5, kPixelKg, std::nan("")).mismatch);
}

TEST(PropellantAccount, TheDragAverageHasItsTimeConstant) {
  fsw::PropellantAccount a = account();
  a.average_drag(1e-3, 0.0);
  EXPECT_DOUBLE_EQ(a.drag_average_n(), 1e-3);
  // A step to 2e-3 held for one time constant covers 1 - 1/e of the step, whatever the
  // cycle length.
  for (int i = 0; i < 5400; ++i) a.average_drag(2e-3, 1.0);
  EXPECT_NEAR(a.drag_average_n(), 1e-3 + 1e-3 * (1.0 - std::exp(-1.0)), 1e-12);
  fsw::PropellantAccount b = account();
  b.average_drag(1e-3, 0.0);
  for (int i = 0; i < 54; ++i) b.average_drag(2e-3, 100.0);
  EXPECT_NEAR(b.drag_average_n(), a.drag_average_n(), 1e-12);
  // Bad estimates are ignored.
  b.average_drag(std::nan(""), 1.0);
  b.average_drag(-1.0, 1.0);
  EXPECT_NEAR(b.drag_average_n(), a.drag_average_n(), 1e-12);
}

TEST(PropellantAccount, SummaryGivesAboutOneOrbitAt250km) {
  // physics.md: 4.0 N s on the edges at s = 0.8 m against about 3.7 N s of drag per orbit.
  const double r = 6378.137e3 + 250e3, mu = 3.986004418e14;
  const double period = 2 * 3.14159265358979323846 * std::sqrt(r * r * r / mu);
  auto table = std::make_unique<PixelTable>();
  ASSERT_EQ(table->build(physics_md_spacecraft(0.8)), pixel_scheduler::LayoutStatus::kOk);
  fsw::PropellantAccount a = account();
  a.average_drag(3.7 / period, 0.0);
  const Vector3d v(1, 0, 0);
  fsw::PropellantSummary s = a.summary(*table, v, period);
  EXPECT_NEAR(s.endurance_orbits, 4.0 / 3.7, 0.02);
  EXPECT_NEAR(s.endurance_s, s.levelled_n_s / (3.7 / period), 1e-9);
  EXPECT_EQ(s.aft_side, 3u);
  EXPECT_NEAR(s.along_track_n_s, s.levelled_n_s / 3.0, 1e-12);
  EXPECT_NEAR(s.side_along_track_n_s[3], s.budget.sides[3].impulse_n_s, 1e-15);
  EXPECT_NEAR(s.side_along_track_n_s[2], 0.5 * s.budget.sides[2].impulse_n_s, 1e-12);
  EXPECT_EQ(s.side_along_track_n_s[0], 0.0);
  EXPECT_EQ(s.turn.steps, 0);
  EXPECT_FALSE(s.exhausted);
  // Every edge pixel spent: exhausted, no endurance, facesheets still hold their fuel.
  for (std::size_t i = 0; i < table->size(); ++i) {
    if (table->line(table->pixel(i).line).kind == pixel_scheduler::LineKind::kEdgeHalfSide) table->set_fuel_kg(i, 0.0);
  }
  s = a.summary(*table, v, period);
  EXPECT_TRUE(s.exhausted);
  EXPECT_EQ(s.endurance_s, 0.0);
  EXPECT_GT(s.budget.facesheet_impulse_n_s, 1.0);
}

TEST(PropellantAccount, NoDragYetMeansUnboundedEnduranceNotZero) {
  auto table = std::make_unique<PixelTable>();
  ASSERT_EQ(table->build(physics_md_spacecraft(0.8)), pixel_scheduler::LayoutStatus::kOk);
  fsw::PropellantAccount a = account();
  const fsw::PropellantSummary s = a.summary(*table, Vector3d::Zero(), 5400.0);
  EXPECT_TRUE(std::isinf(s.endurance_s));
  EXPECT_EQ(s.along_track_n_s, 0.0);
  EXPECT_FALSE(s.exhausted);
}

TEST(PropellantAccount, NoHeapInTheCycle) {
  auto table = std::make_unique<PixelTable>();
  ASSERT_EQ(table->build(physics_md_spacecraft(0.8)), pixel_scheduler::LayoutStatus::kOk);
  fsw::PropellantAccount a = account();
  pixelrig::testing::HeapGuard guard;
  const Firing f{1, 1.0, 0.1};
  a.record_cycle(&f, 1);
  a.reconcile(1, kPixelKg, kPixelKg);
  a.average_drag(1e-3, 0.1);
  EXPECT_GT(a.summary(*table, Vector3d(0, 1, 0), 5400.0).levelled_n_s, 0.0);
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
