// dups_grid: the HexSat's distributed micro-propulsion system (DuPS) as the plant fires it
// (docs/physics.md section 2, Platform).
//
// Pixels: the flight side's table (pixel_scheduler's PixelTable, built from the same
// `spacecraft:` figures), so a pixel index means the same pixel, position and thrust
// direction to fsw and to the plant.
//
// A DupsFireCommand fires pixel i at power P for d seconds from the step it is applied in
// (a new command for a firing pixel replaces it; P = 0 or d = 0 stops it):
//   thrust   T = T_p P along the pixel's thrust direction, at the pixel's position
//   flow     mdot = mdot_f P  (mdot_f: the mass flow at 1 W, linear in P)
//   burn     a full pixel lasts m_pixel / (P mdot_f) s; a pixel stops when its fuel is
//            gone (spent); pixels are re-ignitable until then.
// The step's output is the mean force and torque (fired time / dt of the thrust).
// Power: the grid draws the commanded power of its firing pixels (demand_w) from the bus;
// when the bus gives only a fraction of it (a mission with a battery: power/battery.hpp),
// every firing pixel runs at that fraction of its power, so its thrust and flow scale
// alike (both linear in P).
// A failed pixel (scenario fault) accepts commands but produces nothing.
// Truth for the propellant criteria (docs/physics.md section 2, "Propellant endurance"):
// the edge pixels' impulse left, J = T_p m / mdot_f of their fuel whatever the power, and
// the impulse their firings could at best have given along the flight direction: each
// burn's J at max(0, cos) of its thrust direction to the flight direction when it fired.
// Rejected commands (counted by the caller): unknown pixel, power above the pixel's
// limit, more simultaneous firings than the hardware's slots.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "actuators/actuator_output.hpp"
#include "plant/config_node.hpp"
#include "pixel_layout.hpp"

namespace pixelrig::plant {

struct DupsGridConfig {
  pixel_scheduler::SpacecraftConfig spacecraft{};
  double max_pixel_power_w = 0.0;           //!< [W] a command above is rejected
  std::size_t max_simultaneous_pixels = 32;  //!< the hardware's slots (DupsFireCommand.slot)
  std::size_t rotating_status_per_step = 1;  //!< DupsStatus frames beyond the fired pixels'
};

//! `spacecraft:` (the platform figures, as pixel_scheduler reads them) and
//! `actuators.dups_grid:` (the plant's own figures).
DupsGridConfig load_dups_grid_config(const ConfigNode& mission);

enum class DupsCommandResult : std::uint8_t { accepted, unknown_pixel, power_too_high, no_free_slot };

class DupsGrid {
 public:
  enum class Health : std::uint8_t { ok = 0, spent = 1, failed = 2 };  // DupsStatus.health

  explicit DupsGrid(const DupsGridConfig& config);

  DupsCommandResult command(std::size_t pixel, double power_w, double duration_s, double now_s);
  //! [W] mean electrical power the firings would draw over [t_s, t_s + dt_s) at full power.
  double demand_w(double t_s, double dt_s) const;
  //! Fires over [t_s, t_s + dt_s), every pixel at power_fraction (in [0, 1]) of its command;
  //! flight_direction_b (unit, body frame; zero: none) weighs the edge burns' impulse.
  ActuatorOutput step(double t_s, double dt_s, double power_fraction = 1.0,
                      const Eigen::Vector3d& flight_direction_b = Eigen::Vector3d::Zero());
  void fail_pixel(std::size_t pixel);

  std::size_t size() const { return table_->size(); }
  const pixel_scheduler::PixelTable& table() const { return *table_; }
  double pixel_fuel_kg(std::size_t pixel) const { return table_->pixel(pixel).fuel_kg; }
  Health health(std::size_t pixel) const;
  bool firing(std::size_t pixel) const;
  std::size_t pixels_spent() const;
  std::size_t pixels_failed() const;
  double fuel_remaining_kg() const;
  //! [N s] T_p / mdot_f x the fuel of the edge pixels that can still fire.
  double edge_impulse_left_n_s() const;
  //! [N s] the edge burns so far, each at max(0, thrust direction . flight direction).
  double edge_impulse_at_cosine_n_s() const { return edge_impulse_at_cosine_n_s_; }
  //! [s] how long pixel i burns at power_w from full: m_pixel / (P mdot_f).
  double full_burn_time_s(double power_w) const;
  //! Pixels that fired in the last step, in command order.
  const std::vector<std::uint16_t>& fired_last_step() const { return fired_last_step_; }
  const DupsGridConfig& config() const { return config_; }

 private:
  struct Firing {
    std::uint16_t pixel;
    double power_w;
    double until_s;
  };

  //! The table's own line kind: an edge half-side (in-plane thrust), not a facesheet.
  bool edge_pixel(std::size_t pixel) const;
  //! [s] how long f fires within [t_s, t_s + dt_s) at power_fraction of its power (0: not).
  double fire_time_s(const Firing& f, double t_s, double dt_s, double power_fraction) const;

  DupsGridConfig config_;
  std::unique_ptr<pixel_scheduler::PixelTable> table_;  // ~160 kB: on the heap
  std::vector<Firing> active_;
  std::vector<std::uint16_t> fired_last_step_;
  double edge_impulse_at_cosine_n_s_ = 0.0;
};

}  // namespace pixelrig::plant
