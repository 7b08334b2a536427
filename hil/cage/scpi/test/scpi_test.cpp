// The SCPI driver against the simulated instrument over loopback TCP (127.0.0.1, a real
// socket and parser): the parser's forms and errors; set-points reaching the model and
// read back by MEAS:CURR?; a hung instrument gives a timeout within timeout_ms; a dropped
// connection is re-established; and the loop over SCPI drives outputs to zero and
// latches a fault when a supply stops answering.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "cage_scenario.hpp"
#include "scpi_backend.hpp"
#include "simulated_instrument.hpp"

using namespace pixelrig::cage;

namespace {
void advance(PowerSupplyModel& m, std::mutex& mu, double seconds) {
  std::lock_guard<std::mutex> lock(mu);
  for (int k = 0; k < static_cast<int>(seconds / 1e-4); ++k) m.advance(1e-4);
}
}  // namespace

TEST(ScpiParser, FormsAndErrors) {
  PowerSupplyModel model(PowerSupplyLimits{}, SquareCoilPair{});
  std::mutex mu;
  SimulatedScpiSupply inst(model, mu);
  EXPECT_EQ(inst.handle("*IDN?").rfind("pixelrig,", 0), 0u);
  EXPECT_EQ(inst.handle("SOURce:VOLTage 12.5;:curr 0.25;:OUTPut:STATe ON"), "");
  EXPECT_EQ(inst.handle("VOLT?;CURR?;OUTP?"), "12.500000;0.250000;1");
  EXPECT_EQ(inst.handle("CURR 99"), "");  // out of range: refused, queued as -222
  EXPECT_EQ(inst.handle("CURR?"), "0.250000");
  EXPECT_EQ(inst.handle("SYST:ERR?").rfind("-222", 0), 0u);
  EXPECT_EQ(inst.handle("FROB 1"), "");
  EXPECT_EQ(inst.handle("SYST:ERR?").rfind("-113", 0), 0u);
  EXPECT_EQ(inst.handle("SYST:ERR?").rfind("0,", 0), 0u);
  EXPECT_EQ(inst.handle("OUTP:REL:POL REV;:OUTP:REL:POL?"), "REV");
  for (int k = 0; k < 100; ++k) model.advance(1e-4);  // the polarity relay moves (5 ms)
  EXPECT_DOUBLE_EQ(model.current_setpoint_a(), -0.25);
}

TEST(ScpiDriver, SetPointsAndReadBackOverLoopback) {
  PowerSupplyModel model(PowerSupplyLimits{}, SquareCoilPair{});
  std::mutex mu;
  SimulatedScpiSupply inst(model, mu);
  ASSERT_TRUE(inst.start()) << inst.error();
  ScpiEndpoint ep;
  ep.port = inst.port();
  ScpiSupply supply(ep);
  ASSERT_TRUE(supply.apply(-0.75, 24.0, true)) << supply.client().last_error();
  double i = 0.0;
  ASSERT_TRUE(supply.measure_current(i)) << supply.client().last_error();  // round trip: applied
  advance(model, mu, 0.2);
  ASSERT_TRUE(supply.measure_current(i)) << supply.client().last_error();
  EXPECT_NEAR(i, -0.75, 1e-4);
  EXPECT_NEAR(model.coil_current_a(), -0.75, 1e-4);
  std::string reply;
  ASSERT_TRUE(supply.client().query("VOLT?", reply));
  EXPECT_EQ(reply, "24.000000");
}

TEST(ScpiDriver, TimeoutThenReconnection) {
  PowerSupplyModel model(PowerSupplyLimits{}, SquareCoilPair{});
  std::mutex mu;
  SimulatedScpiSupply inst(model, mu);
  ASSERT_TRUE(inst.start()) << inst.error();
  ScpiEndpoint ep;
  ep.port = inst.port();
  ep.timeout_ms = 100;
  ep.reconnect_interval_ms = 20;
  ScpiClient client(ep);
  std::string reply;
  ASSERT_TRUE(client.query("*IDN?", reply));
  EXPECT_EQ(client.connects(), 1u);

  inst.set_responding(false);  // hung instrument
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(client.query("MEAS:CURR?", reply));
  const double waited_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited_ms, 95.0);
  EXPECT_LT(waited_ms, 1000.0);
  EXPECT_EQ(client.timeouts(), 1u);
  EXPECT_FALSE(client.connected());  // dropped: a late reply cannot be misread
  inst.set_responding(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  ASSERT_TRUE(client.query("*IDN?", reply)) << client.last_error();
  EXPECT_EQ(client.connects(), 2u);

  inst.drop_clients();  // instrument rebooted: connection closed under the driver
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  bool ok = client.query("*IDN?", reply);
  for (int attempt = 0; !ok && attempt < 20; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    ok = client.query("*IDN?", reply);
  }
  EXPECT_TRUE(ok) << client.last_error();
  EXPECT_EQ(client.connects(), 3u);
}

