// hexsat_attitude: the HexSat's attitude module (docs/physics.md section 2, Operating modes).
//   attitude_reference.hpp  Nadir pointing (Eqs. 19-23) and active ground tracking
//                           (Eqs. 24-30): profiles and the references the controller tracks
//   attitude_controller.hpp feed-forward + quaternion PD, saturated to Eqs. 16-17
//   rate_filter.hpp         the gyro's low-pass before the controller's damping
//   operation_energy.hpp    E_op, the AGT budget and cycle count (Eqs. 34-35, 38), analysis
//   rigid_body.hpp          mass and inertia (Eq. 2)
// This header adds the module's configuration, as the mission YAML's `spacecraft:`,
// `earth:` and `hexsat_attitude:` sections give it (hexsat_attitude_config loads it).
// Quaternions follow frames/quaternion.hpp. OS-free, no heap.
#pragma once

#include <cstddef>

#include "attitude_controller.hpp"
#include "attitude_reference.hpp"
#include "operation_energy.hpp"
#include "rate_filter.hpp"
#include "pixel_layout.hpp"
#include "rigid_body.hpp"

namespace pixelrig::hexsat_attitude {

struct HexsatAttitudeConfig {
  pixel_scheduler::SpacecraftConfig spacecraft;  //!< platform figures (docs/physics.md section 2)
  OrbitConfig orbit;
  ControllerConfig controller;
  double rate_filter_time_constant_s;     //!< [s] the gyro's low-pass before the PD (rate_filter.hpp)
  double tracking_half_window_rad;        //!< [rad] AGT window half-width (2 deg)
  double duty_cycle;                      //!< [-] zeta of n_cycles
  std::size_t energy_integration_steps;   //!< [-] Simpson intervals of E_op integrals
};

}  // namespace pixelrig::hexsat_attitude
