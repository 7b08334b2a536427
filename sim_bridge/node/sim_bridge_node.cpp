// sim_bridge: the plant as a roscpp node. Truth on /plant/state and the simulated clock on
// /clock (ROS); sensor frames out and actuator frames in on CAN (msgs/pixelrig.dbc through
// the project's socketcan library). Stepped or real time; see README.md for the stepped
// protocol, the parameters and the exit codes.
//
//   sim_bridge _scenario:=config/scenarios/cubedealps_tumbling.yaml _can_interface:=vcan0
//              [_mode:=stepped|realtime] [_step_timeout_s:=5] [_startup_timeout_s:=30]
//              [_step_resend_s:=1]
//              [_cage:=-1|0|1] [_wait_for_subscribers:=0] [_summary_file:=FILE]
//              [_wait_for_truth_subscribers:=0] [_wait_for_clock_subscribers:=0] [_truth_csv:=FILE] [_truth_bag:=FILE]
//
// ROS binds the loopback only: ROS_IP / ROS_HOSTNAME default to 127.0.0.1 and
// ROS_MASTER_URI to http://127.0.0.1:11311; any other value is refused.
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosgraph_msgs/Clock.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "can_bridge.hpp"
#include "pixelrig_msgs/PlantState.h"
#include "plant/plant.hpp"
#include "socketcan.hpp"
#include "time_series.hpp"

namespace pixelrig::sim_bridge {
namespace {

// Exit codes (README.md).
constexpr int kExitOk = 0;
constexpr int kExitConfig = 2;        // bad parameters, scenario or mission file
constexpr int kExitBus = 3;           // the CAN interface cannot be opened or written
constexpr int kExitTimeout = 4;       // a participant did not answer a step in time
constexpr int kExitInterrupted = 5;   // SIGINT/SIGTERM before the scenario's end
constexpr int kExitEnvironment = 6;   // ROS would not be bound to the loopback
constexpr int kExitRecording = 7;     // the truth bag cannot be written (what it holds is kept)

constexpr double kUnixAtJ2000 = 946728000.0;  // 2000-01-01T12:00:00Z

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

bool loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host.rfind("127.", 0) == 0;
}

//! Keeps ROS on 127.0.0.1: fills in the defaults, refuses anything else.
bool bind_loopback_only() {
  for (const char* var : {"ROS_IP", "ROS_HOSTNAME"}) {
    const char* v = std::getenv(var);
    if (v != nullptr && *v != '\0' && !loopback(v)) {
      std::fprintf(stderr, "sim_bridge: %s=%s: ROS must bind 127.0.0.1 only\n", var, v);
      return false;
    }
  }
  if (std::getenv("ROS_IP") == nullptr && std::getenv("ROS_HOSTNAME") == nullptr) {
    setenv("ROS_IP", "127.0.0.1", 1);
  }
  const char* master = std::getenv("ROS_MASTER_URI");
  if (master == nullptr || *master == '\0') {
    setenv("ROS_MASTER_URI", "http://127.0.0.1:11311", 1);
  } else {
    const std::string m(master);
    if (m.rfind("http://127.", 0) != 0 && m.rfind("http://localhost:", 0) != 0) {
      std::fprintf(stderr, "sim_bridge: ROS_MASTER_URI=%s: the master must be on 127.0.0.1\n", master);
      return false;
    }
  }
  return true;
}

struct Params {
  std::string scenario;
  std::string can_interface = "vcan0";
  std::string mode = "stepped";
  double step_timeout_s = 5.0;
  double startup_timeout_s = 30.0;
  double step_resend_s = 1.0;  // stepped: fsw's step frames again after this long without its ack
  int cage = -1;  // -1: as the scenario says
  int wait_for_subscribers = 0;
  int wait_for_truth_subscribers = 0;  // /plant/truth (a recorder of the run)
  int wait_for_clock_subscribers = 0;  // /clock (a recorder that must see step 0's time)
  std::string summary_file;
  std::string data_dir;
  std::string truth_csv;  // the plant's time series (standalone/time_series.hpp), every output.interval_s
  std::string truth_bag;  // /plant/truth written straight into a bag (no recorder process on the loop)
};

class Node {
 public:
  Node(ros::NodeHandle& nh, const Params& p, const plant::Scenario& scenario)
      : params_(p),
        plant_(scenario, p.data_dir.empty() ? plant::default_data_dir() : p.data_dir),
        bridge_(plant_),
        garbage_stream_(scenario.seed, "bus_garbage"),
        cage_(p.cage < 0 ? scenario.cage_in_loop : p.cage > 0),
        // Latched: a cage_node that starts again while the plant waits for its ack is sent
        // the pending step as it subscribes, and answers it (hil/cage/README.md).
        state_pub_(nh.advertise<pixelrig_msgs::PlantState>("/plant/state", 100, true)),
        truth_pub_(nh.advertise<pixelrig_msgs::PlantState>("/plant/truth", 100)),
        clock_pub_(nh.advertise<rosgraph_msgs::Clock>("/clock", 100)) {
    epoch_unix_s_ = kUnixAtJ2000 + plant_.propagator().config().orbit.epoch.days_utc * 86400.0;
    rows_every_ = static_cast<std::uint64_t>(std::max(1.0, std::round(scenario.output_interval_s / scenario.step_s)));
    if (!p.truth_csv.empty()) {
      truth_ = std::make_unique<standalone::TimeSeriesWriter>(p.truth_csv, plant_, std::vector<std::string>{});
    }
    if (!p.truth_bag.empty()) {
      // rosbag::BagException (cannot create the file) reaches main: a start-up error.
      bag_ = std::make_unique<rosbag::Bag>(p.truth_bag, rosbag::bagmode::Write);
    }
  }

