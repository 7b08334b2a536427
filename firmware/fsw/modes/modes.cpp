// modes: mode machine, interlock, faults.
#include "modes.hpp"

namespace pixelrig::fsw {

const char* mission_name(Mission m) noexcept {
  switch (m) {
    case Mission::kCubeDeAlps: return "cubedealps";
    case Mission::kHexSat: return "hexsat";
    case Mission::kPogSat: return "pogsat";
  }
  return "?";
}

const char* mode_name(Mode m) noexcept {
  switch (m) {
    case Mode::kBoot: return "boot";
    case Mode::kSafe: return "safe";
    case Mode::kDetumble: return "detumble";
    case Mode::kVatDeorbit: return "vat_deorbit";
    case Mode::kNadirPointing: return "nadir_pointing";
    case Mode::kGroundTracking: return "ground_tracking";
    case Mode::kOrbitLowering: return "orbit_lowering";
    case Mode::kStationKeeping: return "station_keeping";
    case Mode::kHallDeorbit: return "hall_deorbit";
    case Mode::kDragCompExhausted: return "drag_comp_exhausted";
  }
  return "?";
}

bool thrusting(Mode m) noexcept {
  switch (m) {
    case Mode::kVatDeorbit:
    case Mode::kNadirPointing:
    case Mode::kGroundTracking:
    case Mode::kOrbitLowering:
    case Mode::kStationKeeping:
    case Mode::kHallDeorbit:
    case Mode::kDragCompExhausted:  // attitude with the facesheet pixels
      return true;
    default:
      return false;
  }
}

ModeConfig default_mode_config(Mission mission, std::uint8_t cup_faces, bool hall_sun_from_array) noexcept {
  ModeConfig c{};
  c.mission = mission;
  c.available[static_cast<std::size_t>(Mode::kBoot)] = true;
  c.available[static_cast<std::size_t>(Mode::kSafe)] = true;
  auto need = [&](Mode m, std::uint8_t bits) {
    c.available[static_cast<std::size_t>(m)] = true;
    c.required_sensors[static_cast<std::size_t>(m)] = bits;
  };
  const std::uint8_t gyro = sensor_bit(Sensor::kGyro), mag = sensor_bit(Sensor::kMagnetometer),
                     sun = sensor_bit(Sensor::kSunSensor), array = sensor_bit(Sensor::kSolarArray),
                     gnss = sensor_bit(Sensor::kGnss), cup1 = sensor_bit(Sensor::kCupFace1),
                     cup2 = sensor_bit(Sensor::kCupFace2);
  switch (mission) {
    case Mission::kCubeDeAlps:
      need(Mode::kVatDeorbit, static_cast<std::uint8_t>(gyro | cup1 | (cup_faces > 1 ? cup2 : 0)));
      c.after_boot = Mode::kSafe;
      c.after_detumble = Mode::kSafe;
      break;
    case Mission::kHexSat: {
      need(Mode::kDetumble, mag);
      const auto pointing = static_cast<std::uint8_t>(gyro | mag | sun | array | gnss);
      need(Mode::kNadirPointing, pointing);
      need(Mode::kGroundTracking, pointing);
      need(Mode::kDragCompExhausted, pointing);
      c.after_boot = Mode::kDetumble;
      c.after_detumble = Mode::kNadirPointing;
      break;
    }
    case Mission::kPogSat: {
      need(Mode::kDetumble, mag);
      const auto hall = static_cast<std::uint8_t>(gnss | (hall_sun_from_array ? array : sun));
      need(Mode::kOrbitLowering, hall);
      need(Mode::kStationKeeping, hall);
      need(Mode::kHallDeorbit, hall);
      c.after_boot = Mode::kDetumble;
      c.after_detumble = Mode::kOrbitLowering;
      break;
    }
  }
  c.boot_duration_s = 1.0;
  return c;
}

ModeManager::ModeManager(const ModeConfig& config, const BusInput& input, EventQueue& events) noexcept
    : config_(config), input_(input), events_(events) {}

bool ModeManager::add_listener(ModeListener& l) noexcept {
  if (listener_count_ >= kMaxListeners) return false;
  listeners_[listener_count_++] = &l;
  return true;
}

bool ModeManager::sensors_ok(Mode m) const noexcept {
  const std::uint8_t need = config_.required_sensors[static_cast<std::size_t>(m)];
  return (input_.health() & need) == need;
}

void ModeManager::enter(Mode to, ModeReason reason) noexcept {
  const Mode from = mode_;
  mode_ = to;
  since_s_ = now_s_;
  ++transitions_;
  events_.emit(EventId::kModeChanged, static_cast<std::int32_t>(reason) * 65536 +
                                          static_cast<std::int32_t>(from) * 256 + static_cast<std::int32_t>(to));
  if (to == Mode::kSafe && (armed_ || fire_enabled_)) disarm(1);
  for (std::size_t i = 0; i < listener_count_; ++i) listeners_[i]->entered(from, to, reason);
}

Refusal ModeManager::request(Mode to, ModeReason reason) noexcept {
  const auto i = static_cast<std::size_t>(to);
  if (i >= kModeCount || !config_.available[i]) return Refusal::kNotFlown;
  if (to == Mode::kBoot) return Refusal::kBoot;
  if (to == mode_) return Refusal::kNone;
  if (!sensors_ok(to)) return Refusal::kSensors;
  for (std::size_t k = 0; k < listener_count_; ++k) {
    if (!listeners_[k]->may_enter(to, reason)) return Refusal::kVetoed;
  }
  enter(to, reason);
  return Refusal::kNone;
}

void ModeManager::force(Mode to, ModeReason reason) noexcept {
  if (to != mode_) enter(to, reason);
}

void ModeManager::run(const CycleContext& ctx) noexcept {
  now_s_ = ctx.time_s;
  if (!started_) {
    started_ = true;
    first_s_ = ctx.time_s;
    since_s_ = ctx.time_s;
  }
  if (mode_ == Mode::kBoot) {
    if (ctx.time_s - first_s_ < config_.boot_duration_s - 1e-9) return;  // 1e-9: sums of 0.1 s
    if (request(config_.after_boot, ModeReason::kBootComplete) != Refusal::kNone) {
      force(Mode::kSafe, ModeReason::kSensorsMissingAtBoot);
    }
    return;
  }
  if (!sensors_ok(mode_)) {
    set_fault(Fault::kSensor);
    force(Mode::kSafe, ModeReason::kSensorFailed);
  }
}

bool ModeManager::arm() noexcept {
  if (mode_ == Mode::kBoot) return false;
  if (!armed_) events_.emit(EventId::kArmed);
  armed_ = true;
  return true;
}

bool ModeManager::fire_enable() noexcept {
  if (!armed_) return false;
  if (!fire_enabled_) events_.emit(EventId::kFireEnabled);
  fire_enabled_ = true;
  return true;
}

void ModeManager::disarm(std::int32_t reason) noexcept {
  armed_ = false;
  fire_enabled_ = false;
  events_.emit(EventId::kDisarmed, reason);
}

void ModeManager::clear_faults() noexcept {
  events_.emit(EventId::kFaultsCleared, faults_);
  faults_ = 0;
}

}  // namespace pixelrig::fsw
