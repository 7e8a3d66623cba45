// SPDX-License-Identifier: MIT
#pragma once

#include <string>

namespace soilbin_twin::compare {

/// One named comparison figure; maps 1:1 to the ROS message soilbin_twin/Metric.
/// `measured` and `simulated` are in `unit`; `error` is always a percentage [%]: the
/// paper's (unsigned) error for the headline metrics, a signed 100·(sim − meas)/scale for
/// the resolved residuals (scale documented per group in resolved_residuals.h).
struct Metric {
  std::string name;    ///< e.g. "horizontal_cpr_rel_error"
  double measured = 0.0;
  double simulated = 0.0;
  double error = 0.0;  ///< [%]
  std::string unit;    ///< unit of measured/simulated: "Pa", "N", "m", "1", "%"
  std::string window;  ///< whole, ramp, steady, end_wall, bin_03, band_01, push/x, ...
};

}  // namespace soilbin_twin::compare