  int open_bus() {
    // StepAck (0x010-0x01F) and fsw's command band (0x020-0x03F); the kernel drops the rest.
    const socketcan::Filter filters[] = {{0x010, 0x7F0, false}, {0x020, 0x7E0, false}};
    socketcan::Options options;
    options.receive_buffer_bytes = 1 << 20;
    const socketcan::Error e = bus_.open(params_.can_interface.c_str(), filters, 2, options);
    if (e != socketcan::Error::none) {
      ROS_FATAL("sim_bridge: cannot open %s: %s", params_.can_interface.c_str(), socketcan::describe(e));
      return kExitBus;
    }
    return kExitOk;
  }

  int run() {
    if (const int rc = open_bus(); rc != kExitOk) {
      failure_ = "cannot open " + params_.can_interface;
      return finish(rc);
    }
    ROS_INFO("sim_bridge: scenario %s (mission %s, %llu steps of %g s, seed %llu), %s mode, cage %s, bus %s",
             plant_.scenario().name.c_str(), plant_.mission().c_str(),
             static_cast<unsigned long long>(plant_.scenario().step_count()), plant_.step_s(),
             static_cast<unsigned long long>(plant_.scenario().seed), params_.mode.c_str(),
             cage_ ? "in the loop" : "out of the loop", params_.can_interface.c_str());
    if (const int rc = wait_for_subscribers(); rc != kExitOk) return finish(rc);
    return finish(params_.mode == "realtime" ? run_realtime() : run_stepped());
  }

 private:
  int wait_for_subscribers() {
    const int wanted = std::max(params_.wait_for_subscribers, cage_ ? 1 : 0);
    const int wanted_truth = params_.wait_for_truth_subscribers;
    const int wanted_clock = params_.wait_for_clock_subscribers;
    if (wanted == 0 && wanted_truth == 0 && wanted_clock == 0) return kExitOk;
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(params_.startup_timeout_s));
    while (static_cast<int>(state_pub_.getNumSubscribers()) < wanted ||
           static_cast<int>(truth_pub_.getNumSubscribers()) < wanted_truth ||
           static_cast<int>(clock_pub_.getNumSubscribers()) < wanted_clock) {
      if (g_stop || !ros::ok()) return kExitInterrupted;
      if (std::chrono::steady_clock::now() > until) {
        failure_ = "not every subscriber to /plant/state, /plant/truth and /clock came within " + fmt(params_.startup_timeout_s) + " s" +
                   (cage_ ? " (the cage is in the loop: is cage_node running?)" : "");
        ROS_FATAL("sim_bridge: %s", failure_.c_str());
        return kExitTimeout;
      }
      ros::WallDuration(0.01).sleep();
    }
    return kExitOk;
  }

