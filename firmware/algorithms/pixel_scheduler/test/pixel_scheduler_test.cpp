// pixel_scheduler_test: the scheduler's decisions (pixel_scheduler.hpp) on docs/physics.md
// section 2 HexSats: least power, largest moment arm, Eq. 1's misalignment factor and
// two-side synthesis, skipping spent and failed pixels, power and simultaneity limits,
// infeasibility, even use of symmetric pixels, fuel bookkeeping, no heap per cycle.
// Tolerances: 1e-9 relative where the result is exact algebra (the LP meets its equalities
// to rounding); 1e-4 relative on energies (the tie-breaks may cost up to 1e-5).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "dups_capability.hpp"
#include "heap_guard.hpp"
#include "hexsat_parameters.hpp"
#include "pixel_scheduler.hpp"

namespace {

using namespace pixelrig::pixel_scheduler;
using pixelrig::pixel_scheduler::test_support::unconstrained_config;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kR = 4.5e-3;
constexpr double kTp = 11.65e-6;

std::unique_ptr<PixelScheduler> make(const SchedulerConfig& c) {
  auto s = std::make_unique<PixelScheduler>();
  EXPECT_EQ(s->init(c), InitStatus::kOk);
  return s;
}

Demand demand(const Vector3d& f, const Vector3d& tau, double power_w = 1e3, double dt = 1.0) {
  return Demand{f, tau, power_w, dt};
}

double rel(const Vector3d& got, const Vector3d& want) {
  return (got - want).norm() / std::max(want.norm(), 1e-300);
}

std::size_t line_of(const PixelScheduler& s, std::size_t pixel) {
  return s.table().pixel(pixel).line;
}
std::size_t index_in_line(const PixelScheduler& s, std::size_t pixel) {
  return pixel - s.table().line(line_of(s, pixel)).first;
}

TEST(PixelScheduler, PureTorqueFiresCornerPixelsAtLeastPower) {
  // Largest moment arm: a pure z torque is made by corner pixels (arm s/2 - R) in pairs
  // whose forces cancel; energy = tau dt / (arm T_p), the least any set of pixels can do.
  const double s = 0.55, tau = 1e-4;
  auto sched = make(unconstrained_config(s));
  const Schedule& out = sched->schedule(demand(Vector3d::Zero(), Vector3d(0, 0, tau)));
  ASSERT_TRUE(out.status.demand_met);
  ASSERT_GE(out.count, 2u);
  for (std::size_t f = 0; f < out.count; ++f) {
    const std::size_t p = out.firings[f].pixel;
    EXPECT_LT(line_of(*sched, p), kEdgeLines);
    EXPECT_EQ(line_of(*sched, p) % 2, 0u);  // the +z half-sides
    EXPECT_EQ(index_in_line(*sched, p), 0u);  // the corner pixel
    EXPECT_EQ(out.firings[f].duration_s, 1.0);
  }
  EXPECT_LT(rel(out.status.torque_delivered_b_nm, Vector3d(0, 0, tau)), 1e-9);
  EXPECT_LT(out.status.force_delivered_b_n.norm(), 1e-9 * tau / s);
  const double e_min = tau / ((s / 2 - kR) * kTp);
  EXPECT_NEAR(out.status.energy_j, e_min, 1e-4 * e_min);
}

TEST(PixelScheduler, PureForceAlongASideUsesItsMidpointPixels) {
  // +x thrust is side 3's (-n_3 = +x): energy F dt / T_p; the tie-break keeps the corner
  // pixels for torque and fires the innermost ones, with opposite torques cancelling.
  const double s = 0.8, f = 1e-4;
  auto sched = make(unconstrained_config(s));
  const Schedule& out = sched->schedule(demand(Vector3d(f, 0, 0), Vector3d::Zero()));
  ASSERT_TRUE(out.status.demand_met);
  for (std::size_t i = 0; i < out.count; ++i) {
    const std::size_t p = out.firings[i].pixel;
    EXPECT_TRUE(line_of(*sched, p) == 6 || line_of(*sched, p) == 7);
    EXPECT_EQ(index_in_line(*sched, p), sched->table().line(line_of(*sched, p)).count - 1);
  }
  EXPECT_LT(rel(out.status.force_delivered_b_n, Vector3d(f, 0, 0)), 1e-9);
  EXPECT_LT(out.status.torque_delivered_b_nm.norm(), 1e-9 * f * s);
  EXPECT_NEAR(out.status.energy_j, f / kTp, 1e-4 * f / kTp);
}

TEST(PixelScheduler, RandomDemandsAreMetWithinLimits) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double s : {0.3, 0.55, 1.2}) {
    SchedulerConfig c = unconstrained_config(s);
    c.max_simultaneous_pixels = 12;
    auto sched = make(c);
    for (int n = 0; n < 200; ++n) {
      const Vector3d f = 2e-4 * Vector3d(u(rng), u(rng), u(rng));
      const Vector3d tau = 1e-4 * s * Vector3d(u(rng), u(rng), u(rng));
      const Schedule& out = sched->schedule(demand(f, tau, 500.0, 0.5));
      ASSERT_TRUE(out.status.demand_met) << s << " " << n;
      EXPECT_LT(rel(out.status.force_delivered_b_n, f), 1e-9);
      EXPECT_LT(rel(out.status.torque_delivered_b_nm, tau), 1e-9);
      EXPECT_LE(out.count, 12u);
      EXPECT_LE(out.status.power_w, 500.0);
      EXPECT_FALSE(out.status.saturated_power || out.status.saturated_simultaneous ||
                   out.status.saturated_capacity);
    }
  }
}

