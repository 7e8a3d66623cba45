// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "soilbin_twin/core/analytic_truth.h"
#include "soilbin_twin/drivers/virtual_bin.h"

namespace soilbin_twin::drivers {
namespace {

struct RecordingSink : DaqSink {
  std::vector<soilbin_lcm::strain_gauge_sample_t> gauges;
  std::vector<soilbin_lcm::imu_sample_t> imus;
  std::vector<soilbin_lcm::cart_state_t> states;
  int heartbeats = 0;
  void gauge(const soilbin_lcm::strain_gauge_sample_t& s) override { gauges.push_back(s); }
  void imu(const soilbin_lcm::imu_sample_t& s) override { imus.push_back(s); }
  void cartState(const soilbin_lcm::cart_state_t& s) override { states.push_back(s); }
  void heartbeat(const soilbin_lcm::heartbeat_t&) override { ++heartbeats; }
};

DaqConfig shippedConfig() { return DaqConfig::loadFile(std::string(SOILBIN_SOURCE_DIR) + "/config/daq.yaml"); }

DaqConfig noiselessConfig() {
  DaqConfig c = shippedConfig();
  for (auto& g : c.gauges) g.noise_std_n = 0.0;
  auto& i = c.imu;
  i.accel_noise_density_mps2_per_sqrt_hz = i.accel_bias_std_mps2 = i.accel_bias_walk_mps2_per_sqrt_s = 0.0;
  i.accel_scale_error_std = i.gyro_noise_density_dps_per_sqrt_hz = i.gyro_bias_std_dps = 0.0;
  i.gyro_bias_walk_dps_per_sqrt_s = i.gyro_scale_error_std = 0.0;
  i.accel_lsb_mps2 = 1e-5;
  i.gyro_lsb_radps = 1e-6;
  c.cart.speed_std_mps = 0.0;
  return c;
}

soilbin_lcm::cart_command_t start(int seq, const std::string& tool = "hp_sweep", double speed = 0.5,
                                  double length = 3.0, double depth = 0.25) {
  soilbin_lcm::cart_command_t c{};
  c.sequence = seq;
  c.command = soilbin_lcm::cart_command_t::START;
  c.tool = tool;
  c.speed_mps = speed;
  c.pass_length_m = length;
  c.tool_depth_m = depth;
  return c;
}

soilbin_lcm::cart_command_t simple(int seq, int8_t command) {
  soilbin_lcm::cart_command_t c{};
  c.sequence = seq;
  c.command = command;
  return c;
}

// Run with a host heartbeat (of the host `host_boot_id`) every 0.2 s until `until_s`.
void run(VirtualBin& bin, RecordingSink& sink, double from_s, double until_s, bool heartbeat = true,
         int64_t host_boot_id = 0) {
  for (double t = from_s; t < until_s - 1e-9; t += 0.01) {
    if (heartbeat && std::fmod(t + 1e-9, 0.2) < 0.01) bin.hostHeartbeat(t, host_boot_id);
    bin.advance(t + 0.01, sink);
  }
}

TEST(VirtualBin, StreamsEveryChannelAtItsRate) {
  VirtualBin bin(shippedConfig(), core::makeAnalyticTruthRun());
  RecordingSink sink;
  run(bin, sink, 0.0, 2.0);
  EXPECT_NEAR(sink.gauges.size(), 3u * 200u, 3u);
  EXPECT_NEAR(sink.imus.size(), 300u, 2u);
  EXPECT_NEAR(sink.states.size(), 200u, 2u);
  EXPECT_NEAR(sink.heartbeats, 10, 1);
  // Device clock: offset 1000 s, 40 ppm fast.
  EXPECT_NEAR(sink.states.back().device_time_us * 1e-6, 1000.0 + 2.0 * (1 + 40e-6), 0.011);
}

TEST(VirtualBin, PassFollowsTheTruthRunThroughTheGaugeModel) {
  const auto truth = core::makeAnalyticTruthRun();
  const auto config = noiselessConfig();
  VirtualBin bin(config, truth);
  RecordingSink sink;
  bin.hostHeartbeat(0.0);
  bin.command(start(1), 0.0);
  run(bin, sink, 0.0, 9.0);
  ASSERT_EQ(bin.cart().phase(), sensors::CartPhase::kStopped);
  EXPECT_EQ(bin.cart().stopReason(), sensors::StopReason::kEndOfSection);
  EXPECT_NEAR(bin.cart().positionM(), 3.0, 1e-3);
  // Pair each HP sample with the cart state of the same device time.
  sensors::StrainGaugeModel hp(config.gauges[kHpCone], 0);
  int compared = 0;
  std::size_t s = 0;
  for (const auto& g : sink.gauges) {
    if (g.channel != kHpCone) continue;
    while (s + 1 < sink.states.size() && sink.states[s].device_time_us < g.device_time_us) ++s;
    if (sink.states[s].device_time_us != g.device_time_us) continue;
    if (sink.states[s].phase == static_cast<int8_t>(sensors::CartPhase::kStopped)) continue;  // tools unloaded
    const double x = sink.states[s].encoder_ticks / config.cart.encoder_ticks_per_m;
    // Tolerance: one count plus the force change over one encoder tick (slope <= 3 kN/m).
    EXPECT_NEAR(hp.toSI(g.raw_counts).force_n, truth.at("hp_cone_force_n", x), 1e-3 + 3000.0 / config.cart.encoder_ticks_per_m);
    ++compared;
  }
  EXPECT_GT(compared, 500);
}

TEST(VirtualBin, ImuSamplesIntegrateBackToTheSensorPath) {
  const auto truth = core::makeAnalyticTruthRun();
  auto config = noiselessConfig();
  VirtualBin bin(config, truth);
  RecordingSink sink;
  bin.hostHeartbeat(0.0);
  bin.command(start(1), 0.0);
  run(bin, sink, 0.0, 8.5);
  sensors::ImuModel model(config.imu, 0);
  // Strap-down integration (trapezoidal in attitude and velocity) with the true initial
  // attitude (identity) and gravity.
  const double h = 1.0 / config.imu.rate_hz;
  auto si = [&](std::size_t k) {
    sensors::ImuRawSample r;
    for (int i = 0; i < 3; ++i) {
      r.accel_counts[i] = sink.imus[k].accel_counts[i];
      r.gyro_counts[i] = sink.imus[k].gyro_counts[i];
    }
    return model.toSI(r);
  };
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), p = truth.sensorPosition(0.0);
  const Eigen::Vector3d g(0, 0, -9.80665);
  for (std::size_t k = 0; k + 1 < sink.imus.size(); ++k) {
    const auto s0 = si(k), s1 = si(k + 1);
    const Eigen::Vector3d a0 = q * s0.accel_mps2 + g;
    const Eigen::Vector3d dtheta = 0.5 * (s0.gyro_radps + s1.gyro_radps) * h;
    if (dtheta.norm() > 0) q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized()))).normalized();
    const Eigen::Vector3d a1 = q * s1.accel_mps2 + g;
    p += v * h + (a0 / 3.0 + a1 / 6.0) * h * h;
    v += 0.5 * (a0 + a1) * h;
  }
  const Eigen::Vector3d end_truth = truth.sensorPosition(3.0);
  EXPECT_LT((p - end_truth).norm(), 0.01) << p.transpose() << " vs " << end_truth.transpose();
}

