// SPDX-License-Identifier: MIT
// chain_fusion_check BAG TRUTH.yaml FUSION.yaml: the trajectory fused from a bag recorded through
// the whole chain (late_motion_chain_test.sh) against the truth run the virtual bin played.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "soilbin_twin/bridge/pass_bag.h"
#include "soilbin_twin/core/truth_run.h"
#include "soilbin_twin/fusion/pass_trajectory.h"
#include "soilbin_twin/fusion/trajectory_metrics.h"

namespace {
std::string g_bag, g_truth, g_fusion;

TEST(ChainFusion, LateSensorMotionIsFusedWithinThreePercentOfPath) {
  namespace fu = soilbin_twin::fusion;
  const auto rec = soilbin_twin::bridge::readPassBag(g_bag);
  const auto [start, end] = rec.passBounds();
  EXPECT_EQ(end.reason.find("final_rest_missing"), std::string::npos) << end.reason;
  const auto config = fu::FusionConfig::loadFile(g_fusion);
  const auto samples = fu::passImuSamples(rec);
  ASSERT_FALSE(samples.empty());
  // the recorder kept the pass open for the sensor's final rest
  EXPECT_GE(fu::trailingRestS(samples, config), config.pass_end.final_rest_s);
  const auto r = fu::fusePass(rec, config);
  for (const auto& n : r.notes) std::printf("fusion note: %s\n", n.c_str());
  EXPECT_EQ(r.quality(), fu::FusionQuality::kGood);
  const auto truth = soilbin_twin::core::TruthRun::load(g_truth);
  std::vector<Eigen::Vector3d> tp;
  for (double x : truth.x()) tp.push_back(truth.sensorPosition(x));
  const double path_m = fu::pathLength(tp);
  // both from the sensor's buried position (fusion.frame.initial_position_m)
  const Eigen::Vector3d err = r.displacement() - (tp.back() - tp.front());
  std::printf("late sensor motion through the chain: truth path %.4f m, end error %.1f mm (%.2f %% of path), "
              "%.2f s of rest after the motion, END %.2f s before the bag's last IMU sample\n",
              path_m, 1e3 * err.norm(), 100.0 * err.norm() / path_m, fu::trailingRestS(samples, config),
              samples.back().time_s - end.time_s);
  ASSERT_GT(path_m, 0.05);
  EXPECT_LE(err.norm(), 0.03 * path_m);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (argc != 4) {
    std::fprintf(stderr, "usage: chain_fusion_check BAG TRUTH.yaml FUSION.yaml\n");
    return 2;
  }
  g_bag = argv[1];
  g_truth = argv[2];
  g_fusion = argv[3];
  return RUN_ALL_TESTS();
}
