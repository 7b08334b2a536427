// plant: the simulated spacecraft of one scenario -- the dynamics and environment
// (propagator/), the mission's sensors (sensors/) and actuators (actuators/) and the
// scenario's faults -- stepped by its driver, the sim_bridge node (over CAN) or the
// standalone plant_run (in process). Both drive it the same way, once per step k:
//
//   PlantRecord r = plant.record();         // truth at t_k (for /plant/state, CSV)
//   SensorReadings s = plant.sample_sensors();  // what the sensors report at t_k
//   ... the flight software answers with commands, applied at t_k:
//   plant.vat()->command(...); plant.hall()->command(...); ...
//   plant.advance();                        // actuators fire over [t_k, t_k+1), integrate
//
// Faults act inside: a sensor fault changes what sample_sensors() reports while it is
// active; a pixel failure kills its pixel when its start is reached (for good); a
// thruster failure silences the Hall thruster while active.
// Power: a mission with `power.battery` has its DuPS fed from the bus (array + battery,
// power/battery.hpp); a step in which the bus cannot give what the firings command runs
// every pixel at the fraction it can. Without it (Cube-de-ALPS, POGSat) nothing limits the
// actuators' power here: their flight software's gating is what the rig tests. bus_garbage is the node's
// (bus_garbage_frames()). Randomness: every model owns a stream seeded from the scenario
// seed and its name, so the same scenario and seed give bit-identical runs.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "actuators/dups_grid.hpp"
#include "actuators/hall_thruster.hpp"
#include "actuators/magnetorquer.hpp"
#include "actuators/vat_grid.hpp"
#include "plant/random_stream.hpp"
#include "plant/scenario.hpp"
#include "power/battery.hpp"
#include "propagator/propagator.hpp"
#include "sensors/sensor_suite.hpp"

namespace pixelrig::plant {

//! The truth of one step, as /plant/state and the CSV time series carry it.
struct PlantRecord {
  std::uint64_t step = 0;
  double time_s = 0.0;                       //!< [s] since the epoch
  TruthState truth;
  double altitude_m = 0.0;                   //!< [m] geodetic
  double shadow_fraction = 1.0;              //!< sigma
  Eigen::Vector3d sun_direction_body = Eigen::Vector3d::UnitX();
  Eigen::Vector3d field_eci_t = Eigen::Vector3d::Zero();
  Eigen::Vector3d field_body_t = Eigen::Vector3d::Zero();  //!< the cage's target
  double solar_array_power_w = 0.0;          //!< Eq. 3, noiseless (0 without an array)
  double propellant_remaining_kg = 0.0;      //!< the mission's main propellant
  //! Battery (0 without one): energy stored, E / capacity, power into it over the last step.
  double battery_energy_j = 0.0;
  double battery_state_of_charge = 0.0;
  double battery_power_w = 0.0;
  //! The last step's actuator output, [t_k-1, t_k) (zero at step 0):
  Eigen::Vector3d thrust_body_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d actuator_torque_body_n_m = Eigen::Vector3d::Zero();
  bool thruster_firing = false;
  //! Every external torque at t_k with the last step's actuators [N m]: aerodynamic, SRP,
  //! gravity gradient, magnetic (m x B) and actuator.
  Eigen::Vector3d torque_body_n_m = Eigen::Vector3d::Zero();
};

//! What the run has done so far, summed over its steps from the truth (not from anything
//! fsw reports): the campaign runner's pass criteria are checks over these and the truth.
//! Each step's contribution is taken at its start t_k with the output over [t_k, t_k+1).
struct RunTotals {
  double firing_time_s = 0.0;             //!< [s] steps in which any thruster produced thrust
  double impulse_n_s = 0.0;               //!< [N s] integral of |F_thrust| dt
  double impulse_along_track_n_s = 0.0;   //!< [N s] integral of F_thrust . v_hat (inertial v); < 0 brakes
  double propellant_used_kg = 0.0;        //!< [kg] integral of the actuators' mass flow
  double drag_impulse_n_s = 0.0;          //!< [N s] integral of |F_drag| dt
  double abs_omega_change_rad_s = 0.0;    //!< [rad/s] sum of |omega_k+1 - omega_k| (integral of |omega dot| dt)
  //! Cube-de-ALPS: firing time of a face whose cup's noiseless SN was below SN_firing
  //! (outside the thrusting cone; noise on the cup lets the criterion fire at its edge),
  //! and below 1 (the cup's true signal under its own noise: far outside the cone).
  double firing_outside_cone_s = 0.0;
  double firing_far_outside_cone_s = 0.0;
  //! Firing time while the array was not in full sun (sigma < 1): POGSat's gate.
  double firing_not_full_sun_s = 0.0;
  //! Time the DuPS got less power than its firings commanded (the bus was short).
  double dups_power_limited_s = 0.0;
  //! [J] load energy the battery could not give (a brown-out; 0 without a battery).
  double power_unmet_j = 0.0;
};

//! Counts for the run's final summary.
//! An error_frames fault's frames of one step.
struct BusErrorBurst {
  BusError error = BusError::protocol;
  std::size_t frames = 0;
};

struct PlantCounters {
  std::uint64_t dups_rejected_unknown_pixel = 0;
  std::uint64_t dups_rejected_power = 0;
  std::uint64_t dups_rejected_no_slot = 0;
  std::uint64_t pixel_failures_injected = 0;
};

class Plant {
 public:
  //! Reads the scenario's mission file (dynamics, environment, sensors, actuators) and
  //! starts at t = 0. ConfigError / PlantConfigError name the file and the field.
  explicit Plant(const Scenario& scenario, const std::string& data_dir = default_data_dir());
  //! Same with the dynamics configured by the caller (tests, Monte Carlo drivers that
  //! perturb the dynamics), the scenario's epoch, orbit, attitude and step applied over it
  //! (with_scenario); sensors and actuators still come from the mission file.
  Plant(const Scenario& scenario, const PlantConfig& dynamics);

