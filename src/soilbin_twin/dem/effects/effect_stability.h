// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Admissible values of a contact effect, before any DEM run (issue: "an effect inside the
/// catalog's range blows the DEM up"). An effect is probed on one contact of every kind a
/// scene has, at the ends of its radius and height ranges, through its own accumulate():
///  - its attractive normal stiffness k_e = -dF_n/d(delta) plus the base law's linear
///    cohesion k dA/d(delta) must stay below `max_attractive_fraction` of the loading
///    spring K1 = 5 R* Y (docs/PHYSICS.md §1.1): at K1 the contact's net force is attractive
///    at every overlap and the spheres sink into each other until the overlap guard stops the
///    run (measured: depth_compaction 1.5e7 J/m^3 per m on the soft sensor, K1 = 1.3e4 N/m,
///    overlap 0.95 R at t = 0.56 s);
///  - its normal damping coefficient c_e = -dF_n/d(v_n) must keep c_e dt / m* below
///    `max_damping_per_step` (the explicit step of a dashpot on the reduced mass m* is
///    stable below 2; the margin keeps it far from it).
/// The probes are exact for effects linear in overlap and in normal velocity (every effect of
/// the catalog) and a check at two points for others.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "soilbin_twin/dem/effects/registry.h"
#include "soilbin_twin/dem/materials.h"

namespace soilbin_twin::dem {

/// One kind of contact a scene has: the materials, sphere-sphere or sphere-geometry, the range
/// of its effective radius R* and of the contact point's height.
struct ContactSite {
  std::string name;  ///< e.g. "sandy_soil-displacement_sensor"
  int material_i = 0, material_j = 0;
  bool geometry = false;  ///< j is a wall or a tool mesh
  double r_star_min_m = 0.0, r_star_max_m = 0.0;
  double mass_min_kg = 0.0;  ///< smallest reduced mass m* of the kind [kg]
  double z_min_m = 0.0, z_max_m = 0.0;
};

struct StabilityLimits {
  double max_attractive_fraction = 0.5;  ///< (0, 1): of K1
  double max_damping_per_step = 0.5;     ///< c dt / m*
  double time_step_s = 0.0;              ///< the run's step [s], > 0
  ContactModelOptions contact_model;     ///< its cohesion area
};

/// The worst probe of one site: what the check compared.
struct StabilityProbe {
  std::string site;
  double k1_n_per_m = 0.0;             ///< loading stiffness at the probe's R*
  double attractive_n_per_m = 0.0;     ///< k_e + base cohesion stiffness
  double damping_per_step = 0.0;       ///< c_e dt / m*
  double r_star_m = 0.0, z_m = 0.0;
  bool stable = true;
  std::string why;  ///< the numbers, when not stable
};

/// Probes `spec` on every site; a probe per site (its worst point).
std::vector<StabilityProbe> probeEffectStability(const EffectSpec& spec, const MaterialTable& materials,
                                                 const std::vector<ContactSite>& sites, const StabilityLimits& limits);

/// The messages of the unstable probes, empty when `spec` is admissible: each names the
/// effect, the contact kind and the numbers.
std::vector<std::string> effectStabilityProblems(const EffectSpec& spec, const MaterialTable& materials,
                                                 const std::vector<ContactSite>& sites, const StabilityLimits& limits);

/// The messages of the unstable probes of the base law alone (its linear cohesion against
/// K1, no effect): a base recalibration of the cohesion energy density is checked with it.
std::vector<std::string> baseLawStabilityProblems(const MaterialTable& materials, const std::vector<ContactSite>& sites,
                                                  const StabilityLimits& limits);

/// The largest v in [lower, upper] with `stable` true on all of [lower, v], assuming the
/// instability grows with v; to 1e-3 relative by bisection; nullopt when `lower` is unstable.
std::optional<double> largestStableValue(double lower, double upper, const std::function<bool(double)>& stable);

/// The admissible part of [lower, upper] of one parameter of an effect (the others at
/// `fixed`): the largest value v in [lower, upper] with every value of [lower, v] stable,
/// assuming that the instability grows with the parameter (true of the catalog's effects);
/// found to 1e-3 relative by bisection; nullopt when `lower` itself is unstable.
std::optional<double> admissibleUpperBound(const std::string& effect, const std::string& parameter,
                            const std::map<std::string, double>& fixed, double lower, double upper,
                            const MaterialTable& materials, const std::vector<ContactSite>& sites,
                            const StabilityLimits& limits);

}  // namespace soilbin_twin::dem
