// bench: the cage's lab as a process of its own (the cage_bench program, node/), so that it
// outlives its controller as a lab's hardware outlives cage_node: killing cage_node leaves
// the supplies, the coils and the magnetometer where they are, and the supplies' own I/O
// watchdog (power_supply/supply_watchdog.hpp) is what makes them safe.
//
// The cage model (model/) behind three simulated SCPI supplies (scpi/simulated_instrument),
// each with its watchdog armed as the lab sets it up, and a fourth instrument, the bench:
//   MEAS:FIELD?     the magnetometer's latest reading, "x,y,z" [T]
//   SIM:ADV <s>     the physics advance s seconds (0 < s <= 1): with the stepped clock only
//                   the controller advances them, a control period at a time with the
//                   plant's steps, so that a run stays deterministic
//   SIM:TIME?       the model's time [s]
//   *IDN?, SYST:ERR? (errors as SCPI's -113 undefined header, -221 settings conflict,
//                   -222 data out of range, -224 illegal parameter value)
// With the realtime clock the bench advances the physics by the monotonic clock itself, at
// every millisecond poll, and refuses SIM:ADV (-221).
// Ports: base .. base + 2 the x, y and z supplies, base + 3 the bench; consecutive, so that a
// controller needs one number (cage_node's ~bench_port).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "cage_model.hpp"
#include "line_server.hpp"
#include "simulated_instrument.hpp"
#include "supply_watchdog.hpp"

namespace pixelrig::cage {

class CageBench {
 public:
  enum class Clock { stepped, realtime };
  CageBench(const CageModelParameters& model, const SupplyWatchdogSettings& watchdog, Clock clock);
  ~CageBench() { stop(); }
  CageBench(const CageBench&) = delete;
  CageBench& operator=(const CageBench&) = delete;

  // Serves on base_port .. base_port + 3 (0: any four free consecutive ports). False with
  // error when the ports cannot be had or the watchdog settings are refused.
  bool start(std::uint16_t base_port, std::string& error);
  void stop();
  std::uint16_t base_port() const noexcept { return supplies_[0]->port(); }
  std::uint16_t bench_port() const noexcept { return bench_.port(); }
  // One line per thing a supply's watchdog did, "supply x: ...", on that supply's thread.
  void set_log(const std::function<void(const std::string&)>& log);

  // The bench instrument's parser: one line -> the reply ("" when nothing is answered).
  std::string handle(const std::string& line);
  SimulatedScpiSupply& supply(int axis) { return *supplies_[static_cast<std::size_t>(axis)]; }
  double time_s();

 private:
  void advance_realtime();
  CageModel model_;
  std::mutex mutex_;  // the model: the four serving threads share it
  Clock clock_;
  SupplyWatchdogSettings watchdog_;
  std::array<std::unique_ptr<SimulatedScpiSupply>, 3> supplies_;
  std::deque<std::string> errors_;  // the bench instrument's, guarded by mutex_
  double last_wall_s_ = -1.0;       // realtime clock: the monotonic time last advanced to
  ScpiLineServer bench_;            // last: its thread stops before what it serves goes
};

}  // namespace pixelrig::cage
