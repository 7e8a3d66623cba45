// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/fusion_node.h"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Path.h>

#include "soilbin_twin/bridge/msg_conversion.h"
#include "soilbin_twin/bridge/params.h"
#include "soilbin_twin/fusion/pass_trajectory.h"

namespace soilbin_twin::bridge {

FusionNode::FusionNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : fusion_(fusion::FusionConfig::loadFile(requiredParam(pnh, "config"))) {
  double period_s = 1.0;
  pnh.param("provisional_period_s", period_s, period_s);
  if (!(period_s >= 0.0 && period_s <= 60.0))
    throw std::runtime_error("parameter '" + pnh.resolveName("provisional_period_s") + "' = " +
                             std::to_string(period_s) + " is outside [0, 60] s");
  path_pub_ = nh.advertise<nav_msgs::Path>("/fusion/path", 2, /*latch=*/true);
  pose_pub_ = nh.advertise<geometry_msgs::PoseStamped>("/fusion/pose", 10);
  imu_sub_ = nh.subscribe("/sensor/imu/data_raw", 2000, &FusionNode::onImu, this);
  event_sub_ = nh.subscribe("/run/events", 20, &FusionNode::onEvent, this);
  timer_ = nh.createWallTimer(ros::WallDuration(period_s > 0 ? std::min(period_s, 0.2) : 0.2), &FusionNode::onTimer, this);
  provisional_period_s_ = period_s;
}

void FusionNode::onImu(const sensor_msgs::Imu::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!in_pass_ && !final_pending_) return;
  const fusion::ImuMeasurement s = toImuMeasurement(*m);
  fusion_.addSample(s);
  samples_.push_back(s);
  if (!final_pending_) return;
  final_deadline_ = ros::WallTime::now() + ros::WallDuration(2.0);
  const auto& pe = fusion_.config().pass_end;
  // the rest check costs O(samples); a few times a second is enough
  const bool check = samples_.size() % 15 == 0 || s.time_s >= final_at_s_;
  if (s.time_s >= final_at_s_ || (check && fusion::trailingRestS(samples_, fusion_.config()) >= pe.final_rest_s)) {
    final_pending_ = false;
    computeAndPublish(true);
  }
}

void FusionNode::onEvent(const RunEvent::ConstPtr& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (e->type == RunEvent::START) {
    if (final_pending_) computeAndPublish(true);  // the previous pass ends here
    fusion_.reset();
    samples_.clear();
    in_pass_ = true;
    final_pending_ = false;
    ROS_INFO("fusion: pass %d started", e->pass_id);
  } else if (e->type == RunEvent::END && in_pass_) {
    in_pass_ = false;
    final_pending_ = true;
    final_at_s_ = e->header.stamp.toSec() + fusion_.config().pass_end.max_wait_s;
    final_deadline_ = ros::WallTime::now() + ros::WallDuration(2.0);
  }
}

void FusionNode::onTimer(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::WallTime now = ros::WallTime::now();
  if (final_pending_ && now >= final_deadline_) {  // the samples stopped before final_rest_s
    final_pending_ = false;
    computeAndPublish(true);
  }
  if (in_pass_ && provisional_period_s_ > 0 && now >= next_provisional_) {
    next_provisional_ = now + ros::WallDuration(provisional_period_s_);
    computeAndPublish(false);
  }
}

void FusionNode::computeAndPublish(bool final_result) {
  fusion::FusionResult r;
  try {
    r = fusion_.compute();
  } catch (const fusion::FusionError& e) {
    if (final_result) ROS_ERROR("fusion: no trajectory for this pass: %s", e.what());
    return;  // provisional: no calibration rest yet
  }
  const nav_msgs::Path path = toPath(r, "bin");
  path_pub_.publish(path);
  if (!path.poses.empty()) {
    pose_pub_.publish(path.poses.back());
    geometry_msgs::TransformStamped t;
    t.header = path.poses.back().header;
    t.child_frame_id = "sensor_measured";
    t.transform.translation.x = path.poses.back().pose.position.x;
    t.transform.translation.y = path.poses.back().pose.position.y;
    t.transform.translation.z = path.poses.back().pose.position.z;
    t.transform.rotation = path.poses.back().pose.orientation;
    tf_.sendTransform(t);
  }
  if (final_result) {
    const Eigen::Vector3d d = r.displacement();
    ROS_INFO("fusion: final path %zu points, displacement (%.3f, %.3f, %.3f) m, quality %s", r.points.size(), d.x(),
             d.y(), d.z(), r.quality() == fusion::FusionQuality::kGood ? "good" : r.quality() == fusion::FusionQuality::kDegraded ? "degraded" : "unconstrained");
    for (const auto& n : r.notes) ROS_WARN("fusion: %s", n.c_str());
  }
}

}  // namespace soilbin_twin::bridge
