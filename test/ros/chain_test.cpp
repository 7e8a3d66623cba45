// SPDX-License-Identifier: MIT
// rostest: virtual bin → LCM → drivers, through launch/virtual_bin.launch.
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <mutex>
#include <vector>

#include <soilbin_twin/CartState.h>
#include <soilbin_twin/PenetrationResistance.h>
#include <soilbin_twin/RunEvent.h>
#include <soilbin_twin/RunPass.h>

#include "ros_test_util.h"
#include "soilbin_twin/core/truth_run.h"

namespace {

/// Messages of one topic and the header stamp of the latest: the rate over a window is
/// Δcount / Δstamp, i.e. the rate the stream was produced at (device clock), which a
/// loaded machine that delivers late does not change.
struct StreamCount {
  std::mutex m;
  int count = 0;
  double last_stamp_s = 0.0;
  void add(const ros::Time& stamp) {
    std::lock_guard<std::mutex> l(m);
    ++count;
    last_stamp_s = stamp.toSec();
  }
  std::pair<int, double> get() {
    std::lock_guard<std::mutex> l(m);
    return {count, last_stamp_s};
  }
};

double rateHz(const std::pair<int, double>& a, const std::pair<int, double>& b) {
  return (b.first - a.first) / std::max(1e-9, b.second - a.second);
}

struct Recorder {
  std::mutex m;
  std::vector<soilbin_twin::RunEvent> events;
  std::vector<soilbin_twin::PenetrationResistance> hp;
  std::vector<soilbin_twin::CartState> cart;
  std::vector<sensor_msgs::Imu> imu;
  nav_msgs::Path fusion_path;
  int fusion_paths = 0;           // /fusion/path messages received
  int fusion_paths_at_end = 0;    // ... when the last END event arrived
  StreamCount hp_force, sweep_force, vp_force, imu_count, cart_count;
};

Recorder* rec = nullptr;

bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(0.02).sleep();
  }
  return done();
}

int countEvents(uint8_t type) {
  std::lock_guard<std::mutex> l(rec->m);
  int n = 0;
  for (const auto& e : rec->events) n += e.type == type;
  return n;
}

soilbin_twin::RunPass::Response runPass(const std::string& tool, double speed, double distance, double depth) {
  soilbin_twin::RunPass srv;
  srv.request.tool = tool;
  srv.request.speed_mps = speed;
  srv.request.distance_m = distance;
  srv.request.depth_m = depth;
  EXPECT_TRUE(ros::service::call("/cart/run_pass", srv));
  return srv.response;
}

TEST(Chain, EveryTopicArrivesAtItsRate) {
  ASSERT_TRUE(ros::service::waitForService("/cart/run_pass", ros::Duration(60)));
  ASSERT_TRUE(waitFor([] {
    // every stream measured below has started (its driver may start last on a loaded machine)
    return rec->imu_count.get().first > 0 && rec->hp_force.get().first > 0 && rec->sweep_force.get().first > 0 &&
           rec->vp_force.get().first > 0 && rec->cart_count.get().first > 0;
  }, 60));
  const auto hp0 = rec->hp_force.get(), sw0 = rec->sweep_force.get(), vp0 = rec->vp_force.get(),
             imu0 = rec->imu_count.get(), cart0 = rec->cart_count.get();
  ros::WallDuration(4.0).sleep();
  EXPECT_NEAR(rateHz(hp0, rec->hp_force.get()), 100.0, 10.0);
  EXPECT_NEAR(rateHz(sw0, rec->sweep_force.get()), 100.0, 10.0);
  EXPECT_NEAR(rateHz(vp0, rec->vp_force.get()), 100.0, 10.0);
  EXPECT_NEAR(rateHz(imu0, rec->imu_count.get()), 150.0, 15.0);
  EXPECT_NEAR(rateHz(cart0, rec->cart_count.get()), 100.0, 10.0);
  EXPECT_GT(rec->hp_force.get().first - hp0.first, 300);  // and they keep arriving
  std::lock_guard<std::mutex> l(rec->m);
  ASSERT_FALSE(rec->imu.empty());
  const auto& m = rec->imu.back();
  EXPECT_EQ(m.orientation_covariance[0], -1.0);
  const double g = std::sqrt(m.linear_acceleration.x * m.linear_acceleration.x +
                             m.linear_acceleration.y * m.linear_acceleration.y +
                             m.linear_acceleration.z * m.linear_acceleration.z);
  EXPECT_NEAR(g, 9.81, 0.2);  // at rest: gravity only (plus bias and noise)
  EXPECT_GT(m.linear_acceleration_covariance[0], 0.0);
}

