// SPDX-License-Identifier: MIT
#include "soilbin_twin/fusion/kinematic_smoother.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace soilbin_twin::fusion {
namespace {

using Mat2 = Eigen::Matrix2d;
using State = Eigen::Matrix<double, 2, 3>;  // rows: position, velocity; columns: x, y, z

}  // namespace

KinematicSmoother::KinematicSmoother(const SmootherConfig& config) : config_(config) {}

KinematicTrack KinematicSmoother::smooth(const std::vector<double>& t,
                                         const std::vector<Eigen::Vector3d>& a,
                                         const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                         double p0_std, double v0_std,
                                         std::vector<KinematicConstraint> cons) const {
  const std::size_t n = t.size();
  if (a.size() != n) throw std::invalid_argument("KinematicSmoother: one acceleration per stamp");
  if (!(p0_std > 0.0) || !(v0_std > 0.0))
    throw std::invalid_argument("KinematicSmoother: initial std must be > 0");
  for (const auto& c : cons) {
    if (c.index >= n)
      throw std::invalid_argument("KinematicSmoother: constraint index " +
                                  std::to_string(c.index) + " >= " + std::to_string(n));
    if (!(c.std > 0.0) || !c.value.allFinite())
      throw std::invalid_argument("KinematicSmoother: constraint std must be > 0 and finite");
  }
  KinematicTrack out;
  if (n == 0) return out;
  std::stable_sort(cons.begin(), cons.end(),
                   [](const KinematicConstraint& x, const KinematicConstraint& y) {
                     return x.index < y.index;
                   });
  const double q2 = config_.accel_error_density_mps2_per_sqrt_hz *
                    config_.accel_error_density_mps2_per_sqrt_hz;
  std::vector<State> xf(n), xp(n);
  std::vector<Mat2> Pf(n), Pp(n);
  State x;
  x.row(0) = p0.transpose();
  x.row(1) = v0.transpose();
  Mat2 P = Mat2::Zero();
  P(0, 0) = p0_std * p0_std;
  P(1, 1) = v0_std * v0_std;
  std::size_t ci = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const double dt = t[k] - t[k - 1];
      if (!(dt >= 0.0)) throw std::invalid_argument("KinematicSmoother: stamps must not decrease");
      Mat2 F;
      F << 1.0, dt, 0.0, 1.0;
      const Eigen::Vector3d am = 0.5 * (a[k - 1] + a[k]);
      State xn = F * x;
      xn.row(0) += 0.5 * dt * dt * am.transpose();
      xn.row(1) += dt * am.transpose();
      x = xn;
      Mat2 Q;
      Q << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
      P = F * P * F.transpose() + q2 * Q;
      // Tiny floor keeps P⁻ invertible across zero steps and exact constraints.
      P(0, 0) += 1e-24;
      P(1, 1) += 1e-24;
    }
    xp[k] = x;
    Pp[k] = P;
    for (; ci < cons.size() && cons[ci].index == k; ++ci) {
      const auto& c = cons[ci];
      const int j = c.kind == KinematicConstraint::Kind::kPosition ? 0 : 1;
      const double r = c.std * c.std;
      const double S = P(j, j) + r;
      const Eigen::Vector2d K = P.col(j) / S;
      x += K * (c.value.transpose() - x.row(j));
      Eigen::Matrix2d IKH = Mat2::Identity();
      IKH.col(j) -= K;
      P = IKH * P * IKH.transpose() + r * K * K.transpose();  // Joseph form
    }
    xf[k] = x;
    Pf[k] = P;
  }
  // Backward RTS pass.
  std::vector<State> xs(n);
  std::vector<Mat2> Ps(n);
  xs[n - 1] = xf[n - 1];
  Ps[n - 1] = Pf[n - 1];
  for (std::size_t kk = n - 1; kk-- > 0;) {
    const double dt = t[kk + 1] - t[kk];
    Mat2 F;
    F << 1.0, dt, 0.0, 1.0;
    const Mat2 A = Pf[kk] * F.transpose() * Pp[kk + 1].inverse();
    xs[kk] = xf[kk] + A * (xs[kk + 1] - xp[kk + 1]);
    Ps[kk] = Pf[kk] + A * (Ps[kk + 1] - Pp[kk + 1]) * A.transpose();
  }
  out.position_m.resize(n);
  out.velocity_mps.resize(n);
  out.position_std_m.resize(n);
  out.velocity_std_mps.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    out.position_m[k] = xs[k].row(0).transpose();
    out.velocity_mps[k] = xs[k].row(1).transpose();
    out.position_std_m[k] = std::sqrt(std::max(0.0, Ps[k](0, 0)));
    out.velocity_std_mps[k] = std::sqrt(std::max(0.0, Ps[k](1, 1)));
  }
  return out;
}

}  // namespace soilbin_twin::fusion
