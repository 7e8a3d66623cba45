// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace soilbin_twin::dem {

/// One element sphere of a clump, in the clump's input frame.
struct ClumpSphere {
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< centre [m]
  double radius_m = 0.0;                               ///< radius [m], > 0
};

/// Rigid multi-sphere body. Mass and inertia are those of the *union* of the (possibly
/// overlapping) spheres, integrated on a voxel grid (docs/PHYSICS.md §1.6), so overlaps are not
/// counted twice. After computeMassProperties() the element offsets are expressed in the
/// principal frame (origin at the centre of mass, axes along the principal axes), where the
/// inertia tensor is diagonal.
class ClumpTemplate {
 public:
  ClumpTemplate() = default;
  /// `mass_kg` > 0 replaces the union mass (e.g. the measured 0.0856 kg of the sensor) and
  /// scales the inertia accordingly; <= 0 uses density * union volume.
  /// Throws std::invalid_argument for an empty list or non-positive radii.
  ClumpTemplate(std::string name, std::vector<ClumpSphere> spheres, double density_kg_per_m3,
                double mass_kg = 0.0, int voxels_per_axis = 96);

  const std::string& name() const { return name_; }
  /// Element spheres in the principal frame.
  const std::vector<ClumpSphere>& spheres() const { return spheres_; }
  double mass() const { return mass_; }                ///< [kg]
  double unionVolume() const { return volume_; }       ///< [m^3]
  const Eigen::Vector3d& principalInertia() const { return inertia_; }  ///< [kg m^2]
  /// Pose of the principal frame in the input frame (T_input_principal).
  const Eigen::Isometry3d& principalFrame() const { return T_input_principal_; }

  /// 4 collinear 7 mm spheres, centres 7 mm apart (an elongated soil clump after Tamas &
  /// Bernon 2021 as used by the paper; the exact EDEM geometry is not given: assumption).
  static ClumpTemplate paperSoilClump(double density_kg_per_m3);

 private:
  std::string name_;
  std::vector<ClumpSphere> spheres_;
  double mass_ = 0.0;
  double volume_ = 0.0;
  Eigen::Vector3d inertia_ = Eigen::Vector3d::Zero();
  Eigen::Isometry3d T_input_principal_ = Eigen::Isometry3d::Identity();
};

/// Union volume [m^3], centroid [m] and volume-inertia tensor about the centroid [m^5]
/// (multiply by density for kg m^2) of overlapping spheres, midpoint voxel rule with
/// `n` cells along the longest bounding-box axis.
void unionSphereMoments(const std::vector<ClumpSphere>& spheres, int n, double* volume,
                        Eigen::Vector3d* centroid, Eigen::Matrix3d* inertia);

}  // namespace soilbin_twin::dem
