// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The paper's base contact law, shared by particle-particle and particle-geometry contacts,
/// and the pair coefficients it reads (mixPair(), lawConstants(): their one owner). The law
/// is written once, as templates over a lane type (lane_math.h): contactForce() evaluates it
/// for one contact in doubles, the SIMD pair kernel (engine/pair_kernel.h) for four contacts
/// per vector, with the same IEEE operations in the same order, so both give the same bits.
/// It is header-only so that the engine's hot loops inline it.
///
/// Sign conventions: the normal `n` points from body j (or the geometry) to body i; the
/// overlap `delta` > 0 when touching; `v_rel` is the velocity of i's contact point minus j's;
/// the returned force acts on i (j receives the opposite force).
///
/// Normal: Hysteretic Spring Contact Model (Walton & Braun 1986, EDEM help "Hysteretic
/// Spring"; docs/PHYSICS.md §1.1): F = max(0, min(K1 d, K2 (d - d0))), K1 = 5 R* min(Y1, Y2),
/// K2 = K1 / e^2; on the K1 branch d0 = d (1 - K1/K2); d0 is forgotten on separation.
///
/// Tangential: incremental spring xi (history), F_t = -k_t xi - c_t v_t with
/// k_t = stiffness_factor * K1 (docs/PHYSICS.md §1.2 working hypothesis), c_t = damping_factor *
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
/// Cohesion: EDEM Linear Cohesion, attraction F = k A while overlapping (docs/PHYSICS.md §1.4).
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

#include "soilbin_twin/dem/lane_math.h"
#include "soilbin_twin/dem/materials.h"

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

/// Per-pair coefficients, from the materials and pair parameters (mixPair()).
struct PairCoefficients {
  double k1_per_radius = 0.0;   ///< 5 min(Y1, Y2) [Pa]; K1 = k1_per_radius * R* [N/m]
  double k2_over_k1 = 1.0;      ///< 1 / e^2 [-]
  double mu_s = 0.0;            ///< static friction [-]
  double mu_r = 0.0;            ///< rolling friction [-]
  double damping_factor = 0.0;  ///< [-]
  double stiffness_factor = 0.85;  ///< [-]
  double cohesion = 0.0;        ///< energy density k [J/m^3]
};

/// The hysteretic spring's loading stiffness K1 = kK1PerRadiusYield R* Y, Y = min(Y_a, Y_b)
/// (docs/PHYSICS.md §1.1): this constant, pairYieldStrength(), k1PerRadius() and
/// elasticSpringForce() are the one place the formula is written.
constexpr double kK1PerRadiusYield = 5.0;

/// Y = min(Y_a, Y_b) [Pa] of two materials; +inf where neither has a yield strength.
inline double pairYieldStrength(const Material& a, const Material& b) {
  return std::min(a.yield_strength_pa, b.yield_strength_pa);
}

/// K1 / R* = 5 Y [Pa] of two materials.
inline double k1PerRadius(const Material& a, const Material& b) {
  return kK1PerRadiusYield * pairYieldStrength(a, b);
}

/// s K1 delta = s 5 R* Y delta [N] (s a factor, e.g. a friction coefficient): the spring's
/// elastic normal force on the K1 branch, for the contact effects, evaluated left to right
/// in this order (the effects' results depend on it to the bit).
inline double elasticSpringForce(double s, double r_star, double yield, double delta) {
  return s * kK1PerRadiusYield * r_star * yield * delta;
}

/// The coefficients of a material pair (LAMMPS' mix_coeffs): K1 / R* = k1PerRadius(),
/// K2 / K1 = 1 / e^2, the rest as given.
inline PairCoefficients mixPair(const Material& a, const Material& b, const PairParameters& p) {
  PairCoefficients c;
  c.k1_per_radius = k1PerRadius(a, b);
  c.k2_over_k1 = 1.0 / (p.restitution * p.restitution);
  c.mu_s = p.static_friction;
  c.mu_r = p.rolling_friction;
  c.damping_factor = p.damping_factor;
  c.stiffness_factor = p.stiffness_factor;
  c.cohesion = p.cohesion_energy_density_j_per_m3;
  return c;
}

/// What every evaluation of the law reads per material pair, derived once from the pair's
/// coefficients (lawConstants()).
struct LawConstants {
  double k1_per_radius = 0.0;     ///< 5 min(Y1, Y2) [Pa]
  double k2_over_k1 = 1.0;        ///< 1 / e^2
  double d0_factor = 0.0;         ///< 1 - K1/K2: residual overlap per overlap on the K1 branch
  double mu_s = 0.0;
  double mu_r = 0.0;
  double stiffness_factor = 0.0;
  double damping2 = 0.0;          ///< 2 damping_factor
  double cohesion = 0.0;          ///< k [J/m^3]
};

