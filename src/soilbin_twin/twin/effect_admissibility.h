// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Effect values the engine can run, for the twin's scenes, before any DEM step
/// (dem/effects/effect_stability.h): the contact kinds of a scene (soil-soil, soil-sensor,
/// soil-wall and tool, sensor-wall and tool) with their radii, masses and heights; the
/// admissible part of each diagnosis catalog range; the refusal of a model whose effects
/// would make a contact collapse.

#include <optional>
#include <string>
#include <vector>

#include "soilbin_twin/compare/diagnosis_loop.h"
#include "soilbin_twin/dem/effects/effect_stability.h"
#include "soilbin_twin/dem/scene_config.h"
#include "soilbin_twin/twin/pass_set.h"

namespace soilbin_twin::twin {

/// The contact kinds of `scene` (spheres of the bed's radius range; the sensor's element
/// spheres when it has one; walls and tools of the bed's wall material), heights from the
/// box floor to the box top, the sensor's from the depth where it is placed.
std::vector<dem::ContactSite> contactSites(const dem::SceneConfig& scene);
/// The scene's time step (dem::sceneTimeStep) and contact model, with the default margins
/// of dem::StabilityLimits.
dem::StabilityLimits stabilityLimits(const dem::SceneConfig& scene);

/// One catalog range against the engine's stability on every scene of a pass set.
struct AdmissibleRange {
  std::string effect, parameter;
  double lower = 0.0, upper = 0.0;         ///< as configured
  std::optional<double> admissible_upper;  ///< nullopt: not even `lower` is stable
  std::string limit;                       ///< the scene and the probe that set the bound
  bool narrowed() const { return !admissible_upper || *admissible_upper < upper; }
};

/// Every catalog entry of `setup` on the scenes of `set` (the smallest bound over them).
std::vector<AdmissibleRange> admissibleRanges(const compare::DiagnosisSetup& setup, const PassSetConfig& set);

/// Narrows the catalog of `setup` to `ranges` (upper bounds; a fingerprint step above the
/// bound moves to it) and returns what it changed, one line each. Throws std::invalid_argument
/// naming the effect and the numbers when a candidate has no admissible value above its
/// lower bound.
std::vector<std::string> narrowToAdmissible(compare::DiagnosisSetup& setup, const std::vector<AdmissibleRange>& ranges);

/// Throws std::invalid_argument naming the effect, the scene, the contact kind and the
/// numbers when an effect of `model` would make a contact of a scene of `set` collapse.
void checkModelStability(const TwinModel& model, const PassSetConfig& set);

}  // namespace soilbin_twin::twin
