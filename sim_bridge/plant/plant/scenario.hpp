// scenario: one run of the plant, from a scenario file (config/scenarios/*.yaml): which
// mission, from which orbit and attitude at which epoch, for how long, at which step, with
// which seed, with the cage in or out of the loop, which faults to inject when, and (for
// standalone runs) which flight algorithms close the loop. The file's `criteria:` section
// (pass criteria, judged by the campaign runner) is kept but not read here.
//
//   name: cubedealps_tumbling
//   mission: cubedealps              # config/missions/cubedealps.yaml
//   epoch_utc: "2014-12-01T00:00:00Z"
//   duration_s: 600.0
//   step_s: 0.1
//   seed: 1
//   initial_orbit: {altitude_km: 617, inclination_deg: 97.8, ...}     # optional
//   initial_attitude: {q_ib_wxyz: [1, 0, 0, 0], rate_deg_s: 30, rate_axis_body: [1, 1, 1]}
//   loop: {cage: false}
//   standalone: {controller: cubedealps_vat, fire_duration_s: 0.5}
//   output: {interval_s: 1.0}
//   faults: [{type: sensor_stuck, target: gyro, start_s: 100, duration_s: 20}, ...]
//   commands: [{time_s: 10, hall_thruster: {enable: true, power_w: 100, burn_duration_s: 60}}]
//   criteria: {...}
// See config/scenarios/README.md for every key. Start-up only (yaml-cpp, heap, exceptions).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "plant/config_node.hpp"

namespace pixelrig::plant {

enum class FaultType : std::uint8_t {
  sensor_stuck,      //!< target: a sensor; it repeats its last reading (counter frozen)
  sensor_dropout,    //!< target: a sensor; it sends nothing
  noise_burst,       //!< target: a sensor; its noise times noise_scale
  pixel_failure,     //!< target: vat_grid (face, pixel) or dups_grid (pixel): dead for good
  thruster_failure,  //!< target: hall_thruster: no thrust while active
  bus_garbage,       //!< target: bus; the node sends frames_per_step malformed frames
  frame_loss,        //!< target: a sensor; each of its frames is lost with `probability`
  error_frames,      //!< target: bus; the node sends frames_per_step error frames of class `error`
  step_tick,         //!< target: bus; after each step's tick, that tick again (`tick`: duplicate)
                     //!< or the step before's (stale), as a bus that repeats or reorders
};
//! The CAN error class an error_frames fault sends (the controller's report a receiver sees).
enum class BusError : std::uint8_t { protocol, controller, bus_off };
//! What a step_tick fault sends after the step's own tick.
enum class TickFault : std::uint8_t { duplicate, stale };
const char* fault_type_name(FaultType type);

struct FaultSpec {
  FaultType type = FaultType::sensor_stuck;
  std::string target;
  double start_s = 0.0;                                        //!< [s]
  double end_s = std::numeric_limits<double>::infinity();      //!< [s] start + duration
  double noise_scale = 10.0;                                   //!< noise_burst
  std::size_t face = 0;                                        //!< pixel_failure, vat_grid
  std::optional<std::size_t> pixel;                            //!< nullopt: a random one
  std::size_t frames_per_step = 20;                            //!< bus_garbage
  double probability = 0.0;                                    //!< frame_loss, (0, 1]
  BusError bus_error = BusError::protocol;                     //!< error_frames
  TickFault tick = TickFault::duplicate;                       //!< step_tick
  //! Active at t_s; slack_s absorbs the rounding of accumulated step times (the plant
  //! passes 1e-3 of a step, so a fault starts exactly at the step its start_s names).
  bool active_at(double t_s, double slack_s = 0.0) const {
    return t_s + slack_s >= start_s && t_s + slack_s < end_s;
  }
};

//! A command the standalone simulator gives the plant at a time, as fsw would.
struct ScriptedCommand {
  enum class Kind : std::uint8_t { vat_grid, dups_grid, hall_thruster, magnetorquer };
  Kind kind = Kind::vat_grid;
  double time_s = 0.0;
  std::array<std::uint8_t, 2> quadrant{4, 4};  //!< vat_grid (4 = off)
  double duration_s = 0.0;  //!< vat_grid fire_duration_s, dups_grid duration_s, hall burn
  std::size_t pixel = 0;    //!< dups_grid
  double power_w = 0.0;     //!< dups_grid, hall_thruster
  bool enable = false;      //!< hall_thruster
  Eigen::Vector3d dipole_am2 = Eigen::Vector3d::Zero();  //!< magnetorquer
};

struct ScenarioOrbit {
  double altitude_km = 0.0;
  double eccentricity = 0.0;
  double inclination_deg = 0.0;
  double raan_deg = 0.0;
  double argument_of_perigee_deg = 0.0;
  double true_anomaly_deg = 0.0;
};

struct ScenarioAttitude {
  Eigen::Quaterniond q_ib = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_body_rad_s = Eigen::Vector3d::Zero();
};

struct Scenario {
  std::string file;          //!< where it was read from ("" if built in code)
  std::string name;
  std::string mission;       //!< cubedealps | hexsat | pogsat
  std::string mission_file;  //!< resolved path of the mission file
  std::optional<std::string> epoch_utc;  //!< overrides the mission's orbit.epoch_utc
  double duration_s = 0.0;
  double step_s = 0.1;
  std::uint64_t seed = 0;
  std::optional<double> stop_altitude_km;  //!< the run ends below it (re-entry)
  std::optional<ScenarioOrbit> initial_orbit;        //!< overrides the mission's orbit
  std::optional<ScenarioAttitude> initial_attitude;  //!< overrides initial_attitude
  bool cage_in_loop = false;
  std::string controller = "none";  //!< standalone: none | cubedealps_vat
  double controller_fire_duration_s = 0.5;  //!< cubedealps_vat: the VatCommand dead-man
  double output_interval_s = 1.0;   //!< standalone CSV rows
  std::vector<FaultSpec> faults;
  std::vector<ScriptedCommand> commands;
  YAML::Node criteria;  //!< untouched: the campaign runner's

  std::uint64_t step_count() const;  //!< steps of step_s in duration_s (rounded)
};

//! Reads and validates a scenario file; ConfigError names the file and the field. The
//! mission file is `mission_file:` (relative to the scenario) if given, else
//! <scenario dir>/../missions/<mission>.yaml.
Scenario load_scenario_file(const std::string& path);
//! Same, from a parsed node; relative paths resolve against base_dir.
Scenario load_scenario(const ConfigNode& root, const std::string& base_dir);

}  // namespace pixelrig::plant
