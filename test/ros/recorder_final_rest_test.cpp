// SPDX-License-Identifier: MIT
// rostest: after END the pass recorder keeps the bag open until the buried sensor has rested
// for fusion.pass_end.final_rest_s, at most max_wait_s; when the rest does not come, the END in
// the bag says so. The test plays the run events and the IMU itself (150 Hz, header stamps of
// ros::Time::now()) to a recorder it starts, after the recorder has subscribed.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>

#include <filesystem>
#include <fstream>

#include <soilbin_twin/RunEvent.h>

#include "ros_test_util.h"
#include "soilbin_twin/bridge/pass_bag.h"
#include "soilbin_twin/fusion/pass_trajectory.h"

namespace fs = std::filesystem;

namespace {

using soilbin_twin::RunEvent;
using soilbin_twin::rostest_util::Child;
using soilbin_twin::rostest_util::filesIn;
using soilbin_twin::rostest_util::waitFor;

const fs::path kWork = fs::temp_directory_path() / ("soilbin_final_rest_" + std::to_string(getpid()));
constexpr double kFinalRestS = 0.5, kMaxWaitS = 2.0;

class RecorderFinalRest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::create_directories(kWork);
    std::ofstream(kWork / "fusion.yaml") << "fusion:\n  pass_end:\n    final_rest_s: " << kFinalRestS
                                         << "\n    max_wait_s: " << kMaxWaitS << "\n";
  }

  /// Starts a recorder writing into `dir`, and the publishers once it has subscribed.
  void start(const std::string& name, const fs::path& dir) {
    ros::param::set("/" + name + "/output_dir", dir.string());
    ros::param::set("/" + name + "/topics", std::vector<std::string>{"/run/events", "/sensor/imu/data_raw"});
    ros::param::set("/" + name + "/fusion_config", (kWork / "fusion.yaml").string());
    ros::param::set("/" + name + "/preroll_s", 0.5);
    ros::param::set("/" + name + "/postroll_s", 0.2);
    recorder_ = std::make_unique<Child>(
        std::vector<std::string>{std::string(std::getenv("SOILBIN_NODE_DIR")) + "/pass_recorder_node", "__name:=" + name});
    ros::NodeHandle nh;
    events_ = nh.advertise<RunEvent>("/run/events", 10);
    imu_ = nh.advertise<sensor_msgs::Imu>("/sensor/imu/data_raw", 1000);
    ASSERT_TRUE(waitFor([&] { return events_.getNumSubscribers() > 0 && imu_.getNumSubscribers() > 0; }, 60))
        << "the recorder did not subscribe";
  }

  void event(uint8_t type, int pass_id = 1) {
    RunEvent e;
    e.header.stamp = ros::Time::now();
    e.type = type;
    e.pass_id = pass_id;
    e.tool = "hp";
    e.reason = type == RunEvent::END ? "end_of_section" : "";
    events_.publish(e);
  }

  /// `seconds` of IMU at 150 Hz: still, or turning at 0.5 rad/s (not a rest).
  void imu(double seconds, bool moving) {
    ros::WallRate rate(150.0);
    for (int k = 0; k < static_cast<int>(seconds * 150.0); ++k) {
      sensor_msgs::Imu m;
      m.header.stamp = ros::Time::now();
      m.linear_acceleration.z = 9.80665;
      m.angular_velocity.z = moving ? 0.5 : 0.0;
      imu_.publish(m);
      rate.sleep();
    }
  }

  std::unique_ptr<Child> recorder_;
  ros::Publisher events_, imu_;
};

