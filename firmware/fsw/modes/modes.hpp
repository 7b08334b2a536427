// modes: fsw's mode machine, the two-step thruster interlock and the latched faults.
//
// Modes (HkMode.mode, msgs/pixelrig.dbc) and which mission flies which:
//   0 boot             all      start-up; no actuator commanded
//   1 safe             all      nothing fires; magnetorquers off; disarmed on entry
//   2 detumble         hexsat, pogsat    B-dot with the magnetorquers
//   3 vat_deorbit      cubedealps        Faraday-cup criterion + quadrant selector -> VatCommand
//   4 nadir_pointing   hexsat            attitude reference + controller + DuPS, drag compensation
//   5 ground_tracking  hexsat            active ground tracking of the configured targets (nadir between them)
//   6 orbit_lowering   pogsat            Hall thruster, full-sun gated (phase 1)
//   7 station_keeping  pogsat            phase 2: raise from 210 km back to 260 km
//   8 hall_deorbit     pogsat            phase 3: down to 75 km
//   9 drag_comp_exhausted hexsat         Nadir held with what is left (the facesheets), no drag
//                                        compensation: along-track authority is gone
//
// Transitions, each recorded as a ModeChanged event with its reason (ModeReason):
//   boot -> modes.after_boot        kBootComplete, boot_duration_s after the first cycle,
//                                   if that mode's sensors are healthy, else
//   boot -> safe                    kSensorsMissingAtBoot
//   any -> safe                     kSensorFailed: a sensor the mode needs is unhealthy
//                                   (bus_input.hpp); the fault bit kSensor latches
//   any -> X                        kTelecommand (SetMode): X flown by this mission, not
//                                   boot, its sensors healthy, and the mission controller
//                                   agrees (ModeListener::may_enter), else NotAllowed
//   detumble -> modes.after_detumble kDetumbled: |omega| below the exit rate for the
//                                   confirmation time (detumble controller)
//   orbit_lowering -> station_keeping kLoweringTargetReached (hall controller)
//   hall_deorbit -> safe            kDeorbitComplete (hall controller)
//   vat_deorbit -> safe, ... -> safe kPropellantExhausted
//   nadir_pointing, ground_tracking -> safe  kAttitudeLost (no attitude fix for too long)
//   nadir_pointing, ground_tracking -> drag_comp_exhausted  kPropellantExhausted (dups_pointing:
//                                   the levelled along-track impulse is gone; event
//                                   DragCompExhausted, fault bit kPropellant)
// A mode is left for safe at once when its sensors fail; safe is left only by telecommand
// (or boot's after_boot): recovering sensors do not re-enter a mode by themselves.
//
// Interlock: nothing fires unless armed AND fire-enabled AND in a thrusting mode. Arm and
// FireEnable are separate telecommands (FireEnable only once armed; neither in boot);
// Disarm clears both; entering safe clears both.
//
// Faults (HkMode.faults): latched bits, cleared by the ClearFaults telecommand.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "bus_input.hpp"
#include "events.hpp"
#include "executive.hpp"

