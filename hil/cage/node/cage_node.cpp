// cage_node: the Helmholtz-cage controller as a thin roscpp wrapper around loop/.
//
// Subscribes /plant/state (pixelrig_msgs/PlantState: field_body_t is the target) and
// /cage/clear_faults (std_msgs/Empty: clears latched faults); publishes /cage/status
// (pixelrig_msgs/CageStatus); puts the Magnetometer frame (0x102) on CAN.
// Private parameters:
//   ~config       config/cage/cage.yaml of the source tree
//   ~calibration  .pixelrig/cage/calibration.yaml (cage_calibrate's output); when the
//                 file is missing, the node calibrates its simulated backend at start-up
//   ~backend      model (default) | scpi_sim | bench (cage_bench, a process of its own: the
//                 controller runs at the config's bench.rate_hz over SCPI)
//   ~bench_port   the bench backend: cage_bench's first port (its ready line says it)
//   ~time_mode    realtime (default: 1 kHz on the monotonic clock, Magnetometer frames at
//                 node.magnetometer_frame_hz) | stepped (per /plant/state(k): sub-steps
//                 at the control rate over the plant step, then the Magnetometer frame,
//                 then StepAck(k, participant=2))
//   ~can_interface  node.can_interface of the config (vcan0)
//   ~plant_step_s   0.05: the first step's length in stepped mode (later: stamp differences;
//                 a step longer than kMaxPlantStepS, 1 s, runs 1 s of periods and is logged)
//   ~stepped_stale_target_s  5.0: the wall-clock watchdog's limit in stepped mode, where
//                 the plant legitimately pauses while it waits for fsw
// A wall-clock watchdog trips the stale-target fault: after safety.stale_target_s without
// /plant/state in real time, after ~stepped_stale_target_s in stepped mode (the loop's own
// rule, in loop time, covers the simulated side).
// Keep-alive (the bench backend, stepped): the supplies' I/O watchdogs trip on silence, and
// in stepped mode the loop is silent while the plant waits for fsw; so every kKeepAliveS of
// wall time without a plant step the node sends the last command again (CageLoop::hold: no
// control update, no time passing), as a lab controller keeps a watchdog fed while idle.
// A cage_node started again mid-run is sent the pending step as it subscribes
// (/plant/state is latched) and answers it: the plant, waiting for that ack, goes on.
#include <ros/ros.h>
#include <std_msgs/Empty.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "cage_setup.hpp"
#include "pixelrig_messages.hpp"
#include "pixelrig_msgs/CageStatus.h"
#include "pixelrig_msgs/PlantState.h"
#include "socketcan.hpp"

using namespace pixelrig::cage;
namespace can = pixelrig::socketcan;
namespace msgs = pixelrig::msgs;

namespace {

constexpr double kKeepAliveS = 0.05;  //!< [s] wall: well inside any supply watchdog's delay

double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class CageNode {
 public:
  CageNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const CageConfig& config, CageRig& rig,
           const Eigen::Matrix3d& gain, bool stepped, const std::string& can_interface, double plant_step_s,
           double stepped_stale_s, bool keep_alive)
      : config_(config), rig_(rig), loop_(config.loop, gain, *rig.backend), stepped_(stepped),
        keep_alive_(stepped && keep_alive),
        plant_step_s_(plant_step_s),
        watchdog_limit_s_(stepped ? stepped_stale_s : config.loop.safety.stale_target_s) {
    if (const can::Error e = bus_.open(can_interface.c_str(), nullptr, 0, can::Options{}); e != can::Error::none) {
      ROS_FATAL("cage_node: CAN %s: %s", can_interface.c_str(), can::describe(e));
      ok_ = false;
      return;
    }
    status_pub_ = nh.advertise<pixelrig_msgs::CageStatus>("/cage/status", 10);
    clear_sub_ = nh.subscribe("/cage/clear_faults", 10, &CageNode::on_clear, this);
    (void)pnh;
    if (stepped_) {
      // Ambient estimate with the coils off, in simulated time, before the first step.
      loop_.start(0.0);
      const double period = config_.loop.controller.period_s;
      double t = 0.0;
      for (; t < config_.loop.ambient_estimate_s + period; t += period) loop_.step(t);
      // The loop's clock continues from there, a control period per sub-step.
      loop_time_s_ = t - period;
      sim_time_s_ = -1.0;
    } else {
      loop_.start(monotonic_s());
    }
    state_sub_ = nh.subscribe("/plant/state", 100, &CageNode::on_state, this, ros::TransportHints().tcpNoDelay());
    watchdog_ = nh.createWallTimer(ros::WallDuration(0.05), &CageNode::on_watchdog, this);
    last_state_wall_s_ = monotonic_s();
  }
  bool ok() const { return ok_; }

