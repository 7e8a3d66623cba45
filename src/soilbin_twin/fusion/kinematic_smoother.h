// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

#include "soilbin_twin/fusion/fusion_config.h"

namespace soilbin_twin::fusion {

/// A measurement of position or velocity at one sample (all three axes).
struct KinematicConstraint {
  enum class Kind { kPosition, kVelocity };
  Kind kind = Kind::kVelocity;
  std::size_t index = 0;                           ///< sample index
  Eigen::Vector3d value = Eigen::Vector3d::Zero(); ///< [m] or [m/s], world frame
  double std = 1e-4;                               ///< standard deviation [m] or [m/s]
};

/// Smoothed kinematics, one entry per sample.
struct KinematicTrack {
  std::vector<Eigen::Vector3d> position_m;
  std::vector<Eigen::Vector3d> velocity_mps;
  std::vector<double> position_std_m;    ///< per-axis standard deviation (same for x, y, z)
  std::vector<double> velocity_std_mps;  ///< per-axis standard deviation
};

/// Kalman filter plus Rauch-Tung-Striebel smoother of [p, v] per axis, driven by a known
/// acceleration with white error of density q (docs/FUSION.md §1.5, OpenShoe's smoothed ZUPT INS,
/// reduced to the translational states):
///   x_k = F x_{k-1} + B ā,  F = [1 dt; 0 1],  B = [dt²/2; dt],  ā = (a_{k-1} + a_k)/2,
///   Q = q² [dt³/3 dt²/2; dt²/2 dt],
/// measurements z = H x + n with H = [1 0] (position) or [0 1] (velocity), Joseph update,
/// then A_k = P_k Fᵀ (P⁻_{k+1})⁻¹, x^s_k = x_k + A_k (x^s_{k+1} - x⁻_{k+1}),
/// P^s_k = P_k + A_k (P^s_{k+1} - P⁻_{k+1}) A_kᵀ.
/// The three axes share F, Q and H, so one 2×2 covariance serves all of them. With exact
/// zero-velocity updates at both ends of a motion the smoothed velocity correction is the
/// straight line of linear de-drift (a Brownian bridge); adding a known end position makes
/// the correction of the acceleration linear in time and meets that position.
class KinematicSmoother {
 public:
  /// Uses the acceleration error density of `config` for the process noise.
  explicit KinematicSmoother(const SmootherConfig& config);

  /// Smooth over samples with stamps `time_s` (non-decreasing) and world-frame acceleration
  /// `accel_mps2` (gravity removed). The initial state is p0, v0 with the given std (use a
  /// tiny std, not zero, for a known state). Constraints may come in any order; indices
  /// must be < time_s.size(). Throws std::invalid_argument on inconsistent input.
  KinematicTrack smooth(const std::vector<double>& time_s,
                        const std::vector<Eigen::Vector3d>& accel_mps2,
                        const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, double p0_std,
                        double v0_std, std::vector<KinematicConstraint> constraints) const;

 private:
  SmootherConfig config_;
};

}  // namespace soilbin_twin::fusion
