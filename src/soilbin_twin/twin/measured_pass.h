// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "soilbin_twin/compare/compare_config.h"
#include "soilbin_twin/compare/pass_signals.h"
#include "soilbin_twin/core/pass_record.h"
#include "soilbin_twin/fusion/fusion_config.h"
#include "soilbin_twin/fusion/trajectory_fusion.h"

namespace soilbin_twin::twin {

/// What the comparison does with a measured sensor trajectory the fusion cannot vouch for
/// (fusion::trajectoryDoubts() not empty).
enum class TrajectoryUse {
  kIfTrusted,  ///< leave it out of the comparison and say why (PassSignals::trajectory_left_out)
  kRequired,   ///< stop with UntrustedTrajectoryError (the user asked for the trajectory)
};

/// The measured trajectory was required (TrajectoryUse::kRequired) but cannot be trusted, or
/// is missing; the message names the bag and every reason.
class UntrustedTrajectoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The measured side of a comparison.
struct MeasuredPass {
  compare::PassSignals signals;
  /// The fused trajectory of the horizontal pass (also when it was left out); empty when the
  /// pass has no IMU samples or no fusion config was given.
  std::optional<fusion::FusionResult> fused;
};

/// The one recipe for the measured signals of a pass set, used by `soilbin compare`,
/// `soilbin diagnose` and the twin node: HP and sweep of `horizontal`, the sensor trajectory
/// fused from its IMU samples (fusion::fusePass, with `fusion`; none when `fusion` is null)
/// and the VP of `vertical` (optional). A trajectory that cannot be trusted, or none at all, is
/// left out with its reasons in `signals.trajectory_left_out`, or stops the run (`use`).
MeasuredPass measuredPass(const core::PassRecord& horizontal, const core::PassRecord* vertical,
                          const compare::CompareConfig& compare, const fusion::FusionConfig* fusion,
                          TrajectoryUse use = TrajectoryUse::kIfTrusted);

}  // namespace soilbin_twin::twin