// In-plane force of magnitude f at angle_rad from +x (side 3's thrust direction).
Vector3d in_plane(double f, double angle_rad) {
  return Vector3d(f * std::cos(angle_rad), f * std::sin(angle_rad), 0.0);
}

TEST(PixelScheduler, MisalignmentWorstCaseSingleSideEq1) {
  // Eq. 1: T_req = T_u / cos(delta), worst case delta = 30 deg: 1.1547. Single-side mode
  // fires only the nearest side; its along-u component meets the demand.
  SchedulerConfig c = unconstrained_config(0.55);
  c.in_plane_mode = InPlaneMode::kSingleSide;
  auto sched = make(c);
  const double f = 1e-4;
  const double e_aligned = sched->schedule(demand(in_plane(f, 0.0), Vector3d::Zero())).status.energy_j;
  for (double delta_deg : {10.0, 20.0, 30.0}) {
    const double delta = delta_deg * kPi / 180.0;
    const Vector3d want = in_plane(f, delta);
    const Schedule& out = sched->schedule(demand(want, Vector3d::Zero()));
    ASSERT_TRUE(out.status.demand_met) << delta_deg;  // met = the mode's target
    const double ratio = out.status.energy_j / e_aligned;
    EXPECT_NEAR(ratio, misalignment_factor(delta), 1e-4) << delta_deg;
    EXPECT_NEAR(out.status.misalignment_rad, delta, 1e-12);
    const Vector3d got = out.status.force_delivered_b_n;
    const Vector3d u_hat = want.normalized();
    EXPECT_NEAR(got.dot(u_hat), f, 1e-9 * f);  // the along-u component is met
    EXPECT_NEAR((got - got.dot(u_hat) * u_hat).norm(), f * std::tan(delta), 1e-9 * f);
  }
  EXPECT_NEAR(misalignment_factor(30.0 * kPi / 180.0), 1.1547, 1e-4);
}

