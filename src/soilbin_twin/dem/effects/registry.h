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

/// Every registered contact effect, in table order.
const std::vector<EffectRegistration>& contactEffectRegistry();
/// New instance of a registered effect; throws std::invalid_argument listing the known
/// types if `type` is not registered.
std::unique_ptr<ContactEffect> makeContactEffect(const std::string& type);

// Factories, one per effect file.
std::unique_ptr<ContactEffect> makeSoilToolAdhesionEffect();
std::unique_ptr<ContactEffect> makeDepthCompactionEffect();

}  // namespace soilbin_twin::dem
