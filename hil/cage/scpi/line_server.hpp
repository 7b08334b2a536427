// line_server: what every simulated instrument of the cage shares: a TCP server on
// 127.0.0.1 only (never a routable address), one client at a time (a reconnecting driver
// wins, as on a lab instrument's raw socket), '\n'-terminated lines in, at most one reply
// line out per line. The supplies (simulated_instrument.hpp) and cage_bench's bench
// instrument (bench/cage_bench.hpp) are its handlers.
// Fault injection: set_responding(false) swallows lines without handling or answering (a
// hung instrument); drop_clients() closes the connection (a rebooted one).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

namespace pixelrig::cage {

class ScpiLineServer {
 public:
  // One received line (without its '\n') -> the reply ("" when nothing is answered).
  using Handler = std::function<std::string(const std::string& line)>;
  ScpiLineServer() = default;
  ~ScpiLineServer() { stop(); }
  ScpiLineServer(const ScpiLineServer&) = delete;
  ScpiLineServer& operator=(const ScpiLineServer&) = delete;

  // Listens on 127.0.0.1:port (0: any free port; see port()) and serves on a thread of its
  // own; idle, if given, runs on that thread at every poll (at most poll_ms apart): an
  // instrument's own clock. False with error() when the port cannot be had.
  bool start(std::uint16_t port, Handler handler, std::function<void()> idle = {}, int poll_ms = 20);
  void stop();
  std::uint16_t port() const noexcept { return port_; }
  const std::string& error() const noexcept { return error_; }
  void set_responding(bool responding) { responding_ = responding; }
  void drop_clients() { drop_ = true; }

 private:
  void serve();
  Handler handler_;
  std::function<void()> idle_;
  int poll_ms_ = 20;
  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> responding_{true};
  std::atomic<bool> drop_{false};
  std::string error_;
};

}  // namespace pixelrig::cage
