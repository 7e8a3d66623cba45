// SPDX-License-Identifier: MIT
// Soil-tool adhesion: an attraction between particles and walls/tool meshes only, added on
// top of the pair table's linear cohesion. Same form as EDEM Linear Cohesion
// (docs/PHYSICS.md §1.4): F = -k_a A n with A = 2 pi R delta (the inferred EDEM-original area at
// a geometry contact, R the particle radius, delta the overlap), acting while overlapping.
// docs/PHYSICS.md §6.1 lists separate soil-tool adhesion as a candidate missing effect
// (signature: proportional to the tool contact area, vertical suction force).
// LIGGGHTS: added to sjkr's cohesionEnergyDensity of the particle-wall and particle-tool
// pairs (the same law to first order in the overlap; docs/LIGGGHTS.md).
#include <cmath>

#include "soilbin_twin/dem/effects/registry.h"

namespace soilbin_twin::dem {
namespace {

class SoilToolAdhesionEffect : public ContactEffect {
 public:
  std::string type() const override { return "soil_tool_adhesion"; }
  std::vector<EffectParameter> parameters() const override {
    return {{"energy_density_j_per_m3", "adhesion energy density k_a [J/m^3]",
             core::Range::closed(0.0, 1.0e8), 0.0}};
  }
  void configure(const EffectValues& v, const MaterialTable&) override {
    k_a_ = v.at("energy_density_j_per_m3");
  }
  EffectContacts contacts() const override { return EffectContacts::kGeometry; }
  LiggghtsCounterpart liggghtsCounterpart() const override {
    return {LiggghtsCounterpart::Kind::kGeometryCohesion,
            {"energy_density_j_per_m3"},
            "sjkr's area at a wall or tool is the lens pi (2 R delta - delta^2), ours 2 pi R delta: the same to first "
            "order in the overlap, smaller by delta / (2 R); added to the pair table's cohesion of each particle-geometry pair"};
  }
  void accumulate(const ContactBatch& b, Eigen::Vector3d* force) const override {
    constexpr double kTwoPi = 6.283185307179586;
    for (size_t c = 0; c < b.size; ++c) {
      if (!b.geometry[c]) continue;
      force[c] -= (k_a_ * kTwoPi * b.r_star[c] * b.overlap[c]) * b.normal[c];
    }
  }

 private:
  double k_a_ = 0.0;
};

}  // namespace

std::unique_ptr<ContactEffect> makeSoilToolAdhesionEffect() {
  return std::make_unique<SoilToolAdhesionEffect>();
}

}  // namespace soilbin_twin::dem
