// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::core {

/// Settings of DeviceClockMapper.
struct ClockMapperConfig {
  double window_s = 2.0;           ///< lower-envelope window of the offset samples [s]
  double warmup_s = 1.0;           ///< after this the estimate only slews [s]
  double max_slew = 2.0e-3;        ///< largest offset change per second of device time [s/s]
  double jump_threshold_s = 0.25;  ///< offset change treated as a clock jump [s]
  int jump_confirm_samples = 5;    ///< consecutive samples needed to accept a jump

  static ClockMapperConfig load(const ConfigNode& node);
  std::vector<std::string> validate() const;
};

/// Maps a device clock (the DAQ's microsecond counter) to host time.
///
/// Each sample gives o_i = t_host_receive − t_device = offset + transport delay, with the
/// delay ≥ 0 and jittery. The offset is the lower envelope of o_i over `window_s`
/// (minimum-delay filter). After warm-up the estimate moves towards that envelope at
/// most `max_slew` s per s, so jitter never makes the mapped time jump and clock drift
/// (ppm) is followed. A persistent change larger than `jump_threshold_s` (device reset,
/// host clock step) restarts the estimator and is counted.
class DeviceClockMapper {
 public:
  explicit DeviceClockMapper(const ClockMapperConfig& config = {});

  /// Feed one sample; returns its mapped host time [s].
  double update(int64_t device_time_us, double host_receive_time_s);
  /// Map without updating (e.g. for a sample that is flagged bad) [s].
  double map(int64_t device_time_us) const;

  /// The device restarted (its clock starts again): the next sample starts a new estimate.
  /// Not counted as a clock jump.
  void restart() { initialised_ = false; }

  bool initialised() const { return initialised_; }
  double offsetS() const { return offset_s_; }
  int clockJumps() const { return clock_jumps_; }

 private:
  void reset(double device_s, double observed_offset_s);

  ClockMapperConfig config_;
  std::deque<std::pair<double, double>> window_;  // (device time s, observed offset s)
  bool initialised_ = false;
  double offset_s_ = 0.0;
  double start_device_s_ = 0.0, last_device_s_ = 0.0;
  int jump_candidates_ = 0;
  int clock_jumps_ = 0;
};

}  // namespace soilbin_twin::core
