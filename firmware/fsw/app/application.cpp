// application: construction from FswConfig, the telecommand handler, housekeeping source,
// supervisor and the service thread's work.
#include "application.hpp"

#include <bitset>
#include <cmath>
#include <stdexcept>

#include "build_info.hpp"
#include "mutants.hpp"
#include "pixelrig_catalog.hpp"
#include <cstdio>

namespace pixelrig::fsw {
namespace {

const char* reason_name(std::int32_t r) noexcept {
  switch (static_cast<ModeReason>(r)) {
    case ModeReason::kNone: return "none";
    case ModeReason::kBootComplete: return "boot complete";
    case ModeReason::kTelecommand: return "telecommand";
    case ModeReason::kSensorFailed: return "sensor failed";
    case ModeReason::kDetumbled: return "detumbled";
    case ModeReason::kLoweringTargetReached: return "lowering target reached";
    case ModeReason::kDeorbitComplete: return "de-orbit complete";
    case ModeReason::kPropellantExhausted: return "propellant exhausted";
    case ModeReason::kSensorsMissingAtBoot: return "sensors missing at boot";
    case ModeReason::kAttitudeLost: return "attitude lost";
  }
  return "?";
}

BuildInfoTelemetry identity_telemetry(const build_info::Identity& id, std::uint32_t boot_count) noexcept {
  BuildInfoTelemetry t{};
  t.version_major = id.numbers.major;
  t.version_minor = id.numbers.minor;
  t.version_patch = id.numbers.patch;
  t.commit_prefix = build_info::hex_prefix(id.compiled.commit, 4);
  t.build_id_prefix = build_info::prefix24(id.build_id);
  t.dirty = id.compiled.dirty;
  t.slot = static_cast<std::uint8_t>(id.slot);
  t.boot_count = boot_count;
  return t;
}

}  // namespace

Application::Application(const FswConfig& config, const CommandLine& cl, const auth::Key& key, FramePort& port,
                         TimeSource& time, const BootCount& boot)
    : config_(config),
      parameters_(config.parameters),
      executive_(config.executive, port, time),
      bus_(config.limits, executive_.input(), events_, &telecommand_),
      telecommand_(config.telecommand, hmac_, state_, *this, events_, executive_.output()),
      modes_(config.modes, bus_, events_),
      housekeeping_(*this, executive_),
      event_sender_(events_, executive_, config.events_per_cycle),
      persistence_(parameters_, state_, cl.params_file, config.mission_name, events_),
      supervisor_(*this),
      build_info_(identity_telemetry(build_info::running(), boot.count), executive_),
      boot_confirmation_(boot, config.healthy_cycles, *this, events_),
      p_replay_(parameters_.bind("replay_input")) {
  hmac_.set_key(key.data(), key.size());

  // The parameter file: what boot found becomes events (queued for the first cycles).
  boot_load_ = load_at_boot(cl.params_file, config.mission_name, parameters_, state_, &book_);
  // Start-up only: the service thread would otherwise write over someone else's file.
  if (!boot_load_.refusal.empty()) throw std::runtime_error("--params-file " + boot_load_.refusal);
  switch (boot_load_.main) {
    case LoadStatus::kOk:
      events_.emit(EventId::kParametersLoaded, static_cast<std::int32_t>(boot_load_.loaded));
      break;
    case LoadStatus::kMissing:
      events_.emit(boot_load_.loaded_from_backup ? EventId::kParametersLoaded : EventId::kParametersDefaulted,
                   static_cast<std::int32_t>(boot_load_.loaded));
      break;
    default:
      events_.emit(EventId::kParametersCorrupt, static_cast<std::int32_t>(boot_load_.main));
      modes_.set_fault(Fault::kParameters);
      break;
  }
  if (boot_load_.sequence_from_backup) events_.emit(EventId::kSequenceRecovered);
  if (boot_load_.sequence_lost) {
    events_.emit(EventId::kSequenceLost);
    modes_.set_fault(Fault::kReplayState);
  }
  if (cl.replay_input) parameters_.set(parameters_.decl(p_replay_).id, 1.0);

  Executive::OutputFrames& out = executive_.output();
  if (config.hall) {
    hall_ = std::make_unique<HallManoeuvreController>(*config.hall, bus_, modes_, parameters_, state_, events_, out);
    modes_.add_listener(*hall_);
  }
  if (config.bdot) {
    detumble_ = std::make_unique<DetumbleController>(*config.bdot, bus_, modes_, parameters_, events_, out,
                                                     hall_ ? static_cast<const NextMode*>(hall_.get()) : nullptr);
    modes_.add_listener(*detumble_);
  }
  if (config.firing && config.selector) {
    vat_ = std::make_unique<VatDeorbitController>(*config.firing, *config.selector, bus_, modes_, parameters_,
                                                  events_, out);
  }
  if (config.dups) {
    dups_ = std::make_unique<DupsPointingController>(*config.dups, bus_, modes_, parameters_, events_, out);
    modes_.add_listener(*dups_);
    // The propellant book: a restart keeps what was spent. Taken every kBookIntervalS: a
    // restart loses at most that much firing, which the next DupsStatus reports correct
    // (as PropellantMismatch events for the pixels fired meanwhile).
    if (book_.pixels > 0) {
      if (dups_->restore_book(book_)) {
        events_.emit(EventId::kPropellantBookLoaded, static_cast<std::int32_t>(book_.partial()));
      } else {
        events_.emit(EventId::kPropellantBookRefused, static_cast<std::int32_t>(book_.pixels));
        book_ = PropellantBook{};
      }
    }
    persistence_.keep_book(*dups_, kBookIntervalS, book_);
  }
  // Frames of identifiers bus_input does not handle never take the per-cycle budget.
  std::bitset<2048> receives, known;
  for (const msgs::MessageInfo* m = msgs::messages_begin(); m != msgs::messages_end(); ++m) {
    known.set(m->frame_id);
    if (BusInput::receives(m->frame_id)) receives.set(m->frame_id);
  }
  executive_.set_receive_filter(receives, known);
  wire_topology(*this);
}

Application::~Application() = default;

bool Application::replay_input() const noexcept { return parameters_.value(p_replay_) > 0.5; }

// ---------------------------------------------------------------------------------------
// Telecommands

TcResult Application::execute(const Telecommand& tc) noexcept {
  switch (static_cast<Opcode>(tc.opcode)) {
    case Opcode::kNoOp:
      return TcResult::kAccepted;
    case Opcode::kSetMode: {
      if (!(tc.value >= 0.0 && tc.value < static_cast<double>(kModeCount)) || tc.value != std::floor(tc.value)) {
        return TcResult::kOutOfRange;
      }
      if (modes_.mode() == Mode::kBoot) return TcResult::kNotAllowed;
      return modes_.request(static_cast<Mode>(static_cast<int>(tc.value)), ModeReason::kTelecommand) == Refusal::kNone
                 ? TcResult::kAccepted
                 : TcResult::kNotAllowed;
    }
    case Opcode::kSetParameter: {
      const SetResult r = parameters_.set(tc.argument_id, tc.value);
      if (r != SetResult::kOk) return TcResult::kOutOfRange;
      events_.emit(EventId::kParameterSet, tc.argument_id);
      return TcResult::kAccepted;
    }
    case Opcode::kArm:
      return modes_.arm() ? TcResult::kAccepted : TcResult::kNotAllowed;
    case Opcode::kFireEnable:
      return modes_.fire_enable() ? TcResult::kAccepted : TcResult::kNotAllowed;
    case Opcode::kDisarm:
      modes_.disarm(0);
      return TcResult::kAccepted;
    case Opcode::kResetCounters:
      bus_.reset_counters();
      telecommand_.reset_counters();
      overrun_offset_ = executive_.counters().overruns;
      rejected_tick_offset_length_ = executive_.counters().ticks_rejected_length;
      rejected_tick_offset_range_ = executive_.counters().ticks_rejected_range;
      unknown_offset_ = executive_.counters().frames_unknown;
      events_.emit(EventId::kCountersReset);
      return TcResult::kAccepted;
    case Opcode::kClearFaults:
      modes_.clear_faults();
      return TcResult::kAccepted;
  }
  return TcResult::kUnknownOpcode;
}

// ---------------------------------------------------------------------------------------
// Housekeeping

ModeTelemetry Application::mode_telemetry(const CycleContext& ctx) const noexcept {
  ModeTelemetry t{};
  t.mode = static_cast<std::uint8_t>(modes_.mode());
  t.mission = static_cast<std::uint8_t>(config_.mission);
  t.armed = modes_.armed();
  t.fire_enabled = modes_.fire_enabled();
  t.replay_input = replay_input();
  t.sensor_health = bus_.health();
  t.faults = modes_.faults();
  const double up = ctx.time_s - executive_.first_time_s();
  t.uptime_s = std::isfinite(up) && up > 0 ? static_cast<std::uint32_t>(std::min(up, 4294967295.0)) : 0u;
  return t;
}

CounterTelemetry Application::counter_telemetry() const noexcept {
  const InputCounters& in = bus_.counters();
  const ExecutiveCounters& ex = executive_.counters();
  CounterTelemetry t{};
  t.rejected_length = in.rejected_length + (ex.ticks_rejected_length - rejected_tick_offset_length_);
  t.rejected_range = in.rejected_range + (ex.ticks_rejected_range - rejected_tick_offset_range_);
  t.rejected_stale = in.rejected_stale;
  t.unknown_id = in.unknown_id + (ex.frames_unknown - unknown_offset_);
  t.tc_accepted = telecommand_.counters().accepted;
  t.tc_rejected = telecommand_.counters().rejected;
  return t;
}

PropulsionTelemetry Application::propulsion_telemetry() const noexcept {
  if (vat_) return vat_->propulsion();
  if (hall_) return hall_->propulsion();
  if (dups_) return dups_->propulsion();
  return PropulsionTelemetry{};
}

PowerTelemetry Application::power_telemetry() const noexcept {
  PowerTelemetry t{};
  if (!dups_) return t;  // HexSat only: the mission with a battery and a power-limited scheduler
  const SensorSamples& s = bus_.samples();
  t.present = true;
  t.array_power_w = s.array.value.power_w;
  t.battery_soc_pct = s.battery.value.state_of_charge_pct;
  t.battery_valid = bus_.healthy(Sensor::kBattery);
  t.propulsion_power_w = dups_->power_available_w();
  t.owed_impulse_n_s = dups_->owed_impulse_n_s();
  t.yaw_hold_impulse_n_s = dups_->yaw_hold_impulse_n_s();
  return t;
}

DupsTelemetry Application::dups_telemetry() const noexcept {
  DupsTelemetry t{};
  if (!dups_) return t;
  const PropellantSummary p = dups_->propellant_summary();
  const pixel_scheduler::SpacecraftConfig& sc = dups_->scheduler().config().spacecraft;
  const double side_full_kg =
      2.0 * static_cast<double>(pixel_scheduler::edge_pixels_per_half_side(sc.side_length_m, sc.pixel_radius_m)) *
      sc.pixel_mass_kg;
  const double faces_full_kg =
      static_cast<double>(pixel_scheduler::kFacesheetLines *
                          pixel_scheduler::facesheet_pixels_per_line(sc.side_length_m, sc.pixel_radius_m)) *
      sc.pixel_mass_kg;
  double edge_kg = 0.0;
  t.present = true;
  t.along_track_n_s = p.along_track_n_s;
  t.levelled_n_s = p.levelled_n_s;
  t.endurance_orbits = p.endurance_orbits;
  t.best_turn_steps = p.turn.steps;
  t.aft_side = static_cast<std::uint8_t>(p.aft_side);
  t.mismatches = dups_->account().mismatches();
  t.exhausted = p.exhausted;
  t.turning = dups_->wear_levelling().turning();
  t.turns = dups_->wear_levelling().turns();
  for (std::size_t k = 0; k < t.side_pct.size(); ++k) {
    t.side_pct[k] = 100.0 * p.budget.sides[k].propellant_kg / side_full_kg;
    edge_kg += p.budget.sides[k].propellant_kg;
  }
  t.facesheet_pct = faces_full_kg > 0.0 ? 100.0 * (p.budget.propellant_kg - edge_kg) / faces_full_kg : 0.0;
  return t;
}

std::uint64_t Application::overruns() const noexcept { return executive_.counters().overruns - overrun_offset_; }

bool Application::cycle_trusted() const noexcept {
  return !executive_.last_overrun() && (modes_.faults() & kTrustFaults) == 0;
}

// ---------------------------------------------------------------------------------------
// Supervisor

void Supervisor::run(const CycleContext& ctx) noexcept {
  Application& a = app_;
  EventQueue& ev = a.events_;
  if (!booted_) {
    booted_ = true;
    ev.emit(EventId::kBoot, static_cast<std::int32_t>(a.config_.mission));
  }
  const bool replay = a.replay_input();
  if (replay != replay_) {
    replay_ = replay;
    ev.emit(EventId::kReplayInput, replay ? 1 : 0);
  }
  if (mutants::active(Mutant::kSafeAt40pct) && ctx.time_s - a.executive_.first_time_s() >= 0.4 * mutants::run_s()) {
    a.modes_.force(Mode::kSafe, ModeReason::kSensorFailed);
  }
  const ExecutiveCounters& c = a.executive_.counters();
  // Faults latch at once; the events say how many, at most once per second.
  if (c.overruns != overruns_) a.modes_.set_fault(Fault::kOverrun);
  if (c.frames_discarded != discarded_) a.modes_.set_fault(Fault::kInputOverflow);
  if (c.receive_errors != receive_errors_ || c.send_failed + c.ack_send_failed != send_failed_) {
    a.modes_.set_fault(Fault::kBus);
  }
  if (ctx.time_s - last_report_s_ < 1.0) return;
  last_report_s_ = ctx.time_s;
  auto delta = [](std::uint64_t now, std::uint64_t& seen) {
    const std::uint64_t d = now - seen;
    seen = now;
    return static_cast<std::int32_t>(d > 8388607u ? 8388607u : d);
  };
  if (c.overruns != overruns_) ev.emit(EventId::kCycleOverrun, delta(c.overruns, overruns_));
  if (c.frames_discarded != discarded_) ev.emit(EventId::kInputOverflow, delta(c.frames_discarded, discarded_));
  const std::uint64_t ticks = c.ticks_rejected_length + c.ticks_rejected_range;
  if (ticks != ticks_rejected_) ev.emit(EventId::kTickRejected, delta(ticks, ticks_rejected_));
  if (c.receive_errors != receive_errors_) {
    receive_errors_ = c.receive_errors;
    ev.emit(EventId::kBusError, static_cast<std::int32_t>(c.last_receive_error));
  }
  const std::uint64_t sends = c.send_failed + c.ack_send_failed;
  if (sends != send_failed_) ev.emit(EventId::kSendFailed, delta(sends, send_failed_));
}

// ---------------------------------------------------------------------------------------
// Service thread

void Application::log_event(const Event& e) const noexcept {
  if (!log_) return;
  const EventInfo* info = find_event(e.id);
  char detail[128] = "";
  if (e.id == EventId::kModeChanged) {
    std::snprintf(detail, sizeof detail, " (%s -> %s: %s)", mode_name(static_cast<Mode>((e.argument >> 8) & 0xFF)),
                  mode_name(static_cast<Mode>(e.argument & 0xFF)), reason_name(e.argument >> 16));
  } else if (e.id == EventId::kSensorFailed || e.id == EventId::kSensorRecovered) {
    std::snprintf(detail, sizeof detail, " (%s)", sensor_name(static_cast<Sensor>(e.argument)));
  } else if (e.id == EventId::kTcRejected) {
    std::snprintf(detail, sizeof detail, " (%s, sequence low %d)", describe(static_cast<TcResult>(e.argument >> 16)),
                  e.argument & 0xFFFF);
  }
  std::fprintf(stderr, "fsw: t=%.3f event %u %s [%s] seq %u arg %d%s\n", e.time_s, static_cast<unsigned>(e.id),
               info != nullptr ? info->name : "?", info != nullptr ? severity_name(info->severity) : "?",
               static_cast<unsigned>(e.sequence), e.argument, detail);
}

bool Application::service_once() noexcept {
  bool did = persistence_.service();
  did = boot_confirmation_.service() || did;
  Event e;
  while (events_.pop_log(e)) {
    log_event(e);
    did = true;
  }
  return did;
}

void Application::flush() noexcept {
  CycleContext ctx{};
  persistence_.take_book();  // the last interval's firing too: a clean stop loses nothing
  persistence_.run(ctx);
  persistence_.service();
  Event e;
  while (events_.pop_log(e)) log_event(e);
}

}  // namespace pixelrig::fsw
