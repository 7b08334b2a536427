#include "supply_watchdog.hpp"

#include <algorithm>
#include <cmath>

namespace pixelrig::cage {

bool SupplyWatchdog::configure(const SupplyWatchdogSettings& settings) noexcept {
  if (!(std::isfinite(settings.delay_s) && settings.delay_s > 0.0) ||
      !(std::isfinite(settings.ramp_a_per_s) && settings.ramp_a_per_s > 0.0)) {
    return false;
  }
  settings_ = settings;
  return true;
}

void SupplyWatchdog::on_command(double now_s) noexcept {
  heard_ = true;
  last_command_s_ = now_s;
}

void SupplyWatchdog::on_output_on(double now_s) noexcept {
  on_command(now_s);
  tripped_ = false;
}

SupplyWatchdog::Action SupplyWatchdog::update(double now_s, double current_a) noexcept {
  Action a;
  a.current_a = current_a;
  // Only a supply that has had a controller can lose it: one never commanded since start
  // (or since its trip) has nothing to protect against and stays as it is.
  if (settings_.enabled && heard_ && !tripped_ && now_s - last_command_s_ > settings_.delay_s) {
    tripped_ = true;
    heard_ = false;
    tripped_at_s_ = now_s;
    ramp_from_a_ = std::fabs(current_a);
    ++trips_;
    a.tripped_now = true;
  }
  if (tripped_) {
    // From the set-point at the trip, whatever is commanded meanwhile: only output-on ends it.
    a.current_a = std::max(0.0, ramp_from_a_ - settings_.ramp_a_per_s * std::max(0.0, now_s - tripped_at_s_));
    a.open_output = a.current_a == 0.0;
  }
  return a;
}

}  // namespace pixelrig::cage
