// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>

#include "soilbin_twin/sensors/cart_model.h"

namespace soilbin_twin::sensors {
namespace {

TEST(CartMotion, RunsUpFollowsTheSetPointWithThePapersSpreadAndStopsAtTheEnd) {
  CartConfig c;
  CartMotion m(c, 11);
  m.start(0.5, 3.0);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int k = 0; k < 20000 && m.phase() != CartPhase::kStopped; ++k) {
    m.step(1e-3);
    if (m.positionM() > 0.5 && m.positionM() < 2.5) {
      sum += m.velocityMps();
      sum2 += m.velocityMps() * m.velocityMps();
      ++n;
    }
  }
  ASSERT_EQ(m.phase(), CartPhase::kStopped);
  EXPECT_EQ(m.stopReason(), StopReason::kEndOfSection);
  EXPECT_NEAR(m.positionM(), 3.0, 1e-3);
  const double mean = sum / n, std = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.5, 0.03);
  EXPECT_GT(std, 0.015);  // a 4 s window of an OU process with tau 0.3 s: spread near 0.043
  EXPECT_LT(std, 0.07);
}

TEST(CartMotion, EstopBrakesHarderThanAStopCommand) {
  CartConfig c;
  c.speed_std_mps = 0.0;
  auto brake_distance = [&](StopReason r) {
    CartMotion m(c, 1);
    m.start(0.8, 3.0);
    for (int k = 0; k < 2500; ++k) m.step(1e-3);
    const double x0 = m.positionM();
    m.stop(r);
    for (int k = 0; k < 5000 && m.phase() != CartPhase::kStopped; ++k) m.step(1e-3);
    EXPECT_EQ(m.stopReason(), r);
    return m.positionM() - x0;
  };
  const double estop = brake_distance(StopReason::kEstop), normal = brake_distance(StopReason::kCommand);
  EXPECT_NEAR(estop, 0.8 * 0.8 / (2 * 5.0), 2e-3);
  EXPECT_NEAR(normal, 0.8 * 0.8 / (2 * 1.0), 2e-3);
}

TEST(CartMotion, EncoderTicksRoundTripThePosition) {
  CartConfig c;
  CartMotion m(c, 1);
  m.start(0.5, 1.0);
  for (int k = 0; k < 1000; ++k) m.step(1e-3);
  EXPECT_NEAR(m.encoderTicks() / c.encoder_ticks_per_m, m.positionM(), 1.0 / c.encoder_ticks_per_m);
}

TEST(PassRequest, RefusedOutsideTheLimitsWithTheReason) {
  CartConfig c;
  EXPECT_EQ(checkPassRequest({"hp_sweep", 0.5, 3.0, 0.25}, c), "");
  EXPECT_NE(checkPassRequest({"hp_sweep", 1.5, 3.0, 0.25}, c).find("speed 1.5"), std::string::npos);
  EXPECT_NE(checkPassRequest({"hp", 0.5, 3.5, 0.25}, c).find("distance"), std::string::npos);
  EXPECT_NE(checkPassRequest({"sweep", 0.5, 3.0, 0.5}, c).find("depth"), std::string::npos);
  EXPECT_NE(checkPassRequest({"plough", 0.5, 3.0, 0.25}, c).find("unknown"), std::string::npos);
  EXPECT_NE(checkPassRequest({"vp", 0.5, 0.0, 0.3}, c).find("push speed"), std::string::npos);
  EXPECT_EQ(checkPassRequest({"vp", 0.02, 0.0, 0.3}, c), "");
}

}  // namespace
}  // namespace soilbin_twin::sensors
