// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>

#include "soilbin_twin/compare/attribution.h"
#include "soilbin_twin/compare/paper_metrics.h"
#include "soilbin_twin/compare/resolved_residuals.h"

namespace soilbin_twin::compare {

/// Everything one comparison produced, written as YAML for the report (matplotlib) and
/// kept next to the run. File format `soilbin_comparison`, version 1:
/// ```yaml
/// format: soilbin_comparison
/// version: 1
/// model_version: v1                  # ledger id of the twin compared
/// metrics: [{name, measured, simulated, error, unit, window}, ...]   # paper + resolved
/// residual: {names: [...], groups: [...], value: [...], valid: [...]}
/// phases_m: {start: 0.0, approach_end: 1.2, push_end: 1.8, side_end: 2.1, end: 3.0}
/// attribution:                       # only when a diagnosis was run
///   verdict: explained
///   summary: "..."
///   residual_chi2: 812.0
///   remainder_chi2: 30.1
///   dof: 31
///   ranking: [{effect, parameter, score, confidence, fraction_alone, fraction_joint,
///              amplitude, significant, detectable, detectable_amplitude, resolution_z, ambiguous_with: [...]}, ...]
///   unexplained: [{group, chi2, share, worst_component, worst_sigma}, ...]
///   remainder: [...]                 # residual units, layout order
/// ```
/// Non-finite numbers (an empty phase's boundary) are written as .nan.
struct ComparisonRecord {
  std::string model_version;
  PaperMetrics paper;
  ResolvedResiduals resolved;
  std::optional<AttributionResult> attribution;

  std::string toYaml() const;
  /// Write to `path` (throws std::runtime_error naming it when it cannot be written).
  void save(const std::string& path) const;
};

}  // namespace soilbin_twin::compare
