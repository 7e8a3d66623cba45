// SPDX-License-Identifier: MIT
#include "soilbin_twin/twin/base_parameters.h"

#include <cmath>
#include <stdexcept>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::twin {
namespace {

/// The field of the soil–soil pair a base parameter names.
double* field(dem::PairParameters& p, const std::string& name) {
  if (name == "static_friction_soil_soil") return &p.static_friction;
  if (name == "rolling_friction_soil_soil") return &p.rolling_friction;
  if (name == "cohesion_energy_density_soil_soil_j_per_m3") return &p.cohesion_energy_density_j_per_m3;
  checkBaseParameterName(name);
  return nullptr;  // (not reached: the name is one of the above)
}

}  // namespace

const std::vector<std::string>& baseParameterNames() {
  static const std::vector<std::string> names = {"static_friction_soil_soil", "rolling_friction_soil_soil",
                                                 "cohesion_energy_density_soil_soil_j_per_m3"};
  return names;
}

void checkBaseParameterName(const std::string& name) {
  std::string known;
  for (const auto& n : baseParameterNames()) {
    if (n == name) return;
    known += (known.empty() ? "" : ", ") + n;
  }
  throw std::invalid_argument("base parameter '" + name + "' is not one the base candidate may change (" + known + ")");
}

double baseParameterValue(const dem::SceneConfig& scene, const std::string& name) {
  const int soil = scene.materials.index(scene.bed.particle_material);
  dem::PairParameters p = scene.materials.pair(soil, soil);
  return *field(p, name);
}

void applyBaseChanges(dem::SceneConfig& scene, const std::map<std::string, double>& changes) {
  if (changes.empty()) return;
  const int soil = scene.materials.index(scene.bed.particle_material);
  dem::PairParameters p = scene.materials.pair(soil, soil);
  for (const auto& [name, change] : changes) {
    double* v = field(p, name);
    const double changed = *v + change;
    if (!std::isfinite(change) || !(changed >= 0.0))
      throw std::invalid_argument("base parameter " + name + ": the change " + core::formatNumber(change) + " takes " +
                                  scene.source + "'s value " + core::formatNumber(*v) + " to " +
                                  core::formatNumber(changed) + ", outside [0, inf)");
    *v = changed;
  }
  scene.materials.setPair(soil, soil, p);
}

}  // namespace soilbin_twin::twin
