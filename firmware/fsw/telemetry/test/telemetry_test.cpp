// telemetry unit tests: the events table is consistent; the queue is FIFO, numbers events,
// clamps arguments, reports losses; housekeeping frames decode to what the source said,
// with saturating counters; the event sender keeps to its per-cycle budget; BuildInfo goes
// out in the first cycle and every 100th (10 s at 10 Hz) in a group of divisor 100, with
// each field saturated at its width.
#include "telemetry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <set>
#include <string>
#include <vector>

#include "fake_port.hpp"
#include "heap_guard.hpp"

namespace fsw = pixelrig::fsw;
namespace msgs = pixelrig::msgs;
using fsw::testing::FakePort;
using fsw::testing::FakeTime;

TEST(TelemetryEvents, TableHasUniqueIdsAndNames) {
  std::set<int> ids;
  std::set<std::string> names;
  for (const fsw::EventInfo* e = fsw::events_begin(); e != fsw::events_end(); ++e) {
    EXPECT_TRUE(ids.insert(static_cast<int>(e->id)).second) << e->name;
    EXPECT_TRUE(names.insert(e->name).second) << e->name;
    EXPECT_LE(static_cast<int>(e->severity), 4);
    EXPECT_EQ(fsw::find_event(e->id), e);
  }
  EXPECT_GE(ids.size(), 30u);
  EXPECT_EQ(fsw::find_event(static_cast<fsw::EventId>(60000)), nullptr);
}

TEST(TelemetryEvents, QueueIsFifoNumberedAndClamped) {
  fsw::EventQueue q;
  q.set_time(12.5);
  q.emit(fsw::EventId::kBoot, 2);
  q.emit(fsw::EventId::kSensorFailed, 100000000);
  q.emit(fsw::EventId::kSensorFailed, -100000000);
  fsw::Event e;
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e.id, fsw::EventId::kBoot);
  EXPECT_EQ(e.sequence, 0);
  EXPECT_EQ(e.argument, 2);
  EXPECT_EQ(e.time_s, 12.5);
  EXPECT_EQ(e.severity, fsw::Severity::kInfo);
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e.argument, 8388607);
  EXPECT_EQ(e.severity, fsw::Severity::kWarning);
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e.argument, -8388608);
  EXPECT_EQ(e.sequence, 2);
  EXPECT_FALSE(q.pop(e));
  // The log ring saw all three.
  int logged = 0;
  while (q.pop_log(e)) ++logged;
  EXPECT_EQ(logged, 3);
}

// A full queue drops and counts; once there is room the loss is reported first, and the
// sequence numbers show the gap.
TEST(TelemetryEvents, OverflowIsReportedAsEventsLost) {
  fsw::EventQueue q;
  for (int i = 0; i < 80; ++i) q.emit(fsw::EventId::kParameterSet, i);
  EXPECT_EQ(q.size(), fsw::EventQueue::kCapacity);
  EXPECT_EQ(q.dropped(), 80u - fsw::EventQueue::kCapacity);
  fsw::Event e;
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(q.pop(e));
  q.emit(fsw::EventId::kBoot);
  std::uint16_t last_seq = 0;
  bool saw_lost = false;
  while (q.pop(e)) {
    if (e.id == fsw::EventId::kEventsLost) {
      saw_lost = true;
      EXPECT_EQ(static_cast<std::uint64_t>(e.argument), q.dropped());
    }
    last_seq = e.sequence;
  }
  EXPECT_TRUE(saw_lost);
  EXPECT_EQ(last_seq, 81);  // 80 emitted (0..79), the loss report 80, Boot 81
}

