// scpi: a simulated SCPI bench supply, served by the project over TCP on 127.0.0.1 only,
// backed by a PowerSupplyModel of the cage model (the same physics as the default
// backend). A real socket and a real parser: ScpiClient's tests and cage_node's lab
// backend talk to it exactly as to an instrument. One client at a time, as many supplies.
//
// Understood (short or long mnemonics, ';' separated, ':' root): *IDN?, *RST, *OPC?, VOLT <v>,
// VOLT?, CURR <a>, CURR?, OUTP ON|OFF|1|0, OUTP?, OUTP:REL:POL NORM|REV, OUTP:REL:POL?,
// MEAS:CURR?, MEAS:VOLT?, SYST:ERR?, and the I/O watchdog (power_supply/supply_watchdog.hpp):
// OUTP:PROT:WDOG ON|OFF, OUTP:PROT:WDOG:DEL <s>, their queries, and OUTP:PROT:WDOG:TRIP?
// (1 while tripped). Errors queue as SCPI's -113 (undefined header), -222 (data out of
// range), -224 (illegal parameter value).
// Fault injection: set_responding(false) swallows commands without acting or answering
// (a hung instrument); drop_clients() closes the connection (a rebooted one).
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include <functional>

#include "power_supply.hpp"
#include "supply_watchdog.hpp"

namespace pixelrig::cage {

class SimulatedScpiSupply {
 public:
  // model_mutex guards model against the simulation thread that advances it.
  SimulatedScpiSupply(PowerSupplyModel& model, std::mutex& model_mutex) : model_(model), mutex_(model_mutex) {}
  ~SimulatedScpiSupply() { stop(); }
  SimulatedScpiSupply(const SimulatedScpiSupply&) = delete;
  SimulatedScpiSupply& operator=(const SimulatedScpiSupply&) = delete;

  // Listens on 127.0.0.1:port (0: any free port; see port()). False with error() on failure.
  bool start(std::uint16_t port = 0);
  void stop();
  std::uint16_t port() const noexcept { return port_; }
  const std::string& error() const noexcept { return error_; }
  void set_responding(bool responding) { responding_ = responding; }
  void drop_clients() { drop_ = true; }
  // The watchdog as the lab set it up (off by default); false for settings it refuses.
  bool set_watchdog(const SupplyWatchdogSettings& settings);
  bool watchdog_tripped() const;
  std::uint32_t watchdog_trips() const;
  // Called (on the serving thread) with one line for each thing the watchdog did.
  void set_log(std::function<void(const std::string&)> log) { log_ = std::move(log); }
  // Runs the watchdog at the instrument's clock; the serving thread calls it every poll.
  void check_watchdog();

  // The parser: one received line -> the reply line ("" when nothing is to be answered).
  std::string handle(const std::string& line);

 private:
  void serve();
  std::string execute(const std::string& command);
  void push_error(const char* e);
  PowerSupplyModel& model_;
  std::mutex& mutex_;
  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> responding_{true};
  std::atomic<bool> drop_{false};
  std::string error_;
  std::deque<std::string> errors_;
  double current_a_ = 0.0;  //!< [A] magnitude set-point, as commanded
  int polarity_ = 1;
  SupplyWatchdog watchdog_;  // guarded by mutex_, as the model
  bool output_opened_by_watchdog_ = false;
  std::function<void(const std::string&)> log_;
};

}  // namespace pixelrig::cage
