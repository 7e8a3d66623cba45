// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/measured_pass.h"

#include "soilbin_twin/fusion/pass_trajectory.h"

namespace soilbin_twin::twin {

MeasuredPass measuredPass(const core::PassRecord& horizontal, const core::PassRecord* vertical,
                          const compare::CompareConfig& compare, const fusion::FusionConfig* fusion,
                          TrajectoryUse use) {
  MeasuredPass out;
  out.signals = compare::PassSignals::fromPassRecord(horizontal, compare.hp_cone_area_m2, compare.vp_cone_area_m2);
  std::vector<std::string> doubts;
  if (!fusion) {
    doubts.push_back("no fusion configuration was given");
  } else if (horizontal.imu.empty()) {
    doubts.push_back("the pass has no IMU samples");
  } else {
    try {
      out.fused = fusion::fusePass(horizontal, *fusion);
      doubts = fusion::trajectoryDoubts(*out.fused);
    } catch (const fusion::FusionError& e) {
      doubts.push_back(e.what());
    }
  }
  if (doubts.empty()) {
    std::vector<double> t;
    for (const auto& p : out.fused->points) t.push_back(p.time_s);
    out.signals.setTrajectory(horizontal, t, out.fused->positions());
  } else if (use == TrajectoryUse::kRequired) {
    std::string msg = horizontal.source + ": the measured sensor trajectory was required but cannot be used:";
    for (const auto& d : doubts) msg += "\n  " + d;
    throw UntrustedTrajectoryError(msg);
  } else {
    out.signals.trajectory_left_out = doubts;
  }
  if (vertical)
    out.signals.vp =
        compare::PassSignals::fromPassRecord(*vertical, compare.hp_cone_area_m2, compare.vp_cone_area_m2).vp;
  return out;
}

}  // namespace soilbin_twin::twin
