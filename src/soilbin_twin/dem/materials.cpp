// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/materials.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "soilbin_twin/core/yaml_config.h"

namespace soilbin_twin::dem {
namespace {
std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : "; ") + s;
  return out;
}
}  // namespace

std::vector<std::string> Material::validate() const {
  std::vector<std::string> e;
  const std::string p = "material '" + name + "': ";
  if (name.empty()) e.push_back("material without a name");
  if (!(density_kg_per_m3 > 0) || !std::isfinite(density_kg_per_m3))
    e.push_back(p + "density_kg_per_m3 = " + core::formatNumber(density_kg_per_m3) + " must be > 0");
  if (!(youngs_modulus_pa > 0) || !std::isfinite(youngs_modulus_pa))
    e.push_back(p + "youngs_modulus_pa = " + core::formatNumber(youngs_modulus_pa) + " must be > 0");
  if (!(shear_modulus_pa > 0) || !std::isfinite(shear_modulus_pa))
    e.push_back(p + "shear_modulus_pa = " + core::formatNumber(shear_modulus_pa) + " must be > 0");
  if (!(poisson_ratio >= 0 && poisson_ratio < 0.5))
    e.push_back(p + "poisson_ratio = " + core::formatNumber(poisson_ratio) + " must be in [0, 0.5)");
  if (!(yield_strength_pa > 0))
    e.push_back(p + "yield_strength_pa = " + core::formatNumber(yield_strength_pa) + " must be > 0");
  return e;
}

std::vector<std::string> PairParameters::validate() const {
  std::vector<std::string> e;
  if (!(restitution > 0 && restitution <= 1))
    e.push_back("restitution = " + core::formatNumber(restitution) + " must be in (0, 1]");
  if (!(static_friction >= 0) || !std::isfinite(static_friction))
    e.push_back("static_friction = " + core::formatNumber(static_friction) + " must be >= 0");
  if (!(rolling_friction >= 0) || !std::isfinite(rolling_friction))
    e.push_back("rolling_friction = " + core::formatNumber(rolling_friction) + " must be >= 0");
  if (!(damping_factor >= 0 && damping_factor <= 1))
    e.push_back("damping_factor = " + core::formatNumber(damping_factor) + " must be in [0, 1]");
  if (!(stiffness_factor > 0) || !std::isfinite(stiffness_factor))
    e.push_back("stiffness_factor = " + core::formatNumber(stiffness_factor) + " must be > 0");
  if (!(cohesion_energy_density_j_per_m3 >= 0) || !std::isfinite(cohesion_energy_density_j_per_m3))
    e.push_back("cohesion_energy_density_j_per_m3 = " + core::formatNumber(cohesion_energy_density_j_per_m3) +
                " must be >= 0");
  return e;
}

void MaterialTable::grow() {
  const size_t n = materials_.size();
  std::vector<PairParameters> p(n * n);
  std::vector<char> h(n * n, 0);
  const size_t o = n - 1;
  for (size_t a = 0; a < o; ++a)
    for (size_t b = 0; b < o; ++b) {
      p[a * n + b] = pairs_[a * o + b];
      h[a * n + b] = has_pair_[a * o + b];
    }
  pairs_.swap(p);
  has_pair_.swap(h);
}

int MaterialTable::addMaterial(const Material& m) {
  auto e = m.validate();
  if (!e.empty()) throw std::invalid_argument(join(e));
  if (hasMaterial(m.name)) throw std::invalid_argument("material '" + m.name + "' defined twice");
  materials_.push_back(m);
  grow();
  return size() - 1;
}

bool MaterialTable::hasMaterial(const std::string& name) const {
  for (const auto& m : materials_)
    if (m.name == name) return true;
  return false;
}

int MaterialTable::index(const std::string& name) const {
  for (size_t i = 0; i < materials_.size(); ++i)
    if (materials_[i].name == name) return static_cast<int>(i);
  throw std::invalid_argument("unknown material '" + name + "'");
}

void MaterialTable::setPair(int a, int b, const PairParameters& p) {
  if (a < 0 || b < 0 || a >= size() || b >= size())
    throw std::invalid_argument("material pair index out of range");
  auto e = p.validate();
  if (!e.empty())
    throw std::invalid_argument("pair (" + materials_[a].name + ", " + materials_[b].name +
                                "): " + join(e));
  if (std::isinf(materials_[a].yield_strength_pa) && std::isinf(materials_[b].yield_strength_pa))
    throw std::invalid_argument("pair (" + materials_[a].name + ", " + materials_[b].name +
                                "): neither material has a yield_strength_pa, K1 = 5 R* min(Y) "
                                "is undefined");
  const size_t n = materials_.size();
  pairs_[a * n + b] = p;
  pairs_[b * n + a] = p;
  has_pair_[a * n + b] = has_pair_[b * n + a] = 1;
}

void MaterialTable::setPair(const std::string& a, const std::string& b, const PairParameters& p) {
  setPair(index(a), index(b), p);
}

bool MaterialTable::hasPair(int a, int b) const {
  if (a < 0 || b < 0 || a >= size() || b >= size()) return false;
  return has_pair_[a * materials_.size() + b] != 0;
}

const PairParameters& MaterialTable::pair(int a, int b) const {
  if (!hasPair(a, b))
    throw std::invalid_argument(
        "no pair parameters for materials (" +
        (a >= 0 && a < size() ? materials_[a].name : std::to_string(a)) + ", " +
        (b >= 0 && b < size() ? materials_[b].name : std::to_string(b)) + ")");
  return pairs_[a * materials_.size() + b];
}

std::vector<std::string> MaterialTable::validate() const {
  std::vector<std::string> e;
  for (const auto& m : materials_)
    for (auto& s : m.validate()) e.push_back(s);
  const size_t n = materials_.size();
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a; b < n; ++b)
      if (has_pair_[a * n + b])
        for (auto& s : pairs_[a * n + b].validate())
          e.push_back("pair (" + materials_[a].name + ", " + materials_[b].name + "): " + s);
  return e;
}

}  // namespace soilbin_twin::dem
