// bus_input: every frame fsw receives, checked before anything uses it.
//
// Runs first in the control rate group, over the frames the executive gathered for this
// cycle (at most max_frames_per_cycle; see executive.hpp). For each frame, in this order:
//   1. not a pixelrig frame (extended, remote, identifier not in msgs/pixelrig.dbc)
//                                        -> unknown_id
//   2. a pixelrig frame fsw does not receive (StepAck of the cage, other nodes' frames)
//                                        -> ignored, not an error
//   3. wrong length                      -> rejected_length
//   4. a signal outside the DBC range, non-finite, or implausible beyond it (limits
//      below: rate norm, field strength, sun vector norm, GNSS radius and speed, Faraday
//      current outside the sensor's range, the wrong number of cup faces, a battery's
//      power beyond battery_max_power_w)
//                                        -> rejected_range
//   5. stale: a rolling counter that did not move (a stuck sensor repeats itself), or, on
//      the real-time clock, a kernel receive timestamp older than max_frame_age_s
//                                        -> rejected_stale
// A rejected frame is counted and ignored: the last good sample stays, and ages. The
// counters feed HkCounters. Accepted samples are stamped with the cycle's time.
//
// Health (HkMode.sensor_health, bit = Sensor): a sensor is healthy while its last
// accepted sample is at most max_age_s old (per sensor). A sensor that stops, freezes or
// sends only garbage therefore fails within max_age_s, whatever the cause; the modes that
// need it fall back to safe (modes.hpp). Changes are reported as SensorFailed /
// SensorRecovered events. A sensor fsw has never heard from is unhealthy but not reported
// as failed until it has once been healthy.
//
// Telecommand frames (TcHeader, TcArgument, TcAuth) pass checks 3 and 4, then go to the
// TelecommandSink with their raw payload (the MAC covers the bytes as received).
// DuPS pixel reports are queued for the DuPS controller (bounded; extras counted).
//
// No heap, no exceptions in the cycle.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "events.hpp"
#include "executive.hpp"