namespace pixelrig::fsw {

enum class Mission : std::uint8_t { kCubeDeAlps = 0, kHexSat = 1, kPogSat = 2 };
const char* mission_name(Mission m) noexcept;  //!< "cubedealps", "hexsat", "pogsat"

enum class Mode : std::uint8_t {
  kBoot = 0,
  kSafe = 1,
  kDetumble = 2,
  kVatDeorbit = 3,
  kNadirPointing = 4,
  kGroundTracking = 5,
  kOrbitLowering = 6,
  kStationKeeping = 7,
  kHallDeorbit = 8,
  kDragCompExhausted = 9,
};
inline constexpr std::size_t kModeCount = 10;
const char* mode_name(Mode m) noexcept;  //!< configuration names: "safe", "vat_deorbit", ...
//! Modes in which the interlock may let a thruster fire.
bool thrusting(Mode m) noexcept;

enum class ModeReason : std::uint8_t {
  kNone = 0,
  kBootComplete = 1,
  kTelecommand = 2,
  kSensorFailed = 3,
  kDetumbled = 4,
  kLoweringTargetReached = 5,
  kDeorbitComplete = 6,
  kPropellantExhausted = 7,
  kSensorsMissingAtBoot = 8,
  kAttitudeLost = 9,  //!< HexSat: no attitude fix for too long (navigation.hpp)
};

enum class Fault : std::uint8_t {
  kSensor = 1u << 0,        //!< a sensor a mode needed failed
  kParameters = 1u << 1,    //!< parameter file corrupt or not writable
  kOverrun = 1u << 2,       //!< a cycle overran its period
  kInputOverflow = 1u << 3, //!< more frames than the per-cycle budget
  kThruster = 1u << 4,      //!< a thruster reports a fault
  kBus = 1u << 5,           //!< CAN controller errors or frames not sent
  kPropellant = 1u << 6,    //!< propellant exhausted, or a report disagrees with fsw's book
  kReplayState = 1u << 7,   //!< telecommand sequence state lost
};

struct ModeConfig {
  Mission mission;
  std::array<bool, kModeCount> available;              //!< modes this mission flies
  std::array<std::uint8_t, kModeCount> required_sensors;  //!< sensor bits per mode
  Mode after_boot;
  Mode after_detumble;
  double boot_duration_s;  //!< [s]
};

//! The modes a mission flies and the sensors each needs (cup_faces: 1 or 2 for
//! Cube-de-ALPS; hall_sun_from_array: POGSat's gate reads the array's power, else the
//! sun sensor).
ModeConfig default_mode_config(Mission mission, std::uint8_t cup_faces, bool hall_sun_from_array) noexcept;

//! Mission controllers take part in transitions: they may veto entering a mode and are
//! told of every transition (to reset their state).
class ModeListener {
 public:
  virtual ~ModeListener() = default;
  virtual bool may_enter(Mode, ModeReason) noexcept { return true; }
  virtual void entered(Mode /*from*/, Mode /*to*/, ModeReason) noexcept {}
};

enum class Refusal : std::uint8_t { kNone, kNotFlown, kSensors, kVetoed, kBoot };

class ModeManager final : public Component {
 public:
  static constexpr std::size_t kMaxListeners = 4;

  ModeManager(const ModeConfig& config, const BusInput& input, EventQueue& events) noexcept;
  const char* name() const noexcept override { return "modes"; }
  //! Control group, after bus_input: boot completion, sensor fallback.
  void run(const CycleContext& ctx) noexcept override;
  bool add_listener(ModeListener& l) noexcept;

  Mode mode() const noexcept { return mode_; }
  //! A transition: checks the mission, the sensors and the listeners; kNone if made (or
  //! already in that mode).
  Refusal request(Mode to, ModeReason reason) noexcept;
  //! Unconditional (fallbacks to safe).
  void force(Mode to, ModeReason reason) noexcept;

  bool arm() noexcept;          //!< false in boot
  bool fire_enable() noexcept;  //!< false unless armed
  void disarm(std::int32_t reason) noexcept;
  bool armed() const noexcept { return armed_; }
  bool fire_enabled() const noexcept { return fire_enabled_; }
  //! The interlock: armed, fire-enabled and in a thrusting mode.
  bool may_fire() const noexcept { return armed_ && fire_enabled_ && thrusting(mode_); }

  void set_fault(Fault f) noexcept { faults_ = static_cast<std::uint8_t>(faults_ | static_cast<std::uint8_t>(f)); }
  std::uint8_t faults() const noexcept { return faults_; }
  void clear_faults() noexcept;
  const ModeConfig& config() const noexcept { return config_; }
  double mode_since_s() const noexcept { return since_s_; }
  std::uint32_t transitions() const noexcept { return transitions_; }

 private:
  void enter(Mode to, ModeReason reason) noexcept;
  bool sensors_ok(Mode m) const noexcept;

  ModeConfig config_;
  const BusInput& input_;
  EventQueue& events_;
  std::array<ModeListener*, kMaxListeners> listeners_{};
  std::size_t listener_count_ = 0;
  Mode mode_ = Mode::kBoot;
  bool started_ = false;
  double first_s_ = 0.0;
  double now_s_ = 0.0;
  double since_s_ = 0.0;
  bool armed_ = false;
  bool fire_enabled_ = false;
  std::uint8_t faults_ = 0;
  std::uint32_t transitions_ = 0;
};

}  // namespace pixelrig::fsw
