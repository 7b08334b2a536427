// can_bridge: the plant's side of the bus, without sockets or ROS so that it can be tested
// alone. It turns the plant's sensor readings and actuator states into frames of
// msgs/pixelrig.dbc (the generated checked structs: never a hand-written layout) and the
// frames fsw sends back into actuator commands.
//
// Incoming frames (the node's socket accepts 0x010-0x01F and 0x020-0x03F):
//   StepAck                    returned to the stepper (who answered which step)
//   VatCommand, DupsFireCommand, HallCommand, MagnetorquerCommand
//                              applied to the plant at once (they act from the current step)
// and every bad frame is counted and ignored, never applied, never fatal:
//   wrong_length   payload length differs from the DBC's
//   unknown_id     an identifier in fsw's bands that the DBC does not define (or an
//                  extended / remote frame)
//   out_of_range   a raw value outside its signal's declared range, or a value this
//                  spacecraft's hardware cannot take (a DuPS pixel that does not exist,
//                  power above the pixel's limit, no free firing slot)
//   not_for_mission a well-formed command for an actuator this mission does not carry
//   unexpected     a well-formed frame the plant does not take (e.g. a StepTick)
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "plant/plant.hpp"
#include "plant/random_stream.hpp"
#include "sensors/scheduled_sensor.hpp"
#include "socketcan.hpp"

namespace pixelrig::sim_bridge {

struct BusCounters {
  std::uint64_t received = 0;
  std::uint64_t applied = 0;          //!< actuator commands applied
  std::uint64_t acks = 0;             //!< StepAck frames (any step, any participant)
  std::uint64_t wrong_length = 0;
  std::uint64_t unknown_id = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t not_for_mission = 0;
  std::uint64_t unexpected = 0;
  std::uint64_t stale_acks = 0;       //!< acks for another step or participant (stepper)
  std::uint64_t sent = 0;
  std::uint64_t send_failed = 0;
  std::uint64_t encode_failed = 0;    //!< a value the frame cannot carry (never expected)
  std::uint64_t garbage_sent = 0;     //!< bus_garbage fault frames
  std::uint64_t error_frames_sent = 0;  //!< error_frames fault frames
  std::uint64_t ticks_duplicated = 0;   //!< step_tick fault: a step's tick sent twice
  std::uint64_t ticks_stale = 0;        //!< step_tick fault: the step before's tick after it

  std::uint64_t rejected() const { return wrong_length + unknown_id + out_of_range; }
};

struct StepAck {
  std::uint32_t step = 0;
  std::uint8_t participant = 0;  //!< 1 fsw, 2 cage_node
  bool overrun = false;
  std::uint32_t cycle_time_us = 0;
};

enum class FrameOutcome : std::uint8_t {
  applied, ack, wrong_length, unknown_id, out_of_range, not_for_mission, unexpected
};
const char* describe(FrameOutcome outcome);

class CanBridge {
 public:
  explicit CanBridge(const plant::Plant& plant);

  //! The frames of one step, in the order they go on the bus: sensor samples due now
  //! (GyroRates, FaradayCup, Magnetometer, SunSensor, SolarArray, GnssPosition,
  //! GnssVelocity), then actuator status (VatStatus per face, DupsStatus, HallStatus) and
  //! BatteryStatus at their rates.
  std::vector<socketcan::Frame> step_frames(const plant::SensorReadings& readings,
                                            const plant::Plant& plant);
  //! StepTick(step, sim_time_s).
  socketcan::Frame step_tick(std::uint32_t step, double sim_time_s);
  //! n malformed frames for the bus_garbage fault, drawn from `stream`: unknown
  //! identifiers in the sensor band, defined sensor frames with a wrong length, defined
  //! sensor frames with random payloads. Never the stepped-time or command bands (the
  //! fault tests fsw's input checks, not its clock).
  std::vector<socketcan::Frame> garbage(std::size_t n, plant::RandomStream& stream);
  //! The error frames of an error_frames fault: what a CAN controller reports (protocol
  //! violation, error-passive, bus-off), which every node with an error filter receives.
  std::vector<socketcan::Frame> error_frames(const plant::BusErrorBurst& burst);
  //! After step k's tick, what a step_tick fault adds: the same tick again, or step k-1's
  //! (time previous_time_s) as a bus that reorders would deliver it.
  socketcan::Frame tick_fault(plant::TickFault fault, std::uint32_t step, double time_s, double previous_time_s);

  //! Handles one received frame; an ack is written to *ack.
  FrameOutcome handle(const socketcan::Frame& frame, plant::Plant& plant, StepAck* ack);

  const BusCounters& counters() const { return counters_; }
  BusCounters& counters() { return counters_; }
  //! A one-line description of the last rejected frame (for the log).
  const std::string& last_rejection() const { return last_rejection_; }

 private:
  template <class Msg>
  bool push(const Msg& msg, std::vector<socketcan::Frame>& out);
  FrameOutcome reject(FrameOutcome outcome, const socketcan::Frame& frame, const char* what);

  BusCounters counters_;
  std::string last_rejection_;
  plant::SampleClock vat_status_clock_;
  plant::SampleClock hall_status_clock_;
  plant::SampleClock battery_status_clock_;
  std::uint32_t dups_rotating_ = 0;
  std::uint32_t dups_counter_ = 0;
  std::uint32_t hall_counter_ = 0;
  std::uint32_t battery_counter_ = 0;
};

}  // namespace pixelrig::sim_bridge