TEST(PixelScheduler, TwoSideSynthesisReproducesTheDirectionExactly) {
  // Two adjacent sides (0 and 60 deg) synthesise any direction between them exactly, at
  // (sin(60 - delta) + sin(delta)) / sin(60) the aligned power (1.1547 at 30 deg too).
  auto sched = make(unconstrained_config(0.55));
  const double f = 1e-4;
  const double e_aligned = sched->schedule(demand(in_plane(f, 0.0), Vector3d::Zero())).status.energy_j;
  for (double delta_deg : {7.5, 15.0, 30.0, 45.0}) {
    const double delta = delta_deg * kPi / 180.0;
    const Vector3d want = in_plane(f, delta);
    const Schedule& out = sched->schedule(demand(want, Vector3d::Zero()));
    ASSERT_TRUE(out.status.demand_met);
    const Vector3d got = out.status.force_delivered_b_n;
    EXPECT_LT(std::atan2(got.cross(want).norm(), got.dot(want)), 1e-9);  // angle [rad]
    EXPECT_NEAR(got.norm(), f, 1e-9 * f);
    const double expected =
        (std::sin(kPi / 3 - delta) + std::sin(delta)) / std::sin(kPi / 3);
    EXPECT_NEAR(out.status.energy_j / e_aligned, expected, 1e-4) << delta_deg;
    EXPECT_LE(out.status.energy_j / e_aligned, 1.1547 + 1e-4);
  }
}

TEST(PixelScheduler, SpentAndFailedPixelsAreSkipped) {
  const double s = 0.3, tau = 5e-5;
  auto sched = make(unconstrained_config(s));
  // Corner pixels of every +z half-side failed, the next ones spent: the third ones fire.
  for (std::size_t k = 0; k < kSides; ++k) {
    const std::size_t first = sched->table().line(2 * k).first;
    sched->set_pixel_health(first, PixelHealth::kFailed);
    sched->set_pixel_fuel_kg(first + 1, 0.0);
  }
  const Schedule& out = sched->schedule(demand(Vector3d::Zero(), Vector3d(0, 0, tau)));
  ASSERT_TRUE(out.status.demand_met);
  for (std::size_t i = 0; i < out.count; ++i) {
    EXPECT_EQ(index_in_line(*sched, out.firings[i].pixel), 2u);
  }
  const double e_min = tau / ((s / 2 - 5 * kR) * kTp);
  EXPECT_NEAR(out.status.energy_j, e_min, 1e-4 * e_min);
}

TEST(PixelScheduler, PowerLimitRespectedAndSaturationReported) {
  const double s = 0.55, tau = 1e-4;
  auto sched = make(unconstrained_config(s));
  const double needed_w = tau / ((s / 2 - kR) * kTp);  // about 31 W
  const double available_w = 0.25 * needed_w;
  const Vector3d f(3e-5, -1e-5, 0.0);
  const Schedule& out = sched->schedule(demand(f, Vector3d(0, 0, tau), available_w));
  EXPECT_TRUE(out.status.saturated_power);
  EXPECT_FALSE(out.status.demand_met);
  EXPECT_LE(out.status.power_w, available_w * (1 + 1e-9));
  EXPECT_GT(out.status.power_w, available_w * (1 - 1e-6));  // uses all that is there
  // Scaled in the demanded direction, and the status says by how much.
  const double a = out.status.in_plane_fraction;
  EXPECT_GT(a, 0.1);
  EXPECT_LE(a, 0.25 + 1e-9);  // the force rides partly on the torque's firings
  EXPECT_LT(rel(out.status.torque_delivered_b_nm, a * Vector3d(0, 0, tau)), 1e-7);
  EXPECT_LT(rel(out.status.force_delivered_b_n, a * f), 1e-7);
  // No power: nothing fires, still reported.
  const Schedule& none = sched->schedule(demand(f, Vector3d(0, 0, tau), 0.0));
  EXPECT_TRUE(none.status.saturated_power);
  EXPECT_EQ(none.count, 0u);
  EXPECT_EQ(none.status.in_plane_fraction, 0.0);
  // Per-pixel power cap: more pixels share the load, nothing is lost.
  SchedulerConfig capped = unconstrained_config(s);
  capped.pixel_power_max_w = 2.0;
  auto sched2 = make(capped);
  const Schedule& shared = sched2->schedule(demand(Vector3d::Zero(), Vector3d(0, 0, tau)));
  EXPECT_TRUE(shared.status.demand_met);
  for (std::size_t i = 0; i < shared.count; ++i) EXPECT_LE(shared.firings[i].power_w, 2.0 + 1e-12);
}