TEST(VirtualBin, HeartbeatLossStopsTheCart) {
  VirtualBin bin(shippedConfig(), core::makeAnalyticTruthRun());
  RecordingSink sink;
  bin.hostHeartbeat(0.0);
  bin.command(start(1), 0.0);
  run(bin, sink, 0.0, 2.0);
  ASSERT_EQ(bin.cart().phase(), sensors::CartPhase::kRunning);
  run(bin, sink, 2.0, 4.0, /*heartbeat=*/false);  // the host goes silent
  EXPECT_EQ(bin.cart().phase(), sensors::CartPhase::kStopped);
  EXPECT_EQ(bin.cart().stopReason(), sensors::StopReason::kHeartbeatLost);
  EXPECT_EQ(sink.states.back().stop_reason, static_cast<int8_t>(sensors::StopReason::kHeartbeatLost));
  EXPECT_LT(bin.cart().positionM(), 1.5);
}

TEST(VirtualBin, EstopLatchesUntilReset) {
  VirtualBin bin(shippedConfig(), core::makeAnalyticTruthRun());
  RecordingSink sink;
  bin.hostHeartbeat(0.0);
  bin.command(start(1), 0.0);
  run(bin, sink, 0.0, 2.0);
  bin.command(simple(2, soilbin_lcm::cart_command_t::ESTOP), 2.0);
  run(bin, sink, 2.0, 3.0);
  EXPECT_EQ(bin.cart().stopReason(), sensors::StopReason::kEstop);
  EXPECT_TRUE(sink.states.back().estop);
  bin.command(start(3), 3.0);
  EXPECT_EQ(bin.refusedCommands(), 1);
  bin.command(simple(4, soilbin_lcm::cart_command_t::RESET), 3.0);
  bin.command(start(5), 3.0);
  EXPECT_EQ(bin.passId(), 2);
}

