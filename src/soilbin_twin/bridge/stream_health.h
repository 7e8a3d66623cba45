// SPDX-License-Identifier: MIT
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <ros/time.h>

#include <cstdint>
#include <string>

#include "soilbin_twin/core/device_clock_mapper.h"
#include "soilbin_twin/core/sequence_tracker.h"

namespace soilbin_twin::bridge {

/// Per-stream bookkeeping of a driver: device → ROS time mapping, sequence checks and
/// counts of flagged samples, reported as one diagnostic_msgs/DiagnosticStatus.
class StreamHealth {
 public:
  StreamHealth(std::string name, const core::ClockMapperConfig& clock);

  /// Classify one sample; returns false when it must be dropped (duplicate, late).
  /// `stamp` receives the mapped ROS time.
  bool accept(uint32_t sequence, int64_t device_time_us, double host_receive_s, ros::Time& stamp);
  void countFlagged() { ++flagged_; }
  diagnostic_msgs::DiagnosticStatus status(const std::string& hardware_id) const;

 private:
  std::string name_;
  core::DeviceClockMapper mapper_;
  core::SequenceTracker tracker_;
  uint64_t flagged_ = 0;
  uint64_t published_ = 0;
};

ros::Time toRosTime(double seconds);

}  // namespace soilbin_twin::bridge