  void run_realtime() {
    const double period = config_.loop.controller.period_s;
    const auto period_ns = static_cast<long>(std::lround(period * 1e9));
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    double last_frame_s = 0.0, last_status_s = 0.0;
    while (ros::ok()) {
      ros::spinOnce();
      const double now = monotonic_s();
      loop_.step(now);
      if (now - last_frame_s >= 1.0 / config_.node.magnetometer_frame_hz) {
        send_magnetometer();
        last_frame_s = now;
      }
      if (now - last_status_s >= 1.0 / config_.node.status_hz) {
        publish_status(ros::Time::now());
        last_status_s = now;
      }
      next.tv_nsec += period_ns;
      while (next.tv_nsec >= 1000000000L) {
        next.tv_nsec -= 1000000000L;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
  }

 private:
  void on_state(const pixelrig_msgs::PlantState::ConstPtr& m) {
    last_state_wall_s_ = monotonic_s();
    const Eigen::Vector3d target(m->field_body_t[0], m->field_body_t[1], m->field_body_t[2]);
    if (!stepped_) {
      if (!loop_.set_target(target, monotonic_s())) warn_target_not_finite();
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double stamp_s = m->header.stamp.toSec();
    const double period = config_.loop.controller.period_s;
    const PlantStep plan = plan_plant_step(stamp_s, sim_time_s_, plant_step_s_, period);
    if (plan.clamped) {
      ++clamped_steps_;
      ROS_WARN("cage_node: plant step %g s (stamp %.3f after %.3f) longer than %g s: %ld control periods run "
               "(%lu steps clamped so far)",
               plan.dt_s, stamp_s, sim_time_s_, kMaxPlantStepS, plan.substeps, clamped_steps_);
    }
    // The loop's own clock: control periods run, never the stamp. A stamp that goes back
    // would take loop time back with it, and safety's timers (a silent supply) with it.
    bool target_taken = true;
    for (long j = 1; j <= plan.substeps; ++j) {
      const double t = loop_time_s_ + static_cast<double>(j) * period;
      target_taken = loop_.set_target(target, t) && target_taken;
      loop_.step(t);
    }
    loop_time_s_ += static_cast<double>(plan.substeps) * period;
    if (!target_taken) warn_target_not_finite();
    sim_time_s_ = stamp_s;
    send_magnetometer();
    const double cycle_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    msgs::StepAck ack;
    ack.step = m->step;
    ack.participant = 2;
    ack.overrun = cycle_us > plan.dt_s * 1e6 ? 1 : 0;
    ack.cycle_time_us = std::min(65535.0, std::round(cycle_us));
    send(ack);
    publish_status(m->header.stamp);
  }

  void warn_target_not_finite() {
    ROS_WARN_THROTTLE(1.0, "cage_node: /plant/state field_body_t not finite: not taken (the stale-target rule "
                           "trips if nothing else comes)");
  }

  void on_clear(const std_msgs::Empty::ConstPtr&) {
    const double now = stepped_ ? loop_time_s_ : monotonic_s();
    ROS_INFO("cage_node: clearing latched faults (%s)", loop_.status().fault_text.c_str());
    loop_.clear_faults(now);
    last_state_wall_s_ = monotonic_s();
  }

  void on_watchdog(const ros::WallTimerEvent&) {
    if (keep_alive_ && monotonic_s() - last_state_wall_s_ >= kKeepAliveS) {
      loop_.hold(loop_time_s_);
    }
    if (loop_.status().state != LoopState::running || (loop_.status().faults & kFaultStaleTarget)) return;
    if (monotonic_s() - last_state_wall_s_ > watchdog_limit_s_) {
      loop_.trip(kFaultStaleTarget, "no /plant/state within the wall-clock watchdog's limit");
      ROS_ERROR("cage_node: stale target: outputs to zero, fault latched (clear: /cage/clear_faults)");
      publish_status(ros::Time::now());
    }
  }

  template <class Msg>
  void send(const Msg& msg) {
    can::Frame f;
    f.id = Msg::frame_id;
    f.length = Msg::length;
    if (!msg.pack(f.data.data())) {
      ROS_WARN_THROTTLE(1.0, "cage_node: %s out of range, not sent", Msg::name);
      return;
    }
    if (const can::Error e = bus_.send(f, 10); e != can::Error::none)
      ROS_WARN_THROTTLE(1.0, "cage_node: CAN send %s: %s", Msg::name, can::describe(e));
  }

  void send_magnetometer() {
    const Eigen::Vector3d b = rig_.backend->magnetometer_t();  // the latest sample
    msgs::Magnetometer m;
    const auto clamp_nt = [](double t) { return std::clamp(t * 1e9, -131000.0, 131000.0); };
    m.field_x_nt = clamp_nt(b[0]);
    m.field_y_nt = clamp_nt(b[1]);
    m.field_z_nt = clamp_nt(b[2]);
    m.counter = counter_;
    counter_ = (counter_ + 1) % 16;
    send(m);
  }

  void publish_status(const ros::Time& stamp) {
    const CageLoopStatus& s = loop_.status();
    pixelrig_msgs::CageStatus m;
    m.header.stamp = stamp;
    for (int k = 0; k < 3; ++k) {
      const auto u = static_cast<std::size_t>(k);
      m.target_field_t[u] = s.target_t[k];
      m.measured_field_t[u] = s.measured_t[k];
      m.error_t[u] = s.error_t[k];
      m.coil_current_a[u] = s.current_a[k];
      m.coil_voltage_v[u] = s.voltage_v[k];
      m.coil_temperature_c[u] = s.temperature_c[k];
    }
    m.health = static_cast<std::uint8_t>(s.health);
    m.faults = s.faults;
    m.fault_text = s.fault_text;
    status_pub_.publish(m);
  }

  const CageConfig& config_;
  CageRig& rig_;
  CageLoop loop_;
  bool stepped_;
  bool keep_alive_;
  double plant_step_s_;
  double watchdog_limit_s_;  //!< [s] wall clock
  bool ok_ = true;
  can::Socket bus_;
  ros::Publisher status_pub_;
  ros::Subscriber state_sub_, clear_sub_;
  ros::WallTimer watchdog_;
  double sim_time_s_ = -1.0;    //!< [s] stamp of the last plant step, -1 before the first
  double loop_time_s_ = 0.0;   //!< [s] the loop's time of the last control period (stepped mode)
  unsigned long clamped_steps_ = 0;  //!< plant steps longer than kMaxPlantStepS
  double last_state_wall_s_ = 0.0;
  int counter_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  // rosconsole writes INFO to stdout, block-buffered into a file: the campaign runner reads
  // the log live for the ready line (a restarted cage_node), so each line goes out whole.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "cage_node");
  ros::NodeHandle nh, pnh("~");
  std::string config_path, calibration_path, backend_name, time_mode, can_interface;
  double plant_step_s = 0.05, stepped_stale_s = 5.0;
  int bench_port = 0;
  pnh.param<std::string>("config", config_path, PIXELRIG_CAGE_CONFIG);
  pnh.param<std::string>("calibration", calibration_path, PIXELRIG_CAGE_CALIBRATION);
  pnh.param<std::string>("backend", backend_name, "model");
  pnh.param<std::string>("time_mode", time_mode, "realtime");
  pnh.param("plant_step_s", plant_step_s, plant_step_s);
  pnh.param("stepped_stale_target_s", stepped_stale_s, stepped_stale_s);
  pnh.param("bench_port", bench_port, bench_port);
  CageConfig config;
  std::string error;
  if (!load_cage_config(config_path, config, error)) {
    ROS_FATAL("cage_node: %s", error.c_str());
    return 1;
  }
  pnh.param<std::string>("can_interface", can_interface, config.node.can_interface);
  if (time_mode != "realtime" && time_mode != "stepped") {
    ROS_FATAL("cage_node: ~time_mode must be realtime or stepped, not '%s'", time_mode.c_str());
    return 1;
  }
  const bool bench = backend_name == "bench";
  use_backend_rate(backend_name, config);
  CageRig rig(config);
  rig.bench_port = bench_port >= 0 && bench_port <= 65535 ? static_cast<std::uint16_t>(bench_port) : 0;
  rig.bench_stepped = time_mode == "stepped";
  if (!rig.open(backend_name, error)) {
    ROS_FATAL("cage_node: %s", error.c_str());
    return 1;
  }
  CalibrationResult cal;
  if (!read_calibration(calibration_path, cal, error)) {
    ROS_WARN("cage_node: %s; calibrating the %s backend now", error.c_str(), backend_name.c_str());
    if (!run_calibration(*rig.backend, config.calibration, config.loop.safety.max_voltage_v, cal, error)) {
      ROS_FATAL("cage_node: calibration: %s", error.c_str());
      return 1;
    }
  }
  ROS_INFO("cage_node: %s backend, %s time, K from %s (residual %.2f nT)", backend_name.c_str(), time_mode.c_str(),
           calibration_path.c_str(), cal.residual_rms_t * 1e9);
  CageNode node(nh, pnh, config, rig, cal.gain_t_per_a, time_mode == "stepped", can_interface, plant_step_s,
               stepped_stale_s, bench);
  if (!node.ok()) return 1;
  ROS_INFO("cage_node: ready (%s backend, control at %g Hz, subscribed to /plant/state)", backend_name.c_str(),
           1.0 / config.loop.controller.period_s);
  if (time_mode == "stepped") {
    ros::spin();
  } else {
    node.run_realtime();
  }
  return 0;
}
