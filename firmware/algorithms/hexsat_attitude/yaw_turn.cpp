// yaw_turn: a reference turned in yaw, and the bang-coast-bang yaw profile (yaw_turn.hpp).
#include "yaw_turn.hpp"

#include <cmath>

namespace pixelrig::hexsat_attitude {

AttitudeReference yawed(const AttitudeReference& ref, const YawState& yaw) {
  const Eigen::AngleAxisd turn(yaw.angle_rad, Eigen::Vector3d::UnitZ());
  const Eigen::Matrix3d c_t = turn.toRotationMatrix().transpose();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d omega_turned = c_t * ref.omega_b_rad_s;
  AttitudeReference out{};
  out.q_ib = (ref.q_ib * Eigen::Quaterniond(turn)).normalized();
  out.omega_b_rad_s = omega_turned + yaw.rate_rad_s * z;
  out.omega_dot_b_rad_s2 =
      c_t * ref.omega_dot_b_rad_s2 + yaw.rate_rad_s * omega_turned.cross(z) + yaw.accel_rad_s2 * z;
  return out;
}

bool YawTurn::plan(double from_rad, double delta_rad, double start_s, const YawTurnLimits& limits) {
  const double v = limits.max_rate_rad_s, a = limits.max_accel_rad_s2;
  if (!std::isfinite(from_rad) || !std::isfinite(delta_rad) || !std::isfinite(start_s) ||
      !std::isfinite(v) || !(v > 0.0) || !std::isfinite(a) || !(a > 0.0)) {
    return false;
  }
  const double distance = std::abs(delta_rad);
  from_rad_ = from_rad;
  delta_rad_ = delta_rad;
  start_s_ = start_s;
  sign_ = delta_rad < 0.0 ? -1.0 : 1.0;
  accel_ = a;
  if (distance <= v * v / a) {  // triangle: the rate limit is never reached
    accel_s_ = std::sqrt(distance / a);
    coast_s_ = 0.0;
  } else {
    accel_s_ = v / a;
    coast_s_ = (distance - v * v / a) / v;
  }
  rate_ = a * accel_s_;
  return true;
}

YawState YawTurn::at(double t_s) const {
  const double t = t_s - start_s_;
  const double ramp = 0.5 * accel_ * accel_s_ * accel_s_;  // [rad] covered by each ramp
  double angle = 0.0, rate = 0.0, accel = 0.0;
  if (!(t > 0.0)) {
    angle = 0.0;
  } else if (t < accel_s_) {
    accel = accel_;
    rate = accel_ * t;
    angle = 0.5 * accel_ * t * t;
  } else if (t < accel_s_ + coast_s_) {
    rate = rate_;
    angle = ramp + rate_ * (t - accel_s_);
  } else if (t < 2.0 * accel_s_ + coast_s_) {
    const double left = 2.0 * accel_s_ + coast_s_ - t;  // time to the end
    accel = -accel_;
    rate = accel_ * left;
    angle = std::abs(delta_rad_) - 0.5 * accel_ * left * left;
  } else {
    angle = std::abs(delta_rad_);
  }
  return YawState{from_rad_ + sign_ * angle, sign_ * rate, sign_ * accel};
}

}  // namespace pixelrig::hexsat_attitude
