// can_bridge: the plant's frames decode (with the generated structs) to the readings they
// carry, within each signal's quantisation; fsw's commands reach the actuators; every bad
// actuator frame (wrong length, unknown identifier in fsw's band, out-of-range value, a
// command for hardware the mission lacks) is counted and ignored, and none changes the
// plant; the bus_garbage fault's frames are all malformed for fsw's decoder or random.
#include <gtest/gtest.h>

#include <cmath>

#include "can_bridge.hpp"
#include "catalog_lookup.hpp"
#include "pixelrig_messages.hpp"
#include "plant_test_scenarios.hpp"

namespace pixelrig::sim_bridge {
namespace {

using plant::test::dynamics_for;
using plant::test::scenario_for;
using socketcan::Frame;

template <class Msg>
Frame frame_of(const Msg& m) {
  Frame f;
  f.id = Msg::frame_id;
  f.length = Msg::length;
  EXPECT_TRUE(m.pack(f.data.data()));
  return f;
}

template <class Msg>
std::optional<Msg> find(const std::vector<Frame>& frames) {
  for (const Frame& f : frames) {
    if (f.id != Msg::frame_id) continue;
    Msg m;
    EXPECT_TRUE(m.unpack(f.data.data(), f.length));
    return m;
  }
  return std::nullopt;
}

TEST(CanBridge, SensorFramesCarryTheReadings) {
  plant::Plant p(scenario_for("cubedealps"), dynamics_for("cubedealps"));
  CanBridge bridge(p);
  const plant::SensorReadings r = p.sample_sensors();
  const auto frames = bridge.step_frames(r, p);
  const auto gyro = find<msgs::GyroRates>(frames);
  ASSERT_TRUE(gyro);
  EXPECT_NEAR(gyro->rate_x_rad_s, r.gyro->rate_rad_s.x(), 2.5e-6);  // half of 5e-6
  EXPECT_NEAR(gyro->rate_z_rad_s, r.gyro->rate_rad_s.z(), 2.5e-6);
  const auto cup = find<msgs::FaradayCup>(frames);
  ASSERT_TRUE(cup);
  EXPECT_NEAR(cup->current_face1_na, r.faraday_cup->current_a[0] * 1e9, 0.0005);
  EXPECT_EQ(cup->faces, 1.0);
  const auto mag = find<msgs::Magnetometer>(frames);
  ASSERT_TRUE(mag);
  EXPECT_NEAR(mag->field_y_nt, r.magnetometer->field_body_t.y() * 1e9, 0.125);
  const auto pos = find<msgs::GnssPosition>(frames);
  ASSERT_TRUE(pos);
  EXPECT_NEAR(pos->pos_x_ecef_m, r.gnss->position_ecef_m.x(), 4.0);
  EXPECT_EQ(pos->fix_valid, 1.0);
  const auto sun = find<msgs::SunSensor>(frames);
  ASSERT_TRUE(sun);
  EXPECT_NEAR(sun->visible_fraction, r.sun_sensor->visible_fraction, 0.0005);
  const auto vat = find<msgs::VatStatus>(frames);
  ASSERT_TRUE(vat);
  EXPECT_EQ(vat->q1_fuel_pct, 100.0);
  EXPECT_EQ(vat->active_quadrant, 4.0);
  EXPECT_EQ(bridge.counters().encode_failed, 0u);
  // Counters roll over at their widths: the gyro's is 4 bits.
  for (int k = 1; k <= 17; ++k) {
    p.advance();
    const auto f = bridge.step_frames(p.sample_sensors(), p);
    EXPECT_EQ(find<msgs::GyroRates>(f)->counter, static_cast<double>(k % 16));
  }
  const Frame tick = bridge.step_tick(17, 1.7);
  msgs::StepTick t;
  ASSERT_TRUE(t.unpack(tick.data.data(), tick.length));
  EXPECT_EQ(t.step, 17.0);
  EXPECT_NEAR(t.sim_time_s, 1.7, 1e-9);
}

TEST(CanBridge, CommandsReachTheActuators) {
  plant::Plant p(scenario_for("cubedealps"), dynamics_for("cubedealps"));
  CanBridge bridge(p);
  msgs::VatCommand v;
  v.quadrant_face1 = 2;
  v.quadrant_face2 = 4;
  v.sequence = 1;
  v.fire_duration_s = 0.3;
  EXPECT_EQ(bridge.handle(frame_of(v), p, nullptr), FrameOutcome::applied);
  p.sample_sensors();
  p.advance();
  EXPECT_EQ(p.vat()->active_quadrant(0), 2);
  EXPECT_EQ(p.vat()->last_step_pulses(0), 10u);

  msgs::StepAck a;
  a.step = 7;
  a.participant = 1;
  a.overrun = 0;
  a.cycle_time_us = 1234;
  StepAck ack;
  EXPECT_EQ(bridge.handle(frame_of(a), p, &ack), FrameOutcome::ack);
  EXPECT_EQ(ack.step, 7u);
  EXPECT_EQ(ack.participant, 1);
  EXPECT_EQ(ack.cycle_time_us, 1234u);
  EXPECT_EQ(bridge.counters().applied, 1u);
  EXPECT_EQ(bridge.counters().rejected(), 0u);
}

TEST(CanBridge, BadActuatorFramesAreCountedAndIgnored) {
  plant::Plant p(scenario_for("cubedealps"), dynamics_for("cubedealps"));
  CanBridge bridge(p);
  msgs::VatCommand v;
  v.quadrant_face1 = 1;
  v.quadrant_face2 = 4;
  v.fire_duration_s = 10.0;
  Frame good = frame_of(v);

  Frame short_frame = good;
  short_frame.length = 3;
  EXPECT_EQ(bridge.handle(short_frame, p, nullptr), FrameOutcome::wrong_length);
  Frame long_frame = good;
  long_frame.length = 8;
  EXPECT_EQ(bridge.handle(long_frame, p, nullptr), FrameOutcome::wrong_length);
  Frame unknown = good;
  unknown.id = 0x024;  // in fsw's command band, not in the DBC
  EXPECT_EQ(bridge.handle(unknown, p, nullptr), FrameOutcome::unknown_id);
  Frame extended = good;
  extended.extended = true;
  EXPECT_EQ(bridge.handle(extended, p, nullptr), FrameOutcome::unknown_id);
  Frame out_of_range = good;
  out_of_range.data[0] = 0x07;  // quadrant_face1 raw 7 > 4
  EXPECT_EQ(bridge.handle(out_of_range, p, nullptr), FrameOutcome::out_of_range);
  msgs::HallCommand h;
  h.enable = 1;
  h.power_w = 100;
  h.burn_duration_s = 10;
  EXPECT_EQ(bridge.handle(frame_of(h), p, nullptr), FrameOutcome::not_for_mission);
  Frame hall_range = frame_of(h);
  hall_range.data[1] = 200;  // power_w raw 200 > 150
  EXPECT_EQ(bridge.handle(hall_range, p, nullptr), FrameOutcome::out_of_range);
  msgs::StepTick t;
  EXPECT_EQ(bridge.handle(frame_of(t), p, nullptr), FrameOutcome::unexpected);

  const BusCounters& c = bridge.counters();
  EXPECT_EQ(c.wrong_length, 2u);
  EXPECT_EQ(c.unknown_id, 2u);
  EXPECT_EQ(c.out_of_range, 2u);
  EXPECT_EQ(c.not_for_mission, 1u);
  EXPECT_EQ(c.unexpected, 1u);
  EXPECT_EQ(c.applied, 0u);
  EXPECT_NE(bridge.last_rejection().find("0x010"), std::string::npos);
  // None of them fired the thruster.
  p.sample_sensors();
  p.advance();
  EXPECT_FALSE(p.last_actuator_output().firing);
}

TEST(CanBridge, DupsCommandsTheGridCannotTakeAreOutOfRange) {
  plant::Plant p(scenario_for("hexsat"), dynamics_for("hexsat"));
  CanBridge bridge(p);
  msgs::DupsFireCommand d;
  d.pixel = static_cast<double>(p.dups()->size());  // one past the last pixel
  d.power_w = 10;
  d.duration_s = 1;
  EXPECT_EQ(bridge.handle(frame_of(d), p, nullptr), FrameOutcome::out_of_range);
  d.pixel = 3;
  d.power_w = 1200;  // above max_pixel_power_w
  EXPECT_EQ(bridge.handle(frame_of(d), p, nullptr), FrameOutcome::out_of_range);
  d.power_w = 10;
  EXPECT_EQ(bridge.handle(frame_of(d), p, nullptr), FrameOutcome::applied);
  EXPECT_EQ(p.counters().dups_rejected_unknown_pixel, 1u);
  EXPECT_EQ(p.counters().dups_rejected_power, 1u);
  p.sample_sensors();
  p.advance();
  // Status: the fired pixel first, then one rotating report.
  std::vector<Frame> status;
  for (const Frame& f : bridge.step_frames(p.sample_sensors(), p)) {
    if (f.id == msgs::DupsStatus::frame_id) status.push_back(f);
  }
  ASSERT_EQ(status.size(), 2u);
  msgs::DupsStatus s;
  ASSERT_TRUE(s.unpack(status[0].data.data(), status[0].length));
  EXPECT_EQ(s.pixel, 3.0);
  EXPECT_EQ(s.firing, 1.0);
  EXPECT_LT(s.fuel_pct, 100.0);
}

TEST(CanBridge, HallCommandAndStatus) {
  plant::Plant p(scenario_for("pogsat"), dynamics_for("pogsat"));
  CanBridge bridge(p);
  msgs::HallCommand h;
  h.enable = 1;
  h.power_w = 100;
  h.burn_duration_s = 60;
  EXPECT_EQ(bridge.handle(frame_of(h), p, nullptr), FrameOutcome::applied);
  p.sample_sensors();
  p.advance();
  const auto status = find<msgs::HallStatus>(bridge.step_frames(p.sample_sensors(), p));
  ASSERT_TRUE(status);
  EXPECT_EQ(status->firing, 1.0);
  EXPECT_EQ(status->discharge_power_w, 100.0);
  EXPECT_NEAR(status->anode_propellant_g, 1000.0, 0.05);
  msgs::MagnetorquerCommand m;
  m.dipole_x_am2 = 3.0;  // saturates at the configured 1 A m^2
  EXPECT_EQ(bridge.handle(frame_of(m), p, nullptr), FrameOutcome::applied);
  EXPECT_EQ(p.magnetorquer()->dipole_body_am2().x(), 1.0);
}

TEST(CanBridge, BatteryStatusCarriesTheStoreAtItsRate) {
  plant::Plant p(scenario_for("hexsat", 3.0), dynamics_for("hexsat"));
  ASSERT_NE(p.battery(), nullptr);
  CanBridge bridge(p);
  int sent = 0;
  std::optional<msgs::BatteryStatus> last;
  while (!p.finished()) {
    const auto frames = bridge.step_frames(p.sample_sensors(), p);
    if (auto b = find<msgs::BatteryStatus>(frames)) {
      ++sent;
      EXPECT_NEAR(b->state_of_charge_pct, 100.0 * p.battery()->state_of_charge(), 0.05);
      EXPECT_NEAR(b->power_w, p.battery()->power_w(), 0.025);
      EXPECT_EQ(b->voltage_v, 28.0);
      EXPECT_EQ(b->counter, static_cast<double>(sent - 1));
      last = b;
    }
    p.advance();
  }
  EXPECT_EQ(sent, 3);  // power.battery.status_rate_hz: 1 Hz over 3 s
  ASSERT_TRUE(last);
  // Cube-de-ALPS has no battery: no frame.
  plant::Plant c(scenario_for("cubedealps", 1.0), dynamics_for("cubedealps"));
  CanBridge cb(c);
  EXPECT_FALSE(find<msgs::BatteryStatus>(cb.step_frames(c.sample_sensors(), c)));
}

TEST(CanBridge, GarbageFramesAreMalformedOrRandomSensorFrames) {
  plant::Plant p(scenario_for("cubedealps"), dynamics_for("cubedealps"));
  CanBridge bridge(p);
  plant::RandomStream stream(5, "bus_garbage");
  const auto frames = bridge.garbage(300, stream);
  int unknown = 0, wrong_length = 0, defined = 0;
  for (const Frame& f : frames) {
    EXPECT_GE(f.id, 0x100u);
    EXPECT_LT(f.id, 0x180u);
    EXPECT_LE(f.length, 8);
    const msgs::MessageInfo* info = msgs::find_message(f.id);
    if (info == nullptr) {
      ++unknown;
    } else if (f.length != info->length) {
      ++wrong_length;
    } else {
      ++defined;
    }
  }
  EXPECT_GT(unknown, 50);
  EXPECT_GT(wrong_length, 50);
  EXPECT_GT(defined, 50);
  EXPECT_EQ(bridge.counters().garbage_sent, 300u);
}

}  // namespace
}  // namespace pixelrig::sim_bridge
