// battery: energy in from the array, out to the loads, with charge and discharge losses.
#include "power/battery.hpp"

#include <algorithm>

namespace pixelrig::plant {

BatteryConfig load_battery_config(const ConfigNode& mission) {
  const ConfigNode b = mission.child("power").child("battery");
  BatteryConfig c;
  c.capacity_j = 3600.0 * b.number("capacity_wh", Range::positive(1e4));
  c.initial_state_of_charge = b.number("initial_state_of_charge", Range::closed(0.0, 1.0));
  c.max_charge_w = b.number("max_charge_w", Range::non_negative(1e4));
  c.max_discharge_w = b.number("max_discharge_w", Range::non_negative(1e4));
  c.charge_efficiency = b.number("charge_efficiency", Range::positive(1.0));
  c.discharge_efficiency = b.number("discharge_efficiency", Range::positive(1.0));
  c.base_load_w = b.number("base_load_w", Range::non_negative(1e4));
  c.bus_voltage_v = b.number("bus_voltage_v", Range::positive(60.0));
  c.status_rate_hz = b.number("status_rate_hz", Range::positive(100.0));
  // BatteryStatus carries +-1600 W.
  if (c.max_charge_w > 1600.0) b.fail("max_charge_w", "exceeds BatteryStatus' 1600 W");
  if (c.max_discharge_w > 1600.0) b.fail("max_discharge_w", "exceeds BatteryStatus' 1600 W");
  return c;
}

Battery::Battery(const BatteryConfig& config)
    : config_(config), energy_j_(config.initial_state_of_charge * config.capacity_j) {}

double Battery::available_w(double array_w, double dt_s) const {
  const double from_store =
      std::min(config_.max_discharge_w, energy_j_ * config_.discharge_efficiency / dt_s);
  return std::max(0.0, array_w - config_.base_load_w + from_store);
}

void Battery::step(double array_w, double load_w, double dt_s) {
  // Each branch books the limited case separately, so that a step the store covers in
  // full leaves exactly nothing unmet or shunted (no rounding residue to judge).
  const double net_w = array_w - config_.base_load_w - load_w;
  if (net_w >= 0.0) {
    const double in_w = std::min(net_w, config_.max_charge_w);
    const double room_j = config_.capacity_j - energy_j_;
    double stored_j = in_w * config_.charge_efficiency * dt_s;
    if (stored_j <= room_j) {
      shunted_j_ += (net_w - in_w) * dt_s;
    } else {
      stored_j = room_j;
      shunted_j_ += net_w * dt_s - room_j / config_.charge_efficiency;
    }
    energy_j_ += stored_j;
    power_w_ = stored_j / dt_s;
    return;
  }
  const double deficit_w = -net_w;
  const double wanted_w = std::min(deficit_w, config_.max_discharge_w);
  double drawn_j = wanted_w * dt_s / config_.discharge_efficiency;
  if (drawn_j <= energy_j_) {
    unmet_j_ += (deficit_w - wanted_w) * dt_s;
  } else {
    drawn_j = energy_j_;
    unmet_j_ += deficit_w * dt_s - drawn_j * config_.discharge_efficiency;
  }
  energy_j_ -= drawn_j;
  power_w_ = -drawn_j / dt_s;
}

}  // namespace pixelrig::plant