namespace {
struct Source final : fsw::HousekeepingSource {
  fsw::ModeTelemetry mode_telemetry(const fsw::CycleContext&) const noexcept override {
    return {5, 1, true, false, true, 0x5B, 0x03, 1234};
  }
  fsw::CounterTelemetry counter_telemetry() const noexcept override { return {1, 5000, 3, 4, 300, 7}; }
  fsw::PropulsionTelemetry propulsion_telemetry() const noexcept override {
    return {87.654, 0.0, true, 12.7};
  }
  fsw::PowerTelemetry power_telemetry() const noexcept override {
    return {power, 312.4, 55.55, true, 90.2, 80.0, 0.1234};
  }
  fsw::DupsTelemetry dups_telemetry() const noexcept override {
    fsw::DupsTelemetry d{};
    d.present = power;
    d.along_track_n_s = 1.33333;
    d.levelled_n_s = 9.0;  // beyond the field's range: clamped, and saturated
    d.endurance_orbits = 0.2;
    d.best_turn_steps = -2;
    d.aft_side = 3;
    d.mismatches = 300;
    d.exhausted = false;
    d.turning = true;
    d.turns = 9;  // beyond the field's 3 bits: 7, and saturated
    d.side_pct = {100.0, 99.8, 50.0, 0.0, 12.3, 130.0};
    d.facesheet_pct = 97.0;
    return d;
  }
  std::uint64_t overruns() const noexcept override { return 70000; }
  bool power = true;
};
}  // namespace

TEST(TelemetryHousekeeping, FramesCarryTheSourceWithSaturation) {
  FakeTime time;
  FakePort port(&time);
  fsw::Executive exec({fsw::ClockKind::kStepped, 10.0, 8, 100, 10, 5}, port, time);
  Source source;
  fsw::Housekeeping hk(source, exec);
  exec.add_group("housekeeping", 10)->add(hk);
  for (std::uint32_t v : {100u, 300u, 200u}) exec.stats().record(v);
  port.queue(fsw::testing::tick(0, 0.0));
  ASSERT_TRUE(exec.run_cycle(nullptr));
  ASSERT_EQ(port.sent.size(), 8u);  // 7 HK frames, then the StepAck
  EXPECT_EQ(hk.counters().pack_failed, 0u);
  msgs::HkMode m;
  ASSERT_TRUE(m.unpack(port.sent[0].data.data(), port.sent[0].length));
  EXPECT_EQ(port.sent[0].id, msgs::HkMode::frame_id);
  EXPECT_EQ(m.mode, 5);
  EXPECT_EQ(m.mission, 1);
  EXPECT_EQ(m.armed, 1);
  EXPECT_EQ(m.fire_enabled, 0);
  EXPECT_EQ(m.replay_input, 1);
  EXPECT_EQ(m.sensor_health, 0x5B);
  EXPECT_EQ(m.faults, 3);
  EXPECT_EQ(m.uptime_s, 1234);
  msgs::HkCounters c;
  ASSERT_TRUE(c.unpack(port.sent[1].data.data(), port.sent[1].length));
  EXPECT_EQ(c.rejected_length, 1);
  EXPECT_EQ(c.rejected_range, 4095);  // saturated
  EXPECT_EQ(c.tc_accepted, 255);      // saturated
  EXPECT_EQ(c.tc_rejected, 7);
  msgs::HkCycle cy;
  ASSERT_TRUE(cy.unpack(port.sent[2].data.data(), port.sent[2].length));
  EXPECT_EQ(cy.overruns, 65535);
  // The window holds the three recorded samples (the current cycle is recorded after it ran).
  EXPECT_EQ(cy.cycle_median_us, 200);
  EXPECT_EQ(cy.cycle_max_us, 300);
  msgs::HkPropulsion p;
  ASSERT_TRUE(p.unpack(port.sent[3].data.data(), port.sent[3].length));
  EXPECT_NEAR(p.fuel_pct, 87.7, 0.05);
  EXPECT_EQ(p.thruster_on, 1);
  EXPECT_EQ(p.firing_time_s, 12);
  msgs::HkPower w;
  ASSERT_EQ(port.sent[4].id, msgs::HkPower::frame_id);
  ASSERT_TRUE(w.unpack(port.sent[4].data.data(), port.sent[4].length));
  EXPECT_EQ(w.array_power_w, 312);
  EXPECT_NEAR(w.battery_soc_pct, 55.6, 0.051);
  EXPECT_EQ(w.battery_valid, 1);
  EXPECT_EQ(w.propulsion_power_w, 90);
  EXPECT_NEAR(w.owed_impulse_n_s, 65.535, 1e-9);  // saturated
  EXPECT_NEAR(w.yaw_hold_impulse_n_s, 0.1234, 1e-9);
  msgs::HkDups d;
  ASSERT_EQ(port.sent[5].id, msgs::HkDups::frame_id);
  ASSERT_TRUE(d.unpack(port.sent[5].data.data(), port.sent[5].length));
  EXPECT_NEAR(d.along_track_n_s, 1.3333, 1e-9);
  EXPECT_NEAR(d.levelled_n_s, 6.5534, 1e-9);  // clamped
  EXPECT_NEAR(d.endurance_orbits, 0.2, 1e-9);
  EXPECT_EQ(d.best_turn_steps, -2);
  EXPECT_EQ(d.aft_side, 3);
  EXPECT_EQ(d.mismatches, 255);  // saturated
  EXPECT_EQ(d.exhausted, 0);
  EXPECT_EQ(d.turning, 1);
  EXPECT_EQ(d.turns, 7);
  EXPECT_EQ(d.saturated, 1);
  msgs::HkDupsSides sd;
  ASSERT_EQ(port.sent[6].id, msgs::HkDupsSides::frame_id);
  ASSERT_TRUE(sd.unpack(port.sent[6].data.data(), port.sent[6].length));
  EXPECT_EQ(sd.side0_pct, 100.0);
  EXPECT_EQ(sd.side1_pct, 100.0);  // 99.8 to the 0.5 % step
  EXPECT_EQ(sd.side2_pct, 50.0);
  EXPECT_EQ(sd.side3_pct, 0.0);
  EXPECT_EQ(sd.side4_pct, 12.5);
  EXPECT_EQ(sd.side5_pct, 100.0);  // clamped
  EXPECT_EQ(sd.facesheet_pct, 97.0);
}