inline LawConstants lawConstants(const PairCoefficients& c) {
  LawConstants k;
  k.k1_per_radius = c.k1_per_radius;
  k.k2_over_k1 = c.k2_over_k1;
  k.d0_factor = 1.0 - 1.0 / c.k2_over_k1;
  k.mu_s = c.mu_s;
  k.mu_r = c.mu_r;
  k.stiffness_factor = c.stiffness_factor;
  k.damping2 = c.damping_factor * 2.0;
  k.cohesion = c.cohesion;
  return k;
}

/// Tangential dashpot c_t = 2 damping_factor sqrt(m* k_t) [kg/s], k_t = stiffness_factor K1,
/// K1 = k1_per_radius R*: fixed per contact (the engine keeps it per neighbour-list entry).
inline double tangentialDamping(const LawConstants& c, double r_star, double m_star) {
  const double k1 = c.k1_per_radius * r_star;
  const double kt = c.stiffness_factor * k1;
  return c.damping2 * std::sqrt(m_star * kt);
}

/// The stiffest spring of a contact, max(K2, k_t) [N/m] (for the time-step check).
inline double stiffestSpring(const PairCoefficients& c, double r_star) {
  const double k1 = c.k1_per_radius * r_star;
  return std::max(k1 * c.k2_over_k1, c.stiffness_factor * k1);
}

