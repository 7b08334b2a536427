// Limits from the DBC's PixelrigYellow/Red attributes: levels at and around the bounds of
// HkPropulsion.fuel_pct (yellow below 20 %, red below 10 %), HkPower.battery_soc_pct (40 %,
// 30 %) and the ground link's frame sets.
#include <gtest/gtest.h>

#include <cstring>

#include "limits.hpp"
#include "pixelrig_messages.hpp"

using namespace pixelrig::ground;

namespace {
const SignalLimit* find(const char* frame, const char* signal) {
  for (std::size_t i = 0; i < kSignalLimitCount; ++i) {
    if (std::strcmp(kSignalLimits[i].frame_name, frame) == 0 && std::strcmp(kSignalLimits[i].signal_name, signal) == 0) {
      return &kSignalLimits[i];
    }
  }
  return nullptr;
}
}  // namespace

TEST(Limits, FuelLevels) {
  const SignalLimit* fuel = find("HkPropulsion", "fuel_pct");
  ASSERT_NE(fuel, nullptr);
  EXPECT_EQ(level_of(*fuel, 50.0), kWithinLimits);
  EXPECT_EQ(level_of(*fuel, 20.0), kWithinLimits);
  EXPECT_EQ(level_of(*fuel, 19.9), kYellow);
  EXPECT_EQ(level_of(*fuel, 9.9), kRed);
}

TEST(Limits, BatteryLevels) {
  const SignalLimit* soc = find("HkPower", "battery_soc_pct");
  ASSERT_NE(soc, nullptr);
  EXPECT_EQ(level_of(*soc, 40.0), kWithinLimits);
  EXPECT_EQ(level_of(*soc, 39.9), kYellow);
  EXPECT_EQ(level_of(*soc, 29.9), kRed);
}

TEST(Limits, CheckFrameDecodesAndReportsTheWorst) {
  pixelrig::msgs::HkPropulsion p;
  p.fuel_pct = 15.0;
  p.cathode_pct = 5.0;
  std::uint8_t data[8] = {};
  ASSERT_TRUE(p.pack(data));
  Violation v[4];
  std::size_t n = 0;
  EXPECT_EQ(check_frame(p.frame_id, data, 8, v, 4, n), kRed);
  ASSERT_EQ(n, 2u);
  EXPECT_EQ(v[0].level, kYellow);
  EXPECT_EQ(v[1].level, kRed);
  EXPECT_EQ(check_frame(p.frame_id, data, 7, v, 4, n), kNotDecodable);
}

TEST(Limits, LinkFrameSets) {
  EXPECT_TRUE(is_downlink_frame(0x280));   // TcAck
  EXPECT_TRUE(is_downlink_frame(0x303));   // HkPropulsion
  EXPECT_TRUE(is_downlink_frame(0x304));   // HkPower
  EXPECT_FALSE(is_downlink_frame(0x183));  // BatteryStatus: plant -> fsw
  EXPECT_FALSE(is_downlink_frame(0x100));  // GyroRates: plant -> fsw, not telemetry
  EXPECT_FALSE(is_downlink_frame(0x010));  // StepTick: from the plant
  EXPECT_TRUE(is_uplink_frame(0x200));
  EXPECT_TRUE(is_uplink_frame(0x202));
  EXPECT_FALSE(is_uplink_frame(0x280));
}