  const Scenario& scenario() const { return scenario_; }
  const std::string& mission() const { return scenario_.mission; }
  std::uint64_t step_index() const { return step_; }
  double time_s() const { return propagator_.state().time_s; }
  double step_s() const { return scenario_.step_s; }
  //! [s] times given in the scenario (faults, commands) match a step within this.
  double time_slack_s() const { return 1e-3 * scenario_.step_s; }
  //! Duration reached, or below the scenario's stop altitude.
  bool finished() const;
  //! "duration" or "stop altitude"; "" while running.
  std::string finish_reason() const;

  const TruthState& truth() const { return propagator_.state(); }
  const EnvironmentSample& environment() const { return propagator_.environment(); }
  const Propagator& propagator() const { return propagator_; }

  //! The sensors at t_k, with the faults active at t_k. Once per step, before advance().
  SensorReadings sample_sensors();
  //! The truth at t_k.
  PlantRecord record() const;

  // The mission's actuators; nullptr where the mission has none. Commands given between
  // sample_sensors() and advance() act from t_k.
  VatGrid* vat() { return vat_.get(); }
  DupsGrid* dups() { return dups_.get(); }
  HallThruster* hall() { return hall_.get(); }
  Magnetorquer* magnetorquer() { return magnetorquer_.get(); }
  const VatGrid* vat() const { return vat_.get(); }
  const DupsGrid* dups() const { return dups_.get(); }
  const HallThruster* hall() const { return hall_.get(); }
  const Magnetorquer* magnetorquer() const { return magnetorquer_.get(); }
  //! The battery; nullptr where the mission has none.
  const Battery* battery() const { return battery_.get(); }
  //! DuPS commands through here are counted when rejected.
  DupsCommandResult command_dups(std::size_t pixel, double power_w, double duration_s);

  //! Fires the actuators over [t_k, t_k + dt) and integrates to t_k+1.
  void advance();

  const ActuatorOutput& last_actuator_output() const { return last_output_; }
  const SensorSuite& sensors() const { return sensors_; }
  const PlantCounters& counters() const { return counters_; }
  const RunTotals& totals() const { return totals_; }
  //! SN_firing that defines the truth's thrusting cone (the mission's faraday_cup.sn_firing).
  double cone_sn_firing() const { return cone_sn_firing_; }
  //! Malformed frames the node puts on the bus at t_k (sum of active bus_garbage faults).
  std::size_t bus_garbage_frames() const;
  //! Error frames the node puts on the bus at t_k (one entry per active error_frames fault).
  std::vector<BusErrorBurst> bus_error_frames() const;
  //! What the node sends after step k's tick (an active step_tick fault), if anything.
  std::optional<TickFault> tick_fault() const;

 private:
  void apply_actuator_faults();
  void add_to_totals(const ActuatorOutput& out, double dt_s);

  Scenario scenario_;
  Propagator propagator_;
  SensorSuite sensors_;
  std::unique_ptr<VatGrid> vat_;
  std::unique_ptr<DupsGrid> dups_;
  std::unique_ptr<HallThruster> hall_;
  std::unique_ptr<Magnetorquer> magnetorquer_;
  std::unique_ptr<Battery> battery_;
  std::vector<FaultSpec> faults_;           //!< random pixels resolved
  std::vector<bool> fault_applied_;
  RandomStream loss_stream_;                //!< frame_loss draws, seeded "frame_loss"
  std::uint64_t step_ = 0;
  ActuatorOutput last_output_;
  PlantCounters counters_;
  RunTotals totals_;
  double cone_sn_firing_ = 0.0;
};

//! The plant's dynamics configuration for a scenario: the mission file's, with the
//! scenario's epoch, initial orbit and attitude and step in their place.
PlantConfig plant_config_for(const Scenario& scenario, const std::string& data_dir);
//! c with what the scenario sets instead: epoch, initial orbit, initial attitude, step.
PlantConfig with_scenario(PlantConfig c, const Scenario& scenario);

}  // namespace pixelrig::plant
