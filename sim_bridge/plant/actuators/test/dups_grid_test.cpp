// DuPS pixels against docs/physics.md section 2 (Platform), HexSat s = 0.55 m:
//  * thrust T_p P along the pixel's direction at its position: force and r x F to 1e-15;
//  * burn time m_pixel / (P mdot_f) (32.571 s at 20 W): the fired time until the pixel is
//    spent equals it within 1e-9 relative, the impulse delivered is T_p m_pixel / mdot_f
//    (whatever the power), the propellant used is m_pixel;
//  * duration_s is honoured (the command's own dead-man); re-ignition until spent;
//  * power: demand_w is the commanded power of the firing pixels (time-weighted within the
//    step); at a fraction of it every pixel's thrust and flow scale by that fraction, and
//    the impulse a pixel holds stays T_p m_pixel / mdot_f;
//  * rejected commands: unknown pixel, power above the limit, no free slot; a failed pixel
//    produces nothing;
//  * the propellant truth (section 2, "Propellant endurance"): at s = 0.8 m the 528 edge
//    pixels hold 528 T_p m_pixel / mdot_f = 4.007 N s; an edge burn counts at max(0, cos)
//    of its thrust direction to the flight direction, a facesheet burn not at all.
#include <gtest/gtest.h>

#include <cmath>

#include "actuators/dups_grid.hpp"

