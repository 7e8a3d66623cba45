// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/effects/effect_stability.h"

#include <cmath>
#include <sstream>

#include "soilbin_twin/dem/contact_law.h"

namespace soilbin_twin::dem {
namespace {

/// The effect's normal force [N] (along n, positive = repulsive) on one contact.
double normalForce(const ContactEffect& effect, const ContactSite& s, double r_star, double z, double overlap,
                   double v_n) {
  const int32_t particle = 0, mi = s.material_i, mj = s.material_j;
  const uint8_t geometry = s.geometry ? 1 : 0;
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  // from j (below) to i
  const Eigen::Vector3d point(0.0, 0.0, z), v_rel = v_n * n;
  ContactBatch b;
  b.size = 1;
  b.particle = &particle;
  b.material_i = &mi;
  b.material_j = &mj;
  b.geometry = &geometry;
  b.normal = &n;
  b.overlap = &overlap;
  b.r_star = &r_star;
  b.point = &point;
  b.v_rel = &v_rel;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  effect.accumulate(b, &f);
  return f.dot(n);
}

bool actsOn(const ContactEffect& e, const ContactSite& s) {
  return e.contacts() == EffectContacts::kAll || (e.contacts() == EffectContacts::kGeometry) == s.geometry;
}

std::string format(double v) {
  std::ostringstream o;
  o.precision(3);
  o << v;
  return o.str();
}

/// The probes of `effect` on every site, or of the base law alone when `effect` is null
/// (`what` names it in the messages).
std::vector<StabilityProbe> probeSites(const ContactEffect* effect, const std::string& what, const MaterialTable& materials,
                                       const std::vector<ContactSite>& sites, const StabilityLimits& limits) {
  auto effectForce = [&](const ContactSite& s, double r_star, double z, double overlap, double v_n) {
    return effect ? normalForce(*effect, s, r_star, z, overlap, v_n) : 0.0;
  };
  std::vector<StabilityProbe> out;
  for (const auto& s : sites) {
    StabilityProbe worst;
    worst.site = s.name;
    if (effect && !actsOn(*effect, s)) {
      out.push_back(worst);
      continue;
    }
    const double y = pairYieldStrength(materials.material(s.material_i), materials.material(s.material_j));
    const double cohesion = materials.pair(s.material_i, s.material_j).cohesion_energy_density_j_per_m3;
    double worst_margin = -1e300;
    for (double r_star : {s.r_star_min_m, s.r_star_max_m}) {
      for (double z : {s.z_min_m, s.z_max_m}) {
        const double d1 = 0.01 * r_star, d2 = 0.02 * r_star;
        const double k_effect = -(effectForce(s, r_star, z, d2, 0.0) - effectForce(s, r_star, z, d1, 0.0)) / (d2 - d1);
        const double k_base = cohesion * (cohesionArea(limits.contact_model.cohesion_area, r_star, d2, s.geometry) -
                                          cohesionArea(limits.contact_model.cohesion_area, r_star, d1, s.geometry)) / (d2 - d1);
        const double k1 = kK1PerRadiusYield * r_star * y;
        // approach (v_n < 0): a damper pushes back, F_n > 0
        const double c_effect = effectForce(s, r_star, z, d1, -1.0) - effectForce(s, r_star, z, d1, 0.0);
        const double damping = c_effect * limits.time_step_s / s.mass_min_kg;
        const double attractive = k_effect + k_base;
        const double margin = std::max(attractive / (limits.max_attractive_fraction * k1), damping / limits.max_damping_per_step);
        if (margin <= worst_margin) continue;
        worst_margin = margin;
        worst.k1_n_per_m = k1;
        worst.attractive_n_per_m = attractive;
        worst.damping_per_step = damping;
        worst.r_star_m = r_star;
        worst.z_m = z;
        worst.stable = margin <= 1.0 && std::isfinite(margin);
      }
    }
    if (!worst.stable) {
      std::ostringstream why;
      why << what << " on " << s.name << " contacts (R* " << format(worst.r_star_m) << " m, z "
          << format(worst.z_m) << " m): ";
      if (worst.attractive_n_per_m > limits.max_attractive_fraction * worst.k1_n_per_m)
        why << "attractive stiffness " << format(worst.attractive_n_per_m) << " N/m (with the base cohesion's) exceeds "
            << format(limits.max_attractive_fraction) << " x K1 = " << format(limits.max_attractive_fraction * worst.k1_n_per_m)
            << " N/m (K1 = 5 R* Y = " << format(worst.k1_n_per_m) << " N/m): the contact would collapse";
      else
        why << "damping c dt / m* = " << format(worst.damping_per_step) << " exceeds " << format(limits.max_damping_per_step)
            << " at the time step " << format(limits.time_step_s) << " s";
      worst.why = why.str();
    }
    out.push_back(worst);
  }
  return out;
}

std::vector<std::string> unstable(const std::vector<StabilityProbe>& probes) {
  std::vector<std::string> problems;
  for (const auto& p : probes)
    if (!p.stable) problems.push_back(p.why);
  return problems;
}

}  // namespace

std::vector<StabilityProbe> probeEffectStability(const EffectSpec& spec, const MaterialTable& materials,
                                                 const std::vector<ContactSite>& sites, const StabilityLimits& limits) {
  const auto effect = makeContactEffect(spec, materials);
  return probeSites(effect.get(), "effect " + spec.type, materials, sites, limits);
}

std::vector<std::string> effectStabilityProblems(const EffectSpec& spec, const MaterialTable& materials,
                                                 const std::vector<ContactSite>& sites, const StabilityLimits& limits) {
  return unstable(probeEffectStability(spec, materials, sites, limits));
}

std::vector<std::string> baseLawStabilityProblems(const MaterialTable& materials, const std::vector<ContactSite>& sites,
                                                  const StabilityLimits& limits) {
  return unstable(probeSites(nullptr, "the base law's cohesion", materials, sites, limits));
}

std::optional<double> largestStableValue(double lower, double upper, const std::function<bool(double)>& stable) {
  if (stable(upper)) return upper;
  if (!stable(lower)) return std::nullopt;
  double good = lower, bad = upper;
  while (bad - good > 1e-3 * std::max(std::abs(good), std::abs(bad)) && bad - good > 1e-12) {
    const double mid = 0.5 * (good + bad);
    (stable(mid) ? good : bad) = mid;
  }
  return good;
}

std::optional<double> admissibleUpperBound(const std::string& effect, const std::string& parameter,
                            const std::map<std::string, double>& fixed, double lower, double upper,
                            const MaterialTable& materials, const std::vector<ContactSite>& sites,
                            const StabilityLimits& limits) {
  return largestStableValue(lower, upper, [&](double v) {
    auto params = fixed;
    params[parameter] = v;
    return effectStabilityProblems(parseEffectSpec(effect, params), materials, sites, limits).empty();
  });
}

}  // namespace soilbin_twin::dem
