// wear_levelling: the yaw-turn trigger and the yaw flown (wear_levelling.hpp).
#include "wear_levelling.hpp"

#include <cmath>

namespace pixelrig::fsw {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kStepRad = kPi / 3.0;

double wrapped(double a) noexcept {  // into (-pi, pi]
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}
bool positive(double x) noexcept { return std::isfinite(x) && x > 0.0; }
bool non_negative(double x) noexcept { return std::isfinite(x) && x >= 0.0; }
}  // namespace

bool WearLevelling::init(const WearLevellingConfig& config) noexcept {
  ok_ = positive(config.check_interval_s) && non_negative(config.min_gain) && non_negative(config.min_gain_n_s) &&
        positive(config.max_error_rad) && positive(config.limits.max_rate_rad_s) &&
        positive(config.limits.max_accel_rad_s2);
  if (!ok_) {
    *this = WearLevelling{};
    return false;
  }
  config_ = config;
  return true;
}

bool WearLevelling::check_due(double t_s) const noexcept {
  return ok_ && config_.enabled && !turning_ && (!have_checked_ || t_s - last_check_s_ >= config_.check_interval_s);
}

WearLevelDecision WearLevelling::check(double t_s, const dups_propellant::TurnChoice& choice, double levelled_n_s,
                                       double attitude_error_rad) noexcept {
  WearLevelDecision d{false, 0, 0.0, 0.0};
  if (!check_due(t_s)) return d;
  have_checked_ = true;
  last_check_s_ = t_s;
  const double gain = choice.impulse_n_s - choice.now_n_s;
  // NaN anywhere fails every comparison below: no turn.
  const bool worth = choice.steps != 0 && gain >= config_.min_gain * levelled_n_s && gain >= config_.min_gain_n_s &&
                     gain > 0.0;
  if (!worth || !(attitude_error_rad < config_.max_error_rad)) return d;
  if (!turn_.plan(offset_rad_, choice.steps * kStepRad, t_s, config_.limits)) return d;
  turning_ = true;
  ++turns_;
  d.turn = true;
  d.steps = choice.steps;
  d.gain_n_s = gain;
  d.duration_s = turn_.end_s() - turn_.start_s();
  return d;
}

hexsat_attitude::YawState WearLevelling::yaw(double t_s) noexcept {
  if (turning_ && t_s >= turn_.end_s()) settle();
  if (!turning_) return {offset_rad_, 0.0, 0.0};
  return turn_.at(t_s);
}

void WearLevelling::settle() noexcept {
  if (!turning_) return;
  turning_ = false;
  offset_rad_ = wrapped(turn_.target_rad());
}

}  // namespace pixelrig::fsw
