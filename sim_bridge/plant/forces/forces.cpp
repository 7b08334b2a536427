// forces: drag and solar radiation pressure per facet. See forces.hpp.
#include "forces/forces.hpp"

#include <algorithm>
#include <cmath>

#include "free_molecular_drag.hpp"

namespace pixelrig::plant::forces {

Wrench aerodynamic_wrench(const spacecraft_geometry::SpacecraftGeometry& g,
                          const Eigen::Vector3d& v, const Flow& flow,
                          const DragConfig& config) noexcept {
  Wrench w;
  const double speed2 = v.squaredNorm();
  if (!(flow.density_kg_m3 > 0.0) || !(speed2 > 0.0)) return w;
  const double speed = std::sqrt(speed2);
  const Eigen::Vector3d v_hat = v / speed;
  const double q = 0.5 * flow.density_kg_m3 * speed2;  // dynamic pressure
  const free_molecular_drag::FlowParameters fm =
      config.model == DragModel::kSentman
          ? free_molecular_drag::flow_parameters(speed, flow.temperature_k, flow.mean_molecular_mass_kg,
                                                 config.wall_temperature_k, config.accommodation)
          : free_molecular_drag::FlowParameters{0.0, 0.0};
  for (const auto& f : g.facets) {
    const double gamma = f.normal_body.dot(v_hat);
    double cd_area = 0.0;
    if (config.model == DragModel::kFlatPlate) {
      if (gamma <= 0.0) continue;
      cd_area = f.surface.drag_coefficient * f.area_m2 * gamma;
    } else {
      cd_area = f.area_m2 * free_molecular_drag::sentman_drag_coefficient(gamma, fm.speed_ratio, fm.reemission_ratio);
    }
    const Eigen::Vector3d force = -q * cd_area * v_hat;
    w.force_n += force;
    w.torque_n_m += f.centre_of_pressure_body_m.cross(force);
  }
  return w;
}

double solar_pressure_n_m2(double d, double p1au) noexcept {
  constexpr double kAu = 1.495978707e11;
  const double r = kAu / d;
  return p1au * r * r;
}

Wrench solar_radiation_wrench(const spacecraft_geometry::SpacecraftGeometry& g,
                              const Eigen::Vector3d& s_hat, double p) noexcept {
  Wrench w;
  if (!(p > 0.0)) return w;
  for (const auto& f : g.facets) {
    const double c = f.normal_body.dot(s_hat);
    if (c <= 0.0) continue;
    const double rs = f.surface.specular_reflectivity;
    const double rd = f.surface.diffuse_reflectivity;
    const Eigen::Vector3d force =
        -p * f.area_m2 * c * ((1.0 - rs) * s_hat + 2.0 * (rs * c + rd / 3.0) * f.normal_body);
    w.force_n += force;
    w.torque_n_m += f.centre_of_pressure_body_m.cross(force);
  }
  return w;
}

Eigen::Vector3d cannonball_drag_acceleration(const Eigen::Vector3d& v, double rho,
                                             double b) noexcept {
  return -0.5 * rho * b * v.norm() * v;
}

Eigen::Vector3d cannonball_srp_acceleration(const Eigen::Vector3d& s_hat, double p,
                                            double b) noexcept {
  return -p * b * s_hat;
}

}  // namespace pixelrig::plant::forces
