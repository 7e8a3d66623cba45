// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/stream_health.h"

#include <diagnostic_msgs/KeyValue.h>

#include <cmath>

namespace soilbin_twin::bridge {

ros::Time toRosTime(double seconds) {
  ros::Time t;
  t.fromSec(std::max(0.0, seconds));
  return t;
}

StreamHealth::StreamHealth(std::string name, const core::ClockMapperConfig& clock)
    : name_(std::move(name)), mapper_(clock) {}

bool StreamHealth::accept(uint32_t sequence, int64_t device_time_us, double host_receive_s,
                          ros::Time& stamp) {
  const auto s = tracker_.update(sequence);
  if (s == core::SequenceStatus::kDuplicate || s == core::SequenceStatus::kOutOfOrder) return false;
  stamp = toRosTime(mapper_.update(device_time_us, host_receive_s));
  ++published_;
  return true;
}

diagnostic_msgs::DiagnosticStatus StreamHealth::status(const std::string& hardware_id) const {
  diagnostic_msgs::DiagnosticStatus st;
  st.name = name_;
  st.hardware_id = hardware_id;
  const bool problems = tracker_.lost() > 0 || tracker_.duplicates() > 0 ||
                        tracker_.outOfOrder() > 0 || flagged_ > 0 || mapper_.clockJumps() > 0;
  st.level = tracker_.received() == 0 ? diagnostic_msgs::DiagnosticStatus::STALE
             : problems              ? diagnostic_msgs::DiagnosticStatus::WARN
                                     : diagnostic_msgs::DiagnosticStatus::OK;
  st.message = tracker_.received() == 0 ? "no samples" : problems ? "stream has defects" : "ok";
  auto kv = [&](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue x;
    x.key = k;
    x.value = v;
    st.values.push_back(x);
  };
  kv("received", std::to_string(tracker_.received()));
  kv("published", std::to_string(published_));
  kv("gaps", std::to_string(tracker_.gaps()));
  kv("lost", std::to_string(tracker_.lost()));
  kv("duplicates", std::to_string(tracker_.duplicates()));
  kv("out_of_order", std::to_string(tracker_.outOfOrder()));
  kv("flagged_saturated_or_nan", std::to_string(flagged_));
  kv("clock_jumps", std::to_string(mapper_.clockJumps()));
  kv("clock_offset_s", std::to_string(mapper_.offsetS()));
  return st;
}

}  // namespace soilbin_twin::bridge
