// attitude_controller: feed-forward + quaternion PD, saturated to Eqs. 16-17 (see header).
#include "attitude_controller.hpp"

#include <algorithm>
#include <cmath>

#include "dups_capability.hpp"
#include "frames/quaternion.hpp"
#include "rigid_body.hpp"

namespace pixelrig::hexsat_attitude {

ControllerStatus AttitudeController::init(const pixel_scheduler::SpacecraftConfig& sc,
                                          const ControllerConfig& config) {
  const double wn = config.natural_frequency_rad_s, zeta = config.damping_ratio;
  if (!std::isfinite(wn) || !(wn > 0.0) || !std::isfinite(zeta) || !(zeta > 0.0) ||
      !std::isfinite(config.attitude_deadband_rad) || config.attitude_deadband_rad < 0.0) {
    return ControllerStatus::kInvalidConfig;
  }
  inertia_kg_m2_ = principal_inertia_kg_m2(sc);
  limit_z_nm_ = pixel_scheduler::peak_torque_z_nm(sc);    // Eq. 16
  limit_xy_nm_ = pixel_scheduler::peak_torque_xy_nm(sc);  // Eq. 17
  if (!inertia_kg_m2_.allFinite() || !(inertia_kg_m2_.minCoeff() > 0.0) ||
      !(limit_z_nm_ > 0.0) || !(limit_xy_nm_ > 0.0)) {
    return ControllerStatus::kInvalidConfig;
  }
  kp_nm_rad_ = inertia_kg_m2_ * (wn * wn);
  kd_nm_s_rad_ = inertia_kg_m2_ * (2.0 * zeta * wn);
  deadband_rad_ = config.attitude_deadband_rad;
  return ControllerStatus::kOk;
}

ControllerOutput AttitudeController::update(const ControllerInput& in) const {
  ControllerOutput out{};
  const Eigen::Quaterniond q_rb = frames::attitude_error(in.reference.q_ib, in.q_ib);
  const Eigen::Vector3d phi = frames::rotation_vector(q_rb);
  const Eigen::Quaterniond q_br = q_rb.conjugate();
  const Eigen::Vector3d omega_r = q_br * in.reference.omega_b_rad_s;
  const Eigen::Vector3d omega_dot_r = q_br * in.reference.omega_dot_b_rad_s2;
  const Eigen::Vector3d& w = in.omega_b_rad_s;
  const Eigen::Vector3d omega_e = w - omega_r;
  const Eigen::Vector3d inertia = inertia_kg_m2_;

  const Eigen::Vector3d feed_forward =
      inertia.cwiseProduct(omega_dot_r - omega_e.cross(omega_r)) +
      w.cross(inertia.cwiseProduct(w));
  const double angle = phi.norm();
  const Eigen::Vector3d phi_beyond = angle > deadband_rad_ ? Eigen::Vector3d(phi * (1.0 - deadband_rad_ / angle))
                                                           : Eigen::Vector3d::Zero();
  const Eigen::Vector3d pd = -kp_nm_rad_.cwiseProduct(phi_beyond) - kd_nm_s_rad_.cwiseProduct(omega_e);
  const Eigen::Vector3d tau = feed_forward + pd;

  // Eqs. 16-17: scale the whole vector into |tau_z| <= tau_z,max, |tau_xy| <= tau_xy,max.
  double scale = 1.0;
  const double tz = std::abs(tau.z()), txy = tau.head<2>().norm();
  if (tz > limit_z_nm_) scale = std::min(scale, limit_z_nm_ / tz);
  if (txy > limit_xy_nm_) scale = std::min(scale, limit_xy_nm_ / txy);

  out.torque_unsaturated_b_nm = tau;
  out.torque_b_nm = scale * tau;
  out.saturated = scale < 1.0;
  out.attitude_error_b_rad = phi;
  out.attitude_error_rad = phi.norm();
  out.rate_error_b_rad_s = omega_e;
  return out;
}

}  // namespace pixelrig::hexsat_attitude
