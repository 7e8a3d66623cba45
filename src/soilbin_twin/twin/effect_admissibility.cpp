// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/effect_admissibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "soilbin_twin/core/yaml_config.h"
#include "soilbin_twin/dem/bed_builder.h"
#include "soilbin_twin/twin/base_parameters.h"

namespace soilbin_twin::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;

double sphereMass(double radius_m, double density_kg_per_m3) {
  return 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m * density_kg_per_m3;
}

double reduced(double a, double b) { return a * b / (a + b); }

/// Each scenario of the set with its scene, loaded once.
std::vector<std::pair<std::string, dem::SceneConfig>> scenes(const PassSetConfig& set) {
  std::vector<std::pair<std::string, dem::SceneConfig>> out;
  for (const auto& [name, config] : {std::pair{"hp", &set.hp}, {"sweep", &set.sweep}, {"vp", &set.vp}})
    if (*config) out.emplace_back(name, dem::loadSceneConfig((*config)->scene_file));
  return out;
}

}  // namespace

std::vector<dem::ContactSite> contactSites(const dem::SceneConfig& scene) {
  const auto& m = scene.materials;
  const auto& bed = scene.bed;
  const int soil = m.index(bed.particle_material), wall = m.index(bed.wall_material);
  const double rho = m.material(soil).density_kg_per_m3;
  const double r0 = bed.radius_min_m, r1 = bed.radius_max_m, m0 = sphereMass(r0, rho);
  const double z1 = bed.box_m.z();
  std::vector<dem::ContactSite> sites;
  sites.push_back({bed.particle_material + "-" + bed.particle_material, soil, soil, false, 0.5 * r0, 0.5 * r1, 0.5 * m0, 0.0, z1});
  sites.push_back({bed.particle_material + "-" + bed.wall_material, soil, wall, true, r0, r1, m0, 0.0, z1});
  if (scene.sensor.enabled && !scene.sensor.spheres.empty()) {
    const int sensor = m.index(scene.sensor.material);
    double s0 = std::numeric_limits<double>::infinity(), s1 = 0.0;
    for (const auto& s : scene.sensor.spheres) s0 = std::min(s0, s.radius_m), s1 = std::max(s1, s.radius_m);
    const double mass = scene.sensor.mass_kg;
    // The sensor's contacts lie no deeper than where it is placed (depth_m below the bed's
    // surface, its element spheres around it): the pile carries it forward and up, the
    // furrow lets it fall back at most to about that depth.
    double extent = 0.0;
    for (const auto& s : scene.sensor.spheres) extent = std::max(extent, s.offset_m.norm() + s.radius_m);
    const double zs = std::max(0.0, bed.fill_height_m - scene.sensor.depth_m - extent - r1);
    sites.push_back({bed.particle_material + "-" + scene.sensor.material, soil, sensor, false, reduced(r0, s0), reduced(r1, s1),
                     reduced(m0, mass), zs, z1});
    sites.push_back({scene.sensor.material + "-" + bed.wall_material, sensor, wall, true, s0, s1, mass, zs, z1});
  }
  return sites;
}

dem::StabilityLimits stabilityLimits(const dem::SceneConfig& scene) {
  dem::StabilityLimits limits;
  limits.contact_model = scene.simulation.model;
  limits.time_step_s = dem::sceneTimeStep(scene);  // the step the bed and the twin run with
  return limits;
}

std::vector<AdmissibleRange> admissibleRanges(const compare::DiagnosisSetup& setup, const PassSetConfig& set) {
  const auto all = scenes(set);
  std::vector<AdmissibleRange> out;
  for (const auto& entry : setup.catalog) {
    const auto& c = entry.candidate;
    AdmissibleRange r{c.effect, c.parameter, c.lower, c.upper, c.upper, ""};
    const bool base = compare::isBaseCandidate(c.effect);
    for (const auto& [name, scene] : all) {
      const auto sites = contactSites(scene);
      const auto limits = stabilityLimits(scene);
      if (base && baseParameterValue(scene, c.parameter) + c.lower < 0.0)  // a change must keep the value >= 0
        throw std::invalid_argument(setup.source + ": catalog base candidate " + c.parameter + ": its lower change " +
                                    core::formatNumber(c.lower) + " takes scene " + name + "'s value " +
                                    core::formatNumber(baseParameterValue(scene, c.parameter)) + " (" + scene.source +
                                    ") below 0; the least allowed is " +
                                    core::formatNumber(-baseParameterValue(scene, c.parameter)));
      // the problems at value v: the effect's probes, or the base law's with the change v
      auto problems = [&](double v) {
        if (base) {
          dem::SceneConfig changed = scene;
          applyBaseChanges(changed, {{c.parameter, v}});
          return dem::baseLawStabilityProblems(changed.materials, sites, limits);
        }
        auto params = entry.fixed_params;
        params[c.parameter] = v;
        return dem::effectStabilityProblems(dem::parseEffectSpec(c.effect, params), scene.materials, sites, limits);
      };
      const auto bound = dem::largestStableValue(c.lower, c.upper, [&](double v) { return problems(v).empty(); });
      if (bound && r.admissible_upper && *bound >= *r.admissible_upper) continue;
      r.admissible_upper = bound;
      // the probe just above the bound says which contact limits it
      const auto why = problems(bound ? std::min(c.upper, *bound + 0.01 * std::abs(*bound) + 1e-12) : c.lower);
      r.limit = "scene " + name + " (" + scene.source + ")" + (why.empty() ? "" : ": " + why.front());
      if (!bound) break;
    }
    out.push_back(r);
  }
  return out;
}

std::vector<std::string> narrowToAdmissible(compare::DiagnosisSetup& setup, const std::vector<AdmissibleRange>& ranges) {
  std::vector<std::string> changed;
  for (size_t k = 0; k < ranges.size() && k < setup.catalog.size(); ++k) {
    const auto& r = ranges[k];
    if (!r.narrowed()) continue;
    auto& c = setup.catalog[k].candidate;
    if (!r.admissible_upper || *r.admissible_upper <= c.lower)
      throw std::invalid_argument(setup.source + ": catalog effect " + c.effect + " has no admissible " + c.parameter +
                                  " above its lower bound " + core::formatNumber(c.lower) + ": " + r.limit);
    std::string line = c.effect + "." + c.parameter + ": upper " + core::formatNumber(c.upper) + " -> " +
                       core::formatNumber(*r.admissible_upper);
    c.upper = *r.admissible_upper;
    if (c.step > c.upper) {
      line += ", fingerprint step " + core::formatNumber(c.step) + " -> " + core::formatNumber(c.upper);
      c.step = c.upper;
    }
    changed.push_back(line + " (" + r.limit + ")");
    for (auto& p : setup.plan.candidates)
      if (p.effect == c.effect && p.parameter == c.parameter) p = c;
  }
  return changed;
}

void checkModelStability(const TwinModel& model, const PassSetConfig& set) {
  for (const auto& [name, scene] : scenes(set)) {
    const auto sites = contactSites(scene);
    const auto limits = stabilityLimits(scene);
    for (const auto& e : model.effects) {
      const auto problems = dem::effectStabilityProblems(e, scene.materials, sites, limits);
      if (!problems.empty())
        throw std::invalid_argument("scene " + name + " (" + scene.source + "): " + problems.front() +
                                    "; a smaller value runs (soilbin diagnose --plan lists the admissible ranges)");
    }
  }
}

}  // namespace soilbin_twin::twin
