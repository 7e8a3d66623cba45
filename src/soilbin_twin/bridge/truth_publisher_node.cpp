// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/truth_publisher_node.h"

#include "soilbin_twin/bridge/msg_conversion.h"
#include "soilbin_twin/bridge/params.h"
#include "soilbin_twin/core/truth_run.h"

namespace soilbin_twin::bridge {

TruthPublisherNode::TruthPublisherNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  const auto truth = core::TruthRun::load(requiredParam(pnh, "truth"));
  if (!truth.hasSensor()) throw std::runtime_error("truth run has no sensor_* columns: nothing to show");
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Quaterniond> q;
  for (double x : truth.x()) {
    p.push_back(truth.sensorPosition(x));
    q.push_back(truth.sensorOrientation(x));
  }
  pub_ = nh.advertise<nav_msgs::Path>("/truth/sensor_path", 1, /*latch=*/true);
  pub_.publish(toPath({}, p, q, "bin"));
  ROS_INFO("truth path: %zu poses from %s", p.size(), truth.description.c_str());
}

}  // namespace soilbin_twin::bridge
