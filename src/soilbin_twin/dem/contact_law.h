// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The paper's base contact law for one contact, shared by particle-particle and
/// particle-geometry contacts. It is header-only so that the engine's hot loops inline it.
///
/// Sign conventions: the normal `n` points from body j (or the geometry) to body i; the
/// overlap `delta` > 0 when touching; `v_rel` is the velocity of i's contact point minus j's;
/// the returned force acts on i (j receives the opposite force).
///
/// Normal: Hysteretic Spring Contact Model (Walton & Braun 1986, EDEM help "Hysteretic
/// Spring"; PHYSICS.md 1.1): F = max(0, min(K1 d, K2 (d - d0))), K1 = 5 R* min(Y1, Y2),
/// K2 = K1 / e^2; on the K1 branch d0 = d (1 - K1/K2); d0 is forgotten on separation.
///
/// Tangential: incremental spring xi (history), F_t = -k_t xi - c_t v_t with
/// k_t = stiffness_factor * K1 (PHYSICS.md 1.2 working hypothesis), c_t = damping_factor *
/// 2 sqrt(m* k_t), Coulomb cap |F_t| <= mu_s F_spring, where F_spring is the hysteretic
/// (repulsive) normal force without cohesion (LIGGGHTS' tangential_reduce off). When the
/// cap is reached the spring is rescaled so that -k_t xi - c_t v_t equals the capped force
/// (Cundall & Strack 1979; LIGGGHTS tangential history).
///
/// Damping factor: with DampingMode::kTangential (default) the dashpot acts on the tangential
/// motion only, so the normal rebound ratio stays e = sqrt(K1/K2) exactly (unit test
/// HscmTangentialDampingKeepsRestitution); kTangentialAndNormal adds a normal dashpot
/// c_n = damping_factor * 2 sqrt(m* K) (K = stiffness of the current branch), which lowers
/// the rebound below e (unit test NormalDashpotLowersRestitution). EDEM does not document the
/// factor; the tangential-only reading is the one that keeps the paper's restitution.
///
/// Cohesion: EDEM Linear Cohesion, attraction F = k A while overlapping (PHYSICS.md 1.4).
/// CohesionArea::kEdemOriginal: A = 2 pi Rc delta with Rc = 2 R* for particle pairs and
/// Rc = R for particle-geometry (= 2 pi R delta for equal spheres and for walls; inferred
/// from the V2 ratios 1/4 and 1/2 of the EDEM help). kEdemV2: A = pi R* delta. kLens: the
/// geometric area pi a^2 of the circle where the undeformed bodies intersect, LIGGGHTS'
/// sjkr: a^2 = 2 R* delta - delta^2 / 4 for two spheres (exact for equal radii, first order
/// in delta otherwise; a^2 = R* delta would be the Hertz contact radius, half of it) and
/// a^2 = 2 R delta - delta^2 for a sphere on a plane.
///
/// Rolling: RollingModel::kConstantTorque is EDEM's Standard Rolling Friction
/// (Sakaguchi et al. 1993): tau_i = -mu_r F_spring R_i w_i/|w_i| with R_i the distance from
/// the contact point to body i's centre of mass; the engine applies it after the other
/// torques and never lets it reverse the spin (so static beds do not chatter). Here the law
/// only returns the magnitudes mu_r F_spring R_i and mu_r F_spring R_j.
/// RollingModel::kEpsd is the elastic-plastic spring (Ai et al. 2011 type C without the
/// viscous part, LIGGGHTS epsd2-like): M += -k_r w_r dt, k_r = 2.25 K1 mu_r^2 R*^2,
/// |M| <= mu_r R* F_spring, w_r = relative rolling velocity without the twist about n;
/// M acts on i and -M on j.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace soilbin_twin::dem {

enum class DampingMode { kTangential, kTangentialAndNormal };
enum class CohesionArea { kEdemOriginal, kEdemV2, kLens };
enum class RollingModel { kConstantTorque, kEpsd, kNone };

/// Choices of the base contact law (see the file comment).
struct ContactModelOptions {
  DampingMode damping_mode = DampingMode::kTangential;
  CohesionArea cohesion_area = CohesionArea::kEdemOriginal;
  RollingModel rolling_model = RollingModel::kConstantTorque;
};

/// Per-pair coefficients, precomputed from the materials and pair parameters.
struct PairCoefficients {
  double k1_per_radius = 0.0;   ///< 5 min(Y1, Y2) [Pa]; K1 = k1_per_radius * R* [N/m]
  double k2_over_k1 = 1.0;      ///< 1 / e^2 [-]
  double mu_s = 0.0;            ///< static friction [-]
  double mu_r = 0.0;            ///< rolling friction [-]
  double damping_factor = 0.0;  ///< [-]
  double stiffness_factor = 0.85;  ///< [-]
  double cohesion = 0.0;        ///< energy density k [J/m^3]
};

/// Number of history doubles per contact for the given options: d0, xi (3), and the
/// rolling spring torque (3) with kEpsd.
inline int contactHistorySize(const ContactModelOptions& o) {
  return o.rolling_model == RollingModel::kEpsd ? 7 : 4;
}

/// Geometry of one contact, input of contactForce().
struct ContactGeometry {
  Eigen::Vector3d n;      ///< unit normal from j to i
  double delta = 0.0;     ///< overlap [m], > 0
  double r_star = 0.0;    ///< effective radius [m]: r_i r_j / (r_i + r_j), or r_i for geometry
  double m_star = 0.0;    ///< effective mass [kg]
  double arm_i = 0.0;     ///< distance contact point - centre of mass of i [m]
  double arm_j = 0.0;     ///< same for j (0 for geometry)
  bool geometry = false;  ///< true for particle-geometry contacts
  Eigen::Vector3d v_rel;  ///< contact-point velocity of i minus j [m/s]
  Eigen::Vector3d w_rel;  ///< angular velocity of i minus j [rad/s]
};

