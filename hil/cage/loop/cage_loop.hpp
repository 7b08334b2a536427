// loop: one control period of the cage, ROS-free: backend (model or lab supplies) ->
// magnetometer -> safety -> controller -> safety.enforce() -> backend. cage_node calls
// step() at 1 kHz (real time) or sub-steps per plant step (stepped); tests and the
// benchmark call it directly.
//
// States: estimating_ambient (coils off, averaging the magnetometer for
// ambient_estimate_s; the result seeds the controller), waiting_for_target (coils off
// until the first target), running. The stale-target rule is armed by the first target.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

#include "field_controller.hpp"
#include "safety.hpp"

namespace pixelrig::cage {

// What the loop drives: the cage model or lab supplies (+ a magnetometer).
class CageBackend {
 public:
  virtual ~CageBackend() = default;
  // Sends one supply its signed current set-point, compliance voltage and output state.
  // False: the supply did not answer.
  virtual bool apply(int axis, double current_a, double voltage_limit_v, bool output_on) = 0;
  // Reads back a supply's coil current; false: no answer.
  virtual bool measure_current(int axis, double& current_a) = 0;
  virtual Eigen::Vector3d magnetometer_t() = 0;
  virtual Eigen::Vector3d coil_voltages_v() { return Eigen::Vector3d::Constant(NAN); }
  // A temperature sensor's reading per pair, NaN where there is none (safety's model is used).
  virtual Eigen::Vector3d coil_temperatures_c() { return Eigen::Vector3d::Constant(NAN); }
  // Simulated time passes (model backends); lab hardware: nothing to do.
  virtual void advance(double /*dt_s*/) {}
};

struct CageLoopParameters {
  FieldControllerParameters controller{};
  SafetyParameters safety{};
  double ambient_estimate_s = 0.2;  //!< [s] coils off at start-up, magnetometer averaged
};

enum class LoopState : std::uint8_t { estimating_ambient, waiting_for_target, running };

struct CageLoopStatus {
  LoopState state = LoopState::estimating_ambient;
  Eigen::Vector3d target_t = Eigen::Vector3d::Zero();
  Eigen::Vector3d measured_t = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_t = Eigen::Vector3d::Zero();        //!< measured - target
  Eigen::Vector3d command_a = Eigen::Vector3d::Zero();      //!< what was sent
  Eigen::Vector3d current_a = Eigen::Vector3d::Zero();      //!< measured
  Eigen::Vector3d voltage_v = Eigen::Vector3d::Zero();
  Eigen::Vector3d temperature_c = Eigen::Vector3d::Zero();
  Eigen::Vector3d ambient_estimate_t = Eigen::Vector3d::Zero();
  bool outputs_on = false;
  Health health = Health::ok;
  std::uint32_t faults = 0;
  std::string fault_text;
};

class CageLoop {
 public:
  CageLoop(const CageLoopParameters& p, const Eigen::Matrix3d& gain_t_per_a, CageBackend& backend);
  void start(double now_s);
  // False, and not taken, when a component is not finite: a NaN would poison the
  // controller's integrator. A sender of nothing else trips the stale-target rule.
  bool set_target(const Eigen::Vector3d& target_t, double now_s);
  // One control period ending at now_s: controls, then lets the backend's time pass by
  // the control period.
  void step(double now_s);
  // Sends the last command again, as it is (safety's limits applied), with no control
  // update and no time passing: a keep-alive for supplies with an I/O watchdog while the
  // loop has no period to run (stepped mode while the plant waits between steps).
  void hold(double now_s);
  void clear_faults(double now_s);
  // Latches a fault and drives the outputs to zero at once.
  void trip(Fault f, const std::string& why);
  const CageLoopStatus& status() const noexcept { return status_; }
  const FieldController& controller() const noexcept { return controller_; }

 private:
  void send(const Eigen::Vector3d& command_a, bool output_on, double now_s);
  CageLoopParameters p_;
  CageBackend& backend_;
  FieldController controller_;
  Safety safety_;
  CageLoopStatus status_;
  double start_s_ = 0.0;
  Eigen::Vector3d ambient_sum_t_ = Eigen::Vector3d::Zero();
  std::uint64_t ambient_samples_ = 0;
  bool have_target_ = false;
};

// Stepped time mode (cage_node): the control periods one plant step (/plant/state) runs.
// The step is the stamp difference; the first one (last_stamp_s < 0) and one whose stamp
// does not advance (a restarted plant) take first_step_s. A stamp far ahead (a new epoch,
// lost steps) would otherwise run lround(dt / period) periods before the node answers: a
// day is 86 million at 1 kHz, and beyond LONG_MAX the conversion is undefined. So a step
// longer than max_step_s runs max_step_s worth and is marked clamped (the node logs it).
struct PlantStep {
  double dt_s = 0.0;     //!< [s] the plant step: stamp difference, or first_step_s
  long substeps = 1;     //!< control periods to run: 1 .. lround(max_step_s / period_s)
  bool clamped = false;  //!< dt_s longer than max_step_s (or not a number)
};
// cage_node's max_step_s: ten plant steps of 0.1 s; more is not a step but a jump.
constexpr double kMaxPlantStepS = 1.0;
PlantStep plan_plant_step(double stamp_s, double last_stamp_s, double first_step_s, double period_s,
                          double max_step_s = kMaxPlantStepS);

}  // namespace pixelrig::cage