TEST(Chain, CommandsOutsideTheLimitsAreRefusedWithTheReason) {
  auto r = runPass("hp_sweep", 2.0, 1.0, 0.25);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("speed 2"), std::string::npos) << r.reason;
  r = runPass("hp", 0.5, 1.0, 0.6);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("depth"), std::string::npos) << r.reason;
  r = runPass("plough", 0.5, 1.0, 0.25);
  EXPECT_FALSE(r.accepted);
}

TEST(Chain, APassStartsRunsEndsAndFollowsTheTruthRun) {
  const auto truth = soilbin_twin::core::TruthRun::load(ros::param::param<std::string>("~truth", ""));
  {
    std::lock_guard<std::mutex> l(rec->m);
    rec->hp.clear();
  }
  const int starts = countEvents(soilbin_twin::RunEvent::START), ends = countEvents(soilbin_twin::RunEvent::END);
  const auto r = runPass("hp_sweep", 0.5, 2.0, 0.25);
  ASSERT_TRUE(r.accepted) << r.reason;
  ASSERT_TRUE(waitFor([&] { return countEvents(soilbin_twin::RunEvent::END) > ends; }, 30));
  EXPECT_EQ(countEvents(soilbin_twin::RunEvent::START), starts + 1);
  double end_x = 0.0;
  {
    std::lock_guard<std::mutex> l(rec->m);
    EXPECT_EQ(rec->events.back().reason, "end_of_section");
    EXPECT_EQ(rec->events.back().tool, "hp_sweep");
    // Cone force against the truth run at the recorded displacement (noise 0.5 N,
    // encoder 0.1 mm, stamps within a 10 ms cart-state period: slope 3 kN/m × 5 mm).
    int checked = 0;
    double worst = 0;
    for (const auto& s : rec->hp) {
      if (s.displacement_m < 0.1 || s.displacement_m > 1.9 || !s.valid) continue;
      const double expected = truth.at("hp_cone_force_n", s.displacement_m);
      worst = std::max(worst, std::fabs(s.force_n - expected));
      EXPECT_NEAR(s.resistance_pa, s.force_n / 3.33e-4, 1e-6 * std::fabs(s.resistance_pa) + 1e-9);
      EXPECT_DOUBLE_EQ(s.depth_m, 0.25);
      ++checked;
    }
    EXPECT_GT(checked, 200);
    EXPECT_LT(worst, 25.0);
    ASSERT_FALSE(rec->cart.empty());
    end_x = rec->cart.back().position_m;
    EXPECT_NEAR(end_x, 2.0, 0.01);
  }
  // The fusion node's final path (the first one published after END; earlier ones are
  // provisional) ends where the truth run puts the sensor (dragged 0.6 m; the fusion
  // reaches a few mm on such passes).
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(rec->m);
    return rec->fusion_paths > rec->fusion_paths_at_end;
  }, 10));
  std::lock_guard<std::mutex> l(rec->m);
  const auto& p = rec->fusion_path.poses.back().pose.position;
  const Eigen::Vector3d end = truth.sensorPosition(end_x);
  EXPECT_LT((Eigen::Vector3d(p.x, p.y, p.z) - end).norm(), 0.03) << p.x << " " << p.y << " " << p.z;
}

TEST(Chain, TfChainsBinCartAndTools) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const auto t = buffer.lookupTransform("bin", "hp_cone", ros::Time(0), ros::Duration(10));
  EXPECT_NEAR(t.transform.translation.z, -0.25, 1e-9);
  EXPECT_NO_THROW(buffer.lookupTransform("bin", "sweep", ros::Time(0), ros::Duration(5)));
  EXPECT_NO_THROW(buffer.lookupTransform("bin", "vp_cone", ros::Time(0), ros::Duration(5)));
}

