// harris_priester: the table's values at its nodes, exponential interpolation between them,
// the diurnal bulge's weight (apex, anti-apex, quadrature, the 30 deg lag) and the range.
#include "harris_priester.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "heap_guard.hpp"

namespace hp = pixelrig::harris_priester;

namespace {
Eigen::Vector3d at_ra(double ra_deg, double dec_deg = 0.0) {
  const double ra = ra_deg * M_PI / 180.0, dec = dec_deg * M_PI / 180.0;
  return {std::cos(dec) * std::cos(ra), std::cos(dec) * std::sin(ra), std::sin(dec)};
}
}  // namespace

TEST(HarrisPriester, TableNodes) {
  // Montenbruck & Gill Table 3.8, 250 km and 500 km.
  EXPECT_NEAR(hp::density_bounds(250e3).minimum_kg_m3, 5.709e-11, 1e-15);
  EXPECT_NEAR(hp::density_bounds(250e3).maximum_kg_m3, 9.308e-11, 1e-15);
  EXPECT_NEAR(hp::density_bounds(500e3).minimum_kg_m3, 3.916e-13, 1e-17);
  EXPECT_NEAR(hp::density_bounds(1000e3).maximum_kg_m3, 1.810e-14, 1e-18);
}

TEST(HarrisPriester, ExponentialBetweenNodes) {
  // Halfway between two nodes an exponential gives their geometric mean.
  EXPECT_NEAR(hp::density_bounds(255e3).minimum_kg_m3, std::sqrt(5.709e-11 * 4.403e-11), 1e-16);
  EXPECT_NEAR(hp::density_bounds(255e3).maximum_kg_m3, std::sqrt(9.308e-11 * 7.555e-11), 1e-16);
  // Monotonic falling with height across a node.
  EXPECT_GT(hp::density_bounds(259.9e3).minimum_kg_m3, hp::density_bounds(260.1e3).minimum_kg_m3);
}

TEST(HarrisPriester, DiurnalBulge) {
  const Eigen::Vector3d sun = at_ra(0.0, 10.0);
  const hp::DensityBounds b = hp::density_bounds(250e3);
  // At the apex (30 deg east of the Sun, at its declination): the maximum; opposite: the minimum.
  EXPECT_NEAR(hp::density_kg_m3(250e3, at_ra(30.0, 10.0), sun, 2.0), b.maximum_kg_m3, 1e-16);
  EXPECT_NEAR(hp::density_kg_m3(250e3, -at_ra(30.0, 10.0), sun, 6.0), b.minimum_kg_m3, 1e-16);
  // 90 deg from the apex: cos^n(45 deg) = (1/2)^(n/2).
  const Eigen::Vector3d quad = at_ra(120.0, 0.0);  // apex at RA 30, dec 10: not quite 90 deg
  const double psi = std::acos(quad.dot(at_ra(30.0, 10.0)));
  const double w2 = std::pow(std::cos(psi / 2.0), 2.0), w6 = std::pow(std::cos(psi / 2.0), 6.0);
  EXPECT_NEAR(hp::density_kg_m3(250e3, quad, sun, 2.0), b.minimum_kg_m3 + (b.maximum_kg_m3 - b.minimum_kg_m3) * w2, 1e-16);
  EXPECT_NEAR(hp::density_kg_m3(250e3, quad, sun, 6.0), b.minimum_kg_m3 + (b.maximum_kg_m3 - b.minimum_kg_m3) * w6, 1e-16);
  // The sub-solar point is 30 deg off the apex: less than the maximum.
  EXPECT_LT(hp::density_kg_m3(250e3, sun, sun, 2.0), b.maximum_kg_m3 * 0.999);
}

TEST(HarrisPriester, OutsideTheRangeIsZeroAndNoHeap) {
  pixelrig::testing::HeapGuard guard;
  EXPECT_EQ(hp::density_kg_m3(99e3, at_ra(0), at_ra(0), 2.0), 0.0);
  EXPECT_EQ(hp::density_kg_m3(1001e3, at_ra(0), at_ra(0), 2.0), 0.0);
  EXPECT_EQ(hp::density_kg_m3(std::nan(""), at_ra(0), at_ra(0), 2.0), 0.0);
  EXPECT_GT(hp::density_kg_m3(100e3, at_ra(0), at_ra(0), 2.0), 4e-7);
  EXPECT_EQ(guard.allocations(), 0u);
}
