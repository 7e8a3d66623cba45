// SPDX-License-Identifier: MIT
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace soilbin_twin::dem {

/// Bulk properties of one material (paper Table 1). SI units throughout.
struct Material {
  std::string name;
  double density_kg_per_m3 = 2500.0;   ///< solids density [kg/m^3]
  double youngs_modulus_pa = 1.0e8;    ///< Young's modulus E [Pa]; enters only the Rayleigh step
  double shear_modulus_pa = 4.0e7;     ///< shear modulus G [Pa]; Rayleigh step (docs/PHYSICS.md §2)
  double poisson_ratio = 0.25;         ///< Poisson ratio nu [-], [0, 0.5)
  /// Yield strength Y [Pa] for the hysteretic spring (K1 = 5 R* min(Y1, Y2)). +inf means
  /// "not given" (walls and tools in the paper): the partner's Y is used.
  double yield_strength_pa = std::numeric_limits<double>::infinity();
  /// Every problem found, empty when valid.
  std::vector<std::string> validate() const;
};

/// Interaction parameters of an unordered material pair (paper Tables 2 and 3).
struct PairParameters {
  double restitution = 0.6;          ///< e in (0, 1]; sets K2 = K1 / e^2 (docs/PHYSICS.md §1.1)
  double static_friction = 0.5;      ///< Coulomb coefficient mu_s >= 0
  double rolling_friction = 0.0;     ///< rolling coefficient mu_r >= 0 (docs/PHYSICS.md §1.5)
  double damping_factor = 0.0;       ///< fraction of critical damping of the dashpot(s), [0, 1]
  double stiffness_factor = 0.85;    ///< tangential stiffness k_t = stiffness_factor * K1, > 0
  double cohesion_energy_density_j_per_m3 = 0.0;  ///< linear cohesion k [J/m^3]: F = k A
  std::vector<std::string> validate() const;
};

/// Materials and their pair table. Indices are dense, in the order of addMaterial().
class MaterialTable {
 public:
  /// Adds a material; throws std::invalid_argument if it is invalid or the name is taken.
  int addMaterial(const Material& m);
  /// Sets the parameters of the unordered pair (a, b); throws if invalid.
  void setPair(int a, int b, const PairParameters& p);
  void setPair(const std::string& a, const std::string& b, const PairParameters& p);
  /// Index of a material by name; throws std::invalid_argument if unknown.
  int index(const std::string& name) const;
  bool hasMaterial(const std::string& name) const;
  int size() const { return static_cast<int>(materials_.size()); }
  const Material& material(int i) const { return materials_.at(i); }
  bool hasPair(int a, int b) const;
  /// Pair parameters; throws std::invalid_argument naming both materials if not set.
  const PairParameters& pair(int a, int b) const;
  /// Every problem found (invalid values, e.g. a pair without usable yield strength).
  std::vector<std::string> validate() const;

 private:
  std::vector<Material> materials_;
  std::vector<PairParameters> pairs_;  // n x n, symmetric
  std::vector<char> has_pair_;
  void grow();
};

}  // namespace soilbin_twin::dem