  //! A JSON string literal's contents.
  static std::string json(const std::string& text) {
    std::string out;
    for (const char c : text) {
      if (c == '"' || c == '\\') out += '\\';
      if (static_cast<unsigned char>(c) >= 0x20) out += c;
    }
    return out;
  }

  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  void publish_state() {
    const ros::Time stamp(epoch_unix_s_ + plant_.time_s());
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub_.publish(clock);
    // The full state only when someone takes it: every step for /plant/state's subscribers
    // (cage_node), every output.interval_s for /plant/truth and the bag.
    const bool truth_step = plant_.step_index() % rows_every_ == 0 || plant_.finished();
    if (!truth_step && state_pub_.getNumSubscribers() == 0) return;
    const plant::PlantRecord r = plant_.record();
    pixelrig_msgs::PlantState m;
    m.header.stamp = stamp;
    m.header.frame_id = "eci";
    m.step = static_cast<std::uint32_t>(r.step);
    m.mission = plant_.mission();
    for (int i = 0; i < 3; ++i) {
      m.position_eci_m[static_cast<std::size_t>(i)] = r.truth.position_eci_m[i];
      m.velocity_eci_m_s[static_cast<std::size_t>(i)] = r.truth.velocity_eci_m_s[i];
      m.omega_body_rad_s[static_cast<std::size_t>(i)] = r.truth.omega_body_rad_s[i];
      m.sun_direction_body[static_cast<std::size_t>(i)] = r.sun_direction_body[i];
      m.field_eci_t[static_cast<std::size_t>(i)] = r.field_eci_t[i];
      m.field_body_t[static_cast<std::size_t>(i)] = r.field_body_t[i];
      m.thrust_body_n[static_cast<std::size_t>(i)] = r.thrust_body_n[i];
      m.torque_body_n_m[static_cast<std::size_t>(i)] = r.torque_body_n_m[i];
    }
    m.q_ib_wxyz = {r.truth.q_ib.w(), r.truth.q_ib.x(), r.truth.q_ib.y(), r.truth.q_ib.z()};
    m.altitude_m = r.altitude_m;
    m.shadow_fraction = r.shadow_fraction;
    m.solar_array_power_w = r.solar_array_power_w;
    m.propellant_remaining_kg = r.propellant_remaining_kg;
    m.battery_energy_j = r.battery_energy_j;
    m.battery_state_of_charge = r.battery_state_of_charge;
    m.battery_power_w = r.battery_power_w;
    m.thruster_firing = r.thruster_firing;
    const plant::RunTotals& t = plant_.totals();
    m.firing_time_s = t.firing_time_s;
    m.impulse_n_s = t.impulse_n_s;
    m.impulse_along_track_n_s = t.impulse_along_track_n_s;
    m.propellant_used_kg = t.propellant_used_kg;
    m.drag_impulse_n_s = t.drag_impulse_n_s;
    m.abs_omega_change_rad_s = t.abs_omega_change_rad_s;
    m.firing_outside_cone_s = t.firing_outside_cone_s;
    m.firing_far_outside_cone_s = t.firing_far_outside_cone_s;
    m.firing_not_full_sun_s = t.firing_not_full_sun_s;
    m.dups_power_limited_s = t.dups_power_limited_s;
    m.power_unmet_j = t.power_unmet_j;
    state_pub_.publish(m);
    // /plant/truth: the same, every output.interval_s (what a recording of a long run keeps).
    if (truth_step) {
      truth_pub_.publish(m);
      if (bag_) write_bag(m);
    }
  }

  //! The truth into the bag; a failure (disk full) ends the run, the bag so far is kept.
  void write_bag(const pixelrig_msgs::PlantState& m) {
    try {
      bag_->write("/plant/truth", m.header.stamp, m);
    } catch (const rosbag::BagException& e) {
      failure_ = std::string("cannot write the truth bag ") + params_.truth_bag + ": " + e.what();
      ROS_FATAL("sim_bridge: %s", failure_.c_str());
      bag_failed_ = true;
    }
  }

