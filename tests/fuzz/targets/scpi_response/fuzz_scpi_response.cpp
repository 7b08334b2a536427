// fuzz_scpi_response: arbitrary text as what an instrument sends back and as what it is sent.
//  1. The input is a byte stream arriving from an instrument in pieces of fuzzer-chosen
//     sizes: each piece goes into a buffer, take_reply_line() takes every complete line out,
//     and each line goes to parse_measurement() (the MEAS:CURR? read-back, scpi_client.hpp).
//  2. Each of those lines is also a command line to SimulatedScpiSupply::handle() (the
//     simulated bench supply's SCPI parser, simulated_instrument.hpp, which the driver's
//     tests and `backend:=scpi_sim` talk to), and its answer goes back through step 1.
//  3. Each line is a bench's MEAS:FIELD? reply to parse_field_reply(), and a command line to
//     CageBench::handle() (cage_bench's bench instrument, bench/cage_bench.hpp).
// Why: the cage loop takes a parsed read-back as the coil current and as proof that the
// supply answers (safety's watchdog), so a reply that is not a measurement must not read as
// one; and the simulated instrument must refuse set-points beyond its limits as a real one.
// Properties asserted (abort with the reason otherwise):
//  - no crash / UB / uncaught exception;
//  - framing: a taken line holds no '\n'; what is left in the buffer holds no '\n'; the
//    lines and what is left add up to the bytes received;
//  - parse_measurement accepts only a reply that is one finite number (spaces around it
//    allowed), below SCPI's not-a-number value 9.9E37, and returns that number;
//  - handle(): its answer holds no '\n'; the model's set-points stay within the supply's
//    limits (0..max_voltage_v, |current| <= max_current_a); the answer to a lone
//    MEAS:CURR?, CURR? or VOLT? parses as a measurement;
//  - parse_field_reply accepts only three measurements separated by two commas, and leaves
//    the reading alone when it refuses;
//  - CageBench::handle(): its answer holds no '\n'; the bench's time never goes back and
//    moves at most 1 s a line (SIM:ADV's range, plus the one model sub-step it may carry);
//    its answer to a lone MEAS:FIELD? parses.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

#include "cage_bench.hpp"
#include "power_supply.hpp"
#include "scpi_client.hpp"
#include "simulated_instrument.hpp"

namespace {

using namespace pixelrig::cage;

[[noreturn]] void fail(const char* why, const std::string& text) {
  std::fprintf(stderr, "scpi_response: %s: '%s'\n", why, text.c_str());
  std::abort();
}

// The contract of parse_measurement, written independently: the whole reply, spaces aside,
// is what strtod reads as one number.
bool is_one_number(const std::string& reply, double& value) {
  const char* begin = reply.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  if (end == begin) return false;
  while (*end == ' ' || *end == '\t') ++end;
  return static_cast<std::size_t>(end - begin) == reply.size();
}

void check_measurement(const std::string& reply) {
  double value = 0.0;
  if (!parse_measurement(reply, value)) return;
  double expected = 0.0;
  if (!is_one_number(reply, expected)) fail("a reply that is not one number read as a measurement", reply);
  if (!std::isfinite(value) || std::fabs(value) >= 9.9e37) fail("a measurement that is not a finite value", reply);
  if (value != expected) fail("the measurement is not the reply's number", reply);
}

void check_instrument(SimulatedScpiSupply& instrument, const PowerSupplyModel& model, const std::string& line) {
  const std::string answer = instrument.handle(line);
  if (answer.find('\n') != std::string::npos) fail("an instrument answer with a line break", line);
  const PowerSupplyLimits& lim = model.limits();
  if (!(model.voltage_limit_v() >= 0.0 && model.voltage_limit_v() <= lim.max_voltage_v)) {
    fail("the voltage set-point left the supply's limits", line);
  }
  if (!(std::fabs(model.current_setpoint_a()) <= lim.max_current_a)) {
    fail("the current set-point left the supply's limits", line);
  }
  for (const char* query : {"MEAS:CURR?", "CURR?", "VOLT?"}) {
    if (line == query) {
      double value = 0.0;
      if (!parse_measurement(answer, value)) fail("the instrument's own answer does not parse", answer);
    }
  }
  check_measurement(answer);
}

void check_field_reply(const std::string& reply) {
  double b[3] = {7.0, 7.0, 7.0};
  const bool accepted = parse_field_reply(reply, b);
  // The contract, written independently: two commas, three parts, each a measurement.
  double expected[3] = {7.0, 7.0, 7.0};
  bool three = false;
  const std::size_t c1 = reply.find(','), c2 = c1 == std::string::npos ? c1 : reply.find(',', c1 + 1);
  if (c2 != std::string::npos && reply.find(',', c2 + 1) == std::string::npos) {
    three = parse_measurement(reply.substr(0, c1), expected[0]) &&
            parse_measurement(reply.substr(c1 + 1, c2 - c1 - 1), expected[1]) &&
            parse_measurement(reply.substr(c2 + 1), expected[2]);
  }
  if (accepted != three) fail(accepted ? "a field reply accepted that is not three readings" : "three readings refused", reply);
  for (int k = 0; k < 3; ++k) {
    if (accepted && b[k] != expected[k]) fail("a field reading is not the reply's number", reply);
    if (!accepted && b[k] != 7.0) fail("a refused field reply changed the reading", reply);
  }
}

void check_bench(CageBench& bench, const std::string& line) {
  const double before = bench.time_s();
  const std::string answer = bench.handle(line);
  if (answer.find('\n') != std::string::npos) fail("a bench answer with a line break", line);
  const double after = bench.time_s();
  // The model runs whole sub-steps and carries the rest to the next advance: a line may move
  // its clock by one sub-step more than SIM:ADV's 1 s (found by this target: ':sim:adv 1' x4).
  const double most = 1.0 + CageModelParameters{}.substep_s + 1e-9;
  if (!(after >= before && after - before <= most)) fail("the bench's time went back or jumped", line);
  if (line == "MEAS:FIELD?") {
    double b[3];
    if (!parse_field_reply(answer, b)) fail("the bench's own field answer does not parse", answer);
  }
  check_field_reply(answer);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  PowerSupplyModel model(PowerSupplyLimits{}, SquareCoilPair{});
  std::mutex model_mutex;
  SimulatedScpiSupply instrument(model, model_mutex);  // never start()ed: no socket
  CageBench bench(CageModelParameters{}, SupplyWatchdogSettings{true, 0.5, 2.0}, CageBench::Clock::stepped);
  std::string buffer;
  std::size_t received = 0, taken = 0;
  while (in.remaining_bytes() > 0) {
    const std::size_t piece = in.ConsumeIntegralInRange<std::size_t>(1, 64);
    buffer += in.ConsumeBytesAsString(piece);
    received = taken + buffer.size();
    std::string line;
    while (take_reply_line(buffer, line)) {
      if (line.find('\n') != std::string::npos) fail("a taken line with a line break", line);
      // The line, its '\n', and a '\r' before that if one was dropped.
      taken += line.size() + 1;
      if (taken + buffer.size() != received) ++taken;
      if (taken + buffer.size() != received) fail("the lines taken and the rest do not add up", line);
      check_measurement(line);
      check_instrument(instrument, model, line);
      check_field_reply(line);
      check_bench(bench, line);
    }
    if (buffer.find('\n') != std::string::npos) fail("a complete line left in the buffer", buffer);
  }
  return 0;
}
