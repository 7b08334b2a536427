#include "cage_bench.hpp"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "scpi_text.hpp"

namespace pixelrig::cage {

namespace {
constexpr int kAttempts = 64;  // port 0: draws of a free base before giving up

double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A port the kernel calls free now (bound to 0 and let go): the draw for a base.
std::uint16_t free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return 0;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  std::uint16_t port = 0;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0)
    port = ntohs(addr.sin_port);
  ::close(fd);
  return port;
}
}  // namespace

CageBench::CageBench(const CageModelParameters& model, const SupplyWatchdogSettings& watchdog, Clock clock)
    : model_(model), clock_(clock), watchdog_(watchdog) {
  // A lab's magnetometer has a reading before any controller asks: one sample period of the
  // cage with its coils off (the model's reading is zero until its first sample).
  model_.advance(1.0 / model.magnetometer.rate_hz);
  for (std::size_t k = 0; k < 3; ++k)
    supplies_[k] = std::make_unique<SimulatedScpiSupply>(model_.supply(static_cast<int>(k)), mutex_);
}

void CageBench::set_log(const std::function<void(const std::string&)>& log) {
  static const char axes[] = "xyz";
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string who = std::string("supply ") + axes[k] + ": ";
    supplies_[k]->set_log([log, who](const std::string& line) { log(who + line); });
  }
}

bool CageBench::start(std::uint16_t base_port, std::string& error) {
  for (auto& s : supplies_) {
    if (!s->set_watchdog(watchdog_)) {
      error = "supply watchdog: delay and ramp must be finite and positive";
      return false;
    }
  }
  const int poll_ms = clock_ == Clock::realtime ? 1 : 20;
  for (int attempt = 0; attempt < (base_port == 0 ? kAttempts : 1); ++attempt) {
    const std::uint16_t base = base_port != 0 ? base_port : free_port();
    if (base == 0 || base > 65532) continue;
    bool ok = true;
    for (std::size_t k = 0; k < 3 && ok; ++k) {
      ok = supplies_[k]->start(static_cast<std::uint16_t>(base + k));
      if (!ok) error = "supply " + std::to_string(k) + ": " + supplies_[k]->error();
    }
    if (ok) {
      ok = bench_.start(static_cast<std::uint16_t>(base + 3), [this](const std::string& l) { return handle(l); },
                        [this] { advance_realtime(); }, poll_ms);
      if (!ok) error = "bench instrument: " + bench_.error();
    }
    if (ok) return true;
    stop();  // one of the four was taken: draw again
  }
  if (base_port == 0) error = "no four consecutive free ports on 127.0.0.1 (" + error + ")";
  return false;
}

void CageBench::stop() {
  bench_.stop();
  for (auto& s : supplies_) s->stop();
}

double CageBench::time_s() {
  std::lock_guard<std::mutex> lock(mutex_);
  return model_.time_s();
}

void CageBench::advance_realtime() {
  if (clock_ != Clock::realtime) return;
  const double now = monotonic_s();
  std::lock_guard<std::mutex> lock(mutex_);
  if (last_wall_s_ >= 0.0 && now > last_wall_s_) model_.advance(now - last_wall_s_);
  last_wall_s_ = now;
}

std::string CageBench::handle(const std::string& line) {
  using scpi_text::number;
  const std::string c = scpi_text::trim(line);
  const auto space = c.find_first_of(" \t");
  std::string header = scpi_text::upper(c.substr(0, space));
  if (!header.empty() && header.front() == ':') header.erase(0, 1);
  const std::string arg = space == std::string::npos ? "" : scpi_text::trim(c.substr(space));
  std::lock_guard<std::mutex> lock(mutex_);
  const auto fail = [this](const char* e) {
    if (errors_.size() < 16) errors_.emplace_back(e);
    return std::string();
  };
  if (c.empty()) return "";
  if (header == "*IDN?") return "pixelrig,simulated-cage-bench,0,0.1";
  if (header == "MEAS:FIELD?" || header == "MEASURE:FIELD?") {
    const Eigen::Vector3d& b = model_.magnetometer_t();
    return number(b[0], "%.9e") + "," + number(b[1], "%.9e") + "," + number(b[2], "%.9e");
  }
  if (header == "SIM:TIME?") return number(model_.time_s(), "%.9f");
  if (header == "SIM:ADV") {
    if (clock_ == Clock::realtime) return fail("-221,\"Settings conflict; the bench runs on its own clock\"");
    char* end = nullptr;
    const double dt = std::strtod(arg.c_str(), &end);
    if (arg.empty() || end == arg.c_str() || *end != '\0' || !std::isfinite(dt))
      return fail("-224,\"Illegal parameter value\"");
    if (!(dt > 0.0 && dt <= 1.0)) return fail("-222,\"Data out of range\"");
    model_.advance(dt);
    return "";
  }
  if (header == "SYST:ERR?" || header == "SYSTEM:ERROR?") {
    if (errors_.empty()) return "0,\"No error\"";
    std::string e = errors_.front();
    errors_.pop_front();
    return e;
  }
  return fail("-113,\"Undefined header\"");
}

}  // namespace pixelrig::cage
