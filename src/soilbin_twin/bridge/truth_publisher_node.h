// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>

namespace soilbin_twin::bridge {

/// Publishes the buried sensor's path of a truth run (the virtual bin's truth, or a twin
/// run record) as a latched nav_msgs/Path on `/truth/sensor_path` (frame `bin`), so that
/// rviz shows it next to the measured one. Private param `truth` (a truth-run file).
class TruthPublisherNode {
 public:
  TruthPublisherNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  ros::Publisher pub_;
};

}  // namespace soilbin_twin::bridge
