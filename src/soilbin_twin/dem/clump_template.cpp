// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/clump_template.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace soilbin_twin::dem {

void unionSphereMoments(const std::vector<ClumpSphere>& s, int n, double* volume,
                        Eigen::Vector3d* centroid, Eigen::Matrix3d* inertia) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& e : s) {
    lo = lo.cwiseMin(e.offset_m - Eigen::Vector3d::Constant(e.radius_m));
    hi = hi.cwiseMax(e.offset_m + Eigen::Vector3d::Constant(e.radius_m));
  }
  const double h = (hi - lo).maxCoeff() / n;
  const Eigen::Vector3i cells = ((hi - lo) / h).array().ceil().cast<int>().max(1);
  double v = 0;
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();  // sum of p p^T
  const double dv = h * h * h;
  for (int i = 0; i < cells.x(); ++i)
    for (int j = 0; j < cells.y(); ++j)
      for (int k = 0; k < cells.z(); ++k) {
        const Eigen::Vector3d p = lo + h * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        bool in = false;
        for (const auto& e : s)
          if ((p - e.offset_m).squaredNorm() <= e.radius_m * e.radius_m) { in = true; break; }
        if (!in) continue;
        v += dv;
        m1 += dv * p;
        m2 += dv * p * p.transpose();
      }
  *volume = v;
  *centroid = m1 / v;
  const Eigen::Matrix3d cov = m2 - v * (*centroid) * centroid->transpose();
  *inertia = cov.trace() * Eigen::Matrix3d::Identity() - cov;
}

ClumpTemplate::ClumpTemplate(std::string name, std::vector<ClumpSphere> spheres, double density,
                             double mass_kg, int voxels) : name_(std::move(name)) {
  if (spheres.empty()) throw std::invalid_argument("clump '" + name_ + "' has no spheres");
  for (const auto& e : spheres)
    if (!(e.radius_m > 0) || !e.offset_m.allFinite())
      throw std::invalid_argument("clump '" + name_ + "': sphere radius must be > 0 and offsets finite");
  if (!(density > 0)) throw std::invalid_argument("clump '" + name_ + "': density must be > 0");
  if (voxels < 8) throw std::invalid_argument("clump '" + name_ + "': voxels_per_axis must be >= 8");
  double vol;
  Eigen::Vector3d c;
  Eigen::Matrix3d iv;
  unionSphereMoments(spheres, voxels, &vol, &c, &iv);
  volume_ = vol;
  mass_ = mass_kg > 0 ? mass_kg : density * vol;
  const double rho = mass_ / vol;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(iv * rho);
  Eigen::Matrix3d R = es.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  inertia_ = es.eigenvalues();
  T_input_principal_ = Eigen::Isometry3d::Identity();
  T_input_principal_.linear() = R;
  T_input_principal_.translation() = c;
  for (auto& e : spheres) e.offset_m = R.transpose() * (e.offset_m - c);
  spheres_ = std::move(spheres);
}

ClumpTemplate ClumpTemplate::paperSoilClump(double density) {
  const double r = 0.007;
  std::vector<ClumpSphere> s;
  for (int k = 0; k < 4; ++k) s.push_back({Eigen::Vector3d((k - 1.5) * r, 0, 0), r});
  return ClumpTemplate("paper_soil_clump", s, density);
}

}  // namespace soilbin_twin::dem
