// SPDX-License-Identifier: MIT
// StreamHealth without a ROS master: a restarted sender is followed, silence is an ERROR at
// once, undecodable packets and restarts are in the status.
#include <gtest/gtest.h>

#include <diagnostic_msgs/DiagnosticStatus.h>

#include "soilbin_twin/bridge/stream_health.h"

namespace soilbin_twin::bridge {
namespace {

std::string value(const diagnostic_msgs::DiagnosticStatus& st, const std::string& key) {
  for (const auto& kv : st.values)
    if (kv.key == key) return kv.value;
  return "(absent)";
}

TEST(StreamHealth, ARestartedSenderIsFollowedFromItsFirstSample) {
  StreamHealth h("cart", {}, 0.5, "SOILBIN_CART_STATE");
  ros::Time stamp;
  for (int k = 0; k < 500; ++k) ASSERT_TRUE(h.accept(7, 1000 + k, 1000000000LL + 10000LL * k, 100.0 + 0.01 * k, stamp));
  EXPECT_FALSE(h.restarted());
  // The DAQ restarts: a new boot id, its sequence and clock start again.
  ASSERT_TRUE(h.accept(8, 0, 1000000000LL, 106.0, stamp)) << "the first sample of the restarted DAQ was dropped";
  EXPECT_TRUE(h.restarted());
  EXPECT_EQ(h.previousBootId(), 7);
  EXPECT_NEAR(stamp.toSec(), 106.0, 1e-3);
  for (int k = 1; k < 50; ++k) ASSERT_TRUE(h.accept(8, k, 1000000000LL + 10000LL * k, 106.0 + 0.01 * k, stamp));
  EXPECT_FALSE(h.restarted());
  EXPECT_NEAR(stamp.toSec(), 106.49, 1e-3);
  const auto st = h.status("udpm://", 106.5);
  EXPECT_EQ(st.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_EQ(value(st, "daq_restarts"), "1");
  EXPECT_EQ(value(st, "lost"), "0");
  EXPECT_EQ(value(st, "clock_jumps"), "0");
  EXPECT_NE(st.message.find("1 DAQ restarts"), std::string::npos) << st.message;
}

TEST(StreamHealth, SilenceAfterSamplesIsAnErrorAtOnce) {
  StreamHealth h("imu", {}, 0.5, "SOILBIN_IMU");
  EXPECT_EQ(h.status("x", 10.0).level, diagnostic_msgs::DiagnosticStatus::STALE);  // nothing yet
  EXPECT_FALSE(h.staleChanged(10.0));
  ros::Time stamp;
  for (int k = 0; k < 100; ++k) h.accept(1, k, 10000LL * k, 10.0 + 0.01 * k, stamp);
  EXPECT_EQ(h.status("x", 11.2).level, diagnostic_msgs::DiagnosticStatus::OK);
  EXPECT_FALSE(h.staleChanged(11.2));
  EXPECT_TRUE(h.staleChanged(11.6));  // 0.61 s of silence
  const auto st = h.status("x", 11.6);
  EXPECT_EQ(st.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_NE(st.message.find("no sample for 0.61 s"), std::string::npos) << st.message;
  EXPECT_FALSE(h.staleChanged(12.0));  // told once
  h.accept(1, 100, 1000000, 12.1, stamp);
  EXPECT_TRUE(h.staleChanged(12.1));
  EXPECT_EQ(h.status("x", 12.1).level, diagnostic_msgs::DiagnosticStatus::OK);
}

TEST(StreamHealth, UndecodablePacketsAreADefectOfTheirChannel) {
  StreamHealth h("gauge hp_cone", {}, 0.5, "SOILBIN_GAUGE");
  ros::Time stamp;
  h.accept(1, 0, 0, 1.0, stamp);
  h.setUndecodable(12);
  const auto st = h.status("x", 1.0);
  EXPECT_EQ(st.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_EQ(value(st, "lcm_channel"), "SOILBIN_GAUGE");
  EXPECT_EQ(value(st, "undecodable_packets"), "12");
}

}  // namespace
}  // namespace soilbin_twin::bridge