TEST(Chain, EstopStopsThePassAndLatchesUntilReset) {
  const int ends = countEvents(soilbin_twin::RunEvent::END);
  ASSERT_TRUE(runPass("hp", 0.8, 3.0, 0.2).accepted);
  ros::WallDuration(1.0).sleep();
  std_srvs::Trigger t;
  ASSERT_TRUE(ros::service::call("/cart/estop", t));
  ASSERT_TRUE(waitFor([&] { return countEvents(soilbin_twin::RunEvent::END) > ends; }, 10));
  {
    std::lock_guard<std::mutex> l(rec->m);
    EXPECT_EQ(rec->events.back().reason, "estop");
    EXPECT_LT(rec->cart.back().position_m, 1.5);
    EXPECT_TRUE(rec->cart.back().estop);
  }
  auto r = runPass("hp", 0.5, 0.5, 0.2);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("e-stop"), std::string::npos) << r.reason;
  ASSERT_TRUE(ros::service::call("/cart/reset", t));
  ASSERT_TRUE(waitFor([] {
    std::lock_guard<std::mutex> l(rec->m);
    return !rec->cart.back().estop;
  }, 5));
  r = runPass("hp", 0.5, 0.3, 0.2);
  EXPECT_TRUE(r.accepted) << r.reason;
  EXPECT_TRUE(waitFor([&] { return countEvents(soilbin_twin::RunEvent::END) > ends + 1; }, 15));
}

}  // namespace

using soilbin_twin::rostest_util::subscribe;

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "chain_test");
  ros::NodeHandle nh;
  Recorder r;
  rec = &r;
  auto s1 = subscribe<soilbin_twin::RunEvent>(nh, "/run/events", [](const soilbin_twin::RunEvent::ConstPtr& e) {
    std::lock_guard<std::mutex> l(rec->m);
    rec->events.push_back(*e);
    if (e->type == soilbin_twin::RunEvent::END) rec->fusion_paths_at_end = rec->fusion_paths;
  });
  auto s2 = subscribe<soilbin_twin::PenetrationResistance>(nh, "/hp/cone/resistance", [](const soilbin_twin::PenetrationResistance::ConstPtr& m) {
        std::lock_guard<std::mutex> l(rec->m);
        rec->hp.push_back(*m);
      });
  auto s3 = subscribe<soilbin_twin::CartState>(nh, "/cart/state", [](const soilbin_twin::CartState::ConstPtr& m) {
    rec->cart_count.add(m->header.stamp);
    std::lock_guard<std::mutex> l(rec->m);
    rec->cart.push_back(*m);
  });
  auto s4 = subscribe<sensor_msgs::Imu>(nh, "/sensor/imu/data_raw", [](const sensor_msgs::Imu::ConstPtr& m) {
    rec->imu_count.add(m->header.stamp);
    std::lock_guard<std::mutex> l(rec->m);
    if (rec->imu.size() > 100) rec->imu.clear();
    rec->imu.push_back(*m);
  });
  auto s5 = subscribe<geometry_msgs::WrenchStamped>(nh, "/hp/cone/force", [](const geometry_msgs::WrenchStamped::ConstPtr& m) { rec->hp_force.add(m->header.stamp); });
  auto s6 = subscribe<geometry_msgs::WrenchStamped>(nh, "/sweep/force", [](const geometry_msgs::WrenchStamped::ConstPtr& m) { rec->sweep_force.add(m->header.stamp); });
  auto s7 = subscribe<geometry_msgs::WrenchStamped>(nh, "/vp/force", [](const geometry_msgs::WrenchStamped::ConstPtr& m) { rec->vp_force.add(m->header.stamp); });
  auto s8 = subscribe<nav_msgs::Path>(nh, "/fusion/path", [](const nav_msgs::Path::ConstPtr& m) {
    std::lock_guard<std::mutex> l(rec->m);
    rec->fusion_path = *m;
    ++rec->fusion_paths;
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  ros::shutdown();
  return result;
}
