// The docs/physics.md section 2 platform figures, restated for the tests so that they also run
// where the mission YAML cannot be read (the aarch64 flight-only build has no yaml-cpp).
// pixel_scheduler_mission_test checks that config/missions/hexsat.yaml holds the same.
#pragma once

#include "pixel_scheduler.hpp"

namespace pixelrig::pixel_scheduler::test_support {

inline SpacecraftConfig physics_md_spacecraft(double side_length_m) {
  SpacecraftConfig sc{};
  sc.side_length_m = side_length_m;
  sc.thickness_m = 0.025;                   // t = 2.5 cm
  sc.plate_density_kg_m3 = 407.44;          // rho
  sc.solar_array_efficiency = 0.15;         // eta
  sc.solar_flux_w_m2 = 1400.0;              // S
  sc.pixel_mass_kg = 0.912e-6;              // m_pixel = 0.912 mg
  sc.pixel_radius_m = 4.5e-3;               // R_pixel = 4.5 mm
  sc.thrust_to_power_n_w = 11.65e-6;        // T_p = 11.65 uN/W
  sc.mass_flow_per_power_kg_s_w = 1.4e-9;   // mdot_f = 1.4 ug/s at 1 W
  return sc;
}

//! A scheduler configuration whose limits stay out of the way unless a test sets them.
inline SchedulerConfig unconstrained_config(double side_length_m) {
  SchedulerConfig c{};
  c.spacecraft = physics_md_spacecraft(side_length_m);
  c.max_simultaneous_pixels = kMaxFirings;
  c.pixel_power_max_w = 1e4;
  c.in_plane_mode = InPlaneMode::kTwoSideExact;
  c.delivery_tolerance = 1e-9;
  c.in_plane_force_slack_n = 0.0;
  return c;
}

}  // namespace pixelrig::pixel_scheduler::test_support