TEST(PixelScheduler, SimultaneityLimitRespectedAndSaturationReported) {
  const double s = 0.55;
  const Vector3d tau(2e-5, 0.0, 2e-5);  // z pair + facesheet pair: 4 pixels at least
  SchedulerConfig c = unconstrained_config(s);
  c.max_simultaneous_pixels = 4;
  auto enough = make(c);
  const Schedule& ok = enough->schedule(demand(Vector3d::Zero(), tau));
  EXPECT_TRUE(ok.status.demand_met);
  EXPECT_FALSE(ok.status.saturated_simultaneous);
  EXPECT_LE(ok.count, 4u);

  for (std::size_t limit : {3u, 1u}) {
    c.max_simultaneous_pixels = limit;
    auto sched = make(c);
    const Schedule& out = sched->schedule(demand(Vector3d::Zero(), tau));
    EXPECT_EQ(out.count, limit);
    EXPECT_TRUE(out.status.saturated_simultaneous);
    EXPECT_FALSE(out.status.demand_met);
    // What is reported is what the kept firings give.
    Vector3d f = Vector3d::Zero(), t = Vector3d::Zero();
    for (std::size_t i = 0; i < out.count; ++i) {
      const std::size_t p = out.firings[i].pixel;
      const Vector3d fi = kTp * out.firings[i].power_w * sched->table().thrust_direction_b(p);
      f += fi;
      t += sched->table().pixel(p).position_b_m.cross(fi);
    }
    EXPECT_LT((f - out.status.force_delivered_b_n).norm(), 1e-15);
    EXPECT_LT((t - out.status.torque_delivered_b_nm).norm(), 1e-15);
  }
}

TEST(PixelScheduler, InfeasibleDemandReported) {
  const double s = 0.55;
  auto sched = make(unconstrained_config(s));
  // Sides 2, 3, 4 thrust at 300, 0 and 60 deg: without them nothing pushes +x.
  for (std::size_t l = 4; l < 10; ++l) {
    const Line& line = sched->table().line(l);
    for (std::size_t i = 0; i < line.count; ++i) {
      sched->set_pixel_health(line.first + i, PixelHealth::kFailed);
    }
  }
  const Vector3d tau_x(1e-5, 0, 0);
  const Schedule& out = sched->schedule(demand(Vector3d(1e-4, 0, 0), tau_x));
  EXPECT_TRUE(out.status.infeasible_in_plane);
  EXPECT_FALSE(out.status.infeasible_out_of_plane);
  EXPECT_FALSE(out.status.demand_met);
  EXPECT_EQ(out.status.in_plane_fraction, 0.0);
  EXPECT_EQ(out.status.out_of_plane_fraction, 1.0);
  EXPECT_LT(out.status.force_delivered_b_n.norm(), 1e-15);  // the in-plane part not fired
  EXPECT_LT(rel(out.status.torque_delivered_b_nm, tau_x), 1e-9);  // the rest still is
  for (std::size_t i = 0; i < out.count; ++i) {
    EXPECT_GE(line_of(*sched, out.firings[i].pixel), kEdgeLines);
  }
  // -x is still possible.
  EXPECT_TRUE(sched->schedule(demand(Vector3d(-1e-4, 0, 0), Vector3d::Zero())).status.demand_met);
  // No bottom facesheet: +F_z impossible.
  for (std::size_t l = kEdgeLines + 4; l < kLines; ++l) {
    const Line& line = sched->table().line(l);
    for (std::size_t i = 0; i < line.count; ++i) sched->set_pixel_fuel_kg(line.first + i, 0.0);
  }
  EXPECT_TRUE(
      sched->schedule(demand(Vector3d(0, 0, 1e-4), Vector3d::Zero())).status.infeasible_out_of_plane);
}

