#include "simulated_instrument.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "scpi_text.hpp"

namespace pixelrig::cage {

namespace {
using scpi_text::number;
using scpi_text::trim;
using scpi_text::upper;

// SCPI mnemonics: the short form or the long form, any case. Returns the short form.
std::string canonical(const std::string& header) {
  static const char* const forms[][2] = {{"VOLT", "VOLTAGE"}, {"CURR", "CURRENT"}, {"OUTP", "OUTPUT"},
                                         {"MEAS", "MEASURE"}, {"REL", "RELAY"},    {"POL", "POLARITY"},
                                         {"SYST", "SYSTEM"},  {"ERR", "ERROR"},    {"SOUR", "SOURCE"},
                                         {"STAT", "STATE"},   {"PROT", "PROTECTION"}, {"DEL", "DELAY"}};
  std::string out;
  std::size_t start = 0;
  const std::string h = upper(header);
  while (start <= h.size()) {
    std::size_t colon = h.find(':', start);
    if (colon == std::string::npos) colon = h.size();
    std::string m = h.substr(start, colon - start);
    const bool query = !m.empty() && m.back() == '?';
    if (query) m.pop_back();
    for (const auto& f : forms) {
      if (m == f[1]) m = f[0];
    }
    if (m == "SOUR" || m == "STAT") {  // optional nodes
      if (query && !out.empty()) out.back() = '?';
    } else if (!m.empty()) {
      if (!out.empty()) out += ':';
      out += m + (query ? "?" : "");
    }
    start = colon + 1;
  }
  return out;
}
// The instrument's own clock: a lab supply's watchdog runs whatever the simulation's time does.
double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

void SimulatedScpiSupply::push_error(const char* e) {
  if (errors_.size() < 16) errors_.emplace_back(e);
}

std::string SimulatedScpiSupply::execute(const std::string& command) {
  const std::string c = trim(command);
  if (c.empty()) return "";
  const auto space = c.find_first_of(" \t");
  const std::string header = canonical(c.substr(0, space));
  const std::string arg = space == std::string::npos ? "" : upper(trim(c.substr(space)));
  const PowerSupplyLimits& lim = model_.limits();
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = seconds_now();
  watchdog_.on_command(now);  // any I/O is the controller being there, as on a lab supply
  if (header == "*IDN?") return "pixelrig,simulated-cage-supply,0,0.1";
  if (header == "*OPC?") return "1";  // commands execute in order: complete on reception
  if (header == "*RST") {
    model_.set_output(false);
    current_a_ = 0.0;
    model_.set_current_a(0.0);
    return "";
  }
  if (header == "VOLT" || header == "CURR") {
    char* end = nullptr;
    const double v = std::strtod(arg.c_str(), &end);
    if (arg.empty() || end == arg.c_str() || !std::isfinite(v)) {
      push_error("-224,\"Illegal parameter value\"");
    } else if (v < 0.0 || v > (header == "VOLT" ? lim.max_voltage_v : lim.max_current_a)) {
      push_error("-222,\"Data out of range\"");
    } else if (header == "VOLT") {
      model_.set_voltage_limit_v(v);
    } else {
      current_a_ = v;
      if (!watchdog_.tripped()) model_.set_current_a(polarity_ * v);  // tripped: kept for output-on
    }
    return "";
  }
  if (header == "VOLT?") return number(model_.voltage_limit_v());
  if (header == "CURR?") return number(std::fabs(model_.current_setpoint_a()));
  if (header == "OUTP") {
    if (arg == "ON" || arg == "1") {
      if (watchdog_.tripped() || output_opened_by_watchdog_) {
        watchdog_.on_output_on(now);  // the controller decides to drive again: the trip ends
        output_opened_by_watchdog_ = false;
        model_.set_current_a(polarity_ * current_a_);
        if (log_) log_("watchdog cleared: output on again at " + number(current_a_) + " A");
      }
      model_.set_output(true);
    } else if (arg == "OFF" || arg == "0") {
      model_.set_output(false);
    } else {
      push_error("-224,\"Illegal parameter value\"");
    }
    return "";
  }
  if (header == "OUTP:PROT:WDOG" || header == "OUTP:PROT:WDOG:DEL") {
    SupplyWatchdogSettings w = watchdog_.settings();
    char* end = nullptr;
    const double v = std::strtod(arg.c_str(), &end);
    if (header == "OUTP:PROT:WDOG" && (arg == "ON" || arg == "1" || arg == "OFF" || arg == "0")) {
      w.enabled = arg == "ON" || arg == "1";
    } else if (header == "OUTP:PROT:WDOG:DEL" && !arg.empty() && end != arg.c_str() && *end == '\0') {
      w.delay_s = v;
    } else {
      push_error("-224,\"Illegal parameter value\"");
      return "";
    }
    if (!watchdog_.configure(w)) push_error("-222,\"Data out of range\"");
    return "";
  }
  if (header == "OUTP:PROT:WDOG?") return watchdog_.settings().enabled ? "1" : "0";
  if (header == "OUTP:PROT:WDOG:DEL?") return number(watchdog_.settings().delay_s);
  if (header == "OUTP:PROT:WDOG:TRIP?") return watchdog_.tripped() ? "1" : "0";
  if (header == "OUTP?") return model_.output_on() ? "1" : "0";
  if (header == "OUTP:REL:POL") {
    if (arg == "NORM" || arg == "NORMAL") polarity_ = 1;
    else if (arg == "REV" || arg == "REVERSE") polarity_ = -1;
    else push_error("-224,\"Illegal parameter value\"");
    if (!watchdog_.tripped()) model_.set_current_a(polarity_ * current_a_);
    return "";
  }
  if (header == "OUTP:REL:POL?") return polarity_ > 0 ? "NORM" : "REV";
  if (header == "MEAS:CURR?") return number(std::fabs(model_.coil_current_a()));
  if (header == "MEAS:VOLT?") return number(std::fabs(model_.coil_voltage_v()));
  if (header == "SYST:ERR?") {
    if (errors_.empty()) return "0,\"No error\"";
    std::string e = errors_.front();
    errors_.pop_front();
    return e;
  }
  push_error("-113,\"Undefined header\"");
  return "";
}

std::string SimulatedScpiSupply::handle(const std::string& line) {
  std::string reply;
  std::size_t start = 0;
  while (start <= line.size()) {
    std::size_t semi = line.find(';', start);
    if (semi == std::string::npos) semi = line.size();
    std::string command = trim(line.substr(start, semi - start));
    if (!command.empty() && command.front() == ':') command.erase(0, 1);
    const std::string r = execute(command);
    if (!r.empty()) reply += (reply.empty() ? "" : ";") + r;
    start = semi + 1;
  }
  return reply;
}

bool SimulatedScpiSupply::set_watchdog(const SupplyWatchdogSettings& settings) {
  std::lock_guard<std::mutex> lock(mutex_);
  return watchdog_.configure(settings);
}

bool SimulatedScpiSupply::watchdog_tripped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return watchdog_.tripped();
}

std::uint32_t SimulatedScpiSupply::watchdog_trips() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return watchdog_.trips();
}

void SimulatedScpiSupply::check_watchdog() {
  std::string said;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const SupplyWatchdog::Action a = watchdog_.update(seconds_now(), current_a_);
    if (a.tripped_now) {
      said = "watchdog tripped: no command for " + number(watchdog_.settings().delay_s) + " s; ramping " +
             number(current_a_) + " A to zero";
    }
    if (watchdog_.tripped() && !output_opened_by_watchdog_) {
      model_.set_current_a(polarity_ * a.current_a);
      if (a.open_output) {
        model_.set_output(false);
        output_opened_by_watchdog_ = true;
        said += (said.empty() ? "" : "; ") + std::string("watchdog: at zero, output open");
      }
    }
  }
  if (!said.empty() && log_) log_(said);
}

bool SimulatedScpiSupply::start(std::uint16_t port) {
  return server_.start(port, [this](const std::string& line) { return handle(line); }, [this] { check_watchdog(); });
}

}  // namespace pixelrig::cage