  //! This step's sensor and status frames (and any bus_garbage), sampled and encoded.
  std::vector<socketcan::Frame> step_frames() {
    const plant::SensorReadings readings = plant_.sample_sensors();
    if (truth_) {
      standalone::keep_latest(latest_, readings);
      if (plant_.step_index() % rows_every_ == 0) truth_->write(plant_, latest_, {});
    }
    std::vector<socketcan::Frame> frames = bridge_.step_frames(readings, plant_);
    const std::size_t garbage = plant_.bus_garbage_frames();
    if (garbage > 0) {
      for (const auto& f : bridge_.garbage(garbage, garbage_stream_)) frames.push_back(f);
    }
    for (const plant::BusErrorBurst& burst : plant_.bus_error_frames()) {
      for (const auto& f : bridge_.error_frames(burst)) frames.push_back(f);
    }
    return frames;
  }

  //! One sendmmsg for the lot (one wake-up of each reader rather than one per frame); a
  //! full queue falls back to send() frame by frame, which waits for room.
  bool send_all(const std::vector<socketcan::Frame>& frames) {
    socketcan::Error e = socketcan::Error::none;
    std::size_t i = bus_.send_batch(frames.data(), frames.size(), e);
    bridge_.counters().sent += i;
    for (; i < frames.size(); ++i) {
      if (!send(frames[i])) return false;
    }
    return true;
  }

  bool send(const socketcan::Frame& f) {
    const socketcan::Error e = bus_.send(f, 100);
    if (e == socketcan::Error::none) {
      ++bridge_.counters().sent;
      return true;
    }
    ++bridge_.counters().send_failed;
    ROS_WARN_THROTTLE(1.0, "sim_bridge: send 0x%03x failed: %s", static_cast<unsigned>(f.id),
                      socketcan::describe(e));
    // A bus that is gone (interface down, no such device) ends the run; a full queue
    // (a flood on the bus) costs only this frame.
    return e == socketcan::Error::timeout || e == socketcan::Error::would_block ||
           e == socketcan::Error::buffer_full;
  }

  //! Handles every frame received until `until` (steady clock) or, if `participant` is
  //! given, until its StepAck for `step` arrives. True if the ack arrived.
  bool receive_until(std::chrono::steady_clock::time_point until, std::uint32_t step,
                     int participant) {
    for (;;) {
      if (g_stop || !ros::ok()) return false;
      const auto now = std::chrono::steady_clock::now();
      if (now >= until) return false;
      const int wait_ms = static_cast<int>(
          std::ceil(std::chrono::duration<double, std::milli>(until - now).count()));
      socketcan::Frame f;
      const socketcan::Error e = bus_.receive(f, std::min(wait_ms, 100));
      if (e == socketcan::Error::timeout) continue;
      if (e != socketcan::Error::none) {
        ROS_WARN_THROTTLE(1.0, "sim_bridge: receive: %s", socketcan::describe(e));
        continue;
      }
      StepAck ack;
      const FrameOutcome o = bridge_.handle(f, plant_, &ack);
      if (o == FrameOutcome::ack) {
        if (participant > 0 && ack.step == step && ack.participant == participant) return true;
        ++bridge_.counters().stale_acks;
        continue;
      }
      if (o != FrameOutcome::applied) {
        ROS_WARN_THROTTLE(1.0, "sim_bridge: ignored (%s): %s [wrong length %llu, unknown id %llu, out of range %llu]",
                          describe(o), bridge_.last_rejection().c_str(),
                          static_cast<unsigned long long>(bridge_.counters().wrong_length),
                          static_cast<unsigned long long>(bridge_.counters().unknown_id),
                          static_cast<unsigned long long>(bridge_.counters().out_of_range));
      }
    }
  }

