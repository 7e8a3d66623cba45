// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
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

// Factories, one per effect file.
std::unique_ptr<ContactEffect> makeSoilToolAdhesionEffect();
std::unique_ptr<ContactEffect> makeDepthCompactionEffect();
std::unique_ptr<ContactEffect> makeRateDependentDampingEffect();
std::unique_ptr<ContactEffect> makeCapillaryCohesionEffect();
std::unique_ptr<ContactEffect> makeSoilToolFrictionEffect();

}  // namespace soilbin_twin::dem