// Only sides 3 and 4 (thrust at 0 and 60 deg) left: every edge firing pushes inside their
// wedge, so no pure yaw torque exists.
void keep_only_sides_3_and_4(PixelScheduler* sched) {
  for (std::size_t l = 0; l < kEdgeLines; ++l) {
    if (l >= 6 && l < 10) continue;
    const Line& line = sched->table().line(l);
    for (std::size_t i = 0; i < line.count; ++i) sched->set_pixel_fuel_kg(line.first + i, 0.0);
  }
}

TEST(PixelScheduler, YawIsHeldOnAdjacentSidesWithinTheForceSlack) {
  const double s = 0.55, slack = 1e-4;
  SchedulerConfig exact = unconstrained_config(s);
  SchedulerConfig allowed = exact;
  allowed.in_plane_force_slack_n = slack;
  auto without = make(exact);
  auto with = make(allowed);
  keep_only_sides_3_and_4(without.get());
  keep_only_sides_3_and_4(with.get());
  for (const double tau : {2e-6, -2e-6}) {
    const Vector3d torque(0, 0, tau);
    const Schedule& no = without->schedule(demand(Vector3d::Zero(), torque));
    EXPECT_TRUE(no.status.infeasible_in_plane);  // dropped: yaw would drift
    EXPECT_LT(no.status.torque_delivered_b_nm.norm(), 1e-15);
    EXPECT_EQ(no.status.force_slack_b_n.norm(), 0.0);

    const Schedule& yes = with->schedule(demand(Vector3d::Zero(), torque));
    EXPECT_FALSE(yes.status.infeasible_in_plane);
    EXPECT_FALSE(yes.status.demand_met);  // the force is off the demand, and says so
    ASSERT_GT(yes.count, 0u);
    EXPECT_LT(rel(yes.status.torque_delivered_b_nm, torque), 1e-9);
    const Vector3d off = yes.status.force_slack_b_n;
    EXPECT_GT(off.norm(), 0.0);
    EXPECT_LE(off.norm(), slack * (1.0 + 1e-9));
    EXPECT_EQ(off.z(), 0.0);
    // What is reported is what the firings deliver (the target was zero force).
    EXPECT_LT((yes.status.force_delivered_b_n - off).norm(), 1e-9 * slack);
    // Inside the wedge of the sides left: between 0 and 60 deg.
    const double bearing = std::atan2(off.y(), off.x());
    EXPECT_GE(bearing, -1e-9);
    EXPECT_LE(bearing, kPi / 3 + 1e-9);
    for (std::size_t i = 0; i < yes.count; ++i) {
      const std::size_t l = line_of(*with, yes.firings[i].pixel);
      EXPECT_TRUE(l >= 6 && l < 10) << "line " << l;
    }
  }
  // A torque that needs more force than the slack allows is scaled to what it allows, in
  // its own direction, and never further off the force target than the bound.
  const Vector3d large(0, 0, 1e-3);
  const Schedule& big = with->schedule(demand(Vector3d::Zero(), large));
  EXPECT_TRUE(big.status.saturated_capacity);
  EXPECT_GT(big.status.in_plane_fraction, 0.0);
  EXPECT_LT(big.status.in_plane_fraction, 1.0);
  EXPECT_LT(rel(big.status.torque_delivered_b_nm, big.status.in_plane_fraction * large), 1e-6);
  EXPECT_LE(big.status.force_slack_b_n.norm(), slack * (1.0 + 1e-9));
  EXPECT_LT((big.status.force_delivered_b_n - big.status.force_slack_b_n).norm(), 1e-9 * slack);
  // Twice the bound makes about twice the torque: the bound is what limits it.
  allowed.in_plane_force_slack_n = 2 * slack;
  auto wider = make(allowed);
  keep_only_sides_3_and_4(wider.get());
  const double fraction = big.status.in_plane_fraction;
  const Schedule& twice = wider->schedule(demand(Vector3d::Zero(), large));
  EXPECT_NEAR(twice.status.in_plane_fraction, 2 * fraction, 1e-6 * fraction);
}