/// Number of history doubles per contact for the given options: d0, xi (3), and the
/// rolling spring torque (3) with kEpsd.
constexpr int kHistorySizeBase = 4, kHistorySizeEpsd = 7;
inline int contactHistorySize(const ContactModelOptions& o) {
  return o.rolling_model == RollingModel::kEpsd ? kHistorySizeEpsd : kHistorySizeBase;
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

namespace detail {

/// Cohesion contact area A [m^2] for the chosen model (file comment), per lane.
template <class L>
SOILBIN_LANES_INLINE typename L::V cohesionAreaT(CohesionArea model, typename L::V r_star, typename L::V delta,
                                                 bool geometry) {
  constexpr double kPi = 3.14159265358979323846;
  const typename L::V zero = L::splat(0.0);
  switch (model) {
    case CohesionArea::kEdemOriginal:
      return 2.0 * kPi * (geometry ? r_star : 2.0 * r_star) * delta;
    case CohesionArea::kEdemV2:
      return kPi * r_star * delta;
    case CohesionArea::kLens:
      if (geometry) {
        const typename L::V a2 = 2.0 * r_star * delta - delta * delta;
        return kPi * L::select(zero < a2, a2, zero);
      }
      return (2.0 * kPi * r_star) * delta - (0.25 * kPi) * (delta * delta);  // > 0: delta < 8 R*
  }
  return zero;
}

/// Geometry of sphere-sphere contacts from the centre offset d = x_i - x_j (d2 = |d|^2):
/// the overlap, the unit normal j -> i (+z for coincident centres), the lever arms from
/// each centre to the contact point (the middle of the overlap), the contact-point velocity
/// of i minus j, and the blow-up test (overlap beyond max_overlap_fraction of the smaller
/// radius, or coincident centres).
template <class L>
struct SpherePair {
  typename L::V dist, delta;
  Vec3<L> n, arm_i, arm_j, v_rel;
  typename L::M too_deep;
};

template <class L>
SOILBIN_LANES_INLINE void spherePair(const Vec3<L>& d, typename L::V d2, typename L::V ri, typename L::V rj,
                                     const Vec3<L>& vi, const Vec3<L>& wi, const Vec3<L>& vj, const Vec3<L>& wj,
                                     double max_overlap_fraction, SpherePair<L>& g) {
  using V = typename L::V;
  const V zero = L::splat(0.0), one = L::splat(1.0);
  const V rs = ri + rj;
  g.dist = L::sqrt(d2);
  g.delta = rs - g.dist;
  const auto apart_centres = g.dist > zero;
  g.n = Vec3<L>{L::select(apart_centres, d.x / g.dist, zero), L::select(apart_centres, d.y / g.dist, zero),
                L::select(apart_centres, d.z / g.dist, one)};
  g.arm_i = (-(ri - 0.5 * g.delta)) * g.n;
  g.arm_j = (rj - 0.5 * g.delta) * g.n;
  g.v_rel = ((vi + cross(wi, g.arm_i)) - vj) - cross(wj, g.arm_j);
  const V rmin = L::select(rj < ri, rj, ri);
  g.too_deep = (g.delta > max_overlap_fraction * rmin) | !(d2 > zero);
}

/// Normal force (hysteretic spring, optional normal dashpot, linear cohesion) and
/// tangential force (incremental spring with the Coulomb cap) of touching contacts, per
/// lane: the file comment's formulas. `c` holds the pair's LawConstants (as doubles or as
/// lanes), `ct` = tangentialDamping(). Advances the history d0, xi by one step `dt`.
/// `normal_dashpot` (kTangentialAndNormal) needs `m_star`. Returns the hysteretic spring
/// force fs, the signed normal force fn and the total force on i.
template <class L, class C>
SOILBIN_LANES_INLINE void normalAndTangential(const C& c, CohesionArea area, bool geometry, bool normal_dashpot,
                                              const Vec3<L>& n, typename L::V delta, typename L::V r_star,
                                              typename L::V m_star, typename L::V ct, const Vec3<L>& v_rel,
                                              typename L::V dt, typename L::V& d0, Vec3<L>& xi, typename L::V& fs,
                                              typename L::V& fn, Vec3<L>& force) {
  using V = typename L::V;
  const V zero = L::splat(0.0);
  // hysteretic spring: F = max(0, min(K1 d, K2 (d - d0)))
  const V k1 = c.k1_per_radius * r_star;
  const V k2 = k1 * c.k2_over_k1;
  const V f_load = k1 * delta;
  const V f_unload = k2 * (delta - d0);
  const auto loading = f_load <= f_unload;
  fs = L::select(loading, f_load, L::select(zero < f_unload, f_unload, zero));
  d0 = L::select(loading, delta * c.d0_factor, d0);
  const V vn = dot(v_rel, n);
  fn = fs;
  if (normal_dashpot) {
    const V kb = L::select(loading, k1, k2);
    const V damped = fs - c.damping2 * L::sqrt(m_star * kb) * vn;
    fn = L::select((c.damping2 > zero) & (fs > zero), L::select(zero < damped, damped, zero), fs);
  }
  // linear cohesion F = k A
  fn = L::select(c.cohesion > zero, fn - c.cohesion * cohesionAreaT<L>(area, r_star, delta, geometry), fn);
  // tangential spring, rotated into the current tangent plane (length kept), with the cap
  const Vec3<L> vt = v_rel - vn * n;
  const V xi2 = squaredNorm(xi);
  const Vec3<L> in_plane = xi - dot(xi, n) * n;
  const V nn2 = squaredNorm(in_plane);
  const V scale = L::sqrt(xi2 / nn2);
  xi = select<L>(xi2 > zero, select<L>(nn2 > zero, scale * in_plane, in_plane), xi);
  xi = xi + dt * vt;
  const V kt = c.stiffness_factor * k1;
  Vec3<L> ft = (-kt) * xi - ct * vt;
  const V cap = c.mu_s * fs;
  const V ft2 = squaredNorm(ft);
  const auto slip = ft2 > cap * cap;
  if (L::any(slip)) {  // sliding: the force capped, the spring rescaled to give it
    const V fac = L::select(ft2 > zero, cap / L::sqrt(ft2), zero);
    ft = select<L>(slip, fac * ft, ft);
    xi = select<L>(slip, (-(ft + ct * vt)) / kt, xi);
  }
  force = fn * n + ft;
}

/// Magnitude mu_r F_spring R of the constant (EDEM standard) rolling torque, R the arm from
/// the contact point to the body's centre of mass.
template <class L>
SOILBIN_LANES_INLINE typename L::V rollingTorque(typename L::V mu_r, typename L::V fs, typename L::V arm) {
  return mu_r * fs * arm;
}

/// The EPSD rolling spring torque m on i (history, rotated into the tangent plane), advanced
/// by one step of the rolling velocity w_rel less its twist about n, capped at mu_r R* fs.
template <class L>
SOILBIN_LANES_INLINE void epsdRolling(typename L::V mu_r, typename L::V k1, typename L::V r_star, typename L::V fs,
                                      const Vec3<L>& n, const Vec3<L>& w_rel, typename L::V dt, Vec3<L>& m) {
  using V = typename L::V;
  const V zero = L::splat(0.0);
  const Vec3<L> wr = w_rel - dot(w_rel, n) * n;
  const V m2 = squaredNorm(m);
  const Vec3<L> in_plane = m - dot(m, n) * n;
  const V mm2 = squaredNorm(in_plane);
  const V scale = L::sqrt(m2 / mm2);
  m = select<L>(m2 > zero, select<L>(mm2 > zero, scale * in_plane, in_plane), m);
  const V kr = 2.25 * k1 * mu_r * mu_r * r_star * r_star;
  m = m - (kr * dt) * wr;
  const V mcap = mu_r * r_star * fs;
  const V mn2 = squaredNorm(m);
  const auto over = mn2 > mcap * mcap;
  if (L::any(over)) m = select<L>(over, L::select(mn2 > zero, mcap / L::sqrt(mn2), zero) * m, m);
}

/// The EPSD rolling model per lane: where mu_r > 0 the spring torque m (history) advances
/// by epsdRolling() and the torque on i is the new m; elsewhere m is kept and the torque is
/// zero. Returns the torque on i.
template <class L>
SOILBIN_LANES_INLINE Vec3<L> epsdRollingTorque(typename L::V mu_r, typename L::V k1, typename L::V r_star,
                                               typename L::V fs, const Vec3<L>& n, const Vec3<L>& w_rel,
                                               typename L::V dt, Vec3<L>& m) {
  const typename L::V zero = L::splat(0.0);
  const Vec3<L> none{zero, zero, zero};
  const auto on = zero < mu_r;
  if (!L::any(on)) return none;
  Vec3<L> next = m;
  epsdRolling<L>(mu_r, k1, r_star, fs, n, w_rel, dt, next);
  m = select<L>(on, next, m);
  return select<L>(on, next, none);
}

inline Vec3<ScalarLanes> lanes(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d eigen(const Vec3<ScalarLanes>& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

}  // namespace detail

/// Cohesion contact area A [m^2] for the chosen model (file comment).
inline double cohesionArea(CohesionArea model, double r_star, double delta, bool geometry) {
  return detail::cohesionAreaT<detail::ScalarLanes>(model, r_star, delta, geometry);
}

/// Evaluates the base law for one touching contact (delta > 0) with the pair's constants
/// and its tangential dashpot ct = tangentialDamping(), and advances its history `hist`
/// (contactHistorySize() doubles, zero for a new contact) by one step `dt` [s].
SOILBIN_LANES_INLINE void contactForce(const LawConstants& c, double ct, const ContactModelOptions& o,
                                       const ContactGeometry& g, double dt, double* hist, ContactResult& out) {
  using L = detail::ScalarLanes;
  detail::Vec3<L> xi{hist[1], hist[2], hist[3]};
  detail::Vec3<L> force;
  double fs, fn;
  detail::normalAndTangential<L>(c, o.cohesion_area, g.geometry, o.damping_mode == DampingMode::kTangentialAndNormal,
                                 detail::lanes(g.n), g.delta, g.r_star, g.m_star, ct, detail::lanes(g.v_rel), dt,
                                 hist[0], xi, fs, fn, force);
  hist[1] = xi.x;
  hist[2] = xi.y;
  hist[3] = xi.z;
  out.normal_spring = fs;
  out.normal_total = fn;
  out.force = detail::eigen(force);
  out.rolling_i = out.rolling_j = 0.0;
  out.torque_i.setZero();
  if (o.rolling_model == RollingModel::kConstantTorque && c.mu_r > 0.0) {
    out.rolling_i = detail::rollingTorque<L>(c.mu_r, fs, g.arm_i);
    out.rolling_j = detail::rollingTorque<L>(c.mu_r, fs, g.arm_j);
  } else if (o.rolling_model == RollingModel::kEpsd) {
    detail::Vec3<L> m{hist[4], hist[5], hist[6]};
    out.torque_i = detail::eigen(detail::epsdRollingTorque<L>(c.mu_r, c.k1_per_radius * g.r_star, g.r_star, fs,
                                                              detail::lanes(g.n), detail::lanes(g.w_rel), dt, m));
    hist[4] = m.x;
    hist[5] = m.y;
    hist[6] = m.z;
  }
}

/// The same from the pair's coefficients (derives the constants and c_t per call).
inline void contactForce(const PairCoefficients& c, const ContactModelOptions& o, const ContactGeometry& g, double dt,
                         double* hist, ContactResult& out) {
  const LawConstants k = lawConstants(c);
  contactForce(k, tangentialDamping(k, g.r_star, g.m_star), o, g, dt, hist, out);
}

}  // namespace soilbin_twin::dem