  //! Until the participant's StepAck for `step`, or the step's timeout. With `resend`
  //! (fsw's wait), the step's frames go again every step_resend_s without an ack: an fsw
  //! restarted mid-step never saw them, and a lost ack is answered again by fsw's repeat
  //! rule (firmware/fsw/executive). Every resend is counted in the summary.
  bool wait_for_ack(std::uint32_t step, int participant, const std::vector<socketcan::Frame>* resend = nullptr) {
    using Clock = std::chrono::steady_clock;
    const auto span = [](double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); };
    const double timeout_s = step == 0 ? params_.startup_timeout_s : params_.step_timeout_s;
    const auto until = Clock::now() + span(timeout_s);
    bool resent = false;
    for (;;) {
      const auto next = resend ? std::min(until, Clock::now() + span(params_.step_resend_s)) : until;
      if (receive_until(next, step, participant)) return true;
      if (g_stop || !ros::ok()) return false;
      if (next >= until) break;
      ++resends_;
      if (!resent) ++steps_resent_;
      resent = true;
      ROS_WARN_THROTTLE(1.0, "sim_bridge: no StepAck from fsw for step %u within %.3g s: step sent again (%llu resends)",
                        step, params_.step_resend_s, static_cast<unsigned long long>(resends_));
      if (!send_all(*resend)) return false;
    }
    failure_ = std::string(participant == 1 ? "fsw (participant 1)" : "cage_node (participant 2)") +
               " did not answer step " + std::to_string(step) + " within " + fmt(timeout_s) + " s";
    ROS_FATAL("sim_bridge: %s", failure_.c_str());
    return false;
  }

  int run_stepped() {
    // Where a step's wall time goes (the summary's step_wall_s: what limits the loop rate).
    using Clock = std::chrono::steady_clock;
    const auto add = [](double& total, Clock::time_point& since) {
      const Clock::time_point now = Clock::now();
      total += std::chrono::duration<double>(now - since).count();
      since = now;
    };
    Clock::time_point t = Clock::now();
    while (!plant_.finished()) {
      if (g_stop || !ros::ok()) return kExitInterrupted;
      const auto k = static_cast<std::uint32_t>(plant_.step_index());
      // (a) the truth of step k; with the cage in the loop, its magnetometer frame for k.
      publish_state();
      if (bag_failed_) return kExitRecording;
      add(wall_.publish_s, t);
      if (cage_ && !wait_for_ack(k, 2)) return g_stop ? kExitInterrupted : kExitTimeout;
      add(wall_.wait_cage_s, t);
      // (b) this step's sensor frames, then the tick.
      std::vector<socketcan::Frame> frames = step_frames();
      frames.push_back(bridge_.step_tick(k, plant_.time_s()));
      if (const auto fault = plant_.tick_fault()) {
        frames.push_back(bridge_.tick_fault(*fault, k, plant_.time_s(), previous_tick_time_s_));
      }
      previous_tick_time_s_ = plant_.time_s();
      add(wall_.sensors_s, t);
      if (!send_all(frames)) return kExitBus;
      add(wall_.send_s, t);
      // (c) fsw's actuator frames arrive (and are applied) before its ack.
      if (!wait_for_ack(k, 1, &frames)) return g_stop ? kExitInterrupted : (failure_.empty() ? kExitBus : kExitTimeout);
      add(wall_.wait_fsw_s, t);
      plant_.advance();
      progress();
      add(wall_.plant_s, t);
      if (k == 0) wall_ = StepWall{};  // step 0 waits for the participants' start-up: not the loop
    }
    publish_state();  // the final state, t_end
    write_final_truth();
    return kExitOk;
  }

  int run_realtime() {
    const auto start = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration<double>(plant_.step_s());
    while (!plant_.finished()) {
      if (g_stop || !ros::ok()) return kExitInterrupted;
      const double k = static_cast<double>(plant_.step_index());
      const auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>((k + 1.0) * period);
      publish_state();
      if (bag_failed_) return kExitRecording;
      if (!send_all(step_frames())) return kExitBus;
      if (std::chrono::steady_clock::now() > deadline) ++overruns_;
      receive_until(deadline, 0, 0);  // commands as they come; acks are not waited for
      plant_.advance();
      progress();
    }
    publish_state();
    write_final_truth();
    return kExitOk;
  }

  void write_final_truth() {
    if (truth_ && plant_.step_index() % rows_every_ == 0) truth_->write(plant_, latest_, {});
  }

  void progress() {
    const auto n = plant_.scenario().step_count();
    if (n >= 20 && plant_.step_index() % (n / 20) == 0) {
      ROS_INFO("sim_bridge: step %llu of %llu (t = %.1f s)",
               static_cast<unsigned long long>(plant_.step_index()),
               static_cast<unsigned long long>(n), plant_.time_s());
    }
  }

  int finish(int rc) {
    const BusCounters& c = bridge_.counters();
    std::ostringstream s;
    s << "{\"result\": \"" << (rc == kExitOk ? "ok" : "failed") << "\", \"exit_code\": " << rc
      << ", \"failure\": \"" << json(failure_) << "\", \"scenario\": \"" << json(plant_.scenario().name)
      << "\", \"mode\": \"" << params_.mode << "\", \"steps\": " << plant_.step_index()
      << ", \"sim_time_s\": " << plant_.time_s() << ", \"finish_reason\": \"" << plant_.finish_reason()
      << "\", \"frames\": {\"received\": " << c.received << ", \"applied\": " << c.applied
      << ", \"acks\": " << c.acks << ", \"stale_acks\": " << c.stale_acks
      << ", \"wrong_length\": " << c.wrong_length << ", \"unknown_id\": " << c.unknown_id
      << ", \"out_of_range\": " << c.out_of_range << ", \"not_for_mission\": " << c.not_for_mission
      << ", \"unexpected\": " << c.unexpected << ", \"sent\": " << c.sent
      << ", \"send_failed\": " << c.send_failed << ", \"encode_failed\": " << c.encode_failed
      << ", \"garbage_sent\": " << c.garbage_sent << ", \"error_frames_sent\": " << c.error_frames_sent
      << ", \"ticks_duplicated\": " << c.ticks_duplicated << ", \"ticks_stale\": " << c.ticks_stale
      << "}, \"realtime_overruns\": " << overruns_
      << ", \"step_resends\": " << resends_ << ", \"steps_resent\": " << steps_resent_
      << ", \"step_wall_s\": {\"plant\": " << wall_.plant_s << ", \"sensors\": " << wall_.sensors_s << ", \"send\": " << wall_.send_s
      << ", \"publish\": " << wall_.publish_s << ", \"wait_fsw\": " << wall_.wait_fsw_s
      << ", \"wait_cage\": " << wall_.wait_cage_s << "}"
      << ", \"sensor_faults\": {";
    bool first = true;
    for (std::size_t i = 0; i < plant::kSensorCount; ++i) {
      const auto id = static_cast<plant::SensorId>(i);
      if (!plant_.sensors().has(id)) continue;
      s << (first ? "" : ", ") << "\"" << plant::sensor_name(id) << "\": {\"stuck\": "
        << plant_.sensors().stuck(id) << ", \"dropped\": " << plant_.sensors().dropped(id)
        << ", \"lost\": " << plant_.sensors().lost(id) << "}";
      first = false;
    }
    s << "}, \"pixel_failures_injected\": " << plant_.counters().pixel_failures_injected << "}";
    const std::string summary = s.str();
    ROS_INFO("sim_bridge: summary %s", summary.c_str());
    std::printf("%s\n", summary.c_str());
    std::fflush(stdout);
    if (!params_.summary_file.empty()) std::ofstream(params_.summary_file) << summary << "\n";
    return rc;
  }

  Params params_;
  plant::Plant plant_;
  CanBridge bridge_;
  plant::RandomStream garbage_stream_;
  bool cage_;
  socketcan::Socket bus_;
  ros::Publisher state_pub_;
  ros::Publisher truth_pub_;
  ros::Publisher clock_pub_;
  double epoch_unix_s_ = 0.0;
  std::uint64_t overruns_ = 0;
  std::uint64_t resends_ = 0;       //!< stepped: a step's frames sent again (no ack from fsw)
  std::uint64_t steps_resent_ = 0;  //!< ... in this many steps
  double previous_tick_time_s_ = 0.0;  //!< the last step's tick time (a stale step_tick fault sends it)
  //! Stepped mode: wall time in each phase of the step loop, summed over steps 1.. [s].
  struct StepWall {
    double plant_s = 0.0;      //!< plant_.advance(): the physics of one step
    double sensors_s = 0.0;    //!< sampling the sensors, the truth CSV row, encoding the frames
    double send_s = 0.0;       //!< sending the frames and the tick
    double publish_s = 0.0;    //!< /clock, /plant/state, /plant/truth
    double wait_fsw_s = 0.0;   //!< from the tick to fsw's ack: fsw's cycle, its frames, the bus
    double wait_cage_s = 0.0;  //!< for cage_node's ack (cage in the loop)
  } wall_;
  std::string failure_;
  std::unique_ptr<standalone::TimeSeriesWriter> truth_;
  std::unique_ptr<rosbag::Bag> bag_;
  bool bag_failed_ = false;
  std::uint64_t rows_every_ = 1;
  plant::SensorReadings latest_;
};

}  // namespace
}  // namespace pixelrig::sim_bridge

