// SPDX-License-Identifier: MIT
// Clumps (rigid multi-sphere bodies): Euler's equations in the principal frame from their
// elements' forces, orientation as a unit quaternion, then the elements' new state.
#include "soilbin_twin/dem/engine/engine_state.h"

#include <omp.h>

#include <cmath>

namespace soilbin_twin::dem {

using namespace engine;

// Clumps from their elements' forces (inside a parallel region, after every sphere's
// integrateRange(): starts with a barrier).
void Simulation::Impl::integrateClumps(double& md2) {
  if (clumps.empty()) return;
#pragma omp barrier
  const double h = dt;
  const Eigen::Vector3d grav = cfg.gravity_m_per_s2;
  const double vmax2 = cfg.max_speed_mps * cfg.max_speed_mps;
  const int C = static_cast<int>(clumps.size());
  Flag& fl = iflags[omp_get_thread_num()];
#pragma omp for schedule(static)
  for (int c = 0; c < C; ++c) {
    Clump& cl = clumps[c];
    const auto& idx = clump_idx[c];
    Eigen::Vector3d F = cl.mass * grav, T = Eigen::Vector3d::Zero();
    double Mr = 0.0;
    const Eigen::Vector3d* ef = &elem_f[clump_first[c]];  // (element q's totals: ef[q], et[q], emr[q])
    const Eigen::Vector3d* et = &elem_t[clump_first[c]];
    const double* emr = &elem_mr[clump_first[c]];
    for (size_t q = 0; q < idx.size(); ++q) {
      const int e = idx[q];
      F += ef[q];
      T += (x[e] - cl.x).cross(ef[q]) + et[q];
      Mr += emr[q];
    }
    cl.v += F * (h / cl.mass);
    cl.x += cl.v * h;
    Eigen::Matrix3d R = cl.q.toRotationMatrix();
    Eigen::Vector3d wb = R.transpose() * cl.w;
    const Eigen::Vector3d Tb = R.transpose() * T;
    wb += h * (Tb - wb.cross(cl.inertia.cwiseProduct(wb))).cwiseQuotient(cl.inertia);
    const double wn = wb.norm();
    if (Mr > 0.0 && wn > 0.0) {
      const Eigen::Vector3d nw = wb - h * Mr * (wb / wn).cwiseQuotient(cl.inertia);
      wb = nw.dot(wb) <= 0.0 ? Eigen::Vector3d::Zero() : nw;
    }
    const double ang = wb.norm() * h;
    if (ang > 0.0) cl.q = (cl.q * Eigen::Quaterniond(Eigen::AngleAxisd(ang, wb.normalized()))).normalized();
    R = cl.q.toRotationMatrix();
    cl.w = R * wb;
    for (size_t q = 0; q < idx.size(); ++q) {
      const int e = idx[q];
      const Eigen::Vector3d arm = R * cl.offsets[q];
      x[e] = cl.x + arm;
      v[e] = cl.v + cl.w.cross(arm);
      w[e] = cl.w;
      const double v2 = v[e].squaredNorm();
      if (!x[e].allFinite() || !std::isfinite(v2)) fl.set(e, kNonFinite, v2);
      else if (v2 > vmax2) fl.set(e, kSpeed, std::sqrt(v2));
      md2 = std::max(md2, (x[e] - x_build[e]).squaredNorm());
    }
  }
}

}  // namespace soilbin_twin::dem