TEST(ScpiDriver, LoopOverScpiFaultsOnHungSupply) {
  const CageConfig config = test::default_config();
  CageModel model(config.model);
  std::mutex mu;
  std::array<std::unique_ptr<SimulatedScpiSupply>, 3> inst;
  std::array<ScpiEndpoint, 3> eps;
  for (int k = 0; k < 3; ++k) {
    inst[static_cast<std::size_t>(k)] = std::make_unique<SimulatedScpiSupply>(model.supply(k), mu);
    ASSERT_TRUE(inst[static_cast<std::size_t>(k)]->start());
    eps[static_cast<std::size_t>(k)].port = inst[static_cast<std::size_t>(k)]->port();
    eps[static_cast<std::size_t>(k)].timeout_ms = 100;  // generous: a loaded CI machine
  }
  const auto magnetometer = [&] { std::lock_guard<std::mutex> l(mu); return Eigen::Vector3d(model.magnetometer_t()); };
  const auto advance = [&](double dt) { std::lock_guard<std::mutex> l(mu); model.advance(dt); };
  CalibrationResult cal;
  std::string error;
  {
    // Calibration gives up at the first unanswered query, and a loaded CI machine once took
    // more than 100 ms to answer over loopback: it runs on connections of its own with a
    // generous timeout. The loop below, whose fault needs supply_timeout_s (0.2 s simulated)
    // without an answer, keeps the short one.
    std::array<ScpiEndpoint, 3> patient = eps;
    for (ScpiEndpoint& e : patient) e.timeout_ms = 2000;
    ScpiBackend calibration_backend(patient, magnetometer, advance);
    ASSERT_TRUE(run_calibration(calibration_backend, config.calibration, 24.0, cal, error)) << error;
  }
  ScpiBackend backend(eps, magnetometer, advance);
  CageLoop loop(config.loop, cal.gain_t_per_a, backend);
  const Eigen::Vector3d target(30e-6, -40e-6, 20e-6);
  double t = 0.0;
  loop.start(t);
  for (int k = 0; k < 600; ++k, t += 1e-3) {
    loop.set_target(target, t);
    loop.step(t);
  }
  EXPECT_TRUE(loop.status().outputs_on);
  EXPECT_LT((loop.status().measured_t - target).norm(), 200e-9);
  inst[0]->set_responding(false);
  // Simulated time runs on while supply x hangs; each of its queries costs timeout_ms of
  // wall time, so the loop is stepped at 20 ms of simulated time per call here.
  for (int k = 0; k < 100 && (loop.status().faults & kFaultSupplyNotAnswering) == 0; ++k, t += 20e-3) {
    loop.set_target(target, t);
    loop.step(t);
  }
  EXPECT_TRUE(loop.status().faults & kFaultSupplyNotAnswering);
  EXPECT_FALSE(loop.status().outputs_on);
  // The instruments act on what they received asynchronously (their own threads).
  const auto outputs_off = [&] {
    std::lock_guard<std::mutex> l(mu);
    return !model.supply(1).output_on() && !model.supply(2).output_on();
  };
  for (int k = 0; k < 100 && !outputs_off(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(model.supply(1).output_on());
  EXPECT_FALSE(model.supply(2).output_on());
  inst[0]->set_responding(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  for (int k = 0; k < 50; ++k, t += 1e-3) loop.step(t);
  for (int k = 0; k < 100 && model.supply(0).output_on(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(model.supply(0).output_on());  // reconnected: zero sent, fault still latched
  EXPECT_TRUE(loop.status().faults & kFaultSupplyNotAnswering);
}

// The I/O watchdog over SCPI: set up by commands, tripped by silence on the instrument's own
// clock, ramping the set-point to zero and opening the output; a controller that comes back
// finds it tripped and must turn the output on again.
TEST(ScpiParser, WatchdogCommandsAndQueries) {
  PowerSupplyModel model(PowerSupplyLimits{}, SquareCoilPair{});
  std::mutex mu;
  SimulatedScpiSupply inst(model, mu);
  EXPECT_EQ(inst.handle("OUTP:PROT:WDOG?;OUTP:PROT:WDOG:TRIP?"), "0;0");
  EXPECT_EQ(inst.handle("OUTPut:PROTection:WDOG:DELay 0.25;:OUTP:PROT:WDOG:STAT ON"), "");
  EXPECT_EQ(inst.handle("OUTP:PROT:WDOG?;OUTP:PROT:WDOG:DEL?"), "1;0.250000");
  EXPECT_EQ(inst.handle("OUTP:PROT:WDOG:DEL -1"), "");  // refused, kept
  EXPECT_EQ(inst.handle("SYST:ERR?").rfind("-222", 0), 0u);
  EXPECT_EQ(inst.handle("OUTP:PROT:WDOG:DEL 0.1x"), "");
  EXPECT_EQ(inst.handle("SYST:ERR?").rfind("-224", 0), 0u);
  EXPECT_EQ(inst.handle("OUTP:PROT:WDOG:DEL?"), "0.250000");
}

TEST(ScpiDriver, ASilentControllerTripsTheWatchdogToASafeSupply) {
  PowerSupplyModel model(PowerSupplyLimits{}, SquareCoilPair{});
  std::mutex mu;
  SimulatedScpiSupply inst(model, mu);
  ASSERT_TRUE(inst.set_watchdog({true, 0.2, 10.0}));  // 0.2 s of silence; 10 A/s: 0.1 s to zero
  std::vector<std::string> said;
  std::mutex said_mu;
  inst.set_log([&](const std::string& line) {
    std::lock_guard<std::mutex> lock(said_mu);
    said.push_back(line);
  });
  ASSERT_TRUE(inst.start()) << inst.error();
  ScpiEndpoint ep;
  ep.port = inst.port();
  {
    ScpiSupply supply(ep);
    ASSERT_TRUE(supply.apply(1.0, 24.0, true)) << supply.client().last_error();
    std::lock_guard<std::mutex> lock(mu);
    EXPECT_DOUBLE_EQ(model.current_setpoint_a(), 1.0);
  }  // the controller is gone
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  bool open = false;
  while (!open && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::lock_guard<std::mutex> lock(mu);
    open = !model.output_on();
  }
  ASSERT_TRUE(open) << "the supply was still driving its coil 10 s after its controller went silent";
  EXPECT_TRUE(inst.watchdog_tripped());
  EXPECT_EQ(inst.watchdog_trips(), 1u);
  {
    std::lock_guard<std::mutex> lock(mu);
    EXPECT_DOUBLE_EQ(model.current_setpoint_a(), 0.0);
  }
  {
    std::lock_guard<std::mutex> lock(said_mu);
    std::string all;  // the trip, then 0.1 s of ramp later the open output (one line if late)
    for (const std::string& line : said) all += line + "\n";
    const auto tripped = all.find("watchdog tripped"), opened = all.find("output open");
    ASSERT_NE(tripped, std::string::npos) << all;
    ASSERT_NE(opened, std::string::npos) << all;
    EXPECT_LT(tripped, opened) << all;
  }
  // A controller back: its set-point waits for output-on, which clears the trip.
  ScpiSupply again(ep);
  std::string reply;
  ASSERT_TRUE(again.client().query("OUTP:PROT:WDOG:TRIP?", reply));
  EXPECT_EQ(reply, "1");
  ASSERT_TRUE(again.apply(0.5, 24.0, true)) << again.client().last_error();
  ASSERT_TRUE(again.client().query("OUTP:PROT:WDOG:TRIP?;OUTP?", reply));
  EXPECT_EQ(reply, "0;1");
  std::lock_guard<std::mutex> lock(mu);
  EXPECT_DOUBLE_EQ(model.current_setpoint_a(), 0.5);
}

// A bench's MEAS:FIELD? reply: three numbers, two commas, nothing else (a NaN or SCPI's
// not-a-number 9.9E37 is no reading; the backend then keeps the last one).
TEST(ScpiParser, FieldReplies) {
  double b[3] = {7.0, 7.0, 7.0};
  ASSERT_TRUE(parse_field_reply("2.000000000e-05,-1.5e-06, 4.5e-05 ", b));
  EXPECT_DOUBLE_EQ(b[0], 2e-5);
  EXPECT_DOUBLE_EQ(b[1], -1.5e-6);
  EXPECT_DOUBLE_EQ(b[2], 4.5e-5);
  for (const char* bad : {"", "1,2", "1,2,3,4", "1,,3", "1,2,x", "nan,0,0", "9.9E37,0,0", "-113,\"Undefined header\"",
                          "1;2;3"}) {
    double v[3] = {7.0, 7.0, 7.0};
    EXPECT_FALSE(parse_field_reply(bad, v)) << bad;
    EXPECT_EQ(v[0], 7.0) << bad << ": a refused reply must leave the reading alone";
  }
}