TEST(TelemetryHousekeeping, HkDupsSaysWhenNothingWasClampedAndWhenNoDragIsKnownYet) {
  struct InRange final : fsw::HousekeepingSource {
    fsw::ModeTelemetry mode_telemetry(const fsw::CycleContext&) const noexcept override { return {}; }
    fsw::CounterTelemetry counter_telemetry() const noexcept override { return {}; }
    fsw::PropulsionTelemetry propulsion_telemetry() const noexcept override { return {}; }
    fsw::PowerTelemetry power_telemetry() const noexcept override { return {true, 0, 0, false, 0, 0, yaw_hold}; }
    fsw::DupsTelemetry dups_telemetry() const noexcept override {
      fsw::DupsTelemetry d{};
      d.present = true;
      d.along_track_n_s = 1.0;
      d.levelled_n_s = 4.0;
      d.endurance_orbits = endurance;
      d.exhausted = true;
      d.turns = 7;  // the field's top: not clamped
      return d;
    }
    std::uint64_t overruns() const noexcept override { return 0; }
    double endurance = 1.5;
    double yaw_hold = 0.0;
  };
  struct Case {
    double endurance, yaw_hold;
  };
  for (const Case k : {Case{1.5, 0.0}, Case{std::numeric_limits<double>::infinity(), 0.0}, Case{1.5, 1.6383},
                       Case{1.5, 2.0}}) {
    const double endurance = k.endurance;
    FakeTime time;
    FakePort port(&time);
    fsw::Executive exec({fsw::ClockKind::kStepped, 10.0, 8, 100, 10, 5}, port, time);
    InRange source;
    source.endurance = endurance;
    source.yaw_hold = k.yaw_hold;
    fsw::Housekeeping hk(source, exec);
    exec.add_group("housekeeping", 10)->add(hk);
    port.queue(fsw::testing::tick(0, 0.0));
    ASSERT_TRUE(exec.run_cycle(nullptr));
    msgs::HkDups d;
    ASSERT_EQ(port.sent[5].id, msgs::HkDups::frame_id);
    ASSERT_TRUE(d.unpack(port.sent[5].data.data(), port.sent[5].length));
    EXPECT_EQ(d.exhausted, 1);
    EXPECT_EQ(d.turns, 7);
    EXPECT_EQ(d.turning, 0);
    msgs::HkPower w;
    ASSERT_TRUE(w.unpack(port.sent[4].data.data(), port.sent[4].length));
    EXPECT_NEAR(w.yaw_hold_impulse_n_s, std::min(k.yaw_hold, 1.6383), 1e-9);
    if (std::isinf(endurance)) {
      EXPECT_NEAR(d.endurance_orbits, 81.9, 1e-9);
      EXPECT_EQ(d.saturated, 1);
    } else if (k.yaw_hold > 1.6383) {
      EXPECT_EQ(d.saturated, 1);  // the yaw-hold impulse held at its field's top
    } else {
      EXPECT_NEAR(d.endurance_orbits, 1.5, 1e-9);
      EXPECT_EQ(d.saturated, 0);
    }
  }
}