/// Output of contactForce().
struct ContactResult {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     ///< on i [N]
  Eigen::Vector3d torque_i = Eigen::Vector3d::Zero();  ///< pure torque on i (EPSD) [N m]
  double rolling_i = 0.0;  ///< standard rolling torque magnitude on i [N m]
  double rolling_j = 0.0;  ///< same on j [N m]
  double normal_spring = 0.0;  ///< hysteretic normal force [N] (>= 0)
  double normal_total = 0.0;   ///< signed normal force on i along n incl. cohesion [N]
};

/// Cohesion contact area A [m^2] for the chosen model (file comment).
inline double cohesionArea(CohesionArea model, double r_star, double delta, bool geometry) {
  constexpr double kPi = 3.14159265358979323846;
  switch (model) {
    case CohesionArea::kEdemOriginal:
      return 2.0 * kPi * (geometry ? r_star : 2.0 * r_star) * delta;
    case CohesionArea::kEdemV2:
      return kPi * r_star * delta;
    case CohesionArea::kLens:
      return geometry ? kPi * std::max(0.0, 2.0 * r_star * delta - delta * delta)
                      : (2.0 * kPi * r_star) * delta - (0.25 * kPi) * (delta * delta);  // > 0: delta < 8 R*
  }
  return 0.0;
}

/// Evaluates the base law for one touching contact (delta > 0) and advances its history
/// `hist` (contactHistorySize() doubles, zero for a new contact) by one step `dt` [s].
__attribute__((always_inline)) inline void contactForce(const PairCoefficients& c, const ContactModelOptions& o,
                         const ContactGeometry& g, double dt, double* hist, ContactResult& out) {
  const double k1 = c.k1_per_radius * g.r_star;
  const double k2 = k1 * c.k2_over_k1;
  double& d0 = hist[0];
  const double f_load = k1 * g.delta;
  const double f_unload = k2 * (g.delta - d0);
  double fs;
  bool loading;
  if (f_load <= f_unload) {
    fs = f_load;
    d0 = g.delta * (1.0 - 1.0 / c.k2_over_k1);
    loading = true;
  } else {
    fs = std::max(0.0, f_unload);
    loading = false;
  }
  const double vn = g.v_rel.dot(g.n);
  double fn = fs;
  if (o.damping_mode == DampingMode::kTangentialAndNormal && c.damping_factor > 0.0 && fs > 0.0) {
    const double kb = loading ? k1 : k2;
    fn = std::max(0.0, fs - c.damping_factor * 2.0 * std::sqrt(g.m_star * kb) * vn);
  }
  if (c.cohesion > 0.0) fn -= c.cohesion * cohesionArea(o.cohesion_area, g.r_star, g.delta, g.geometry);
  out.normal_spring = fs;
  out.normal_total = fn;

  // Tangential spring with Coulomb cap.
  const Eigen::Vector3d vt = g.v_rel - vn * g.n;
  Eigen::Map<Eigen::Vector3d> xi(hist + 1);
  const double xi2 = xi.squaredNorm();
  if (xi2 > 0.0) {
    xi -= xi.dot(g.n) * g.n;  // rotate the spring into the current tangent plane
    const double nn2 = xi.squaredNorm();
    if (nn2 > 0.0) xi *= std::sqrt(xi2 / nn2);
  }
  xi += vt * dt;
  const double kt = c.stiffness_factor * k1;
  const double ct = c.damping_factor * 2.0 * std::sqrt(g.m_star * kt);
  Eigen::Vector3d ft = -kt * xi - ct * vt;
  const double cap = c.mu_s * fs;
  const double ft2 = ft.squaredNorm();
  if (ft2 > cap * cap) {
    ft *= (ft2 > 0.0 ? cap / std::sqrt(ft2) : 0.0);
    xi = -(ft + ct * vt) / kt;
  }
  out.force = fn * g.n + ft;

  // Rolling resistance.
  out.rolling_i = out.rolling_j = 0.0;
  out.torque_i.setZero();
  if (c.mu_r > 0.0) {
    if (o.rolling_model == RollingModel::kConstantTorque) {
      out.rolling_i = c.mu_r * fs * g.arm_i;
      out.rolling_j = c.mu_r * fs * g.arm_j;
    } else if (o.rolling_model == RollingModel::kEpsd) {
      Eigen::Map<Eigen::Vector3d> m(hist + 4);
      const Eigen::Vector3d wr = g.w_rel - g.w_rel.dot(g.n) * g.n;
      const double m2 = m.squaredNorm();
      if (m2 > 0.0) {
        m -= m.dot(g.n) * g.n;
        const double mm2 = m.squaredNorm();
        if (mm2 > 0.0) m *= std::sqrt(m2 / mm2);
      }
      const double kr = 2.25 * k1 * c.mu_r * c.mu_r * g.r_star * g.r_star;
      m -= kr * dt * wr;
      const double mcap = c.mu_r * g.r_star * fs;
      const double mn2 = m.squaredNorm();
      if (mn2 > mcap * mcap) m *= (mn2 > 0.0 ? mcap / std::sqrt(mn2) : 0.0);
      out.torque_i = m;
    }
  }
}

}  // namespace soilbin_twin::dem
