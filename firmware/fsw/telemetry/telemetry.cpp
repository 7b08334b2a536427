// telemetry: housekeeping and event frames.
#include "telemetry.hpp"

#include <algorithm>
#include <cmath>

namespace pixelrig::fsw {

template <class M>
void Housekeeping::send(const M& m) noexcept {
  Frame f;
  if (!pack_frame(m, f)) {
    ++counters_.pack_failed;
    return;
  }
  if (executive_.output().push(f)) ++counters_.hk_sent;
}

void Housekeeping::run(const CycleContext& ctx) noexcept {
  const ModeTelemetry mt = source_.mode_telemetry(ctx);
  msgs::HkMode mode;
  mode.mode = mt.mode;
  mode.mission = mt.mission;
  mode.armed = mt.armed ? 1.0 : 0.0;
  mode.fire_enabled = mt.fire_enabled ? 1.0 : 0.0;
  mode.replay_input = mt.replay_input ? 1.0 : 0.0;
  mode.sensor_health = mt.sensor_health;
  mode.faults = mt.faults;
  mode.uptime_s = mt.uptime_s;
  send(mode);

  const CounterTelemetry ct = source_.counter_telemetry();
  msgs::HkCounters c;
  c.rejected_length = saturate(ct.rejected_length, 4095);
  c.rejected_range = saturate(ct.rejected_range, 4095);
  c.rejected_stale = saturate(ct.rejected_stale, 4095);
  c.unknown_id = saturate(ct.unknown_id, 4095);
  c.tc_accepted = saturate(ct.tc_accepted, 255);
  c.tc_rejected = saturate(ct.tc_rejected, 255);
  send(c);

  msgs::HkCycle cy;
  std::uint32_t median_us = 0, max_us = 0;
  executive_.stats().take_window(median_us, max_us);
  cy.cycle_median_us = saturate(median_us, 65535);
  cy.cycle_max_us = saturate(max_us, 65535);
  cy.overruns = saturate(source_.overruns(), 65535);
  cy.cycles = static_cast<double>(executive_.counters().cycles % 65536u);
  send(cy);

  const PropulsionTelemetry pt = source_.propulsion_telemetry();
  msgs::HkPropulsion p;
  auto pct = [](double v) {
    if (!std::isfinite(v)) return 0.0;
    return std::round(std::min(std::max(v, 0.0), 100.0) * 10.0) / 10.0;
  };
  p.fuel_pct = pct(pt.fuel_pct);
  p.cathode_pct = pct(pt.cathode_pct);
  p.thruster_on = pt.thruster_on ? 1.0 : 0.0;
  p.firing_time_s = std::isfinite(pt.firing_time_s)
                        ? std::min(std::max(std::floor(pt.firing_time_s), 0.0), 4294967295.0)
                        : 0.0;
  send(p);

  const PowerTelemetry pw = source_.power_telemetry();
  if (!pw.present) return;
  // Rounded to the field's step, then clamped again: hi / step * step can land an ulp above
  // hi (6.5535 / 0.0001 * 0.0001 does), which the frame's range check refuses.
  auto clamped = [](double v, double lo, double hi, double step) {
    if (!std::isfinite(v)) return lo;
    return std::min(std::max(std::round(std::min(std::max(v, lo), hi) / step) * step, lo), hi);
  };
  msgs::HkPower w;
  w.array_power_w = clamped(pw.array_power_w, 0.0, 1300.0, 1.0);
  w.battery_soc_pct = pct(pw.battery_soc_pct);
  w.battery_valid = pw.battery_valid ? 1.0 : 0.0;
  w.propulsion_power_w = clamped(pw.propulsion_power_w, 0.0, 4000.0, 1.0);
  w.owed_impulse_n_s = clamped(pw.owed_impulse_n_s, 0.0, 65.535, 0.001);
  w.yaw_hold_impulse_n_s = clamped(pw.yaw_hold_impulse_n_s, 0.0, 1.6383, 0.0001);
  const bool yaw_hold_held = !(pw.yaw_hold_impulse_n_s <= 1.6383);  // HkDups.saturated
  send(w);

  const DupsTelemetry dt = source_.dups_telemetry();
  if (!dt.present) return;
  bool saturated = false;
  // Clamped to [lo, hi] on step; saturated notes a value beyond the range (inf included).
  auto field = [&saturated, &clamped](double v, double lo, double hi, double step) {
    if (!(v >= lo && v <= hi)) saturated = true;
    return clamped(v, lo, hi, step);
  };
  msgs::HkDups d;
  d.along_track_n_s = field(dt.along_track_n_s, 0.0, 6.5534, 0.0001);
  d.levelled_n_s = field(dt.levelled_n_s, 0.0, 6.5534, 0.0001);
  // No drag estimate yet is an unbounded endurance: the top of the range, and saturated
  // (clamped() would send a non-finite value as 0, the opposite of the truth).
  const bool unbounded = std::isinf(dt.endurance_orbits) && dt.endurance_orbits > 0.0;
  if (unbounded || yaw_hold_held) saturated = true;
  d.endurance_orbits = unbounded ? 81.9 : field(dt.endurance_orbits, 0.0, 81.9, 0.02);
  d.best_turn_steps = std::min(std::max(dt.best_turn_steps, -2), 3);
  d.aft_side = std::min<std::uint8_t>(dt.aft_side, 5);
  d.mismatches = saturate(dt.mismatches, 255);
  d.exhausted = dt.exhausted ? 1.0 : 0.0;
  d.turning = dt.turning ? 1.0 : 0.0;
  if (dt.turns > 7) saturated = true;
  d.turns = saturate(dt.turns, 7);
  d.saturated = saturated ? 1.0 : 0.0;
  send(d);

  msgs::HkDupsSides sides;
  double* side_fields[6] = {&sides.side0_pct, &sides.side1_pct, &sides.side2_pct,
                            &sides.side3_pct, &sides.side4_pct, &sides.side5_pct};
  for (std::size_t k = 0; k < 6; ++k) *side_fields[k] = clamped(dt.side_pct[k], 0.0, 100.0, 0.5);
  sides.facesheet_pct = clamped(dt.facesheet_pct, 0.0, 100.0, 0.5);
  send(sides);
}

void BuildInfoSender::run(const CycleContext&) noexcept {
  msgs::BuildInfo b;
  b.version_major = saturate(info_.version_major, 15);
  b.version_minor = saturate(info_.version_minor, 63);
  b.version_patch = saturate(info_.version_patch, 63);
  b.commit_prefix = saturate(info_.commit_prefix, 0xFFFF);
  b.build_id_prefix = saturate(info_.build_id_prefix, 0xFFFFFF);
  b.dirty = info_.dirty ? 1.0 : 0.0;
  b.slot = info_.slot <= 2 ? info_.slot : 0.0;  // an unknown slot is reported as none
  b.boot_count = saturate(info_.boot_count, 15);
  Frame f;
  if (pack_frame(b, f) && executive_.output().push(f)) ++sent_;
}

void EventSender::run(const CycleContext&) noexcept {
  for (std::uint32_t i = 0; i < per_cycle_; ++i) {
    if (executive_.output().full()) return;
    Event e;
    if (!queue_.pop(e)) return;
    msgs::Event m;
    m.event_id = static_cast<double>(e.id);
    m.severity = static_cast<double>(e.severity);
    m.sequence = e.sequence;
    m.argument = e.argument;
    Frame f;
    if (pack_frame(m, f) && executive_.output().push(f)) ++sent_;
  }
}

}  // namespace pixelrig::fsw
