// rate_filter_test: the gyro's first-order low-pass (rate_filter.hpp): the step response
// is 1 - exp(-t / tau) (1e-12), white noise comes out with its standard deviation times
// sqrt(a / (2 - a)), a = 1 - exp(-dt / tau) (the stationary variance of the recursion; 3 %
// over 200,000 samples), tau = 0 and a bad dt pass the sample through, reset restarts.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rate_filter.hpp"

namespace {

using pixelrig::hexsat_attitude::RateFilter;
using Eigen::Vector3d;

TEST(RateFilter, StepResponseIsTheFirstOrderExponential) {
  RateFilter f(3.0);
  f.update(Vector3d::Zero(), 0.1);
  for (int k = 1; k <= 100; ++k) {
    const Vector3d& y = f.update(Vector3d(1.0, -2.0, 0.5), 0.1);
    const double want = 1.0 - std::exp(-0.1 * k / 3.0);
    EXPECT_NEAR(y.x(), want, 1e-12);
    EXPECT_NEAR(y.y(), -2.0 * want, 1e-12);
    EXPECT_NEAR(y.z(), 0.5 * want, 1e-12);
  }
}

TEST(RateFilter, WhiteNoiseComesOutSmallerByTheRecursionsGain) {
  const double sigma = 1.4e-4;  // the HexSat gyro's rate noise per 0.1 s sample (ARW 0.15 deg/sqrt(h))
  RateFilter f(3.0);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  double sum2 = 0.0;
  const int n = 200000;
  for (int k = 0; k < n + 1000; ++k) {
    const Vector3d& y = f.update(Vector3d(noise(rng), noise(rng), noise(rng)), 0.1);
    if (k >= 1000) sum2 += y.squaredNorm() / 3.0;
  }
  const double a = 1.0 - std::exp(-0.1 / 3.0);
  EXPECT_NEAR(std::sqrt(sum2 / n), sigma * std::sqrt(a / (2.0 - a)), 0.03 * sigma * std::sqrt(a / (2.0 - a)));
}

TEST(RateFilter, NoTimeConstantOrNoTimeStepPassesTheSampleThrough) {
  RateFilter off(0.0);
  off.update(Vector3d::Zero(), 0.1);
  EXPECT_EQ(off.update(Vector3d(1, 2, 3), 0.1), Vector3d(1, 2, 3));
  RateFilter f(3.0);
  f.update(Vector3d::Zero(), 0.1);
  EXPECT_EQ(f.update(Vector3d(1, 2, 3), 0.0), Vector3d(1, 2, 3));      // a repeated time: restart
  EXPECT_EQ(f.update(Vector3d(4, 5, 6), std::nan("")), Vector3d(4, 5, 6));
  f.reset();
  EXPECT_EQ(f.update(Vector3d(7, 8, 9), 0.1), Vector3d(7, 8, 9));       // the first after reset
  EXPECT_EQ(RateFilter(-1.0).time_constant_s(), 0.0);
}

}  // namespace
