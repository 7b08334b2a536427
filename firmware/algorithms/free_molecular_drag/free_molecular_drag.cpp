// free_molecular_drag: Sentman's flat-plate drag coefficient and the hexagonal plate's drag.
#include "free_molecular_drag.hpp"

#include <cmath>

namespace pixelrig::free_molecular_drag {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

FlowParameters flow_parameters(double speed_m_s, double temperature_k, double mean_molecular_mass_kg,
                               double wall_temperature_k, double accommodation) noexcept {
  if (!(speed_m_s > 0.0) || !(temperature_k > 0.0) || !(mean_molecular_mass_kg > 0.0)) return {0.0, 0.0};
  const double rs = kBoltzmannJ_K / mean_molecular_mass_kg;  // specific gas constant
  const double ratio = 0.5 * (1.0 + accommodation * (4.0 * rs * wall_temperature_k / (speed_m_s * speed_m_s) - 1.0));
  return {speed_m_s / std::sqrt(2.0 * rs * temperature_k), std::sqrt(ratio > 0.0 ? ratio : 0.0)};
}

double sentman_drag_coefficient(double gamma, double s, double reemission) noexcept {
  const double p = std::exp(-gamma * gamma * s * s) / s;
  const double q = 1.0 + 1.0 / (2.0 * s * s);
  const double z = 1.0 + std::erf(gamma * s);
  return p / std::sqrt(kPi) + gamma * q * z + 0.5 * gamma * reemission * (gamma * std::sqrt(kPi) * z + p);
}

Eigen::Vector3d hexagonal_plate_drag_n(const Eigen::Vector3d& v_rel_b, double density_kg_m3,
                                       const FlowParameters& flow, double side_m, double thickness_m) noexcept {
  const double speed2 = v_rel_b.squaredNorm();
  if (!(density_kg_m3 > 0.0) || !(speed2 > 0.0) || !(flow.speed_ratio > 0.0)) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d v_hat = v_rel_b / std::sqrt(speed2);
  const double s = flow.speed_ratio, re = flow.reemission_ratio;
  const double face_area = 1.5 * std::sqrt(3.0) * side_m * side_m, edge_area = side_m * thickness_m;
  // gamma = n . v_hat: the facesheets' normals are +-z; the edges' at azimuth 60 k deg.
  double cd_area = face_area * (sentman_drag_coefficient(v_hat.z(), s, re) + sentman_drag_coefficient(-v_hat.z(), s, re));
  for (int k = 0; k < 6; ++k) {
    const double az = k * kPi / 3.0;
    cd_area += edge_area * sentman_drag_coefficient(std::cos(az) * v_hat.x() + std::sin(az) * v_hat.y(), s, re);
  }
  return -0.5 * density_kg_m3 * speed2 * cd_area * v_hat;
}

}  // namespace pixelrig::free_molecular_drag