namespace pixelrig::fsw {

enum class Sensor : std::uint8_t {
  kGyro = 0,
  kCupFace1 = 1,
  kCupFace2 = 2,
  kMagnetometer = 3,
  kSunSensor = 4,
  kSolarArray = 5,
  kGnss = 6,
  kBattery = 7,  //!< BatteryStatus (HexSat's power system)
};
inline constexpr std::size_t kSensorCount = 8;
constexpr std::uint8_t sensor_bit(Sensor s) noexcept {
  return static_cast<std::uint8_t>(1u << static_cast<unsigned>(s));
}
const char* sensor_name(Sensor s) noexcept;

struct BusInputLimits {
  std::array<double, kSensorCount> max_age_s;  //!< [s] per Sensor: older -> unhealthy
  double max_frame_age_s;        //!< [s] realtime: kernel timestamp age limit
  double gyro_max_rate_rad_s;    //!< [rad/s] |omega| above: implausible
  std::uint8_t cup_faces;        //!< 1 (1-F) or 2 (2-F); 0: no Faraday cup on this mission
  double cup_min_current_a;      //!< [A] the cup's range (faraday_cup config)
  double cup_max_current_a;      //!< [A]
  double field_min_t;            //!< [T] |B| outside [min, max]: implausible
  double field_max_t;            //!< [T]
  double sun_norm_tolerance;     //!< [-] a valid sun vector's norm within 1 +- this
  double array_max_power_w;      //!< [W]
  double battery_max_power_w;    //!< [W] |BatteryStatus.power_w| above: implausible
  double gnss_min_radius_m;      //!< [m] |r_ecef| outside: implausible
  double gnss_max_radius_m;      //!< [m]
  double gnss_min_speed_m_s;     //!< [m/s] |v_ecef| outside: implausible
  double gnss_max_speed_m_s;     //!< [m/s]
  double thruster_status_max_age_s;  //!< [s] VatStatus/HallStatus older: unknown
};

template <class T>
struct Sample {
  T value{};
  double time_s = -std::numeric_limits<double>::infinity();  //!< [s] cycle time accepted
  bool ever = false;
  int counter = -1;  //!< last accepted rolling counter (-1: none yet)
  double age_s(double now_s) const noexcept { return now_s - time_s; }
};

struct CupReadings {
  std::array<double, 2> current_a{};  //!< [A] per face
  std::uint8_t faces = 0;
};

struct SunReading {
  Eigen::Vector3d sun_b = Eigen::Vector3d::Zero();  //!< [-] unit sun direction, body
  double visible_fraction = 0.0;                    //!< [-] sigma of the solar disc
  bool sun_valid = false;                           //!< the sensor sees the Sun
};

struct ArrayReading {
  double power_w = 0.0, voltage_v = 0.0, current_a = 0.0;
};

struct BatteryReading {
  double state_of_charge_pct = 0.0;  //!< [%]
  double power_w = 0.0;              //!< [W] into the battery, - discharging
  double voltage_v = 0.0;            //!< [V]
};

struct GnssReading {
  Eigen::Vector3d position_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ecef_m_s = Eigen::Vector3d::Zero();
  double position_time_s = -std::numeric_limits<double>::infinity();
  double velocity_time_s = -std::numeric_limits<double>::infinity();
};

struct VatStatusReading {
  std::array<double, 4> quadrant_fuel_pct{};  //!< [%]
  std::uint8_t active_quadrant = 4;
  bool fault = false;
  std::uint8_t pixels_spent = 0;
};

struct HallStatusReading {
  bool firing = false;
  std::uint8_t fault = 0;
  double anode_propellant_g = 0.0, cathode_xenon_g = 0.0;
};

struct DupsPixelReport {
  std::uint16_t pixel;
  double fuel_pct;       //!< [%]
  std::uint8_t health;   //!< 0 ok, 1 spent, 2 failed
  bool firing;
};

struct SensorSamples {
  Sample<Eigen::Vector3d> gyro;          //!< [rad/s] omega_b
  Sample<CupReadings> cup;
  Sample<Eigen::Vector3d> field;         //!< [T] B_b
  Sample<SunReading> sun;
  Sample<ArrayReading> array;
  Sample<BatteryReading> battery;
  Sample<GnssReading> gnss;              //!< time_s: the older of position and velocity
  std::array<Sample<VatStatusReading>, 2> vat;  //!< per face
  Sample<HallStatusReading> hall;
  static constexpr std::size_t kMaxDupsReports = 64;
  std::array<DupsPixelReport, kMaxDupsReports> dups_reports{};  //!< this cycle's
  std::size_t dups_report_count = 0;
  std::uint16_t dups_pixels_spent = 0, dups_pixels_failed = 0;
};

struct InputCounters {
  std::uint64_t accepted = 0;
  std::uint64_t rejected_length = 0;
  std::uint64_t rejected_range = 0;
  std::uint64_t rejected_stale = 0;
  std::uint64_t unknown_id = 0;
  std::uint64_t ignored = 0;
  std::uint64_t dups_reports_dropped = 0;
};

//! Telecommand frames, after the length and range checks, raw payload included.
class TelecommandSink {
 public:
  virtual ~TelecommandSink() = default;
  virtual void on_telecommand_frame(const Frame& frame, double now_s) noexcept = 0;
};

class BusInput final : public Component {
 public:
  //! The identifiers bus_input handles (sensors, thruster status, telecommands) -- the
  //! executive's receive filter; frames on any other identifier are counted as unknown
  //! (or, if a pixelrig frame of another node, ignored) by the application.
  static bool receives(std::uint32_t id) noexcept;
  BusInput(const BusInputLimits& limits, const Executive::InputFrames& input, EventQueue& events,
           TelecommandSink* telecommands) noexcept;
  const char* name() const noexcept override { return "bus_input"; }
  void run(const CycleContext& ctx) noexcept override;

  //! One frame (run() calls it for each gathered frame; tests call it directly).
  void process(const Frame& f, const CycleContext& ctx) noexcept;
  //! Re-evaluates health at ctx.time_s and reports changes (run() calls it after the frames).
  void update_health(const CycleContext& ctx) noexcept;

  const SensorSamples& samples() const noexcept { return samples_; }
  std::uint8_t health() const noexcept { return health_; }
  bool healthy(Sensor s) const noexcept { return (health_ & sensor_bit(s)) != 0; }
  const InputCounters& counters() const noexcept { return counters_; }
  void reset_counters() noexcept { counters_ = InputCounters{}; }
  const BusInputLimits& limits() const noexcept { return limits_; }

 private:
  bool stale_by_timestamp(const Frame& f, const CycleContext& ctx) const noexcept;
  //! Stores an accepted sample: its value, the cycle's time and its rolling counter.
  template <class T>
  static void accept(Sample<T>& s, const T& value, double now_s, int counter) noexcept;
  //! Counter check: true (and counted) when the counter did not move.
  template <class T>
  bool stuck(Sample<T>& s, int counter) noexcept;

  BusInputLimits limits_;
  const Executive::InputFrames& input_;
  EventQueue& events_;
  TelecommandSink* telecommands_;
  SensorSamples samples_;
  InputCounters counters_;
  std::uint8_t health_ = 0;
  std::uint8_t ever_healthy_ = 0;
};

}  // namespace pixelrig::fsw
