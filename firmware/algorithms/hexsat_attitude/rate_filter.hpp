// rate_filter: a first-order low-pass on the gyro's body rate before the attitude
// controller's damping term uses it.
//
// Why: the damping gain K_d = 2 zeta omega_n I turns gyro noise straight into torque. With
// HexSat's gyro (angle random walk 0.15 deg/sqrt(h): 1.4e-4 rad/s per 0.1 s sample) and
// s = 0.8 m that is ~3e-5 N m of torque flipping sign every cycle, which the pixels make
// as force-free couples: at 400 km, where the drag needs only ~2 W, the DuPS burnt 14 W on
// it (measured on the rig). The loop's bandwidth is omega_n = 0.05 rad/s (20 s); a filter
// of a few seconds passes it with a few degrees of phase and cuts the noise's standard
// deviation by sqrt(dt / (2 tau)) (white noise through exp(-dt/tau) per sample).
//
//   y_k = y_{k-1} + a (x_k - y_{k-1}),  a = 1 - exp(-dt / tau)   (exact for a held input)
// tau = 0 passes the rate through. The first sample after reset() is taken as it is.
// OS-free, no heap.
#pragma once

#include <Eigen/Core>

namespace pixelrig::hexsat_attitude {

class RateFilter {
 public:
  //! tau_s >= 0 (finite); a negative or non-finite one is taken as 0 (no filtering).
  explicit RateFilter(double tau_s = 0.0);

  void reset() { primed_ = false; }
  //! The filtered rate after sample x taken dt_s after the previous one; dt_s <= 0 or not
  //! finite restarts from x.
  const Eigen::Vector3d& update(const Eigen::Vector3d& x, double dt_s);
  const Eigen::Vector3d& value() const { return y_; }
  double time_constant_s() const { return tau_s_; }

 private:
  double tau_s_;
  bool primed_ = false;
  Eigen::Vector3d y_ = Eigen::Vector3d::Zero();
};

}  // namespace pixelrig::hexsat_attitude
