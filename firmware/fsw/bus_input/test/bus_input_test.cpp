// bus_input unit tests: each rejection class is counted in its own counter and leaves the
// last good sample alone; health follows freshness with events on the changes; telecommand
// frames reach their sink raw; kernel timestamps age frames on the real-time clock; no heap.
#include "bus_input.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "fake_port.hpp"
#include "heap_guard.hpp"

namespace fsw = pixelrig::fsw;
namespace msgs = pixelrig::msgs;
using fsw::testing::frame_of;
using fsw::testing::raw;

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

fsw::CycleContext at(double t) {
  fsw::CycleContext c{};
  c.time_s = t;
  c.period_s = 0.1;
  c.clock = fsw::ClockKind::kStepped;
  return c;
}

fsw::Frame gyro(double x, double y, double z, int counter) {
  msgs::GyroRates m;
  m.rate_x_rad_s = x;
  m.rate_y_rad_s = y;
  m.rate_z_rad_s = z;
  m.counter = counter;
  return frame_of(m);
}

fsw::Frame field(double x_nt, int counter) {
  msgs::Magnetometer m;
  m.field_x_nt = x_nt;
  m.field_y_nt = 0;
  m.field_z_nt = 0;
  m.counter = counter;
  return frame_of(m);
}

struct Sink final : fsw::TelecommandSink {
  void on_telecommand_frame(const fsw::Frame& f, double) noexcept override { frames.push_back(f); }
  std::vector<fsw::Frame> frames;
};

struct Rig {
  Rig() : bus(limits(), input, events, &sink) {}
  fsw::Executive::InputFrames input;
  fsw::EventQueue events;
  Sink sink;
  fsw::BusInput bus;
};

}  // namespace