namespace pixelrig::plant {
namespace {

DupsGridConfig hexsat(double side_m) {
  DupsGridConfig c;
  auto& sc = c.spacecraft;
  sc.side_length_m = side_m;
  sc.thickness_m = 0.025;
  sc.plate_density_kg_m3 = 407.44;
  sc.solar_array_efficiency = 0.15;
  sc.solar_flux_w_m2 = 1400.0;
  sc.pixel_mass_kg = 0.912e-6;
  sc.pixel_radius_m = 4.5e-3;
  sc.thrust_to_power_n_w = 11.65e-6;
  sc.mass_flow_per_power_kg_s_w = 1.4e-9;
  c.max_pixel_power_w = 1000.0;
  c.max_simultaneous_pixels = 4;
  return c;
}

TEST(DupsGrid, ThrustIsTpTimesPowerAlongThePixelAtItsPosition) {
  DupsGrid dups(hexsat(0.55));
  ASSERT_GT(dups.size(), 100u);
  for (const std::size_t i : {std::size_t{0}, dups.size() / 2, dups.size() - 1}) {
    DupsGrid g(hexsat(0.55));
    ASSERT_EQ(g.command(i, 10.0, 1.0, 0.0), DupsCommandResult::accepted);
    const ActuatorOutput out = g.step(0.0, 0.1);
    const Eigen::Vector3d f = g.table().thrust_direction_b(i) * (11.65e-6 * 10.0);
    EXPECT_NEAR((out.force_body_n - f).norm(), 0.0, 1e-15);
    EXPECT_NEAR((out.torque_body_n_m - g.table().pixel(i).position_b_m.cross(f)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(out.mass_flow_kg_s, 1.4e-9 * 10.0, 1e-20);
    EXPECT_TRUE(g.firing(i));
  }
}

TEST(DupsGrid, BurnTimeIsPixelMassOverMassFlow) {
  DupsGrid dups(hexsat(0.55));
  const double p_w = 20.0;
  const double burn_s = 0.912e-6 / (p_w * 1.4e-9);  // 32.571 s
  EXPECT_NEAR(dups.full_burn_time_s(p_w), burn_s, 1e-12);
  const std::size_t i = 7;
  double fired_s = 0, impulse_n_s = 0;
  int k = 0;
  for (; k < 1000; ++k) {
    if (k % 100 == 0) dups.command(i, p_w, 60.0, 0.1 * k);  // re-ignite every 10 s
    const ActuatorOutput out = dups.step(0.1 * k, 0.1);
    if (!out.firing) break;
    fired_s += 0.1 * out.force_body_n.norm() / (11.65e-6 * p_w);
    impulse_n_s += 0.1 * out.force_body_n.norm();
  }
  EXPECT_NEAR(fired_s, burn_s, 1e-9 * burn_s);
  EXPECT_NEAR(impulse_n_s, 11.65e-6 * 0.912e-6 / 1.4e-9, 1e-9 * impulse_n_s);
  EXPECT_EQ(k, 326);  // 32.571 s at 0.1 s steps: the 326th step fires its last 0.071 s
  EXPECT_EQ(dups.health(i), DupsGrid::Health::spent);
  EXPECT_EQ(dups.pixel_fuel_kg(i), 0.0);
  EXPECT_EQ(dups.pixels_spent(), 1u);
  EXPECT_EQ(dups.command(i, p_w, 1.0, 100.0), DupsCommandResult::accepted);
  EXPECT_FALSE(dups.step(100.0, 0.1).firing);  // spent: nothing left to burn
}

TEST(DupsGrid, DemandIsTheFiringPixelsPowerWithinTheStep) {
  DupsGrid g(hexsat(0.55));
  EXPECT_DOUBLE_EQ(g.demand_w(0.0, 0.1), 0.0);
  ASSERT_EQ(g.command(3, 10.0, 1.0, 0.0), DupsCommandResult::accepted);
  ASSERT_EQ(g.command(4, 20.0, 0.05, 0.0), DupsCommandResult::accepted);  // half the step
  EXPECT_NEAR(g.demand_w(0.0, 0.1), 10.0 + 20.0 * 0.5, 1e-12);
  g.fail_pixel(3);
  EXPECT_NEAR(g.demand_w(0.0, 0.1), 10.0, 1e-12);  // a failed pixel draws nothing
}

TEST(DupsGrid, APowerFractionScalesThrustAndFlowAlike) {
  DupsGrid full(hexsat(0.55)), part(hexsat(0.55));
  for (DupsGrid* g : {&full, &part}) {
    ASSERT_EQ(g->command(5, 30.0, 1.0, 0.0), DupsCommandResult::accepted);
    ASSERT_EQ(g->command(200, 10.0, 1.0, 0.0), DupsCommandResult::accepted);
  }
  const ActuatorOutput a = full.step(0.0, 0.1, 1.0);
  const ActuatorOutput b = part.step(0.0, 0.1, 0.25);
  EXPECT_NEAR((b.force_body_n - 0.25 * a.force_body_n).norm(), 0.0, 1e-15);
  EXPECT_NEAR((b.torque_body_n_m - 0.25 * a.torque_body_n_m).norm(), 0.0, 1e-15);
  EXPECT_NEAR(b.mass_flow_kg_s, 0.25 * a.mass_flow_kg_s, 1e-20);
  DupsGrid none(hexsat(0.55));
  ASSERT_EQ(none.command(5, 30.0, 1.0, 0.0), DupsCommandResult::accepted);
  const ActuatorOutput z = none.step(0.0, 0.1, 0.0);
  EXPECT_FALSE(z.firing);
  EXPECT_DOUBLE_EQ(none.pixel_fuel_kg(5), 0.912e-6);
  EXPECT_DOUBLE_EQ(none.demand_w(0.1, 0.1), 30.0);  // still commanded: fires once powered
}

TEST(DupsGrid, AtReducedPowerAPixelHoldsTheSameImpulse) {
  DupsGrid g(hexsat(0.55));
  ASSERT_EQ(g.command(9, 20.0, 600.0, 0.0), DupsCommandResult::accepted);
  double impulse_n_s = 0.0;
  for (int k = 0; k < 6000 && g.pixel_fuel_kg(9) > 0.0; ++k) {
    impulse_n_s += g.step(0.1 * k, 0.1, 0.5).force_body_n.norm() * 0.1;
  }
  EXPECT_NEAR(impulse_n_s, 11.65e-6 * 0.912e-6 / 1.4e-9, 1e-9 * 7.6e-3);
}

TEST(DupsGrid, DurationIsHonoured) {
  DupsGrid dups(hexsat(0.55));
  dups.command(3, 1.0, 0.25, 0.0);
  double fired_s = 0;
  for (int k = 0; k < 10; ++k) {
    fired_s += 0.1 * dups.step(0.1 * k, 0.1).force_body_n.norm() / 11.65e-6;
  }
  EXPECT_NEAR(fired_s, 0.25, 1e-12);
  EXPECT_NEAR(dups.pixel_fuel_kg(3), 0.912e-6 - 1.4e-9 * 0.25, 1e-18);
  // Power 0 stops a firing at once.
  dups.command(3, 1.0, 10.0, 1.0);
  dups.command(3, 0.0, 10.0, 1.0);
  EXPECT_FALSE(dups.step(1.0, 0.1).firing);
}

TEST(DupsGrid, RejectsWhatTheHardwareCannotDo) {
  DupsGrid dups(hexsat(0.55));
  EXPECT_EQ(dups.command(dups.size(), 1.0, 1.0, 0.0), DupsCommandResult::unknown_pixel);
  EXPECT_EQ(dups.command(0, 1000.5, 1.0, 0.0), DupsCommandResult::power_too_high);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(dups.command(i, 1.0, 1.0, 0.0), DupsCommandResult::accepted);
  EXPECT_EQ(dups.command(4, 1.0, 1.0, 0.0), DupsCommandResult::no_free_slot);
  EXPECT_EQ(dups.command(2, 2.0, 1.0, 0.0), DupsCommandResult::accepted);  // replaces its own
}

TEST(DupsGrid, FailedPixelProducesNothing) {
  DupsGrid dups(hexsat(0.55));
  dups.fail_pixel(5);
  EXPECT_EQ(dups.command(5, 10.0, 1.0, 0.0), DupsCommandResult::accepted);
  EXPECT_FALSE(dups.step(0.0, 0.1).firing);
  EXPECT_EQ(dups.health(5), DupsGrid::Health::failed);
  EXPECT_EQ(dups.pixels_failed(), 1u);
  EXPECT_DOUBLE_EQ(dups.pixel_fuel_kg(5), 0.912e-6);
}

TEST(DupsGrid, EdgeImpulseLeftIsEveryEdgePixelsImpulse) {
  DupsGrid g(hexsat(0.8));
  const double pixel_n_s = 11.65e-6 * 0.912e-6 / 1.4e-9;  // 7.589 mN s
  EXPECT_NEAR(g.edge_impulse_left_n_s(), 528 * pixel_n_s, 1e-12);
  // Spending edge pixel 0 completely takes one pixel's impulse; a failed edge pixel too.
  ASSERT_EQ(g.command(0, 20.0, 100.0, 0.0), DupsCommandResult::accepted);
  for (int k = 0; k < 400; ++k) g.step(0.1 * k, 0.1);
  EXPECT_EQ(g.health(0), DupsGrid::Health::spent);
  g.fail_pixel(1);
  EXPECT_NEAR(g.edge_impulse_left_n_s(), 526 * pixel_n_s, 1e-12);
}

TEST(DupsGrid, AnEdgeBurnCountsAtTheCosineToTheFlightDirection) {
  const double pixel_n_s = 11.65e-6 * 0.912e-6 / 1.4e-9;
  for (const double angle_deg : {0.0, 60.0, 120.0, 180.0}) {
    DupsGrid g(hexsat(0.8));
    const Eigen::Vector3d d = g.table().thrust_direction_b(5);
    ASSERT_NEAR(d.z(), 0.0, 1e-15);  // an edge pixel
    const double a = angle_deg * M_PI / 180.0;
    const Eigen::Vector3d flight = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * d;
    ASSERT_EQ(g.command(5, 20.0, 100.0, 0.0), DupsCommandResult::accepted);
    for (int k = 0; k < 400; ++k) g.step(0.1 * k, 0.1, 1.0, flight);
    EXPECT_NEAR(g.edge_impulse_at_cosine_n_s(), pixel_n_s * std::max(0.0, std::cos(a)), 1e-9 * pixel_n_s)
        << angle_deg << " deg";
  }
  // A facesheet pixel (thrust along +-z) gives no along-track impulse: it is not counted.
  DupsGrid g(hexsat(0.8));
  const std::size_t face = g.size() - 1;
  ASSERT_GT(std::abs(g.table().thrust_direction_b(face).z()), 0.99);
  ASSERT_EQ(g.command(face, 20.0, 5.0, 0.0), DupsCommandResult::accepted);
  for (int k = 0; k < 50; ++k) g.step(0.1 * k, 0.1, 1.0, g.table().thrust_direction_b(face));
  EXPECT_EQ(g.edge_impulse_at_cosine_n_s(), 0.0);
}

}  // namespace
}  // namespace pixelrig::plant