TEST(TelemetryHousekeeping, NoPowerFrameWhereTheMissionReportsNone) {
  FakeTime time;
  FakePort port(&time);
  fsw::Executive exec({fsw::ClockKind::kStepped, 10.0, 8, 100, 10, 5}, port, time);
  Source source;
  source.power = false;
  fsw::Housekeeping hk(source, exec);
  exec.add_group("housekeeping", 10)->add(hk);
  port.queue(fsw::testing::tick(0, 0.0));
  ASSERT_TRUE(exec.run_cycle(nullptr));
  ASSERT_EQ(port.sent.size(), 5u);  // HkMode, HkCounters, HkCycle, HkPropulsion, StepAck
  for (const auto& f : port.sent) {
    EXPECT_NE(f.id, msgs::HkPower::frame_id);
    EXPECT_NE(f.id, msgs::HkDups::frame_id);
    EXPECT_NE(f.id, msgs::HkDupsSides::frame_id);
  }
}

TEST(TelemetryEvents, SenderKeepsItsBudgetAndAllocatesNothing) {
  FakeTime time;
  FakePort port(&time);
  fsw::Executive exec({fsw::ClockKind::kStepped, 10.0, 8, 100, 10, 5}, port, time);
  fsw::EventQueue q;
  fsw::EventSender sender(q, exec, 2);
  exec.add_group("control", 1)->add(sender);
  for (int i = 0; i < 5; ++i) q.emit(fsw::EventId::kParameterSet, i);
  for (std::uint32_t k = 0; k < 4; ++k) port.queue(fsw::testing::tick(k, 0.1 * k));
  pixelrig::testing::HeapGuard guard;
  ASSERT_TRUE(exec.run_cycle(nullptr));
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(port.sent.size(), 3u);  // 2 events + ack
  msgs::Event ev;
  ASSERT_TRUE(ev.unpack(port.sent[1].data.data(), port.sent[1].length));
  EXPECT_EQ(ev.event_id, static_cast<double>(fsw::EventId::kParameterSet));
  EXPECT_EQ(ev.argument, 1);
  EXPECT_EQ(ev.sequence, 1);
  ASSERT_TRUE(exec.run_cycle(nullptr));
  ASSERT_TRUE(exec.run_cycle(nullptr));
  EXPECT_EQ(sender.sent(), 5u);
}

namespace {
std::vector<msgs::BuildInfo> build_infos(const FakePort& port, std::vector<std::size_t>* cycles = nullptr) {
  std::vector<msgs::BuildInfo> out;
  std::size_t cycle = 0;
  for (const auto& f : port.sent) {
    if (f.id == msgs::StepAck::frame_id) ++cycle;  // the ack closes a cycle's frames
    msgs::BuildInfo b;
    if (f.id == msgs::BuildInfo::frame_id && b.unpack(f.data.data(), f.length)) {
      out.push_back(b);
      if (cycles != nullptr) cycles->push_back(cycle);
    }
  }
  return out;
}
}  // namespace

