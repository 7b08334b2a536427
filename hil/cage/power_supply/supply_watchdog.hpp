// supply_watchdog: a bench supply's protection against losing its controller, the I/O
// watchdog of lab supplies (Keysight's OUTPut:PROTection:WDOG, for one): no command within
// delay_s trips it. Tripped, the supply ramps its current set-point to zero at
// ramp_a_per_s, then opens its output. A ramp, not an open circuit at once: a coil pair is
// an inductor, and opening it at full current puts its stored energy into an arc across the
// output relay. The trip is latched: only an explicit output-on clears it, so a controller
// that comes back finds the supply safe and must decide to drive it again.
// Pure logic, time passed in (seconds on any monotonic clock): the instrument calls it from
// its own clock, the tests from theirs.
#pragma once

#include <cstdint>

namespace pixelrig::cage {

struct SupplyWatchdogSettings {
  bool enabled = false;
  double delay_s = 0.5;        //!< [s] silence that trips it
  double ramp_a_per_s = 2.0;   //!< [A/s] set-point ramp to zero once tripped
};

class SupplyWatchdog {
 public:
  explicit SupplyWatchdog(const SupplyWatchdogSettings& settings = {}) noexcept : settings_(settings) {}

  // False (and nothing changed) for a delay or ramp that is not finite and positive.
  bool configure(const SupplyWatchdogSettings& settings) noexcept;
  const SupplyWatchdogSettings& settings() const noexcept { return settings_; }

  void on_command(double now_s) noexcept;    // any command received: the controller is there
  void on_output_on(double now_s) noexcept;  // the controller turns the output on: clears a trip

  // What the supply does at now_s with current set-point magnitude current_a [A]: that
  // set-point while it is not tripped; once tripped, the ramp from the set-point it had then.
  struct Action {
    double current_a = 0.0;      //!< [A] set-point magnitude to apply
    bool open_output = false;    //!< the ramp has reached zero: open the output
    bool tripped_now = false;    //!< this call tripped it
  };
  Action update(double now_s, double current_a) noexcept;

  bool tripped() const noexcept { return tripped_; }
  std::uint32_t trips() const noexcept { return trips_; }   //!< since start
  double tripped_at_s() const noexcept { return tripped_at_s_; }

 private:
  SupplyWatchdogSettings settings_;
  bool heard_ = false;           //!< a command came since start or the last trip
  double last_command_s_ = 0.0;
  bool tripped_ = false;
  double tripped_at_s_ = 0.0;
  double ramp_from_a_ = 0.0;     //!< [A] set-point magnitude at the trip
  std::uint32_t trips_ = 0;
};

}  // namespace pixelrig::cage
