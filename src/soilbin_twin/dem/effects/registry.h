// SPDX-License-Identifier: MIT
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "soilbin_twin/dem/effects/contact_effect.h"

namespace soilbin_twin::dem {

/// One row of the explicit effect table (no self-registration: a linker may drop it).
struct EffectRegistration {
  const char* type;
  std::unique_ptr<ContactEffect> (*make)();
  const char* summary;
};

/// Every registered contact effect: the table of registry.cpp, then those added with
/// registerContactEffect(), in that order.
const std::vector<EffectRegistration>& contactEffectRegistry();
/// Adds an effect that lives outside the table (a plugin, an example, a test): one line at
/// the end of the effect's own file, e.g.
/// `static const bool kRegistered = registerContactEffect({"my_effect", &makeMyEffect, "..."});`
/// Returns true; throws std::invalid_argument if the type is empty or already registered.
bool registerContactEffect(const EffectRegistration& registration);
/// New instance of a registered effect; throws std::invalid_argument listing the known
/// types if `type` is not registered.
std::unique_ptr<ContactEffect> makeContactEffect(const std::string& type);

/// One enabled contact effect: registry type and its parameter values (defaults filled).
struct EffectSpec {
  std::string type;
  EffectValues values;
};

/// Refusal of parseEffectSpec(): the message names the effect, the key, the value and what
/// is allowed; `key` is the refused parameter (empty when the type is unknown).
class EffectSpecError : public std::invalid_argument {
 public:
  EffectSpecError(const std::string& what, std::string key) : std::invalid_argument(what), key(std::move(key)) {}
  std::string key;
};

/// The one reader of an effect's parameters (scene files, the twin's model versions, the
/// command line): `type` must be registered; every key of `params` must be one of its
/// parameters() (unit-suffixed names) and lie in its range; the others get their defaults.
/// Throws EffectSpecError.
EffectSpec parseEffectSpec(const std::string& type, const std::map<std::string, double>& params);

/// The same from the command-line form `TYPE[:KEY=VALUE[,KEY=VALUE...]]`, e.g.
/// `rate_dependent_damping:viscosity_pa_s=20`. Throws EffectSpecError.
EffectSpec parseEffectSpec(const std::string& text);

/// A new instance of the spec's effect, configured with its values and the material table.
std::unique_ptr<ContactEffect> makeContactEffect(const EffectSpec& spec, const MaterialTable& materials);

// Factories, one per effect file.
std::unique_ptr<ContactEffect> makeSoilToolAdhesionEffect();
std::unique_ptr<ContactEffect> makeDepthCompactionEffect();
std::unique_ptr<ContactEffect> makeRateDependentDampingEffect();
std::unique_ptr<ContactEffect> makeCapillaryCohesionEffect();
std::unique_ptr<ContactEffect> makeSoilToolFrictionEffect();

}  // namespace soilbin_twin::dem
