// SPDX-License-Identifier: MIT
// LcmDaq over LCM's in-process memq provider (one instance publishes and receives, as
// memq requires): every type round-trips through real LCM encoding.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "soilbin_twin/drivers/lcm_daq.h"

namespace soilbin_twin::drivers {
namespace {

TEST(LcmDaq, EveryMessageTypeRoundTripsThroughLcm) {
  LcmDaq daq("memq://");
  daq.setClock([] { return 42.0; });
  int gauges = 0, imus = 0, states = 0, commands = 0, heartbeats = 0;
  double receive_time = 0;
  daq.onGauge([&](const soilbin_lcm::strain_gauge_sample_t& s, double t) {
    EXPECT_EQ(s.raw_counts, -123456);
    receive_time = t;
    ++gauges;
  });
  daq.onImu([&](const soilbin_lcm::imu_sample_t& s, double) {
    EXPECT_EQ(s.gyro_counts[2], 77);
    ++imus;
  });
  daq.onCartState([&](const soilbin_lcm::cart_state_t& s, double) {
    EXPECT_EQ(s.tool, "vp");
    ++states;
  });
  daq.onCartCommand([&](const soilbin_lcm::cart_command_t& c, double) {
    EXPECT_EQ(c.command, +soilbin_lcm::cart_command_t::ESTOP);
    ++commands;
  });
  daq.onHostHeartbeat([&](const soilbin_lcm::heartbeat_t&, double) { ++heartbeats; });
  soilbin_lcm::strain_gauge_sample_t g{};
  g.raw_counts = -123456;
  soilbin_lcm::imu_sample_t i{};
  i.gyro_counts[2] = 77;
  soilbin_lcm::cart_state_t s{};
  s.tool = "vp";
  soilbin_lcm::cart_command_t c{};
  c.command = soilbin_lcm::cart_command_t::ESTOP;
  soilbin_lcm::heartbeat_t h{};
  h.source = "test";
  daq.write(g);
  daq.write(i);
  daq.write(s);
  daq.write(c);
  daq.writeHostHeartbeat(h);
  daq.writeDaqHeartbeat(h);  // not subscribed: must not reach the host handler
  EXPECT_EQ(daq.read(0.1), 5);  // the unsubscribed DAQ heartbeat is not delivered
  EXPECT_EQ(gauges + imus + states + commands, 4);
  EXPECT_EQ(heartbeats, 1);
  EXPECT_DOUBLE_EQ(receive_time, 42.0);
}

TEST(LcmDaq, PacketsThatDoNotDecodeAreCountedPerChannelAndNeverDelivered) {
  LcmDaq daq("memq://");
  int gauges = 0, imus = 0;
  daq.onGauge([&](const soilbin_lcm::strain_gauge_sample_t&, double) { ++gauges; });
  daq.onImu([&](const soilbin_lcm::imu_sample_t&, double) { ++imus; });
  daq.onCartState([&](const soilbin_lcm::cart_state_t&, double) {});
  std::vector<std::string> told;
  daq.onUndecodable([&](const std::string& channel, std::size_t, uint64_t count) {
    told.push_back(channel + " " + std::to_string(count));
  });
  // Random bytes, a truncated gauge sample, an IMU sample on the gauge channel, an empty packet.
  const std::vector<uint8_t> garbage = {0xde, 0xad, 0xbe, 0xef, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09};
  soilbin_lcm::strain_gauge_sample_t g{};
  std::vector<uint8_t> encoded(g.getEncodedSize());
  ASSERT_GT(g.encode(encoded.data(), 0, static_cast<int>(encoded.size())), 0);
  soilbin_lcm::imu_sample_t i{};
  std::vector<uint8_t> imu_bytes(i.getEncodedSize());
  i.encode(imu_bytes.data(), 0, static_cast<int>(imu_bytes.size()));
  daq.writeRaw(LcmChannels::kGauge, garbage.data(), garbage.size());
  daq.writeRaw(LcmChannels::kGauge, encoded.data(), encoded.size() - 3);
  daq.writeRaw(LcmChannels::kGauge, imu_bytes.data(), imu_bytes.size());
  daq.writeRaw(LcmChannels::kImu, garbage.data(), 0);
  daq.writeRaw(LcmChannels::kCartState, garbage.data(), 5);
  daq.write(g);  // and one good sample: still delivered
  daq.read(0.1);
  EXPECT_EQ(gauges, 1);
  EXPECT_EQ(imus, 0);
  EXPECT_EQ(daq.undecodable(LcmChannels::kGauge), 3u);
  EXPECT_EQ(daq.undecodable(LcmChannels::kImu), 1u);
  EXPECT_EQ(daq.undecodable(LcmChannels::kCartState), 1u);
  EXPECT_EQ(daq.undecodableTotal(), 5u);
  ASSERT_EQ(told.size(), 5u);
  EXPECT_EQ(told[2], std::string(LcmChannels::kGauge) + " 3");
}

TEST(LcmDaq, BootIdsAreNonZeroAndDifferPerStart) {
  const int64_t a = newBootId(), b = newBootId();
  EXPECT_NE(a, 0);
  EXPECT_NE(a, b);
}

TEST(LcmDaq, BadUrlIsAClearError) {
  try {
    LcmDaq daq("nonsense://x");
    FAIL() << "accepted a bad URL";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nonsense://x"), std::string::npos);
  }
}

}  // namespace
}  // namespace soilbin_twin::drivers