TEST(TelemetryBuildInfo, SentInTheFirstCycleThenEveryTenSeconds) {
  FakeTime time;
  FakePort port(&time);
  fsw::Executive exec({fsw::ClockKind::kStepped, 10.0, 8, 100, 10, 5}, port, time);
  const fsw::BuildInfoTelemetry info{0, 1, 0, 0xCE45, 0xA1B2C3, false, 2, 3};
  fsw::BuildInfoSender sender(info, exec);
  exec.add_group("identity", 100)->add(sender);
  const std::uint32_t cycles = 250;  // 25 s at 10 Hz
  for (std::uint32_t k = 0; k < cycles; ++k) port.queue(fsw::testing::tick(k, 0.1 * k));
  std::size_t allocations = 0;
  for (std::uint32_t k = 0; k < cycles; ++k) {
    pixelrig::testing::HeapGuard guard;
    ASSERT_TRUE(exec.run_cycle(nullptr));
    allocations += guard.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  std::vector<std::size_t> at;
  const std::vector<msgs::BuildInfo> got = build_infos(port, &at);
  ASSERT_EQ(got.size(), 3u);  // t = 0, 10, 20 s
  EXPECT_EQ(at, (std::vector<std::size_t>{0, 100, 200}));
  EXPECT_EQ(sender.sent(), 3u);
  const msgs::BuildInfo& b = got[0];
  EXPECT_EQ(b.version_major, 0);
  EXPECT_EQ(b.version_minor, 1);
  EXPECT_EQ(b.version_patch, 0);
  EXPECT_EQ(b.commit_prefix, 0xCE45);
  EXPECT_EQ(b.build_id_prefix, 0xA1B2C3);
  EXPECT_EQ(b.dirty, 0);
  EXPECT_EQ(b.slot, 2);
  EXPECT_EQ(b.boot_count, 3);
  // The layout is the DBC's: 4 + 6 + 6 version bits, then 16, 24, 1, 2, 4 (bit 63 spare).
  const auto& f = port.sent.front();
  ASSERT_EQ(f.id, msgs::BuildInfo::frame_id);
  ASSERT_EQ(f.length, 8);
  std::uint64_t raw = 0;
  for (int i = 7; i >= 0; --i) raw = (raw << 8) | f.data[static_cast<std::size_t>(i)];
  EXPECT_EQ(raw & 0xF, 0u);
  EXPECT_EQ((raw >> 4) & 0x3F, 1u);
  EXPECT_EQ((raw >> 16) & 0xFFFF, 0xCE45u);
  EXPECT_EQ((raw >> 32) & 0xFFFFFF, 0xA1B2C3u);
  EXPECT_EQ((raw >> 57) & 0x3, 2u);
  EXPECT_EQ((raw >> 59) & 0xF, 3u);
  EXPECT_EQ(raw >> 63, 0u);
}

TEST(TelemetryBuildInfo, FieldsSaturateAtTheirWidths) {
  FakeTime time;
  FakePort port(&time);
  fsw::Executive exec({fsw::ClockKind::kStepped, 10.0, 8, 100, 10, 5}, port, time);
  const fsw::BuildInfoTelemetry info{16, 64, 1000, 0x1FFFF, 0xFFFFFFFF, true, 7, 40};
  fsw::BuildInfoSender sender(info, exec);
  exec.add_group("identity", 100)->add(sender);
  port.queue(fsw::testing::tick(0, 0.0));
  ASSERT_TRUE(exec.run_cycle(nullptr));
  const std::vector<msgs::BuildInfo> got = build_infos(port);
  ASSERT_EQ(got.size(), 1u) << "a saturated value is still sent, never refused";
  EXPECT_EQ(got[0].version_major, 15);
  EXPECT_EQ(got[0].version_minor, 63);
  EXPECT_EQ(got[0].version_patch, 63);
  EXPECT_EQ(got[0].commit_prefix, 0xFFFF);
  EXPECT_EQ(got[0].build_id_prefix, 0xFFFFFF);
  EXPECT_EQ(got[0].dirty, 1);
  EXPECT_EQ(got[0].slot, 0) << "an unknown slot is reported as none";
  EXPECT_EQ(got[0].boot_count, 15);
}
