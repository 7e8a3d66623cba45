// SPDX-License-Identifier: MIT
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <ros/time.h>

#include <cstdint>
#include <string>

#include "soilbin_twin/core/device_clock_mapper.h"
#include "soilbin_twin/core/sequence_tracker.h"

namespace soilbin_twin::bridge {

/// Per-stream bookkeeping of a driver: device → ROS time mapping, sequence checks, restarts
/// of the sender, silence, and counts of flagged and undecodable samples, reported as one
/// diagnostic_msgs/DiagnosticStatus.
///
/// Level: STALE before the first sample; ERROR while the stream is silent for more than
/// `stale_after_s` after it had samples (the DAQ is lost or stopped); WARN once it had any
/// defect (lost, duplicated, late, flagged or undecodable samples, a clock jump, a
/// restart of the sender); OK otherwise.
class StreamHealth {
 public:
  /// `channel`: the LCM channel of the stream (shown in the status).
  StreamHealth(std::string name, const core::ClockMapperConfig& clock, double stale_after_s,
               std::string channel);

  /// Classify one sample of the sender started as `boot_id`; returns false when it must be
  /// dropped (duplicate, late). A boot id other than the previous one is a restarted
  /// sender: its sequence and clock are followed from this sample on (counted, and
  /// `restarted()` says so until the next sample). `stamp` receives the mapped ROS time.
  bool accept(int64_t boot_id, uint32_t sequence, int64_t device_time_us, double host_receive_s,
              ros::Time& stamp);
  /// Whether the last sample passed to accept() came from a restarted sender.
  bool restarted() const { return restarted_; }
  /// The boot id before the last restart (valid when restarted()).
  int64_t previousBootId() const { return previous_boot_id_; }
  int64_t bootId() const { return boot_id_; }
  uint64_t restarts() const { return tracker_.restarts(); }

  void countFlagged() { ++flagged_; }
  /// Packets of the stream's channel that did not decode so far (from LcmDaq).
  void setUndecodable(uint64_t n) { undecodable_ = n; }

  /// Seconds since the last accepted sample at host time `now_s`; 0 before the first.
  double silenceS(double now_s) const;
  /// Silent for more than stale_after_s after having had samples.
  bool stale(double now_s) const;
  /// Updates the remembered stale state; true when it changed since the last call (the
  /// caller then publishes at once and logs).
  bool staleChanged(double now_s);

  diagnostic_msgs::DiagnosticStatus status(const std::string& hardware_id, double now_s) const;

 private:
  std::string name_, channel_;
  double stale_after_s_;
  core::DeviceClockMapper mapper_;
  core::SequenceTracker tracker_;
  bool have_boot_id_ = false, restarted_ = false, was_stale_ = false;
  int64_t boot_id_ = 0, previous_boot_id_ = 0;
  double last_accept_s_ = 0.0;
  uint64_t flagged_ = 0;
  uint64_t published_ = 0;
  uint64_t undecodable_ = 0;
};

ros::Time toRosTime(double seconds);

}  // namespace soilbin_twin::bridge
