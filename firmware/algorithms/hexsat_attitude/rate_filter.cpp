// rate_filter: first-order low-pass of the body rate (see header).
#include "rate_filter.hpp"

#include <cmath>

namespace pixelrig::hexsat_attitude {

RateFilter::RateFilter(double tau_s) : tau_s_(std::isfinite(tau_s) && tau_s > 0.0 ? tau_s : 0.0) {}

const Eigen::Vector3d& RateFilter::update(const Eigen::Vector3d& x, double dt_s) {
  if (!primed_ || !(tau_s_ > 0.0) || !std::isfinite(dt_s) || !(dt_s > 0.0)) {
    y_ = x;
    primed_ = true;
    return y_;
  }
  const double a = 1.0 - std::exp(-dt_s / tau_s_);
  y_ += a * (x - y_);
  return y_;
}

}  // namespace pixelrig::hexsat_attitude
