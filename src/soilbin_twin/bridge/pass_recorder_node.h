// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>

#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <soilbin_twin/RunEvent.h>

namespace soilbin_twin::bridge {

/// Records one rosbag per pass: every topic in the private parameter `topics` (raw and
/// calibrated), from `preroll_s` before the RunEvent START (the tare window) to
/// `postroll_s` after END, plus the files named in `config_files` as std_msgs/String on
/// `/run/config` (YAML: file name → content) so a bag carries the configuration and
/// calibration it was recorded with. The bag is written as `<name>.bag.active` and
/// renamed to `<name>.bag` when closed; a recorder that is killed leaves the `.active`
/// file, which `rosbag reindex` repairs (README); chunks of 16 KB bound what such a kill
/// can lose.
/// Bag name: `<output_dir>/<YYYY-MM-DD-HH-MM-SS>_<tool>_pass<id>.bag` (local time of START).
class PassRecorderNode {
 public:
  PassRecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~PassRecorderNode();

 private:
  struct Buffered {
    std::string topic;
    ros::Time time;
    boost::shared_ptr<const topic_tools::ShapeShifter> msg;
    boost::shared_ptr<ros::M_string> header;
  };
  void onMessage(const ros::MessageEvent<const topic_tools::ShapeShifter>& event, const std::string& topic);
  void onRunEvent(const RunEvent::ConstPtr& e);
  void checkClose(const ros::WallTimerEvent&);
  void openBag(const RunEvent& start);
  void closeBag();
  void write(const Buffered& b);

  std::string output_dir_;
  std::vector<std::string> topics_, config_files_;
  double preroll_s_ = 1.0, postroll_s_ = 0.5;
  std::mutex mutex_;
  std::deque<Buffered> preroll_;
  std::unique_ptr<rosbag::Bag> bag_;
  std::string bag_path_;
  bool closing_ = false;
  ros::Time close_at_;
  std::vector<ros::Subscriber> subs_;
  ros::Subscriber event_sub_;
  ros::WallTimer close_timer_;
  uint64_t written_ = 0;
};

}  // namespace soilbin_twin::bridge