int main(int argc, char** argv) {
  using namespace pixelrig::sim_bridge;
  if (!bind_loopback_only()) return kExitEnvironment;
  ros::init(argc, argv, "sim_bridge", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  Params p;
  pnh.param<std::string>("scenario", p.scenario, "");
  pnh.param<std::string>("can_interface", p.can_interface, p.can_interface);
  pnh.param<std::string>("mode", p.mode, p.mode);
  pnh.param("step_timeout_s", p.step_timeout_s, p.step_timeout_s);
  pnh.param("startup_timeout_s", p.startup_timeout_s, p.startup_timeout_s);
  pnh.param("step_resend_s", p.step_resend_s, p.step_resend_s);
  pnh.param("cage", p.cage, p.cage);
  pnh.param("wait_for_subscribers", p.wait_for_subscribers, p.wait_for_subscribers);
  pnh.param("wait_for_truth_subscribers", p.wait_for_truth_subscribers, p.wait_for_truth_subscribers);
  pnh.param("wait_for_clock_subscribers", p.wait_for_clock_subscribers, p.wait_for_clock_subscribers);
  pnh.param<std::string>("summary_file", p.summary_file, "");
  pnh.param<std::string>("data_dir", p.data_dir, "");
  pnh.param<std::string>("truth_csv", p.truth_csv, "");
  pnh.param<std::string>("truth_bag", p.truth_bag, "");
  // Parameters are per run: `_name:=value` arguments land on the parameter server and
  // would otherwise outlive this process and silently configure the next sim_bridge.
  for (const char* name : {"scenario", "can_interface", "mode", "step_timeout_s", "startup_timeout_s", "step_resend_s",
                           "cage", "wait_for_subscribers", "wait_for_truth_subscribers", "wait_for_clock_subscribers", "summary_file", "data_dir", "truth_csv", "truth_bag"}) {
    pnh.deleteParam(name);
  }
  if (p.scenario.empty()) {
    ROS_FATAL("sim_bridge: the private parameter ~scenario (a scenario file) is required");
    return kExitConfig;
  }
  if (p.mode != "stepped" && p.mode != "realtime") {
    ROS_FATAL("sim_bridge: ~mode must be stepped or realtime, got '%s'", p.mode.c_str());
    return kExitConfig;
  }
  if (!(p.step_timeout_s > 0.0) || !(p.startup_timeout_s > 0.0)) {
    ROS_FATAL("sim_bridge: ~step_timeout_s and ~startup_timeout_s must be > 0");
    return kExitConfig;
  }
  if (!(p.step_resend_s >= 0.05) || !std::isfinite(p.step_resend_s)) {
    ROS_FATAL("sim_bridge: ~step_resend_s must be a finite number of seconds >= 0.05, got %g", p.step_resend_s);
    return kExitConfig;
  }
  if (p.wait_for_subscribers < 0 || p.wait_for_truth_subscribers < 0 || p.wait_for_clock_subscribers < 0) {
    ROS_FATAL("sim_bridge: ~wait_for_subscribers, ~wait_for_truth_subscribers and ~wait_for_clock_subscribers "
              "count subscribers and must be >= 0");
    return kExitConfig;
  }
  // Nodes started after this one follow /clock.
  if (!nh.hasParam("/use_sim_time")) nh.setParam("/use_sim_time", true);
  try {
    const pixelrig::plant::Scenario scenario = pixelrig::plant::load_scenario_file(p.scenario);
    Node node(nh, p, scenario);
    const int rc = node.run();
    ros::shutdown();
    return rc;
  } catch (const std::exception& e) {
    ROS_FATAL("sim_bridge: %s", e.what());
    return kExitConfig;
  }
}
