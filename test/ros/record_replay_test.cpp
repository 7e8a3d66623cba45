// SPDX-License-Identifier: MIT
// rostest: a pass recorded by record.launch, replayed by replay.launch, arrives with the
// same messages; a recorder killed mid-pass leaves a bag that `rosbag reindex` repairs.
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <mutex>

#include <soilbin_twin/CartState.h>
#include <soilbin_twin/RunEvent.h>
#include <soilbin_twin/RunPass.h>

#include "soilbin_twin/bridge/pass_bag.h"
#include "ros_test_util.h"

namespace fs = std::filesystem;

namespace {

using soilbin_twin::rostest_util::Child;
using soilbin_twin::rostest_util::filesIn;
using soilbin_twin::rostest_util::waitFor;

struct Events {
  std::mutex m;
  std::vector<soilbin_twin::RunEvent> list;
  int ends() {
    std::lock_guard<std::mutex> l(m);
    int n = 0;
    for (const auto& e : list) n += e.type == soilbin_twin::RunEvent::END;
    return n;
  }
};

bool runPass(double distance_m) {
  soilbin_twin::RunPass srv;
  srv.request.tool = "hp_sweep";
  srv.request.speed_mps = 0.5;
  srv.request.distance_m = distance_m;
  srv.request.depth_m = 0.25;
  return ros::service::call("/cart/run_pass", srv) && srv.response.accepted;
}

const fs::path kWork = fs::temp_directory_path() / ("soilbin_record_replay_" + std::to_string(getpid()));

TEST(RecordReplay, RecordedPassReplaysWithTheSameMessagesAndAKilledRecorderIsRepairable) {
  ros::NodeHandle nh;
  Events events;
  auto ev_sub = nh.subscribe<soilbin_twin::RunEvent>(
      "/run/events", 100, boost::function<void(const soilbin_twin::RunEvent::ConstPtr&)>(
                              [&](const soilbin_twin::RunEvent::ConstPtr& e) {
                                std::lock_guard<std::mutex> l(events.m);
                                events.list.push_back(*e);
                              }));
  const fs::path bags = kWork / "bags", killed = kWork / "killed";
  fs::create_directories(killed);
  Child live({"roslaunch", "soilbin_twin", "virtual_bin.launch"});
  Child recorder({"roslaunch", "soilbin_twin", "record.launch", "bag_dir:=" + bags.string()});
  // A second recorder run directly so that its process can be killed with SIGKILL.
  const std::string exe = std::string(std::getenv("SOILBIN_NODE_DIR")) + "/pass_recorder_node";
  ros::param::set("/killed_recorder/output_dir", killed.string());
  ros::param::set("/killed_recorder/topics", std::vector<std::string>{"/run/events", "/cart/state", "/hp/cone/force"});
  ros::param::set("/killed_recorder/fusion_config", std::string(SOILBIN_SOURCE_DIR) + "/config/fusion.yaml");
  Child victim({exe, "__name:=killed_recorder"});
  ASSERT_TRUE(ros::service::waitForService("/cart/run_pass", ros::Duration(60)));
  ASSERT_TRUE(waitFor([] {
    std::vector<std::string> nodes;
    ros::master::getNodes(nodes);
    int n = 0;
    for (const auto& x : nodes) n += x == "/pass_recorder" || x == "/killed_recorder";
    return n == 2;
  }, 30));
  ros::WallDuration(1.5).sleep();  // tare window

  // Pass 1, killed recorder: SIGKILL in the middle of the pass.
  ASSERT_TRUE(runPass(1.5));
  ros::WallDuration(2.0).sleep();
  victim.stop(SIGKILL);
  ASSERT_TRUE(waitFor([&] { return events.ends() >= 1; }, 20));
  const auto active = filesIn(killed, ".bag.active");
  ASSERT_EQ(active.size(), 1u) << "the killed recorder should leave one .bag.active";
  ASSERT_EQ(std::system(("rosbag reindex -q " + active[0].string() + " > /dev/null").c_str()), 0);
  {
    rosbag::Bag b(active[0].string(), rosbag::bagmode::Read);
    rosbag::View v(b, rosbag::TopicQuery(std::vector<std::string>{"/hp/cone/force"}));
    EXPECT_GT(v.size(), 100u) << "messages recorded before the kill must survive";
  }
  // The repaired bag has the START only; close_pass_bag.py appends the END the recorder
  // could not write, and the partial pass is then a pass the offline tools read.
  EXPECT_THROW(soilbin_twin::bridge::readPassBag(active[0].string()).passBounds(), std::exception);
  const std::string close = std::string(SOILBIN_SOURCE_DIR) + "/scripts/close_pass_bag.py " + active[0].string();
  ASSERT_EQ(std::system((close + " > /dev/null").c_str()), 0);
  {
    const auto partial = soilbin_twin::bridge::readPassBag(active[0].string());
    ASSERT_NO_THROW(partial.passBounds());
    const auto end = std::find_if(partial.events.begin(), partial.events.end(), [](const auto& e) { return e.type == 1; });
    ASSERT_NE(end, partial.events.end());
    EXPECT_EQ(end->reason.rfind("end_missing: ", 0), 0u) << end->reason;
    EXPECT_EQ(std::system((close + " | grep -q 'already has its END'").c_str()), 0) << "a second run leaves the bag as it is";
  }

  // Pass 2, recorded by record.launch; then stop the live chain.
  ASSERT_TRUE(waitFor([&] { return filesIn(bags, ".bag").size() == 1; }, 10));
  ros::WallDuration(1.0).sleep();
  ASSERT_TRUE(runPass(1.0));
  ASSERT_TRUE(waitFor([&] { return events.ends() >= 2; }, 20));
  ASSERT_TRUE(waitFor([&] { return filesIn(bags, ".bag").size() == 2 && filesIn(bags, ".bag.active").empty(); }, 10));
  recorder.stop();
  live.stop();
  auto recorded = filesIn(bags, ".bag");
  std::sort(recorded.begin(), recorded.end());
  const fs::path bag = recorded.back();
  EXPECT_NE(bag.filename().string().find("_hp_sweep_pass"), std::string::npos) << bag;
  const auto rec = soilbin_twin::bridge::readPassBag(bag.string());
  EXPECT_NE(rec.config_yaml.find("gauge_rate_hz"), std::string::npos) << "config must travel with the bag";
  ASSERT_NO_THROW(rec.passBounds());

  // What the bag holds, per topic.
  std::map<std::string, std::vector<double>> in_bag;  // topic -> header stamps
  {
    rosbag::Bag b(bag.string(), rosbag::bagmode::Read);
    rosbag::View v(b, rosbag::TopicQuery(std::vector<std::string>{"/cart/state", "/hp/cone/force", "/sensor/imu/data_raw"}));
    for (const auto& m : v) {
      if (auto c = m.instantiate<soilbin_twin::CartState>()) in_bag[m.getTopic()].push_back(c->header.stamp.toSec() + c->position_m);
      if (auto w = m.instantiate<geometry_msgs::WrenchStamped>()) in_bag[m.getTopic()].push_back(w->header.stamp.toSec() + w->wrench.force.x);
      if (auto i = m.instantiate<sensor_msgs::Imu>()) in_bag[m.getTopic()].push_back(i->header.stamp.toSec() + i->linear_acceleration.z);
    }
  }
  ASSERT_GT(in_bag["/hp/cone/force"].size(), 150u);

  // Replay through replay.launch and receive it like a downstream node would.
  std::mutex m;
  std::map<std::string, std::vector<double>> received;
  auto s1 = nh.subscribe<soilbin_twin::CartState>("/cart/state", 10000,
      boost::function<void(const soilbin_twin::CartState::ConstPtr&)>([&](const soilbin_twin::CartState::ConstPtr& c) {
        std::lock_guard<std::mutex> l(m);
        received["/cart/state"].push_back(c->header.stamp.toSec() + c->position_m);
      }));
  auto s2 = nh.subscribe<geometry_msgs::WrenchStamped>("/hp/cone/force", 10000,
      boost::function<void(const geometry_msgs::WrenchStamped::ConstPtr&)>([&](const geometry_msgs::WrenchStamped::ConstPtr& w) {
        std::lock_guard<std::mutex> l(m);
        received["/hp/cone/force"].push_back(w->header.stamp.toSec() + w->wrench.force.x);
      }));
  auto s3 = nh.subscribe<sensor_msgs::Imu>("/sensor/imu/data_raw", 10000,
      boost::function<void(const sensor_msgs::Imu::ConstPtr&)>([&](const sensor_msgs::Imu::ConstPtr& i) {
        std::lock_guard<std::mutex> l(m);
        received["/sensor/imu/data_raw"].push_back(i->header.stamp.toSec() + i->linear_acceleration.z);
      }));
  Child replay({"roslaunch", "soilbin_twin", "replay.launch", "bag:=" + bag.string(), "delay:=2.0"});
  EXPECT_NE(replay.wait(90.0), -1) << "replay did not finish";
  ros::WallDuration(0.5).sleep();
  std::lock_guard<std::mutex> l(m);
  for (const auto& [topic, stamps] : in_bag) {
    ASSERT_EQ(received[topic].size(), stamps.size()) << topic;
    for (std::size_t k = 0; k < stamps.size(); ++k) ASSERT_DOUBLE_EQ(received[topic][k], stamps[k]) << topic << " #" << k;
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "record_replay_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  std::error_code ec;
  if (result == 0) fs::remove_all(kWork, ec);
  ros::shutdown();
  return result;
}
