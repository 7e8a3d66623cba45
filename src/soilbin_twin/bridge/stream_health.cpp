// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/stream_health.h"

#include <diagnostic_msgs/KeyValue.h>

#include <cmath>
#include <cstdio>

namespace soilbin_twin::bridge {

ros::Time toRosTime(double seconds) {
  ros::Time t;
  t.fromSec(std::max(0.0, seconds));
  return t;
}

StreamHealth::StreamHealth(std::string name, const core::ClockMapperConfig& clock, double stale_after_s,
                           std::string channel)
    : name_(std::move(name)), channel_(std::move(channel)), stale_after_s_(stale_after_s), mapper_(clock) {}

bool StreamHealth::accept(int64_t boot_id, uint32_t sequence, int64_t device_time_us, double host_receive_s,
                          ros::Time& stamp) {
  restarted_ = have_boot_id_ && boot_id != boot_id_;
  if (restarted_) {
    previous_boot_id_ = boot_id_;
    tracker_.restart();
    mapper_.restart();
  }
  have_boot_id_ = true;
  boot_id_ = boot_id;
  const auto s = tracker_.update(sequence);
  if (s == core::SequenceStatus::kDuplicate || s == core::SequenceStatus::kOutOfOrder) return false;
  stamp = toRosTime(mapper_.update(device_time_us, host_receive_s));
  last_accept_s_ = host_receive_s;
  ++published_;
  return true;
}

double StreamHealth::silenceS(double now_s) const { return published_ == 0 ? 0.0 : now_s - last_accept_s_; }

bool StreamHealth::stale(double now_s) const { return published_ > 0 && silenceS(now_s) > stale_after_s_; }

bool StreamHealth::staleChanged(double now_s) {
  const bool s = stale(now_s);
  if (s == was_stale_) return false;
  was_stale_ = s;
  return true;
}

diagnostic_msgs::DiagnosticStatus StreamHealth::status(const std::string& hardware_id, double now_s) const {
  diagnostic_msgs::DiagnosticStatus st;
  st.name = name_;
  st.hardware_id = hardware_id;
  std::string defects;
  auto defect = [&](uint64_t n, const char* what) {
    if (n > 0) defects += (defects.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  defect(tracker_.lost(), "lost");
  defect(tracker_.duplicates(), "duplicated");
  defect(tracker_.outOfOrder(), "out of order");
  defect(flagged_, "flagged (saturated or NaN)");
  defect(undecodable_, "undecodable packets");
  defect(static_cast<uint64_t>(mapper_.clockJumps()), "clock jumps");
  defect(tracker_.restarts(), "DAQ restarts");
  char silence[160];
  std::snprintf(silence, sizeof(silence), "stale: no sample for %.2f s (more than %.2f s): the DAQ is lost or stopped",
                silenceS(now_s), stale_after_s_);
  if (stale(now_s)) {
    st.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    st.message = silence;
  } else if (tracker_.received() == 0) {
    st.level = diagnostic_msgs::DiagnosticStatus::STALE;
    st.message = "no samples";
  } else if (!defects.empty()) {
    st.level = diagnostic_msgs::DiagnosticStatus::WARN;
    st.message = "stream has defects: " + defects;
  } else {
    st.level = diagnostic_msgs::DiagnosticStatus::OK;
    st.message = "ok";
  }
  auto kv = [&](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue x;
    x.key = k;
    x.value = v;
    st.values.push_back(x);
  };
  kv("lcm_channel", channel_);
  kv("received", std::to_string(tracker_.received()));
  kv("published", std::to_string(published_));
  kv("gaps", std::to_string(tracker_.gaps()));
  kv("lost", std::to_string(tracker_.lost()));
  kv("duplicates", std::to_string(tracker_.duplicates()));
  kv("out_of_order", std::to_string(tracker_.outOfOrder()));
  kv("flagged_saturated_or_nan", std::to_string(flagged_));
  kv("undecodable_packets", std::to_string(undecodable_));
  kv("clock_jumps", std::to_string(mapper_.clockJumps()));
  kv("clock_offset_s", std::to_string(mapper_.offsetS()));
  kv("daq_restarts", std::to_string(tracker_.restarts()));
  kv("daq_boot_id", std::to_string(boot_id_));
  kv("silence_s", std::to_string(silenceS(now_s)));
  return st;
}

}  // namespace soilbin_twin::bridge