TEST(BusInput, EachRejectionHasItsCounterAndKeepsTheLastGoodSample) {
  Rig r;
  const auto c = at(1.0);
  r.bus.process(gyro(0.1, 0.2, 0.3, 1), c);
  EXPECT_EQ(r.bus.counters().accepted, 1u);
  r.bus.process(raw(0x7F0, 8), c);  // not in the DBC
  fsw::Frame ext = gyro(0.1, 0, 0, 2);
  ext.extended = true;
  r.bus.process(ext, c);
  EXPECT_EQ(r.bus.counters().unknown_id, 2u);
  r.bus.process(raw(msgs::GyroRates::frame_id, 5), c);  // wrong length
  EXPECT_EQ(r.bus.counters().rejected_length, 1u);
  fsw::Frame over = raw(msgs::GyroRates::frame_id, 8, 0xFF);  // raw values at the edge
  over.data = {0xFF, 0xFF, 0x07, 0x00, 0x00, 0x00, 0x00, 0x00};  // rate_x = +524287 * 5e-6 > 2.5
  r.bus.process(over, c);
  r.bus.process(gyro(1.9, 1.9, 0, 3), c);  // within the DBC, but |omega| > 2 rad/s
  r.bus.process(field(0.0, 1), c);         // |B| = 0: implausible
  EXPECT_EQ(r.bus.counters().rejected_range, 3u);
  r.bus.process(gyro(0.5, 0.5, 0.5, 1), c);  // counter did not move: stuck
  EXPECT_EQ(r.bus.counters().rejected_stale, 1u);
  msgs::StepAck ack;
  ack.step = 1;
  ack.participant = 2;
  r.bus.process(frame_of(ack), c);  // the cage's ack: not for fsw
  EXPECT_EQ(r.bus.counters().ignored, 1u);
  EXPECT_NEAR((r.bus.samples().gyro.value - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 0.0, 1e-5);  // 5e-6 steps
  EXPECT_EQ(r.bus.counters().accepted, 1u);
}

TEST(BusInput, HealthFollowsFreshnessWithEvents) {
  Rig r;
  r.bus.update_health(at(0.0));
  EXPECT_EQ(r.bus.health(), 0);
  fsw::Event e;
  EXPECT_FALSE(r.events.pop(e));  // never heard of: not reported
  r.bus.process(gyro(0, 0, 0.1, 0), at(1.0));
  r.bus.update_health(at(1.0));
  EXPECT_TRUE(r.bus.healthy(fsw::Sensor::kGyro));
  r.bus.update_health(at(1.3));
  EXPECT_TRUE(r.bus.healthy(fsw::Sensor::kGyro));
  r.bus.update_health(at(1.4));  // 0.4 s > 0.35 s
  EXPECT_FALSE(r.bus.healthy(fsw::Sensor::kGyro));
  ASSERT_TRUE(r.events.pop(e));
  EXPECT_EQ(e.id, fsw::EventId::kSensorFailed);
  EXPECT_EQ(e.argument, 0);
  r.bus.process(gyro(0, 0, 0.1, 1), at(1.5));
  r.bus.update_health(at(1.5));
  ASSERT_TRUE(r.events.pop(e));
  EXPECT_EQ(e.id, fsw::EventId::kSensorRecovered);
  // A frozen counter never refreshes the sample: the sensor fails.
  for (int k = 0; k < 5; ++k) r.bus.process(gyro(0, 0, 0.1, 1), at(1.6 + 0.1 * k));
  r.bus.update_health(at(2.0));
  EXPECT_FALSE(r.bus.healthy(fsw::Sensor::kGyro));
  EXPECT_EQ(r.bus.counters().rejected_stale, 5u);
}

fsw::Frame battery(double soc_pct, double power_w, int counter) {
  msgs::BatteryStatus m;
  m.state_of_charge_pct = soc_pct;
  m.power_w = power_w;
  m.voltage_v = 28.0;
  m.counter = counter;
  return frame_of(m);
}

TEST(BusInput, BatteryStatusIsCheckedAndAgesLikeASensor) {
  Rig r;
  r.bus.process(battery(62.5, -41.0, 0), at(1.0));
  r.bus.update_health(at(1.0));
  EXPECT_TRUE(r.bus.healthy(fsw::Sensor::kBattery));
  EXPECT_NEAR(r.bus.samples().battery.value.state_of_charge_pct, 62.5, 0.05);
  EXPECT_NEAR(r.bus.samples().battery.value.power_w, -41.0, 0.025);
  r.bus.process(battery(70.0, -900.0, 1), at(1.1));  // in the DBC's range, beyond the limit
  EXPECT_EQ(r.bus.counters().rejected_range, 1u);
  fsw::Frame over = battery(0.0, 0.0, 2);
  over.data[0] = 0xFF;  // state of charge raw 1023 -> 102.3 % > 100 %
  over.data[1] |= 0x03;
  r.bus.process(over, at(1.2));
  EXPECT_EQ(r.bus.counters().rejected_range, 2u);
  r.bus.process(battery(63.0, -40.0, 0), at(1.3));  // counter did not move
  EXPECT_EQ(r.bus.counters().rejected_stale, 1u);
  r.bus.process(raw(msgs::BatteryStatus::frame_id, 6), at(1.4));
  EXPECT_EQ(r.bus.counters().rejected_length, 1u);
  EXPECT_NEAR(r.bus.samples().battery.value.state_of_charge_pct, 62.5, 0.05);  // the last good one
  r.bus.update_health(at(4.4));  // 3.4 s old: still within 3.5 s
  EXPECT_TRUE(r.bus.healthy(fsw::Sensor::kBattery));
  r.bus.update_health(at(4.6));
  EXPECT_FALSE(r.bus.healthy(fsw::Sensor::kBattery));
  fsw::Event e;
  bool failed = false;
  while (r.events.pop(e)) failed = failed || (e.id == fsw::EventId::kSensorFailed && e.argument == 7);
  EXPECT_TRUE(failed);
}

TEST(BusInput, GnssNeedsPositionAndVelocity) {
  Rig r;
  msgs::GnssPosition p;
  p.pos_x_ecef_m = 6878000;
  p.pos_y_ecef_m = 0;
  p.pos_z_ecef_m = 0;
  p.fix_valid = 1;
  msgs::GnssVelocity v;
  v.vel_x_ecef_m_s = 0;
  v.vel_y_ecef_m_s = 7000;
  v.vel_z_ecef_m_s = 0;
  v.fix_valid = 1;
  r.bus.process(frame_of(p), at(1.0));
  r.bus.update_health(at(1.0));
  EXPECT_FALSE(r.bus.healthy(fsw::Sensor::kGnss));
  r.bus.process(frame_of(v), at(1.0));
  r.bus.update_health(at(1.0));
  EXPECT_TRUE(r.bus.healthy(fsw::Sensor::kGnss));
  p.pos_x_ecef_m = 100000;  // inside the Earth: implausible
  r.bus.process(frame_of(p), at(1.1));
  EXPECT_EQ(r.bus.counters().rejected_range, 1u);
}

TEST(BusInput, CupFacesMustMatchTheLayout) {
  Rig r;
  msgs::FaradayCup m;
  m.current_face1_na = 3.0;
  m.current_face2_na = 0.0;
  m.counter = 1;
  m.faces = 2;  // a 1-F spacecraft
  r.bus.process(frame_of(m), at(1.0));
  EXPECT_EQ(r.bus.counters().rejected_range, 1u);
  m.faces = 1;
  m.current_face1_na = 5000.0;  // 5 uA: outside the sensor's 1 uA range
  r.bus.process(frame_of(m), at(1.0));
  EXPECT_EQ(r.bus.counters().rejected_range, 2u);
  m.current_face1_na = 3.0;
  r.bus.process(frame_of(m), at(1.0));
  EXPECT_NEAR(r.bus.samples().cup.value.current_a[0], 3e-9, 1e-15);
}

TEST(BusInput, TelecommandFramesReachTheSinkRaw) {
  Rig r;
  msgs::TcHeader h;
  h.sequence = 77;
  h.opcode = 3;
  h.argument_id = 0;
  h.key_id = 0;
  r.bus.process(frame_of(h), at(1.0));
  r.bus.process(raw(msgs::TcAuth::frame_id, 7), at(1.0));  // wrong length: never reaches it
  ASSERT_EQ(r.sink.frames.size(), 1u);
  EXPECT_EQ(r.sink.frames[0].data, frame_of(h).data);
  EXPECT_EQ(r.bus.counters().rejected_length, 1u);
}

TEST(BusInput, RealtimeKernelTimestampsAgeFrames) {
  Rig r;
  fsw::CycleContext c = at(5.0);
  c.clock = fsw::ClockKind::kRealtime;
  c.realtime_now_ns = 10'000'000'000ULL;
  fsw::Frame old = gyro(0, 0, 0, 1);
  old.timestamp_ns = c.realtime_now_ns - 600'000'000ULL;  // 0.6 s > 0.5 s
  r.bus.process(old, c);
  EXPECT_EQ(r.bus.counters().rejected_stale, 1u);
  fsw::Frame fresh = gyro(0, 0, 0, 2);
  fresh.timestamp_ns = c.realtime_now_ns - 50'000'000ULL;
  r.bus.process(fresh, c);
  EXPECT_EQ(r.bus.counters().accepted, 1u);
}

TEST(BusInput, NoHeapPerCycle) {
  Rig r;
  for (int k = 0; k < 16; ++k) r.input.push(gyro(0.01 * k, 0, 0, k));
  r.input.push(raw(0x7F0, 8));
  r.input.push(field(30000, 3));
  pixelrig::testing::HeapGuard guard;
  for (int k = 0; k < 100; ++k) r.bus.run(at(0.1 * k));
  EXPECT_EQ(guard.allocations(), 0u);
}
