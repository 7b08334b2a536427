// telemetry: fsw's housekeeping and event frames (msgs/pixelrig.dbc, band 0x280-0x3FF).
//
//   Housekeeping (rate group "housekeeping", 1 Hz): HkMode, HkCounters, HkCycle,
//   HkPropulsion, and HkPower, HkDups and HkDupsSides where the mission reports power and
//   flies the DuPS (HexSat; each field clamped to its range, and HkDups.saturated says when
//   one was), built from what a
//   HousekeepingSource reports (the application gathers
//   it from the modules) and from the executive's cycle statistics:
//     HkCycle.cycle_median_us / cycle_max_us  over the cycles since the last HkCycle,
//     HkCycle.overruns                        since boot (or the last reset), saturating,
//     HkCycle.cycles                          since boot, modulo 65536.
//   HkCounters' fields saturate at their bit width (4095 or 255), never wrap.
//   EventSender (rate group "control"): up to events_per_cycle queued events per cycle
//   as Event frames, oldest first.
//   BuildInfoSender (rate group "identity": the first cycle, then every 10 s): BuildInfo,
//   which build flies (version numbers, commit and build-id prefixes, dirty), from which
//   slot, after how many unconfirmed boots; values taken once at start-up, each saturated
//   at its field's width (a version 16.0.0 is sent as 15.0.0, boot count 20 as 15).
// Both components append frames to the executive's output list; nothing here blocks.
#pragma once

#include <array>
#include <cstdint>

#include "events.hpp"
#include "executive.hpp"

namespace pixelrig::fsw {

struct ModeTelemetry {
  std::uint8_t mode;
  std::uint8_t mission;
  bool armed;
  bool fire_enabled;
  bool replay_input;
  std::uint8_t sensor_health;  //!< bit per sensor, 1 = healthy (HkMode.sensor_health)
  std::uint8_t faults;         //!< latched fault bits (modes.hpp Fault)
  std::uint32_t uptime_s;      //!< [s]
};

struct CounterTelemetry {
  std::uint64_t rejected_length;
  std::uint64_t rejected_range;
  std::uint64_t rejected_stale;
  std::uint64_t unknown_id;
  std::uint64_t tc_accepted;
  std::uint64_t tc_rejected;
};

struct PropulsionTelemetry {
  double fuel_pct;       //!< [%] propellant (anode) left, fsw's estimate
  double cathode_pct;    //!< [%] cathode propellant left (POGSat), else 0
  bool thruster_on;      //!< commanded this cycle
  double firing_time_s;  //!< [s] total time commanded on since boot
};

struct PowerTelemetry {
  bool present;               //!< the mission reports power (HexSat); false: no HkPower
  double array_power_w;       //!< [W] last accepted SolarArray power
  double battery_soc_pct;     //!< [%] last accepted BatteryStatus state of charge
  bool battery_valid;         //!< BatteryStatus fresh
  double propulsion_power_w;  //!< [W] what the thruster scheduler was given
  double owed_impulse_n_s;    //!< [N s] drag impulse owed (HexSat), >= 0
  double yaw_hold_impulse_n_s;//!< [N s] in-plane impulse accepted off the demand to hold yaw
                              //!< (the scheduler's force slack), since boot
};

//! The DuPS's propellant account (HexSat; propellant_account.hpp) for HkDups and HkDupsSides.
struct DupsTelemetry {
  bool present;                    //!< the mission flies the DuPS; false: neither frame
  double along_track_n_s;          //!< [N s] at the current attitude
  double levelled_n_s;             //!< [N s] every side spent while aft
  double endurance_orbits;         //!< [orbits] levelled over the mean drag (+inf: no drag yet)
  int best_turn_steps;             //!< -2 .. 3
  std::uint8_t aft_side;           //!< 0 .. 5
  std::uint32_t mismatches;        //!< reports off the book
  bool exhausted;
  bool turning;                    //!< a wear-levelling yaw turn is flown
  std::uint32_t turns;             //!< wear-levelling turns since boot
  std::array<double, 6> side_pct;  //!< [%] of a full side
  double facesheet_pct;            //!< [%] of the full facesheets
};

struct BuildInfoTelemetry {
  std::uint32_t version_major;    //!< project version numbers of the build's version string
  std::uint32_t version_minor;
  std::uint32_t version_patch;
  std::uint32_t commit_prefix;    //!< the commit's first 4 hex digits as a number
  std::uint32_t build_id_prefix;  //!< the ELF build-id's first 6 hex digits as a number
  bool dirty;                     //!< built from a modified tree
  std::uint8_t slot;              //!< 0 none, 1 a, 2 b (build_info::Slot)
  std::uint32_t boot_count;       //!< the boot counter as fsw found it at start-up
};

class HousekeepingSource {
 public:
  virtual ~HousekeepingSource() = default;
  virtual ModeTelemetry mode_telemetry(const CycleContext& ctx) const noexcept = 0;
  virtual CounterTelemetry counter_telemetry() const noexcept = 0;
  virtual PropulsionTelemetry propulsion_telemetry() const noexcept = 0;
  virtual PowerTelemetry power_telemetry() const noexcept = 0;
  virtual DupsTelemetry dups_telemetry() const noexcept = 0;
  //! Overruns since boot or the last counter reset.
  virtual std::uint64_t overruns() const noexcept = 0;
};

struct TelemetryCounters {
  std::uint64_t hk_sent = 0;
  std::uint64_t events_sent = 0;
  std::uint64_t pack_failed = 0;  //!< a value the frame refused (a bug; counted, not sent)
};

class Housekeeping final : public Component {
 public:
  Housekeeping(const HousekeepingSource& source, Executive& executive) noexcept
      : source_(source), executive_(executive) {}
  const char* name() const noexcept override { return "housekeeping"; }
  void run(const CycleContext& ctx) noexcept override;
  const TelemetryCounters& counters() const noexcept { return counters_; }