TEST_F(RecorderFinalRest, TheBagStaysOpenUntilTheSensorHasRested) {
  const fs::path dir = kWork / "rest";
  start("recorder_rest", dir);
  imu(1.0, false);
  event(RunEvent::START);
  imu(1.0, false);
  imu(1.0, true);   // the sensor moves up to END ...
  event(RunEvent::END);
  imu(0.3, true);   // ... and a little after it
  imu(2.5, false);  // then rests
  ASSERT_TRUE(waitFor([&] { return filesIn(dir, ".bag").size() == 1; }, 10));
  const auto rec = soilbin_twin::bridge::readPassBag(filesIn(dir, ".bag")[0].string());
  const auto [start, end] = rec.passBounds();
  EXPECT_EQ(end.reason, "end_of_section");
  soilbin_twin::fusion::FusionConfig cfg;
  cfg.pass_end.final_rest_s = kFinalRestS;
  const auto samples = soilbin_twin::fusion::passImuSamples(rec);
  EXPECT_GE(soilbin_twin::fusion::trailingRestS(samples, cfg), kFinalRestS) << "closed before the rest";
  EXPECT_GT(samples.back().time_s - end.time_s, 0.3 + kFinalRestS) << "the bag must hold the rest after the motion";
  EXPECT_LT(samples.back().time_s - end.time_s, kMaxWaitS) << "and no more than it needs";
}

TEST_F(RecorderFinalRest, WithoutTheRestTheBagClosesAtTheLimitAndEndSaysWhy) {
  const fs::path dir = kWork / "moving";
  start("recorder_moving", dir);
  imu(1.0, false);
  event(RunEvent::START);
  imu(1.0, false);
  imu(1.0, true);
  event(RunEvent::END);
  imu(kMaxWaitS + 1.0, true);  // never rests
  ASSERT_TRUE(waitFor([&] { return filesIn(dir, ".bag").size() == 1; }, 10));
  const auto rec = soilbin_twin::bridge::readPassBag(filesIn(dir, ".bag")[0].string());
  const auto [start, end] = rec.passBounds();
  EXPECT_EQ(end.reason.rfind("end_of_section; final_rest_missing: ", 0), 0u) << end.reason;
  const double after_end_s = rec.imu.back().time_s - end.time_s;
  EXPECT_GE(after_end_s, kMaxWaitS - 0.2);
  EXPECT_LT(after_end_s, kMaxWaitS + 0.9);
}

TEST_F(RecorderFinalRest, APassWithoutImuClosesAfterThePostroll) {
  const fs::path dir = kWork / "no_imu";
  start("recorder_no_imu", dir);
  event(RunEvent::START);
  ros::WallDuration(0.5).sleep();
  event(RunEvent::END);
  ASSERT_TRUE(waitFor([&] { return filesIn(dir, ".bag").size() == 1; }, 5));
  const auto rec = soilbin_twin::bridge::readPassBag(filesIn(dir, ".bag")[0].string());
  EXPECT_EQ(rec.passBounds().second.reason, "end_of_section");
}

TEST_F(RecorderFinalRest, APassWhoseEndNeverComesEndsWithTheRecordersOwnEndSayingWhy) {
  const fs::path dir = kWork / "no_end";
  start("recorder_no_end", dir);
  imu(0.6, false);
  event(RunEvent::START, 1);
  imu(0.5, false);
  event(RunEvent::START, 2);  // pass 1's END never came (a restarted cart driver)
  imu(0.5, false);
  ASSERT_TRUE(waitFor([&] { return filesIn(dir, "_pass1.bag").size() == 1; }, 10));
  const auto first = soilbin_twin::bridge::readPassBag(filesIn(dir, "_pass1.bag")[0].string());
  const auto [start1, end1] = first.passBounds();
  EXPECT_EQ(end1.reason.rfind("end_missing: pass 2 started before this pass's END", 0), 0u) << end1.reason;
  EXPECT_GE(end1.time_s, first.imu.back().time_s - 1e-6) << "stamped at the last message recorded";
  recorder_->stop(SIGINT);  // the recorder stopped during pass 2
  ASSERT_EQ(filesIn(dir, "_pass2.bag").size(), 1u);
  const auto second = soilbin_twin::bridge::readPassBag(filesIn(dir, "_pass2.bag")[0].string());
  EXPECT_EQ(second.passBounds().second.reason, "end_missing: the recorder was stopped before the pass's END");
  EXPECT_GT(second.imu.size(), 50u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "recorder_final_rest_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  std::error_code ec;
  if (result == 0) fs::remove_all(kWork, ec);
  ros::shutdown();
  return result;
}
