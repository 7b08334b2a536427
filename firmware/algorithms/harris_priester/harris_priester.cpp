// harris_priester: Montenbruck & Gill's Table 3.8 and the diurnal bulge.
#include "harris_priester.hpp"

#include <cmath>
#include <cstddef>

namespace pixelrig::harris_priester {
namespace {

struct Row {
  double h_km, rho_min, rho_max;  // [km], [kg/m^3] (the book's g/km^3 x 1e-12)
};

// Montenbruck & Gill 2000, Table 3.8 (mean solar activity).
constexpr Row kTable[] = {
    {100, 4.974e-07, 4.974e-07}, {120, 2.490e-08, 2.490e-08}, {130, 8.377e-09, 8.710e-09},
    {140, 3.899e-09, 4.059e-09}, {150, 2.122e-09, 2.215e-09}, {160, 1.263e-09, 1.344e-09},
    {170, 8.008e-10, 8.758e-10}, {180, 5.283e-10, 6.010e-10}, {190, 3.617e-10, 4.297e-10},
    {200, 2.557e-10, 3.162e-10}, {210, 1.839e-10, 2.396e-10}, {220, 1.341e-10, 1.853e-10},
    {230, 9.949e-11, 1.455e-10}, {240, 7.488e-11, 1.157e-10}, {250, 5.709e-11, 9.308e-11},
    {260, 4.403e-11, 7.555e-11}, {270, 3.430e-11, 6.182e-11}, {280, 2.697e-11, 5.095e-11},
    {290, 2.139e-11, 4.226e-11}, {300, 1.708e-11, 3.526e-11}, {320, 1.099e-11, 2.511e-11},
    {340, 7.214e-12, 1.819e-11}, {360, 4.824e-12, 1.337e-11}, {380, 3.274e-12, 9.955e-12},
    {400, 2.249e-12, 7.492e-12}, {420, 1.558e-12, 5.684e-12}, {440, 1.091e-12, 4.355e-12},
    {460, 7.701e-13, 3.362e-12}, {480, 5.474e-13, 2.612e-12}, {500, 3.916e-13, 2.042e-12},
    {520, 2.819e-13, 1.605e-12}, {540, 2.042e-13, 1.267e-12}, {560, 1.488e-13, 1.005e-12},
    {580, 1.092e-13, 7.997e-13}, {600, 8.070e-14, 6.390e-13}, {620, 6.012e-14, 5.123e-13},
    {640, 4.519e-14, 4.121e-13}, {660, 3.430e-14, 3.325e-13}, {680, 2.632e-14, 2.691e-13},
    {700, 2.043e-14, 2.185e-13}, {720, 1.607e-14, 1.779e-13}, {740, 1.281e-14, 1.452e-13},
    {760, 1.036e-14, 1.190e-13}, {780, 8.496e-15, 9.776e-14}, {800, 7.069e-15, 8.059e-14},
    {840, 4.680e-15, 5.741e-14}, {880, 3.200e-15, 4.210e-14}, {920, 2.210e-15, 3.130e-14},
    {960, 1.560e-15, 2.360e-14}, {1000, 1.150e-15, 1.810e-14},
};
constexpr std::size_t kRows = sizeof(kTable) / sizeof(kTable[0]);

double interpolate(double h_km, double h0, double rho0, double h1, double rho1) noexcept {
  const double scale_height_km = (h0 - h1) / std::log(rho1 / rho0);
  return rho0 * std::exp(-(h_km - h0) / scale_height_km);
}

}  // namespace

DensityBounds density_bounds(double altitude_m) noexcept {
  const double h = altitude_m / 1e3;
  if (!(altitude_m >= kMinAltitudeM) || !(altitude_m <= kMaxAltitudeM)) return {0.0, 0.0};
  std::size_t i = 0;
  while (i + 2 < kRows && h >= kTable[i + 1].h_km) ++i;
  const Row& a = kTable[i];
  const Row& b = kTable[i + 1];
  return {interpolate(h, a.h_km, a.rho_min, b.h_km, b.rho_min), interpolate(h, a.h_km, a.rho_max, b.h_km, b.rho_max)};
}

double density_kg_m3(double altitude_m, const Eigen::Vector3d& r_hat, const Eigen::Vector3d& sun_hat,
                     double cos_exponent) noexcept {
  const DensityBounds b = density_bounds(altitude_m);
  if (!(b.maximum_kg_m3 > 0.0)) return 0.0;
  // The bulge's apex: the Sun's right ascension + 30 deg, at the Sun's declination.
  const double ra = std::atan2(sun_hat.y(), sun_hat.x()) + kBulgeLagRad;
  const double dec = std::atan2(sun_hat.z(), std::hypot(sun_hat.x(), sun_hat.y()));
  const Eigen::Vector3d apex(std::cos(dec) * std::cos(ra), std::cos(dec) * std::sin(ra), std::sin(dec));
  const double c = 0.5 + 0.5 * r_hat.dot(apex);
  const double weight = std::pow(c > 0.0 ? c : 0.0, 0.5 * cos_exponent);
  return b.minimum_kg_m3 + (b.maximum_kg_m3 - b.minimum_kg_m3) * weight;
}

}  // namespace pixelrig::harris_priester
