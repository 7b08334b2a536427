// application: fsw as one object -- every module, built from FswConfig at start-up and
// wired into the executive's rate groups by topology.cpp; the telecommand handler and the
// housekeeping source; the supervisor that turns the executive's counters into faults and
// events; which cycles count towards confirming this build (TrustSource, boot_count.hpp);
// and the service thread's work (parameter persistence, the boot counter, the event log).
//
// Start-up (the constructor): heap, exceptions and file I/O allowed -- parameter table,
// parameter file (load_at_boot, events for what it found), key, the mission's
// controllers, the build's identity (build_info::running(): BuildInfo's values). After it, run_cycle() allocates nothing, throws nothing and does no
// blocking I/O (app_test proves the first for every mission, OpenSSL included).
#pragma once

#include <csignal>
#include <cstdint>
#include <memory>
#include <string>

#include "auth.hpp"
#include "boot_count.hpp"
#include "bus_input.hpp"
#include "configuration.hpp"
#include "detumble.hpp"
#include "dups_pointing.hpp"
#include "events.hpp"
#include "executive.hpp"
#include "hall_manoeuvre.hpp"
#include "modes.hpp"
#include "parameter_file.hpp"
#include "parameters.hpp"
#include "telecommand.hpp"
#include "telemetry.hpp"
#include "vat_deorbit.hpp"

namespace pixelrig::fsw {

class Application;

//! Per cycle, after the controllers: the executive's and the service thread's counters as
//! latched faults and (rate-limited) events; the Boot and ReplayInput events.
class Supervisor final : public Component {
 public:
  explicit Supervisor(Application& app) noexcept : app_(app) {}
  const char* name() const noexcept override { return "supervisor"; }
  void run(const CycleContext& ctx) noexcept override;

 private:
  Application& app_;
  bool booted_ = false;
  std::uint64_t overruns_ = 0, discarded_ = 0, ticks_rejected_ = 0, receive_errors_ = 0, send_failed_ = 0;
  bool replay_ = false;
  double last_report_s_ = -1e300;
};

class Application final : public HousekeepingSource, public TelecommandHandler, public TrustSource {
 public:
  //! boot: the boot counter main read (--boot-count-file); none by default (tests, bench).
  Application(const FswConfig& config, const CommandLine& cl, const auth::Key& key, FramePort& port,
              TimeSource& time, const BootCount& boot = BootCount{});
  ~Application() override;
  Application(const Application&) = delete;
  Application& operator=(const Application&) = delete;

  //! One cycle of the executive (see executive.hpp); false on a stop request.
  bool run_cycle(const volatile std::sig_atomic_t* stop) noexcept { return executive_.run_cycle(stop); }
  //! The service thread's work, once: persistence, then the event log. Returns true if
  //! it did something.
  bool service_once() noexcept;
  //! Shutdown: hands the latest state to persistence and writes it (call after the cycle
  //! loop ended, with the service thread stopped).
  void flush() noexcept;

  // HousekeepingSource
  ModeTelemetry mode_telemetry(const CycleContext& ctx) const noexcept override;
  CounterTelemetry counter_telemetry() const noexcept override;
  PropulsionTelemetry propulsion_telemetry() const noexcept override;
  PowerTelemetry power_telemetry() const noexcept override;
  DupsTelemetry dups_telemetry() const noexcept override;
  std::uint64_t overruns() const noexcept override;
  // TelecommandHandler
  TcResult execute(const Telecommand& tc) noexcept override;
  // TrustSource: the cycle just run met its deadline and no fault of kTrustFaults is latched.
  bool cycle_trusted() const noexcept override;
  //! Faults that say the build itself is not to be trusted: it cannot keep its deadlines, or
  //! cannot read or write its own state. Sensor, thruster, bus, propellant and input-flood
  //! faults are the spacecraft's: another build would meet them too.
  //! [s] of cycle time between takes of the propellant book for the parameter file: 10 s
  //! of lost firing at a restart against a write (two fsyncs) every 10 s while firing.
  static constexpr double kBookIntervalS = 10.0;
  static constexpr std::uint8_t kTrustFaults =
      static_cast<std::uint8_t>(Fault::kOverrun) | static_cast<std::uint8_t>(Fault::kParameters);

  Executive& executive() noexcept { return executive_; }
  const FswConfig& config() const noexcept { return config_; }
  ModeManager& modes() noexcept { return modes_; }
  const BusInput& bus_input() const noexcept { return bus_; }
  ParameterStore& parameters() noexcept { return parameters_; }
  const PersistentState& state() const noexcept { return state_; }
  EventQueue& events() noexcept { return events_; }
  const TelecommandProcessor& telecommands() const noexcept { return telecommand_; }
  const ParameterPersistence& persistence() const noexcept { return persistence_; }
  const BootLoad& boot_load() const noexcept { return boot_load_; }
  const BuildInfoSender& build_info() const noexcept { return build_info_; }
  const BootConfirmation& boot_confirmation() const noexcept { return boot_confirmation_; }
  DetumbleController* detumble() noexcept { return detumble_.get(); }
  VatDeorbitController* vat() noexcept { return vat_.get(); }
  HallManoeuvreController* hall() noexcept { return hall_.get(); }
  DupsPointingController* dups() noexcept { return dups_.get(); }
  bool replay_input() const noexcept;
  //! stderr lines for the event log (service thread); set false to silence (tests, bench).
  void set_log(bool on) noexcept { log_ = on; }

 private:
  friend class Supervisor;
  friend void wire_topology(Application& app);
  void log_event(const Event& e) const noexcept;

  FswConfig config_;
  EventQueue events_;
  EventClock event_clock_{events_};
  ParameterStore parameters_;
  PersistentState state_;
  PropellantBook book_;  //!< the propellant book the parameter file held at boot
  BootLoad boot_load_;
  auth::HmacSha256 hmac_;
  Executive executive_;
  BusInput bus_;
  TelecommandProcessor telecommand_;
  ModeManager modes_;
  Housekeeping housekeeping_;
  EventSender event_sender_;
  ParameterPersistence persistence_;
  Supervisor supervisor_;
  BuildInfoSender build_info_;
  BootConfirmation boot_confirmation_;
  std::unique_ptr<HallManoeuvreController> hall_;
  std::unique_ptr<DetumbleController> detumble_;
  std::unique_ptr<VatDeorbitController> vat_;
  std::unique_ptr<DupsPointingController> dups_;
  std::size_t p_replay_;
  std::uint64_t overrun_offset_ = 0;
  std::uint64_t rejected_tick_offset_length_ = 0, rejected_tick_offset_range_ = 0;
  std::uint64_t unknown_offset_ = 0;
  bool log_ = true;
};

//! The one place where components meet rate groups (topology.cpp).
void wire_topology(Application& app);

}  // namespace pixelrig::fsw
