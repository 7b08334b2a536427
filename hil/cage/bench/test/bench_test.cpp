// cage_bench's lab: the bench instrument's parser (field, simulated time, the clock rule, its
// errors); four consecutive ports, a supply driven over SCPI moving the field the bench
// reports; and a controller gone silent leaving the supply it drove safe by that supply's
// own watchdog, with the supplies it never drove left alone.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "cage_bench.hpp"
#include "cage_scenario.hpp"
#include "scpi_client.hpp"

using namespace pixelrig::cage;

namespace {
Eigen::Vector3d field(ScpiClient& bench) {
  std::string reply;
  double b[3] = {NAN, NAN, NAN};
  EXPECT_TRUE(bench.query("MEAS:FIELD?", reply)) << bench.last_error();
  EXPECT_TRUE(parse_field_reply(reply, b)) << reply;
  return {b[0], b[1], b[2]};
}
}  // namespace

TEST(Bench, TheInstrumentReadsTheFieldAndAdvancesOnlyWhenTold) {
  const CageConfig c = test::default_config();
  CageBench bench(c.model, c.bench.watchdog, CageBench::Clock::stepped);
  EXPECT_EQ(bench.handle("*IDN?").rfind("pixelrig,simulated-cage-bench", 0), 0u);
  // The bench comes up one magnetometer sample into its time, so that there is a reading.
  const double t0 = std::stod(bench.handle("SIM:TIME?"));
  EXPECT_NEAR(t0, 1.0 / c.model.magnetometer.rate_hz, 1e-12);
  double b[3];
  ASSERT_TRUE(parse_field_reply(bench.handle("MEAS:FIELD?"), b));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b[k], c.model.ambient_t[k], 1e-6) << k;
  for (int k = 0; k < 10; ++k) EXPECT_EQ(bench.handle("SIM:ADV 0.001"), "");
  EXPECT_NEAR(std::stod(bench.handle(":sim:time?")) - t0, 0.01, 1e-9);
  ASSERT_TRUE(parse_field_reply(bench.handle("MEAS:FIELD?"), b));
  // Coils off: the ambient field the magnetometer sees (bias and misalignment: < 1 uT).
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b[k], c.model.ambient_t[k], 1e-6) << k;
  EXPECT_EQ(bench.handle("SYST:ERR?"), "0,\"No error\"");
  for (const auto& [line, code] : std::vector<std::pair<std::string, std::string>>{
           {"SIM:ADV 0", "-222"}, {"SIM:ADV 2", "-222"}, {"SIM:ADV -1", "-222"}, {"SIM:ADV x", "-224"},
           {"SIM:ADV", "-224"}, {"SIM:ADV 0.1s", "-224"}, {"SIM:ADV nan", "-224"}, {"MEAS:VOLT?", "-113"}}) {
    EXPECT_EQ(bench.handle(line), "") << line;
    EXPECT_EQ(bench.handle("SYST:ERR?").substr(0, 4), code) << line;
  }
  EXPECT_NEAR(std::stod(bench.handle("SIM:TIME?")) - t0, 0.01, 1e-9);  // nothing refused advanced it
  CageBench realtime(c.model, c.bench.watchdog, CageBench::Clock::realtime);
  EXPECT_EQ(realtime.handle("SIM:ADV 0.01"), "");
  EXPECT_EQ(realtime.handle("SYST:ERR?").substr(0, 4), "-221");
}

TEST(Bench, FourConsecutivePortsAndASupplyDrivenOverScpiMovesTheField) {
  const CageConfig c = test::default_config();
  CageBench bench(c.model, c.bench.watchdog, CageBench::Clock::stepped);
  std::string error;
  ASSERT_TRUE(bench.start(0, error)) << error;
  EXPECT_EQ(bench.bench_port(), bench.base_port() + 3);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(bench.supply(k).port(), bench.base_port() + k);
  ScpiEndpoint e;
  e.port = bench.bench_port();
  e.timeout_ms = 2000;  // a loaded machine, not the loop's 50 ms
  ScpiClient instrument(e);
  const Eigen::Vector3d before = field(instrument);
  e.port = bench.base_port();
  ScpiSupply x(e);
  ASSERT_TRUE(x.apply(1.0, 24.0, true)) << x.client().last_error();
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(instrument.write("SIM:ADV 0.01"));  // 40 L/R times
  const Eigen::Vector3d after = field(instrument);
  std::string t;
  ASSERT_TRUE(instrument.query("SIM:TIME?", t));
  EXPECT_NEAR(std::stod(t), 0.2 + 1.0 / c.model.magnetometer.rate_hz, 1e-9);
  // 1 A in the x pair: tens of uT along x (K's diagonal), the cross-coupling's percent on y, z.
  const Eigen::Vector3d moved = after - before;
  EXPECT_GT(moved[0], 10e-6) << moved.transpose();
  EXPECT_LT(std::fabs(moved[1]), 0.05 * moved[0]) << moved.transpose();
  EXPECT_LT(std::fabs(moved[2]), 0.05 * moved[0]) << moved.transpose();
}

TEST(Bench, ASilentControllerLeavesTheSupplyItDroveSafe) {
  const CageConfig c = test::default_config();
  CageBench bench(c.model, {true, 0.2, 20.0}, CageBench::Clock::stepped);  // 1 A ramps down in 50 ms
  std::mutex said_mu;
  std::vector<std::string> said;
  bench.set_log([&](const std::string& line) {
    std::lock_guard<std::mutex> lock(said_mu);
    said.push_back(line);
  });
  std::string error;
  ASSERT_TRUE(bench.start(0, error)) << error;
  ScpiEndpoint e;
  e.port = bench.base_port();
  e.timeout_ms = 2000;
  {
    ScpiSupply x(e);
    ASSERT_TRUE(x.apply(1.0, 24.0, true)) << x.client().last_error();
  }  // the controller is gone
  e.port = bench.bench_port();
  ScpiClient instrument(e);  // the bench instrument is not a supply: its I/O feeds no watchdog
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!bench.supply(0).watchdog_tripped() && std::chrono::steady_clock::now() < deadline) {
    std::string reply;
    ASSERT_TRUE(instrument.query("SIM:TIME?", reply));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(bench.supply(0).watchdog_tripped()) << "x still driven 10 s after its controller went silent";
  std::string all;
  for (int k = 0; k < 500 && all.find("output open") == std::string::npos; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::lock_guard<std::mutex> lock(said_mu);
    all.clear();
    for (const std::string& line : said) all += line + "\n";
  }
  EXPECT_EQ(all.rfind("supply x: watchdog tripped", 0), 0u) << all;
  EXPECT_NE(all.find("supply x: watchdog: at zero, output open"), std::string::npos) << all;
  EXPECT_EQ(all.find("supply y"), std::string::npos) << all;
  EXPECT_FALSE(bench.supply(1).watchdog_tripped());
  EXPECT_FALSE(bench.supply(2).watchdog_tripped());
  EXPECT_EQ(bench.supply(0).watchdog_trips(), 1u);
}
