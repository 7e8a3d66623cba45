// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/effects/registry.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace soilbin_twin::dem {

namespace {
std::vector<EffectRegistration>& table() {
  static std::vector<EffectRegistration> rows = {
      {"soil_tool_adhesion", &makeSoilToolAdhesionEffect,
       "linear adhesion F = k_a A on particle-geometry contacts only"},
      {"depth_compaction", &makeDepthCompactionEffect,
       "extra particle cohesion growing linearly with depth below the surface (compacted subsoil)"},
      {"rate_dependent_damping", &makeRateDependentDampingEffect,
       "viscous normal dashpot F = -eta R* v_n on every contact: resistance grows with speed"},
      {"capillary_cohesion", &makeCapillaryCohesionEffect,
       "liquid-bridge attraction F = 2 pi R* gamma cos(theta) between touching particles (moisture)"},
      {"soil_tool_friction", &makeSoilToolFrictionEffect,
       "added kinetic friction dmu K1 delta on particle-tool contacts (rough tool faces)"},
  };
  return rows;
}
}  // namespace

const std::vector<EffectRegistration>& contactEffectRegistry() { return table(); }

bool registerContactEffect(const EffectRegistration& registration) {
  if (!registration.type || !*registration.type || !registration.make)
    throw std::invalid_argument("registerContactEffect: an effect needs a type name and a factory");
  for (const auto& r : table())
    if (std::string(r.type) == registration.type)
      throw std::invalid_argument("registerContactEffect: effect type '" + std::string(registration.type) +
                                  "' is already registered");
  table().push_back(registration);
  return true;
}

std::unique_ptr<ContactEffect> makeContactEffect(const std::string& type) {
  std::string known;
  for (const auto& r : contactEffectRegistry()) {
    if (type == r.type) return r.make();
    known += (known.empty() ? "" : ", ") + std::string(r.type);
  }
  throw std::invalid_argument("unknown contact effect type '" + type + "' (registered: " + known + ")");
}

EffectSpec parseEffectSpec(const std::string& type, const std::map<std::string, double>& params) {
  std::unique_ptr<ContactEffect> effect;
  try {
    effect = makeContactEffect(type);
  } catch (const std::invalid_argument& e) {
    throw EffectSpecError(e.what(), "");
  }
  const auto parameters = effect->parameters();
  EffectSpec spec;
  spec.type = type;
  std::string known;
  for (const auto& p : parameters) {
    spec.values[p.name] = p.default_value;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  for (const auto& [key, value] : params) {
    const auto it = std::find_if(parameters.begin(), parameters.end(), [&](const EffectParameter& p) { return p.name == key; });
    if (it == parameters.end())
      throw EffectSpecError("effect " + type + ": unknown parameter '" + key + "' (parameters: " + known + ")", key);
    if (!std::isfinite(value) || !it->range.contains(value))
      throw EffectSpecError("effect " + type + ": " + key + " = " + core::formatNumber(value) + " is outside " +
                                it->range.describe(),
                            key);
    spec.values[key] = value;
  }
  return spec;
}

EffectSpec parseEffectSpec(const std::string& text) {
  const auto colon = text.find(':');
  std::map<std::string, double> params;
  if (colon != std::string::npos) {
    std::string rest = text.substr(colon + 1);
    while (!rest.empty()) {
      const auto comma = rest.find(',');
      const std::string kv = rest.substr(0, comma);
      const auto eq = kv.find('=');
      char* end = nullptr;
      const double v = eq == std::string::npos ? 0.0 : std::strtod(kv.c_str() + eq + 1, &end);
      if (eq == std::string::npos || end == kv.c_str() + eq + 1 || *end != '\0')
        throw EffectSpecError("effect '" + text + "': '" + kv + "' must be KEY=NUMBER", kv.substr(0, eq));
      params[kv.substr(0, eq)] = v;
      rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
    }
  }
  return parseEffectSpec(text.substr(0, colon), params);
}

std::unique_ptr<ContactEffect> makeContactEffect(const EffectSpec& spec, const MaterialTable& materials) {
  auto effect = makeContactEffect(spec.type);
  effect->configure(spec.values, materials);
  return effect;
}

}  // namespace soilbin_twin::dem
