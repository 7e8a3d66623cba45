// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The base parameters the diagnosis' base candidate may change (compare::kBaseCandidate,
/// issue 15 item 6): the soil–soil parameters the paper calibrates against the measured HP
/// CPR (section 3.1: "the friction parameters and the energy density of the material pairs").
/// A change is added to the scene's value, so 0 is the baseline.

#include <map>
#include <string>
#include <vector>

#include "soilbin_twin/dem/scene_config.h"

namespace soilbin_twin::twin {

/// static_friction_soil_soil, rolling_friction_soil_soil,
/// cohesion_energy_density_soil_soil_j_per_m3: the bed's particle material with itself.
const std::vector<std::string>& baseParameterNames();

/// Throws std::invalid_argument naming `name` and the allowed names when it is not one of them.
void checkBaseParameterName(const std::string& name);

/// The scene's value of base parameter `name`; throws std::invalid_argument naming the
/// parameter and the allowed names when it is not one.
double baseParameterValue(const dem::SceneConfig& scene, const std::string& name);

/// Adds each change of `changes` (name → change) to the scene's soil–soil pair; the bed cache
/// key holds the materials: the twin applies the changes to its replay only (TwinModel). Throws
/// std::invalid_argument naming the parameter, the change, the scene's value and the allowed
/// range when a name is unknown or the changed value leaves the pair's range (≥ 0).
void applyBaseChanges(dem::SceneConfig& scene, const std::map<std::string, double>& changes);

}  // namespace soilbin_twin::twin