TEST(PixelScheduler, TheForceSlackIsNeverTakenWhereAnExactPlanExists) {
  // All pixels full: the same demands give the same plan with the slack allowed as without,
  // and none of it is taken.
  const double s = 0.55;
  SchedulerConfig allowed = unconstrained_config(s);
  allowed.in_plane_force_slack_n = 1e-4;
  auto exact = make(unconstrained_config(s));
  auto with = make(allowed);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> f(-2e-4, 2e-4), t(-2e-5, 2e-5);
  for (int k = 0; k < 100; ++k) {
    const Demand d = demand(Vector3d(f(rng), f(rng), f(rng)), Vector3d(t(rng), t(rng), t(rng)));
    const Schedule& a = exact->schedule(d);
    const double energy = a.status.energy_j;
    const std::size_t count = a.count;
    const Schedule& b = with->schedule(d);
    ASSERT_TRUE(b.status.demand_met) << k;
    EXPECT_LT(b.status.force_slack_b_n.norm(), 1e-15) << k;
    EXPECT_NEAR(b.status.energy_j, energy, 1e-9 * energy) << k;
    EXPECT_EQ(b.count, count) << k;
  }
}

TEST(PixelScheduler, EvenUseAcrossSymmetricPixels) {
  // Pure z torque, cycle after cycle: the six symmetric corner pixels of the +z half-sides
  // take turns (least-used first), so their fuel stays level to within one cycle's use.
  const double s = 0.55, tau = 2e-5, dt = 1.0;
  const SchedulerConfig c = unconstrained_config(s);
  auto sched = make(c);
  const double per_cycle_kg =  // one pixel of a pair, as a mass
      tau * dt / (2 * (s / 2 - kR)) / kTp * c.spacecraft.mass_flow_per_power_kg_s_w;
  for (int n = 0; n < 300; ++n) {
    ASSERT_TRUE(sched->schedule(demand(Vector3d::Zero(), Vector3d(0, 0, tau), 1e3, dt)).status.demand_met);
  }
  double lo = 1.0, hi = 0.0;
  for (std::size_t k = 0; k < kSides; ++k) {
    const double used = c.spacecraft.pixel_mass_kg -
                        sched->table().pixel(sched->table().line(2 * k).first).fuel_kg;
    lo = std::min(lo, used);
    hi = std::max(hi, used);
  }
  EXPECT_GT(lo, 0.0);
  EXPECT_LE(hi - lo, per_cycle_kg * (1 + 1e-6));
  // Drag compensation along +x: side 3's two half-sides share it equally.
  auto drag = make(c);
  for (int n = 0; n < 100; ++n) drag->schedule(demand(Vector3d(1e-4, 0, 0), Vector3d::Zero()));
  const Line& a = drag->table().line(6);
  const Line& b = drag->table().line(7);
  EXPECT_NEAR(drag->table().pixel(a.first + a.count - 1).fuel_kg,
              drag->table().pixel(b.first + b.count - 1).fuel_kg, 1e-6 * c.spacecraft.pixel_mass_kg);
}

TEST(PixelScheduler, CommandedFuelBookkeeping) {
  const SchedulerConfig c = unconstrained_config(0.55);
  auto sched = make(c);
  auto before = std::make_unique<PixelTable>(sched->table());
  const Schedule& out = sched->schedule(demand(Vector3d(1e-4, 2e-5, 3e-5), Vector3d(1e-5, -2e-5, 3e-5), 1e3, 2.0));
  ASSERT_TRUE(out.status.demand_met);
  double expected_total = 0.0;
  for (std::size_t i = 0; i < out.count; ++i) {
    const Firing& f = out.firings[i];
    const double burned = c.spacecraft.mass_flow_per_power_kg_s_w * f.power_w * f.duration_s;
    expected_total += burned;
    EXPECT_NEAR(before->pixel(f.pixel).fuel_kg - sched->table().pixel(f.pixel).fuel_kg, burned,
                1e-12 * c.spacecraft.pixel_mass_kg);
  }
  double total = 0.0;
  for (std::size_t p = 0; p < before->size(); ++p) {
    total += before->pixel(p).fuel_kg - sched->table().pixel(p).fuel_kg;
  }
  EXPECT_NEAR(total, expected_total, 1e-12 * c.spacecraft.pixel_mass_kg);
  EXPECT_NEAR(out.status.energy_j * c.spacecraft.mass_flow_per_power_kg_s_w, expected_total,
              1e-9 * expected_total);
}

