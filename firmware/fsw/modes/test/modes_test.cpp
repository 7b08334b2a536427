// modes unit tests: boot completion per mission, telecommanded transitions checked against
// the mission's modes, the sensors and the listeners; fallback to safe on a failed sensor
// with its reason; the two-step interlock; latched faults.
#include "modes.hpp"

#include <gtest/gtest.h>

#include "fake_port.hpp"

namespace fsw = pixelrig::fsw;
namespace msgs = pixelrig::msgs;
using fsw::testing::frame_of;

namespace {

fsw::BusInputLimits limits() {
  fsw::BusInputLimits l{};
  l.max_age_s = {0.35, 0.35, 0.35, 0.35, 0.35, 0.35, 2.5, 3.5};
  l.max_frame_age_s = 0.5;
  l.gyro_max_rate_rad_s = 2.0;
  l.cup_faces = 1;
  l.cup_min_current_a = -1e-7;
  l.cup_max_current_a = 1e-6;
  l.field_min_t = 1e-6;
  l.field_max_t = 1e-4;
  l.sun_norm_tolerance = 0.1;
  l.array_max_power_w = 1300;
  l.battery_max_power_w = 500;
  l.gnss_min_radius_m = 6.4e6;
  l.gnss_max_radius_m = 9.4e6;
  l.gnss_min_speed_m_s = 5000;
  l.gnss_max_speed_m_s = 9000;
  l.thruster_status_max_age_s = 2.0;
  return l;
}

struct Rig {
  explicit Rig(fsw::Mission m)
      : bus(limits(), input, events, nullptr), modes(fsw::default_mode_config(m, 1, false), bus, events) {}
  fsw::Executive::InputFrames input;
  fsw::EventQueue events;
  fsw::BusInput bus;
  fsw::ModeManager modes;
  int counter = 0;

  // One cycle at t with the given sensors sending.
  void cycle(double t, bool gyro, bool cup, bool mag) {
    fsw::CycleContext c{};
    c.time_s = t;
    c.clock = fsw::ClockKind::kStepped;
    ++counter;
    if (gyro) {
      msgs::GyroRates g;
      g.counter = counter % 16;
      bus.process(frame_of(g), c);
    }
    if (cup) {
      msgs::FaradayCup f;
      f.current_face1_na = 10;
      f.faces = 1;
      f.counter = counter % 256;
      bus.process(frame_of(f), c);
    }
    if (mag) {
      msgs::Magnetometer b;
      b.field_x_nt = 30000;
      b.counter = counter % 16;
      bus.process(frame_of(b), c);
    }
    bus.update_health(c);
    modes.run(c);
  }
  // The last ModeChanged event's argument, -1 if none.
  int last_mode_change() {
    fsw::Event e;
    int arg = -1;
    while (events.pop(e)) {
      if (e.id == fsw::EventId::kModeChanged) arg = e.argument;
    }
    return arg;
  }
};

int change(fsw::ModeReason r, fsw::Mode from, fsw::Mode to) {
  return static_cast<int>(r) * 65536 + static_cast<int>(from) * 256 + static_cast<int>(to);
}

}  // namespace

