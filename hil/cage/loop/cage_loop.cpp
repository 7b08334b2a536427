#include "cage_loop.hpp"

#include <algorithm>
#include <cmath>

namespace pixelrig::cage {

CageLoop::CageLoop(const CageLoopParameters& p, const Eigen::Matrix3d& gain_t_per_a, CageBackend& backend)
    : p_(p), backend_(backend), controller_(p.controller, gain_t_per_a), safety_(p.safety) {}

void CageLoop::start(double now_s) {
  start_s_ = now_s;
  safety_.reset(now_s);
  ambient_sum_t_.setZero();
  ambient_samples_ = 0;
  have_target_ = false;
  status_ = CageLoopStatus{};
  status_.temperature_c = safety_.temperatures_c();
  send(Eigen::Vector3d::Zero(), false, now_s);
}

bool CageLoop::set_target(const Eigen::Vector3d& target_t, double now_s) {
  if (!target_t.allFinite()) return false;
  status_.target_t = target_t;
  have_target_ = true;
  safety_.note_target(now_s);
  return true;
}

void CageLoop::send(const Eigen::Vector3d& command_a, bool output_on, double now_s) {
  // Every set-point passes safety's limits here, the one place commands leave from.
  const Eigen::Vector3d safe_a = output_on ? safety_.enforce(command_a) : Eigen::Vector3d::Zero();
  const bool on = output_on && safety_.outputs_enabled();
  for (int k = 0; k < 3; ++k) {
    if (backend_.apply(k, on ? safe_a[k] : 0.0, safety_.voltage_limit_v(), on)) safety_.note_supply_answer(k, now_s);
  }
  status_.command_a = on ? safe_a : Eigen::Vector3d::Zero();
  status_.outputs_on = on;
}

void CageLoop::step(double now_s) {
  const double dt_s = p_.controller.period_s;
  const Eigen::Vector3d measured_t = backend_.magnetometer_t();
  status_.measured_t = measured_t;
  Eigen::Vector3d current_a = status_.current_a;
  for (int k = 0; k < 3; ++k) {
    double i = 0.0;
    if (backend_.measure_current(k, i)) {
      current_a[k] = i;
      safety_.note_supply_answer(k, now_s);
    }
  }
  status_.current_a = current_a;

  if (status_.state == LoopState::estimating_ambient) {
    ambient_sum_t_ += measured_t;
    ++ambient_samples_;
    if (now_s - start_s_ >= p_.ambient_estimate_s) {
      controller_.reset(ambient_sum_t_ / static_cast<double>(ambient_samples_));
      status_.state = LoopState::waiting_for_target;
    }
  }
  if (status_.state == LoopState::waiting_for_target && have_target_) status_.state = LoopState::running;

  if (status_.state == LoopState::running) {
    safety_.update(now_s, current_a, dt_s, backend_.coil_temperatures_c());
  } else {
    safety_.note_target(now_s);  // the stale-target rule is armed by the first target
    safety_.update(now_s, current_a, dt_s, backend_.coil_temperatures_c());
  }

  if (status_.state == LoopState::running && safety_.outputs_enabled()) {
    const Eigen::Vector3d command_a = controller_.update(status_.target_t, measured_t, safety_.current_limit_a(), current_a);
    send(command_a, true, now_s);
  } else {
    if (!safety_.outputs_enabled()) controller_.reset(controller_.ambient_estimate_t());
    send(Eigen::Vector3d::Zero(), false, now_s);
  }

  status_.error_t = measured_t - status_.target_t;
  status_.voltage_v = backend_.coil_voltages_v();
  status_.temperature_c = safety_.temperatures_c();
  status_.ambient_estimate_t = controller_.ambient_estimate_t();
  status_.health = safety_.health();
  status_.faults = safety_.faults();
  status_.fault_text = safety_.fault_text();
  backend_.advance(dt_s);
}

void CageLoop::hold(double now_s) { send(status_.command_a, status_.outputs_on, now_s); }

void CageLoop::clear_faults(double now_s) { safety_.clear_faults(now_s); }

void CageLoop::trip(Fault f, const std::string& why) {
  safety_.raise(f, why);
  controller_.reset(controller_.ambient_estimate_t());
  for (int k = 0; k < 3; ++k) backend_.apply(k, 0.0, safety_.voltage_limit_v(), false);
  status_.command_a.setZero();
  status_.outputs_on = false;
  status_.faults = safety_.faults();
  status_.fault_text = safety_.fault_text();
  status_.health = safety_.health();
}

PlantStep plan_plant_step(double stamp_s, double last_stamp_s, double first_step_s, double period_s,
                          double max_step_s) {
  PlantStep step;
  step.dt_s = last_stamp_s < 0.0 || !(stamp_s > last_stamp_s) ? first_step_s : stamp_s - last_stamp_s;
  if (!(period_s > 0.0)) return step;  // the config's range excludes it; one period
  // A bound far below LONG_MAX whatever max_step_s / period_s is (NaN included: 1).
  const double ratio = std::round(max_step_s / period_s);
  const double max_periods = ratio >= 1.0 ? std::min(ratio, 1e9) : 1.0;
  const double periods = step.dt_s / period_s;
  if (std::isnan(periods) || periods > max_periods) {
    step.clamped = true;
    step.substeps = std::isnan(periods) ? 1 : static_cast<long>(max_periods);
  } else if (periods >= 1.0) {
    step.substeps = std::lround(periods);
  }
  return step;
}

}  // namespace pixelrig::cage