TEST(PixelScheduler, FuelCapacityShortfallThenExhausted) {
  // Only a sliver of fuel left on the +z half-sides: the cycle delivers what is there
  // (saturated_capacity, in the demanded direction), then the direction is infeasible.
  const double s = 0.3, tau = 1e-4;
  const SchedulerConfig c = unconstrained_config(s);
  auto sched = make(c);
  for (std::size_t k = 0; k < kSides; ++k) {
    const Line& line = sched->table().line(2 * k);
    for (std::size_t i = 0; i < line.count; ++i) {
      sched->set_pixel_fuel_kg(line.first + i, i == 0 ? 1e-4 * c.spacecraft.pixel_mass_kg : 0.0);
    }
  }
  const Schedule& first = sched->schedule(demand(Vector3d::Zero(), Vector3d(0, 0, tau)));
  EXPECT_TRUE(first.status.saturated_capacity);
  EXPECT_FALSE(first.status.demand_met);
  const double h = first.status.torque_delivered_b_nm.z();
  const double available = 6 * 1e-4 * pixel_impulse_n_s(c.spacecraft) * (s / 2 - kR);
  EXPECT_NEAR(h, available, 1e-6 * available);
  EXPECT_LT(first.status.torque_delivered_b_nm.head<2>().norm() + first.status.force_delivered_b_n.norm(), 1e-15);
  const Schedule& next = sched->schedule(demand(Vector3d::Zero(), Vector3d(0, 0, tau)));
  EXPECT_TRUE(next.status.infeasible_in_plane);
  EXPECT_EQ(next.count, 0u);
}

TEST(PixelScheduler, InvalidInputsAreRefused) {
  SchedulerConfig c = unconstrained_config(0.55);
  c.max_simultaneous_pixels = 0;
  auto s = std::make_unique<PixelScheduler>();
  EXPECT_EQ(s->init(c), InitStatus::kInvalidScheduler);
  c = unconstrained_config(3.0);
  EXPECT_EQ(s->init(c), InitStatus::kTooManyPixels);
  ASSERT_EQ(s->init(unconstrained_config(0.55)), InitStatus::kOk);
  EXPECT_TRUE(s->schedule(demand(Vector3d(std::nan(""), 0, 0), Vector3d::Zero())).status.invalid_demand);
  EXPECT_TRUE(s->schedule(demand(Vector3d::Zero(), Vector3d::Zero(), 1.0, 0.0)).status.invalid_demand);
  EXPECT_TRUE(s->schedule(demand(Vector3d::Zero(), Vector3d::Zero(), -1.0)).status.invalid_demand);
  const Schedule& idle = s->schedule(demand(Vector3d::Zero(), Vector3d::Zero()));
  EXPECT_TRUE(idle.status.demand_met);
  EXPECT_EQ(idle.count, 0u);
}

TEST(PixelScheduler, NoHeapPerCycle) {
  SchedulerConfig c = unconstrained_config(1.2);
  c.max_simultaneous_pixels = 3;
  auto sched = make(c);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  pixelrig::testing::HeapGuard guard;
  for (int n = 0; n < 100; ++n) {
    // Mixed: met, simultaneity-limited, power-limited.
    const Vector3d f = 1e-4 * Vector3d(u(rng), u(rng), u(rng));
    const Vector3d tau = 1e-4 * Vector3d(u(rng), u(rng), u(rng));
    sched->schedule(demand(f, tau, n % 3 == 0 ? 1.0 : 1e3, 0.5));
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
