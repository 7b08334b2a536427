// scpi: a simulated SCPI bench supply, served by the project over TCP on 127.0.0.1 only,
// backed by a PowerSupplyModel of the cage model (the same physics as the default
// backend). A real socket (line_server.hpp) and a real parser: ScpiClient's tests and
// cage_node's lab backend talk to it exactly as to an instrument. One client at a time.
//
// Understood (short or long mnemonics, ';' separated, ':' root): *IDN?, *RST, *OPC?, VOLT <v>,
// VOLT?, CURR <a>, CURR?, OUTP ON|OFF|1|0, OUTP?, OUTP:REL:POL NORM|REV, OUTP:REL:POL?,
// MEAS:CURR?, MEAS:VOLT?, SYST:ERR?, and the I/O watchdog (power_supply/supply_watchdog.hpp):
// OUTP:PROT:WDOG ON|OFF, OUTP:PROT:WDOG:DEL <s>, their queries, and OUTP:PROT:WDOG:TRIP?
// (1 while tripped). Errors queue as SCPI's -113 (undefined header), -222 (data out of
// range), -224 (illegal parameter value).
// Fault injection: set_responding(false) swallows commands without acting or answering
// (a hung instrument); drop_clients() closes the connection (a rebooted one).
// Its watchdog runs on the instrument's own clock (CLOCK_MONOTONIC), whatever the
// simulation's time does, as a lab supply's does.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>

#include "line_server.hpp"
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
  void stop() { server_.stop(); }
  std::uint16_t port() const noexcept { return server_.port(); }
  const std::string& error() const noexcept { return server_.error(); }
  void set_responding(bool responding) { server_.set_responding(responding); }
  void drop_clients() { server_.drop_clients(); }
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
  std::string execute(const std::string& command);
  void push_error(const char* e);
  PowerSupplyModel& model_;
  std::mutex& mutex_;
  std::deque<std::string> errors_;
  double current_a_ = 0.0;  //!< [A] magnitude set-point, as commanded
  int polarity_ = 1;
  SupplyWatchdog watchdog_;  // guarded by mutex_, as the model
  bool output_opened_by_watchdog_ = false;
  std::function<void(const std::string&)> log_;
  ScpiLineServer server_;  // last: its thread stops before the state it serves goes
};

}  // namespace pixelrig::cage