TEST(VirtualBin, RefusesStartsWithoutHeartbeatOrOutsideLimitsAndIgnoresRepeats) {
  VirtualBin bin(shippedConfig(), core::makeAnalyticTruthRun());
  bin.command(start(1), 0.0);  // no heartbeat yet
  EXPECT_EQ(bin.passId(), 0);
  bin.hostHeartbeat(0.0);
  bin.command(start(2, "hp", 2.0), 0.0);  // too fast
  bin.command(start(3, "hp", 0.5, 3.0, 0.9), 0.0);  // too deep
  EXPECT_EQ(bin.refusedCommands(), 3);
  bin.command(start(4), 0.0);
  bin.command(start(4), 0.0);  // a repeated sequence number is not a second command
  EXPECT_EQ(bin.passId(), 1);
}

TEST(VirtualBin, ARestartedHostDriverIsFollowedFromItsFirstCommand) {
  VirtualBin bin(shippedConfig(), core::makeAnalyticTruthRun(), /*boot_id=*/77);
  RecordingSink sink;
  auto from = [](soilbin_lcm::cart_command_t c, int64_t host) {
    c.boot_id = host;
    return c;
  };
  bin.hostHeartbeat(0.0, 11);
  bin.command(from(start(1, "hp", 0.5, 0.5), 11), 0.0);
  run(bin, sink, 0.0, 3.0, true, 11);
  ASSERT_EQ(bin.passId(), 1);
  for (int seq = 2; seq <= 4; ++seq) bin.command(from(simple(seq, soilbin_lcm::cart_command_t::STOP), 11), 3.0);
  // The driver restarts: its count starts again at 1, below the old driver's 4.
  bin.hostHeartbeat(3.0, 22);
  EXPECT_EQ(bin.hostRestarts(), 1);
  bin.command(from(start(1, "hp", 0.5, 0.5), 22), 3.0);
  EXPECT_EQ(bin.passId(), 2) << "the new driver's first command was taken for a repeat";
  bin.command(from(start(1, "hp", 0.5, 0.5), 22), 3.0);  // its own repeats are still repeats
  run(bin, sink, 3.0, 3.1, true, 22);
  EXPECT_EQ(bin.passId(), 2);
  EXPECT_EQ(bin.refusedCommands(), 0);
  const auto& s = sink.states.back();
  EXPECT_EQ(s.host_restarts, 1);
  EXPECT_EQ(s.host_boot_id, 22);
  EXPECT_EQ(s.boot_id, 77);
  EXPECT_EQ(sink.gauges.back().boot_id, 77);
  EXPECT_EQ(sink.imus.back().boot_id, 77);
}

TEST(VirtualBin, VerticalPassPushesAtEveryPointAndMeasuresForceVsDepth) {
  const auto truth = core::makeAnalyticTruthRun();
  const auto config = noiselessConfig();
  VirtualBin bin(config, truth);
  RecordingSink sink;
  bin.hostHeartbeat(0.0);
  bin.command(start(1, "vp", 0.1, 0.0, 0.3), 0.0);
  run(bin, sink, 0.0, 40.0);
  EXPECT_EQ(sink.states.back().phase, static_cast<int8_t>(sensors::CartPhase::kStopped));
  EXPECT_EQ(sink.states.back().stop_reason, static_cast<int8_t>(sensors::StopReason::kEndOfSection));
  sensors::StrainGaugeModel vp(config.gauges[kVerticalPenetrometer], 0);
  std::set<int> points;
  int compared = 0;
  std::size_t s = 0;
  for (const auto& g : sink.gauges) {
    if (g.channel != kVerticalPenetrometer) continue;
    while (s + 1 < sink.states.size() && sink.states[s].device_time_us < g.device_time_us) ++s;
    const auto& st = sink.states[s];
    if (st.device_time_us != g.device_time_us || st.vp_point < 0) continue;
    points.insert(st.vp_point);
    const double depth = st.vertical_encoder_ticks / config.cart.vertical_ticks_per_m;
    if (depth < 0.02 || depth > 0.29) continue;  // skip the tip entry and the turn-round
    EXPECT_NEAR(vp.toSI(g.raw_counts).force_n, truth.vpForce(st.vp_point, depth), 1.0) << depth;
    ++compared;
  }
  EXPECT_EQ(points.size(), 5u);
  EXPECT_GT(compared, 50);
}

}  // namespace
}  // namespace soilbin_twin::drivers
