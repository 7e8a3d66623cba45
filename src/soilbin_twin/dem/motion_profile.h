// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "soilbin_twin/dem/simulation.h"

namespace soilbin_twin::dem {

/// Time-stamped prescribed trajectory of a rigid tool: positions are interpolated linearly
/// and orientations by slerp between waypoints; the velocities are those of the current
/// segment (piecewise constant). Before the first waypoint the body rests at it, after the
/// last one it rests at the last. Use with Simulation::setMeshMotion:
/// `sim.setMeshMotion(id, [p](double t) { return p.at(t); });`
class MotionProfile {
 public:
  struct Waypoint {
    double time_s;
    Eigen::Vector3d position_m;
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  };
  /// Throws std::invalid_argument unless there is at least one waypoint and times increase.
  explicit MotionProfile(std::vector<Waypoint> waypoints);
  /// Constant velocity from `start` at time `t0_s` [s] with `velocity_mps` [m/s].
  static MotionProfile linear(const Eigen::Vector3d& start, const Eigen::Vector3d& velocity_mps, double t0_s, double t1_s);
  BodyKinematics at(double time_s) const;

 private:
  std::vector<Waypoint> w_;
};

}  // namespace soilbin_twin::dem
