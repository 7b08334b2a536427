// config: loads config/cage/cage.yaml (units in the keys) into the parameters of the
// model, the loop and the calibration plan, range-checking every field: an error names
// the field and its allowed range.
#pragma once

#include <string>

#include "cage_loop.hpp"
#include "cage_model.hpp"
#include "calibration.hpp"
#include "supply_watchdog.hpp"

namespace pixelrig::cage {

struct CageNodeParameters {
  std::string can_interface = "vcan0";
  double magnetometer_frame_hz = 10.0;  //!< [Hz]
  double status_hz = 50.0;              //!< [Hz]
};

// The lab as a process of its own (bench/cage_bench.hpp, backend:=bench): the controller
// runs over SCPI at rate_hz, since a loop over instruments' sockets costs round trips a
// period (lab loops over SCPI run at 10-100 Hz, not the model backend's 1 kHz); each supply's
// I/O watchdog is armed with watchdog.
struct CageBenchParameters {
  double rate_hz = 100.0;  //!< [Hz]
  SupplyWatchdogSettings watchdog{true, 0.5, 2.0};
};

struct CageConfig {
  CageModelParameters model{};
  CageLoopParameters loop{};
  CalibrationPlan calibration{};
  CageNodeParameters node{};
  CageBenchParameters bench{};
};

bool load_cage_config(const std::string& path, CageConfig& config, std::string& error);

}  // namespace pixelrig::cage
