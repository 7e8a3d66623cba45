// SPDX-License-Identifier: MIT
#include "soilbin_twin/fusion/pass_trajectory.h"

#include "soilbin_twin/fusion/rest_detector.h"

#include <algorithm>
#include <limits>

namespace soilbin_twin::fusion {

ImuMeasurement toImuMeasurement(const core::PassRecord::ImuSample& in) {
  ImuMeasurement s;
  s.time_s = in.time_s;
  s.accel_mps2 = in.accel_mps2;
  s.gyro_radps = in.gyro_radps;
  return s;
}

std::vector<ImuMeasurement> passImuSamples(const core::PassRecord& record) {
  std::vector<ImuMeasurement> out;
  out.reserve(record.imu.size() + record.imu_dropped_s.size());
  for (const auto& s : record.imu) out.push_back(toImuMeasurement(s));
  // A sample the driver held back is unknown: NaN, which the fusion drops and flags
  // (kInvalidSamplesDropped), so a saturated motion cannot pass for a clean one.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double t : record.imu_dropped_s) {
    ImuMeasurement m;
    m.time_s = t;
    m.accel_mps2.setConstant(nan);
    m.gyro_radps.setConstant(nan);
    out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const ImuMeasurement& a, const ImuMeasurement& b) { return a.time_s < b.time_s; });
  return out;
}

FusionResult fusePass(const core::PassRecord& record, const FusionConfig& config) {
  try {
    return TrajectoryFusion::fuse(passImuSamples(record), config);
  } catch (const FusionError& e) {
    throw FusionError(record.source + ": " + e.what());
  }
}

double trailingRestS(const std::vector<ImuMeasurement>& samples, const FusionConfig& config) {
  if (samples.size() < 3) return 0.0;
  const auto rests = RestDetector(config.rest, config.nominal_gravity_mps2).detect(samples);
  if (rests.empty() || rests.back().end != samples.size()) return 0.0;
  return rests.back().duration();
}

std::vector<std::string> trajectoryDoubts(const FusionResult& r) {
  if (r.quality() == FusionQuality::kGood) return {};
  constexpr uint32_t kDoubtful = kNoFinalRest | kUnconstrained | kGapInMotion | kAccelSaturated | kGyroSaturated |
                                 kInvalidSamplesDropped | kClockJumpDropped | kLongMotion | kShortEndRest |
                                 kShortCalibrationRest;
  return describeFlags(r.flags & kDoubtful);
}

}  // namespace soilbin_twin::fusion
