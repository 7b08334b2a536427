#include "scpi_client.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace pixelrig::cage {

namespace {
std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

bool take_reply_line(std::string& buffer, std::string& line) {
  const std::size_t eol = buffer.find('\n');
  if (eol == std::string::npos) return false;
  line = buffer.substr(0, eol);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  buffer.erase(0, eol + 1);
  return true;
}

bool parse_measurement(const std::string& reply, double& value) {
  // One number and nothing else, spaces aside: strtod alone read the -222 of an error reply
  // ('-222,"Data out of range"') or the first answer of a compound one as a current, and
  // SCPI's not-a-number 9.9E37 is finite (found by tests/fuzz/targets/scpi_response).
  const char* begin = reply.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v) || std::fabs(v) >= 9.9e37) return false;
  while (*end == ' ' || *end == '\t') ++end;
  if (end != begin + reply.size()) return false;
  value = v;
  return true;
}

bool parse_field_reply(const std::string& reply, double (&field_t)[3]) {
  double v[3];
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = reply.find(',', start);
    if ((k < 2) != (comma != std::string::npos)) return false;  // exactly two commas
    const std::size_t end = k < 2 ? comma : reply.size();
    if (!parse_measurement(reply.substr(start, end - start), v[k])) return false;
    start = end + 1;
  }
  for (int k = 0; k < 3; ++k) field_t[k] = v[k];
  return true;
}

ScpiClient::~ScpiClient() { disconnect(); }

void ScpiClient::disconnect() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  buffer_.clear();
}

bool ScpiClient::ensure_connected() {
  if (fd_ >= 0) return true;
  const std::int64_t t = now_ms();
  if (t - last_attempt_ms_ < endpoint_.reconnect_interval_ms) {
    last_error_ = "not connected (waiting to reconnect)";
    return false;
  }
  last_attempt_ms_ = t;
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    last_error_ = std::strerror(errno);
    return false;
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(endpoint_.port);
  if (::inet_pton(AF_INET, endpoint_.host.c_str(), &addr.sin_addr) != 1) {
    ::close(fd);
    last_error_ = "not an IPv4 address: " + endpoint_.host;
    return false;
  }
  int rc = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  if (rc != 0 && errno == EINPROGRESS) {
    pollfd p{fd, POLLOUT, 0};
    rc = ::poll(&p, 1, endpoint_.timeout_ms);
    int err = 0;
    socklen_t len = sizeof err;
    if (rc == 1 && ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) == 0 && err == 0) {
      rc = 0;
    } else {
      last_error_ = rc == 0 ? "connect timed out" : std::strerror(err != 0 ? err : errno);
      rc = -1;
    }
  } else if (rc != 0) {
    last_error_ = std::strerror(errno);
  }
  if (rc != 0) {
    ::close(fd);
    return false;
  }
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  fd_ = fd;
  buffer_.clear();
  ++connects_;
  return true;
}

bool ScpiClient::send_line(const std::string& line) {
  const std::string out = line + "\n";
  std::size_t sent = 0;
  const std::int64_t deadline = now_ms() + endpoint_.timeout_ms;
  while (sent < out.size()) {
    const ssize_t n = ::send(fd_, out.data() + sent, out.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      const std::int64_t left = deadline - now_ms();
      pollfd p{fd_, POLLOUT, 0};
      if (left > 0 && ::poll(&p, 1, static_cast<int>(left)) == 1) continue;
      ++timeouts_;
      last_error_ = "write timed out";
    } else {
      last_error_ = std::strerror(errno);
    }
    disconnect();
    return false;
  }
  return true;
}

bool ScpiClient::write(const std::string& command) { return ensure_connected() && send_line(command); }

bool ScpiClient::query(const std::string& command, std::string& reply) {
  if (!ensure_connected() || !send_line(command)) return false;
  const std::int64_t deadline = now_ms() + endpoint_.timeout_ms;
  for (;;) {
    if (take_reply_line(buffer_, reply)) return true;
    const std::int64_t left = deadline - now_ms();
    pollfd p{fd_, POLLIN, 0};
    if (left <= 0 || ::poll(&p, 1, static_cast<int>(left)) != 1) {
      ++timeouts_;
      last_error_ = "no answer to '" + command + "' within timeout_ms";
      disconnect();  // a late answer must not be taken for the next query's
      return false;
    }
    char chunk[256];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n <= 0) {
      last_error_ = n == 0 ? "instrument closed the connection" : std::strerror(errno);
      disconnect();
      return false;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

bool ScpiSupply::confirmed(const char* line) {
  std::string reply;
  return client_.query(line, reply) && reply == "1";
}

bool ScpiSupply::apply(double current_a, double voltage_limit_v, bool output_on) {
  const int polarity = current_a < 0.0 ? -1 : 1;
  char line[160];
  if (!polarity_known_ || (polarity != polarity_ && current_a != 0.0)) {
    std::snprintf(line, sizeof line, "VOLT %.4f;:CURR %.5f;:OUTP:REL:POL %s;:OUTP %s;*OPC?", voltage_limit_v,
                  std::fabs(current_a), polarity < 0 ? "REV" : "NORM", output_on ? "ON" : "OFF");
    if (!confirmed(line)) {
      polarity_known_ = false;
      return false;
    }
    polarity_ = polarity;
    polarity_known_ = true;
    return true;
  }
  std::snprintf(line, sizeof line, "VOLT %.4f;:CURR %.5f;:OUTP %s;*OPC?", voltage_limit_v, std::fabs(current_a),
                output_on ? "ON" : "OFF");
  if (!confirmed(line)) {
    polarity_known_ = false;
    return false;
  }
  return true;
}

bool ScpiSupply::measure_current(double& current_a) {
  std::string reply;
  if (!client_.query("MEAS:CURR?", reply)) return false;
  double magnitude = 0.0;
  if (!parse_measurement(reply, magnitude)) return false;
  current_a = polarity_ * magnitude;
  return true;
}

}  // namespace pixelrig::cage