TEST(Modes, CubeDeAlpsBootsToSafeThenDeorbitsByTelecommand) {
  Rig r(fsw::Mission::kCubeDeAlps);
  r.cycle(0.0, true, true, true);
  EXPECT_EQ(r.modes.mode(), fsw::Mode::kBoot);
  r.cycle(0.5, true, true, true);
  EXPECT_EQ(r.modes.mode(), fsw::Mode::kBoot);
  r.cycle(1.0, true, true, true);
  EXPECT_EQ(r.modes.mode(), fsw::Mode::kSafe);
  EXPECT_EQ(r.last_mode_change(), change(fsw::ModeReason::kBootComplete, fsw::Mode::kBoot, fsw::Mode::kSafe));
  EXPECT_EQ(r.modes.request(fsw::Mode::kDetumble, fsw::ModeReason::kTelecommand), fsw::Refusal::kNotFlown);
  EXPECT_EQ(r.modes.request(fsw::Mode::kBoot, fsw::ModeReason::kTelecommand), fsw::Refusal::kBoot);
  EXPECT_EQ(r.modes.request(fsw::Mode::kVatDeorbit, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
  EXPECT_EQ(r.modes.mode(), fsw::Mode::kVatDeorbit);
  EXPECT_EQ(r.last_mode_change(), change(fsw::ModeReason::kTelecommand, fsw::Mode::kSafe, fsw::Mode::kVatDeorbit));
  // The cup goes silent: safe within max_age, with the reason and the fault bit.
  r.cycle(1.1, true, false, true);
  r.cycle(1.2, true, false, true);
  r.cycle(1.3, true, false, true);
  EXPECT_EQ(r.modes.mode(), fsw::Mode::kVatDeorbit);
  r.cycle(1.5, true, false, true);
  EXPECT_EQ(r.modes.mode(), fsw::Mode::kSafe);
  EXPECT_EQ(r.last_mode_change(), change(fsw::ModeReason::kSensorFailed, fsw::Mode::kVatDeorbit, fsw::Mode::kSafe));
  EXPECT_NE(r.modes.faults() & static_cast<std::uint8_t>(fsw::Fault::kSensor), 0);
  // Back only by telecommand, and only with the cup healthy again.
  EXPECT_EQ(r.modes.request(fsw::Mode::kVatDeorbit, fsw::ModeReason::kTelecommand), fsw::Refusal::kSensors);
  r.cycle(1.6, true, true, true);
  EXPECT_EQ(r.modes.mode(), fsw::Mode::kSafe);
  EXPECT_EQ(r.modes.request(fsw::Mode::kVatDeorbit, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
}

TEST(Modes, PogsatBootsIntoDetumbleOrSafeWithoutItsSensor) {
  Rig r(fsw::Mission::kPogSat);
  r.cycle(0.0, true, false, true);
  r.cycle(1.0, true, false, true);
  EXPECT_EQ(r.modes.mode(), fsw::Mode::kDetumble);
  Rig s(fsw::Mission::kPogSat);
  s.cycle(0.0, true, false, false);
  s.cycle(1.0, true, false, false);
  EXPECT_EQ(s.modes.mode(), fsw::Mode::kSafe);
  EXPECT_EQ(s.last_mode_change(), change(fsw::ModeReason::kSensorsMissingAtBoot, fsw::Mode::kBoot, fsw::Mode::kSafe));
}

TEST(Modes, InterlockNeedsArmFireEnableAndAThrustingMode) {
  Rig r(fsw::Mission::kCubeDeAlps);
  r.cycle(0.0, true, true, true);
  EXPECT_FALSE(r.modes.arm());  // boot
  r.cycle(1.0, true, true, true);
  EXPECT_FALSE(r.modes.fire_enable());  // not armed
  EXPECT_TRUE(r.modes.arm());
  EXPECT_TRUE(r.modes.fire_enable());
  EXPECT_FALSE(r.modes.may_fire());  // safe is not a thrusting mode
  r.modes.request(fsw::Mode::kVatDeorbit, fsw::ModeReason::kTelecommand);
  EXPECT_TRUE(r.modes.may_fire());
  r.modes.disarm(0);
  EXPECT_FALSE(r.modes.may_fire());
  EXPECT_FALSE(r.modes.fire_enabled());
  r.modes.arm();
  r.modes.fire_enable();
  EXPECT_TRUE(r.modes.may_fire());
  r.modes.request(fsw::Mode::kSafe, fsw::ModeReason::kTelecommand);  // safe disarms
  EXPECT_FALSE(r.modes.armed());
  EXPECT_FALSE(r.modes.fire_enabled());
}

TEST(Modes, ListenersMayVetoAndAreTold) {
  struct L final : fsw::ModeListener {
    bool may_enter(fsw::Mode to, fsw::ModeReason) noexcept override { return to != fsw::Mode::kStationKeeping; }
    void entered(fsw::Mode, fsw::Mode to, fsw::ModeReason) noexcept override { last = to; }
    fsw::Mode last = fsw::Mode::kBoot;
  } l;
  Rig r(fsw::Mission::kPogSat);
  r.modes.add_listener(l);
  r.cycle(0.0, true, false, true);
  r.cycle(1.0, true, false, true);
  EXPECT_EQ(l.last, fsw::Mode::kDetumble);
  r.modes.force(fsw::Mode::kSafe, fsw::ModeReason::kTelecommand);
  EXPECT_EQ(l.last, fsw::Mode::kSafe);
}

TEST(Modes, FaultsLatchUntilCleared) {
  Rig r(fsw::Mission::kHexSat);
  r.modes.set_fault(fsw::Fault::kParameters);
  r.modes.set_fault(fsw::Fault::kOverrun);
  EXPECT_EQ(r.modes.faults(), 0x06);
  r.modes.clear_faults();
  EXPECT_EQ(r.modes.faults(), 0);
}