 private:
  template <class M>
  void send(const M& m) noexcept;

  const HousekeepingSource& source_;
  Executive& executive_;
  TelemetryCounters counters_;
};

class EventSender final : public Component {
 public:
  EventSender(EventQueue& queue, Executive& executive, std::uint32_t events_per_cycle) noexcept
      : queue_(queue), executive_(executive), per_cycle_(events_per_cycle) {}
  const char* name() const noexcept override { return "events"; }
  void run(const CycleContext& ctx) noexcept override;
  std::uint64_t sent() const noexcept { return sent_; }

 private:
  EventQueue& queue_;
  Executive& executive_;
  std::uint32_t per_cycle_;
  std::uint64_t sent_ = 0;
};

class BuildInfoSender final : public Component {
 public:
  BuildInfoSender(const BuildInfoTelemetry& info, Executive& executive) noexcept
      : info_(info), executive_(executive) {}
  const char* name() const noexcept override { return "build_info"; }
  void run(const CycleContext& ctx) noexcept override;
  std::uint64_t sent() const noexcept { return sent_; }
  const BuildInfoTelemetry& info() const noexcept { return info_; }

 private:
  BuildInfoTelemetry info_;
  Executive& executive_;
  std::uint64_t sent_ = 0;
};

//! First in the control group: stamps the cycle's time on the events emitted in it.
class EventClock final : public Component {
 public:
  explicit EventClock(EventQueue& queue) noexcept : queue_(queue) {}
  const char* name() const noexcept override { return "event_clock"; }
  void run(const CycleContext& ctx) noexcept override { queue_.set_time(ctx.time_s); }

 private:
  EventQueue& queue_;
};

//! Saturating narrow: min(v, max).
constexpr double saturate(std::uint64_t v, std::uint64_t max) noexcept {
  return static_cast<double>(v < max ? v : max);
}

}  // namespace pixelrig::fsw
