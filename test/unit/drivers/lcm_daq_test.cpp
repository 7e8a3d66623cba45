// SPDX-License-Identifier: MIT
// LcmDaq over LCM's in-process memq provider (one instance publishes and receives, as
// memq requires): every type round-trips through real LCM encoding.
#include <gtest/gtest.h>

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
