// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::compare {

/// Windows along the horizontal pass (HP cone and sweep). Positions are the cart (tool)
/// position x in the bin frame [m] (x = 0 at the start of the measuring section). The
/// paper (§3, Fig. 14) shows an initial rise of the force (ramp), a steady part and a
/// rise over the last ~1 m caused by the end wall; its steady-state mean is taken between.
struct PassWindowConfig {
  double start_m = 0.0;          ///< first tool position compared [m]
  double ramp_end_m = 0.5;       ///< end of the ramp window = start of the steady window [m]
  double end_wall_start_m = 2.0; ///< end of the steady window = start of the end-wall window [m]
  double end_m = 3.0;            ///< last tool position compared [m]
  double bin_width_m = 0.5;      ///< width of the fixed displacement bins over [start, end] [m]
  double grid_step_m = 0.005;    ///< common resampling step for curve errors [m]

  /// Number of fixed bins: ceil((end − start) / bin_width).
  int binCount() const;
  std::vector<std::string> validate() const;
};

/// Vertical penetrometer: the CPR–depth curves are resampled on a common grid.
struct VerticalConfig {
  double depth_min_m = 0.02;   ///< shallowest depth compared [m]
  double depth_max_m = 0.40;   ///< deepest depth compared [m]
  double grid_step_m = 0.005;  ///< common depth grid step [m]
  /// Depth band edges [m], strictly increasing, inside [depth_min, depth_max]; band i is
  /// [edge_i, edge_{i+1}).
  std::vector<double> band_edges_m = {0.02, 0.10, 0.20, 0.30, 0.40};
  std::vector<std::string> validate() const;
};

/// Phases of the displacement-sensor trajectory, defined on the measured trajectory
/// (see resolved_residuals.h for the rule).
struct TrajectoryConfig {
  /// The sensor counts as moving once it is this far from its rest position [m].
  double motion_threshold_m = 0.005;
  /// Common cart-position step on which both trajectories are resampled [m].
  double grid_step_m = 0.005;
  std::vector<std::string> validate() const;
};

/// Seed-to-seed noise floor of the residual vector.
struct NoiseConfig {
  /// Replicate twin runs (other bed seeds) needed before a floor is trusted.
  int min_replicates = 3;
  /// Lower bound on every component's standard deviation (dimensionless, the residual
  /// components are relative errors): keeps a component whose replicates agree by chance
  /// from dominating the whitened residual.
  double min_sigma = 0.005;
  /// Bed-to-bed variance of the measurement relative to the twin's: the measured bed is one
  /// more packing, so the residual's covariance is (1 + ratio) × the replicates' (1 = the
  /// real bed varies like the twin's; 0 = the measurement is noise-free).
  double measurement_variance_ratio = 1.0;
  /// Shrinkage λ of the replicate covariance towards its diagonal, S ← (1 − λ)S + λ diag(S)
  /// (Ledoit & Wolf 2004 with a diagonal target, fixed λ): keeps each component's own
  /// variance in every direction when there are fewer replicates than components.
  double covariance_shrinkage = 0.3;
  std::vector<std::string> validate() const;
};

/// Residual attribution (attribution.h).
struct AttributionConfig {
  /// A candidate or the whole residual is significant above this many standard deviations
  /// (score S_k > sigma², and the global χ² test through Wilson–Hilferty).
  double significance_sigma = 3.0;
  /// Two whitened fingerprints with |cos| above this are reported as ambiguous.
  double degenerate_cosine = 0.98;
  /// A fingerprint whose whitened change at its probed step, ‖s̃·step‖², is below this is
  /// "not detectable" (no signature above the noise).
  double min_fingerprint_chi2 = 1.0;
  std::vector<std::string> validate() const;
};

/// Everything config/compare.yaml sets (key `compare`).
struct CompareConfig {
  /// Projected cone cross-section of the horizontal penetrometer [m²] (paper §2.3:
  /// 3.33 cm², base Ø 2.06 cm, 60°). CPR = cone force / area.
  double hp_cone_area_m2 = 3.33e-4;
  /// Projected cone cross-section of the vertical penetrometer [m²] (1 cm², config/daq.yaml).
  /// Used for twin runs in the TruthRun format, which store forces.
  double vp_cone_area_m2 = 1.0e-4;
  /// Table-4 "average deviation": `mean_of_metrics` (mean of the four metrics) or
  /// `paper_rows` (mean of the five rows above it, i.e. the four metrics and the max
  /// deviation — this reproduces the paper's 41.9, 99.1 and 60.6 %).
  std::string table4_average = "mean_of_metrics";
  PassWindowConfig pass;
  VerticalConfig vertical;
  TrajectoryConfig trajectory;
  NoiseConfig noise;
  AttributionConfig attribution;

  /// Every problem found (empty when valid), each naming its key.
  std::vector<std::string> validate() const;
  /// Throws core::ConfigError listing every problem, prefixed with `source`.
  void validateOrThrow(const std::string& source) const;

  /// Read the map under `compare` (every key optional, defaults as above); strict.
  static CompareConfig load(const core::ConfigNode& node);
  /// Load a file whose root has the single key `compare`; unknown keys are errors.
  static CompareConfig loadFile(const std::string& path);
};

}  // namespace soilbin_twin::compare
