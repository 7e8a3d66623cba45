// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/fusion/fusion_config.h"
#include "soilbin_twin/fusion/imu_measurement.h"
#include "soilbin_twin/fusion/trajectory_fusion.h"

namespace soilbin_twin::fusion {

/// One recorded IMU sample as the fusion consumes it.
ImuMeasurement toImuMeasurement(const core::PassRecord::ImuSample& sample);

/// The IMU samples of a recorded pass that the fusion uses: every sample of the record, i.e.
/// the recorder's pre-roll before START (the sensor's rest before the pass, which calibrates
/// the gyro) through the rest after END that the recorder waits for (PassEndConfig), in time
/// order; a sample the driver held back (PassRecord::imu_dropped_s) is a NaN sample there.
std::vector<ImuMeasurement> passImuSamples(const core::PassRecord& record);

/// The sensor trajectory of a recorded pass: TrajectoryFusion on passImuSamples(). Throws
/// FusionError naming the record's source when it cannot be fused at all.
FusionResult fusePass(const core::PassRecord& record, const FusionConfig& config);

/// Duration of the rest at the end of time-sorted `samples` [s], as the fusion's rest detector
/// sees it (0 when they end moving or are too few). The pass recorder and the fusion node wait
/// after END until it reaches PassEndConfig::final_rest_s.
double trailingRestS(const std::vector<ImuMeasurement>& samples, const FusionConfig& config);

/// Why a fused trajectory cannot be trusted for a comparison with a twin: one sentence per
/// reason (the fusion's quality is not kGood: unconstrained end, gaps in motion, saturation,
/// dropped samples, a long motion, a calibration or final rest too short). Empty when it can.
std::vector<std::string> trajectoryDoubts(const FusionResult& result);

}  // namespace soilbin_twin::fusion
