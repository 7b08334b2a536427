// scpi: the lab-hardware driver for programmable bench supplies over SCPI on TCP (raw
// socket, port 5025 on most instruments), one line per message, '\n' terminated.
//
// ScpiClient: one connection. Every write and query has a timeout; on a timeout or a
// socket error the connection is dropped (a late reply must not be read as the answer to
// the next query) and the next call reconnects, at most once per reconnect_interval_ms.
// ScpiSupply: one coil-pair supply in constant-current mode:
//   VOLT <v> (compliance), CURR <a> (magnitude), OUTP:REL:POL NORM|REV (polarity relay,
//   the Keysight form), OUTP ON|OFF, MEAS:CURR? (read-back).
// Limits are enforced by the caller (safety/) before anything is sent here.
#pragma once

#include <cstdint>
#include <string>

namespace pixelrig::cage {

struct ScpiEndpoint {
  std::string host = "127.0.0.1";
  std::uint16_t port = 5025;
  int timeout_ms = 50;              //!< [ms] per write or query
  int reconnect_interval_ms = 200;  //!< [ms] between connection attempts
};

// The parsing of an instrument's answers, pure so that it is tested and fuzzed without a
// socket (tests/fuzz/targets/scpi_response); ScpiClient and ScpiSupply use nothing else.
// take_reply_line: moves the first '\n'-terminated line of buffer (without the '\n', and
// without a '\r' before it) into line; false, buffer untouched, while no line is complete.
bool take_reply_line(std::string& buffer, std::string& line);
// parse_measurement: the value of a measurement reply (MEAS:CURR? etc.); false unless the
// reply is one finite number (spaces around it allowed) below SCPI's not-a-number 9.9E37.
bool parse_measurement(const std::string& reply, double& value);
// parse_field_reply: a bench's MEAS:FIELD? reply, "x,y,z" [T]: three measurements as
// parse_measurement reads them, comma separated, and nothing else; false otherwise.
bool parse_field_reply(const std::string& reply, double (&field_t)[3]);

class ScpiClient {
 public:
  explicit ScpiClient(const ScpiEndpoint& endpoint) : endpoint_(endpoint) {}
  ~ScpiClient();
  ScpiClient(const ScpiClient&) = delete;
  ScpiClient& operator=(const ScpiClient&) = delete;

  bool write(const std::string& command);
  bool query(const std::string& command, std::string& reply);
  bool connected() const noexcept { return fd_ >= 0; }
  void disconnect();
  std::uint64_t timeouts() const noexcept { return timeouts_; }
  std::uint64_t connects() const noexcept { return connects_; }
  const std::string& last_error() const noexcept { return last_error_; }

 private:
  bool ensure_connected();
  bool send_line(const std::string& line);
  ScpiEndpoint endpoint_;
  int fd_ = -1;
  std::string buffer_;
  std::int64_t last_attempt_ms_ = -1000000;
  std::uint64_t timeouts_ = 0;
  std::uint64_t connects_ = 0;
  std::string last_error_;
};

class ScpiSupply {
 public:
  explicit ScpiSupply(const ScpiEndpoint& endpoint) : client_(endpoint) {}
  // Signed current [A] (sign through the polarity relay), compliance [V], output state.
  bool apply(double current_a, double voltage_limit_v, bool output_on);
  // Signed read-back of the coil current [A].
  bool measure_current(double& current_a);
  ScpiClient& client() noexcept { return client_; }

 private:
  bool confirmed(const char* line);
  ScpiClient client_;
  int polarity_ = 1;
  bool polarity_known_ = false;
};

}  // namespace pixelrig::cage
