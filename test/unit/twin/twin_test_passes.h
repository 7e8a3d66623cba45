// SPDX-License-Identifier: MIT
#pragma once
// Cart motions for twin tests: what a recorded pass gives the twin to replay (START/END
// events and /cart/state samples at 100 Hz), without a bag.
#include <string>

#include "soilbin_twin/core/pass_record.h"

namespace soilbin_twin::twin::test {

/// A horizontal pass of `tool` at 0.5 m/s from bin x = 0 to `to_x_m`.
inline core::PassRecord horizontalPass(const std::string& tool, double to_x_m) {
  core::PassRecord p;
  p.source = "synthetic " + tool + " pass";
  p.events.push_back({0.0, 0, 1, tool, "", 0.5, to_x_m, 0.25});
  for (double t = 0; t <= to_x_m / 0.5 + 1e-9; t += 0.01) p.cart.push_back({t, 0.5 * t, 0.5, 0.25, 0.0, -1});
  p.events.push_back({to_x_m / 0.5, 1, 1, tool, "end_of_section", 0.5, to_x_m, 0.25});
  return p;
}

/// A vertical pass: one push at bin x = `x_m` to `depth_m` at 0.05 m/s.
inline core::PassRecord verticalPass(double x_m, double depth_m) {
  core::PassRecord p;
  p.source = "synthetic vp pass";
  p.events.push_back({0.0, 0, 2, "vp", "", 0.05, 0.0, depth_m});
  double t = 0.0;
  for (; t < 1.0; t += 0.01) p.cart.push_back({t, x_m * t, x_m, 0.0, 0.0, -1});  // transit
  for (double d = 0.0; d <= depth_m + 1e-9; d += 0.0005, t += 0.01) p.cart.push_back({t, x_m, 0.0, 0.0, d, 0});
  p.events.push_back({t, 1, 2, "vp", "end_of_section", 0.05, 0.0, depth_m});
  return p;
}

}  // namespace soilbin_twin::twin::test
