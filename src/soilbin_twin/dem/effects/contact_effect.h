// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Extension point for physical effects that add a force to contacts.
///
/// How to add an effect (one file plus one registry row, docs/STYLE.md §6):
///  1. Write `src/soilbin_twin/dem/effects/<name>_effect.cpp` with a class derived from
///     ContactEffect. Its comment states the formula and its source. `parameters()` lists
///     every parameter with unit, range and default; `configure()` receives validated values
///     once before the run; `accumulate()` receives touching contacts as a batch (structure
///     of arrays), so the virtual call stays out of the inner loop, and adds its force on
///     particle i for each contact; `contacts()` says which contacts it acts on;
///     `liggghtsCounterpart()` what the LIGGGHTS deck maps it onto, or why nothing.
///  2. Add `{"<name>", &make<Name>Effect, "<one-line summary>"},` to the table in
///     `effects/registry.cpp` and declare the factory in `effects/registry.h`.
///  3. Users enable it in YAML: `dem.effects: [{type: <name>, params: {key: value}}]`;
///     keys are checked against parameters() (unit suffix, range, unknown keys refused).
///
/// How the engine calls it: inside its threaded pair and geometry passes, one batch per
/// chunk of contacts (a few hundred), from every thread at once. So accumulate() must be
/// safe to call concurrently (it is const: keep no mutable state) and the force of contact
/// c may depend only on contact c (and the configuration), never on the batch it came in.
/// Every touching contact of a step is in exactly one batch; particle pairs and geometry
/// contacts come in separate batches, and an effect is only given the kind that contacts()
/// names. With no effect enabled the passes do no extra work at all. The engine applies
/// each returned force at the contact point (force on i, the opposite on j or on the tool
/// body), so Newton's third law holds by construction; test/unit/dem/effects_test.cpp
/// checks every registered effect for finiteness, zero force without overlap and that it
/// changes a contact.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "soilbin_twin/core/yaml_config.h"
#include "soilbin_twin/dem/contact_law.h"
#include "soilbin_twin/dem/materials.h"

namespace soilbin_twin::dem {

/// One numeric parameter of an effect.
struct EffectParameter {
  std::string name;         ///< YAML key, with its unit suffix
  std::string description;  ///< meaning and unit
  core::Range range;        ///< allowed values
  double default_value = 0.0;
};

using EffectValues = std::map<std::string, double>;

/// Touching contacts of one time step (a part of them: see the file comment), structure of
/// arrays. Index c in [0, size).
struct ContactBatch {
  size_t size = 0;
  const int32_t* particle = nullptr;    ///< storage index of particle i
  const int32_t* material_i = nullptr;  ///< material of i
  const int32_t* material_j = nullptr;  ///< material of j (particle or geometry)
  const uint8_t* geometry = nullptr;    ///< 1: j is a wall or tool mesh, 0: a particle
  const Eigen::Vector3d* normal = nullptr;  ///< unit normal from j to i
  const double* overlap = nullptr;          ///< [m] > 0
  const double* r_star = nullptr;           ///< effective radius [m]
  const Eigen::Vector3d* point = nullptr;   ///< contact point, world [m]
  const Eigen::Vector3d* v_rel = nullptr;   ///< contact-point velocity of i minus j [m/s]
};

/// Which contacts an effect acts on (ContactEffect::contacts()).
enum class EffectContacts { kParticlePairs, kGeometry, kAll };

/// How the LIGGGHTS deck generator (twin/liggghts_deck.h, docs/LIGGGHTS.md "Catalog effects")
/// carries an effect onto LIGGGHTS-PUBLIC 3.8. Each effect states it next to its parameters
/// (ContactEffect::liggghtsCounterpart()), so no second list of effects can drift from the catalog.
struct LiggghtsCounterpart {
  enum class Kind {
    kNone,              ///< no counterpart: the deck refuses the effect, with `note` as the reason
    /// `cohesion washino/capillary/viscous` between particles (pair gran only; not at walls or
    /// tools): surfaceTension = parameters[0] [N/m], contactAngle = parameters[1] [deg]
    kCapillaryBridge,
    /// `cohesion sjkr` at walls and tools: parameters[0] [J/m^3] added to the
    /// cohesionEnergyDensity of every particle-geometry type pair
    kGeometryCohesion,
    /// parameters[0] added to the coefficientFriction of every particle-geometry type pair
    kGeometryFriction,
  };
  Kind kind = Kind::kNone;
  std::vector<std::string> parameters;  ///< names (EffectParameter::name) the kind reads, in its order
  std::string note;                     ///< kNone: why there is none; else what differs from ours
};

/// A force term added to the base contact law (see the file comment).
class ContactEffect {
 public:
  virtual ~ContactEffect() = default;
  virtual std::string type() const = 0;
  virtual std::vector<EffectParameter> parameters() const = 0;
  /// Called once with every parameter present (defaults filled in, ranges checked).
  virtual void configure(const EffectValues& values, const MaterialTable& materials) = 0;
  /// Adds the effect's force on particle i of each contact to `force[c]` [N]. Thread-safe;
  /// contact c's force depends on contact c only (file comment).
  virtual void accumulate(const ContactBatch& batch, Eigen::Vector3d* force) const = 0;
  /// The contacts it acts on: the engine gives it no batch of the other kind (it would add
  /// nothing there).
  virtual EffectContacts contacts() const { return EffectContacts::kAll; }
  /// Its counterpart on LIGGGHTS (the struct's comment). By default none: the deck refuses it.
  virtual LiggghtsCounterpart liggghtsCounterpart() const {
    return {LiggghtsCounterpart::Kind::kNone, {}, "the effect states no LIGGGHTS counterpart (ContactEffect::liggghtsCounterpart)"};
  }
};

/// The yield strength Y = pairYieldStrength() (contact_law.h) of every material pair, for
/// effects loaded by the hysteretic spring's elastic normal force K1 delta.
struct PairYieldTable {
  int materials = 0;
  std::vector<double> yield_pa;  ///< [Pa] by material_i * materials + material_j; +inf: none given
  PairYieldTable() = default;
  explicit PairYieldTable(const MaterialTable& table) : materials(table.size()) {
    for (int a = 0; a < materials; ++a)
      for (int b = 0; b < materials; ++b) yield_pa.push_back(pairYieldStrength(table.material(a), table.material(b)));
  }
  double at(int a, int b) const { return yield_pa[static_cast<size_t>(a) * materials + b]; }
};

/// Kinetic friction of coefficient `mu` against the tangential slip of contact c, loaded by
/// the hysteretic spring's elastic normal force K1 delta = elasticSpringForce()
/// (docs/PHYSICS.md §1.1): F = -mu K1 delta v_t / |v_t|. Zero without slip or where neither
/// material has a yield strength.
inline Eigen::Vector3d kineticFriction(const ContactBatch& b, size_t c, double mu, const PairYieldTable& yield) {
  const Eigen::Vector3d& n = b.normal[c];
  const Eigen::Vector3d v_t = b.v_rel[c] - b.v_rel[c].dot(n) * n;
  const double speed = v_t.norm();
  const double y = yield.at(b.material_i[c], b.material_j[c]);
  if (speed < 1e-9 || !std::isfinite(y) || b.overlap[c] <= 0.0) return Eigen::Vector3d::Zero();
  return (elasticSpringForce(-mu, b.r_star[c], y, b.overlap[c]) / speed) * v_t;
}

}  // namespace soilbin_twin::dem
