// SPDX-License-Identifier: MIT
#pragma once

#include <ros/ros.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>

#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <soilbin_twin/RunEvent.h>

#include "soilbin_twin/fusion/fusion_config.h"
#include "soilbin_twin/fusion/imu_measurement.h"

namespace soilbin_twin::bridge {

/// Records one rosbag per pass: every topic in the private parameter `topics` (raw and
/// calibrated; it must hold `/run/events`), from `preroll_s` before the RunEvent START (the tare
/// window) to `postroll_s` after END or later: the pass stays open until the buried sensor
/// (IMU on `imu_topic`, default /sensor/imu/data_raw) has rested for the fusion's final rest,
/// at most `max_wait_s` after END; both come from `fusion.pass_end` of the file in
/// `fusion_config` (config/fusion.yaml), the setting the fusion node and `soilbin fuse` use.
/// When the rest does not come, the END event written to the bag carries the reason
/// (`<reason>; final_rest_missing: ...`). A pass that the cart driver ended with `daq_lost`
/// or `daq_restarted` closes after `postroll_s`: no sample can follow, and the partial pass
/// is kept with its END. A pass whose END never comes (the recorder is stopped first, or the
/// next START comes first, e.g. after a restart of the cart driver) gets an END written by the
/// recorder, reason `end_missing: <why>`. Also the files named in `config_files` as std_msgs/String on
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
  /// A run event: START opens a bag, END starts waiting for the final rest. True when `b` was
  /// taken care of (END is held until the bag closes).
  bool onRunEvent(const Buffered& b);
  void checkClose(const ros::WallTimerEvent&);
  void openBag(const RunEvent& start);
  /// Writes the held END (with `missing_rest`, when not empty, appended to its reason) and
  /// closes the bag.
  void closeBag(const std::string& missing_rest = "");
  /// Closes a bag whose END never came (the recorder stopped, or the next START came first),
  /// ending it with an END that the recorder writes itself: reason `end_missing: <why>`,
  /// stamped with the last message, so that the partial pass stays usable and says why.
  void closeWithoutEnd(const std::string& why);
  void write(const Buffered& b);

  std::string output_dir_, events_topic_ = "/run/events", imu_topic_ = "/sensor/imu/data_raw";
  std::vector<std::string> topics_, config_files_;
  double preroll_s_ = 1.0, postroll_s_ = 0.5;
  fusion::FusionConfig fusion_;               // pass_end and the rest detector
  std::vector<fusion::ImuMeasurement> imu_;   // IMU samples of the open pass
  std::optional<RunEvent> end_;               // the END held until the bag closes
  Buffered end_buffered_;
  RunEvent start_;        // the START of the open pass
  ros::Time last_time_;   // receipt time of the last message written
  std::mutex mutex_;
  std::deque<Buffered> preroll_;
  std::unique_ptr<rosbag::Bag> bag_;
  std::string bag_path_;
  ros::Time end_received_;
  std::vector<ros::Subscriber> subs_;
  ros::WallTimer close_timer_;
  uint64_t written_ = 0;
};

}  // namespace soilbin_twin::bridge
