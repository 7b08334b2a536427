// The mission controllers' test rig: a mission's real configuration (config/missions and
// config/fsw, through the configuration module), a bus input, modes and a parameter store
// on it, an output list, and builders for the sensor frames. Test support only.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bus_input.hpp"
#include "configuration.hpp"
#include "fake_port.hpp"
#include "modes.hpp"
#include "parameter_file.hpp"
#include "parameters.hpp"

namespace pixelrig::fsw::testing {

inline FswConfig mission_config(const std::string& mission) {
  CommandLine cl;
  cl.mission = mission;
  cl.config_path = std::string(PIXELRIG_CONFIG_DIR) + "/missions/" + mission + ".yaml";
  cl.key_file = std::string(PIXELRIG_CONFIG_DIR) + "/fsw/development.key";
  cl.params_file = "/nonexistent";
  return load_config(cl);
}

struct ControllerRig {
  explicit ControllerRig(const std::string& mission)
      : config(mission_config(mission)),
        parameters(config.parameters),
        bus(config.limits, input, events, nullptr),
        modes(config.modes, bus, events) {}

  FswConfig config;
  EventQueue events;
  ParameterStore parameters;
  PersistentState state;
  Executive::InputFrames input;
  BusInput bus;
  ModeManager modes;
  Executive::OutputFrames output;
  std::vector<Frame> pending;
  int counter = 0;

  CycleContext context(double t) const {
    CycleContext c{};
    c.time_s = t;
    c.period_s = 0.1;
    c.clock = ClockKind::kStepped;
    return c;
  }
  //! Bus input over the pending frames (as the executive gathers them: BusInput::run,
  //! per-cycle queues reset), health, modes; then the caller runs its controller.
  CycleContext begin(double t) {
    const CycleContext c = context(t);
    events.set_time(t);
    output.clear();
    input.clear();
    for (const Frame& f : pending) EXPECT_TRUE(input.push(f)) << "more pending frames than a cycle takes";
    pending.clear();
    bus.run(c);
    modes.run(c);
    ++counter;
    return c;
  }
  void set(const char* name, double value) {
    ASSERT_EQ(parameters.set(parameters.decl(parameters.bind(name)).id, value), SetResult::kOk) << name;
  }
  template <class M>
  std::vector<M> sent() const {
    std::vector<M> out;
    for (const Frame& f : output) {
      if (f.id != M::frame_id) continue;
      M m;
      EXPECT_TRUE(m.unpack(f.data.data(), f.length));
      out.push_back(m);
    }
    return out;
  }
  bool saw_event(EventId id) {
    Event e;
    bool seen = false;
    while (events.pop(e)) seen |= e.id == id;
    return seen;
  }

  // Sensor frames (the plant's, at step counter `counter`).
  void gyro(const Eigen::Vector3d& w) {
    msgs::GyroRates m;
    m.rate_x_rad_s = w.x();
    m.rate_y_rad_s = w.y();
    m.rate_z_rad_s = w.z();
    m.counter = counter % 16;
    pending.push_back(frame_of(m));
  }
  void magnetometer(const Eigen::Vector3d& b_t) {
    msgs::Magnetometer m;
    m.field_x_nt = b_t.x() * 1e9;
    m.field_y_nt = b_t.y() * 1e9;
    m.field_z_nt = b_t.z() * 1e9;
    m.counter = counter % 16;
    pending.push_back(frame_of(m));
  }
  void cup(double face1_na, int faces = 1, double face2_na = 0.0) {
    msgs::FaradayCup m;
    m.current_face1_na = face1_na;
    m.current_face2_na = face2_na;
    m.faces = faces;
    m.counter = counter % 256;
    pending.push_back(frame_of(m));
  }
  void sun(const Eigen::Vector3d& s_b, double fraction, bool valid) {
    msgs::SunSensor m;
    m.sun_x = s_b.x();
    m.sun_y = s_b.y();
    m.sun_z = s_b.z();
    m.visible_fraction = fraction;
    m.valid = valid ? 1 : 0;
    m.counter = counter % 16;
    pending.push_back(frame_of(m));
  }
  void array(double power_w) {
    msgs::SolarArray m;
    m.power_w = power_w;
    m.voltage_v = 28;
    m.current_a = power_w / 28;
    m.counter = counter % 256;
    pending.push_back(frame_of(m));
  }
  void battery(double state_of_charge_pct, double power_w) {
    msgs::BatteryStatus m;
    m.state_of_charge_pct = state_of_charge_pct;
    m.power_w = power_w;
    m.voltage_v = 28;
    m.counter = counter % 256;
    pending.push_back(frame_of(m));
  }
  void gnss(const Eigen::Vector3d& r_ecef_m, const Eigen::Vector3d& v_ecef_m_s) {
    msgs::GnssPosition p;
    p.pos_x_ecef_m = r_ecef_m.x();
    p.pos_y_ecef_m = r_ecef_m.y();
    p.pos_z_ecef_m = r_ecef_m.z();
    p.fix_valid = 1;
    msgs::GnssVelocity v;
    v.vel_x_ecef_m_s = v_ecef_m_s.x();
    v.vel_y_ecef_m_s = v_ecef_m_s.y();
    v.vel_z_ecef_m_s = v_ecef_m_s.z();
    v.fix_valid = 1;
    pending.push_back(frame_of(p));
    pending.push_back(frame_of(v));
  }
};

}  // namespace pixelrig::fsw::testing
