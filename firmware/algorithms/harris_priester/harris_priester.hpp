// harris_priester: the modified Harris-Priester density of the upper atmosphere, 100..1000 km
// (Montenbruck & Gill, "Satellite Orbits", 2000, section 3.5.2; Table 3.8's coefficients,
// which hold for mean solar activity, F10.7 about 150): the on-board model of fsw's drag
// estimate. OS-free, allocation-free; a table and a few exponentials per call.
//
//   rho(h) = rho_m(h) + (rho_M(h) - rho_m(h)) cos^n(psi/2)
//   rho_m, rho_M: the night-time minimum and the day-time maximum, tabulated at h_i and
//                 interpolated exponentially: rho(h) = rho(h_i) exp(-(h - h_i)/H_i),
//                 H_i = (h_i - h_{i+1}) / ln(rho(h_{i+1}) / rho(h_i))
//   psi:          the angle between the satellite's position and the diurnal bulge's apex,
//                 which lags the Sun by 30 deg in right ascension (at the Sun's declination)
//   cos^n(psi/2) = (1/2 + cos(psi)/2)^(n/2); n = 2 for low inclinations, 6 for polar orbits.
// Outside 100..1000 km the model gives 0 (as in Montenbruck & Gill): callers at those
// heights need another model.
#pragma once

#include <Eigen/Core>

namespace pixelrig::harris_priester {

constexpr double kMinAltitudeM = 100e3;
constexpr double kMaxAltitudeM = 1000e3;
constexpr double kBulgeLagRad = 30.0 * 3.14159265358979323846 / 180.0;

//! The night-time minimum and day-time maximum [kg/m^3] at altitude_m (0 outside the table).
struct DensityBounds {
  double minimum_kg_m3;
  double maximum_kg_m3;
};
DensityBounds density_bounds(double altitude_m) noexcept;

//! The density [kg/m^3] at altitude_m (above the ellipsoid) for a satellite in direction
//! r_hat (unit, inertial) with the Sun in direction sun_hat (unit, same frame), exponent n.
double density_kg_m3(double altitude_m, const Eigen::Vector3d& r_hat, const Eigen::Vector3d& sun_hat,
                     double cos_exponent) noexcept;

}  // namespace pixelrig::harris_priester
