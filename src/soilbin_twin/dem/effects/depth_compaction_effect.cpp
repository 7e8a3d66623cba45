// SPDX-License-Identifier: MIT
// Depth-dependent compaction: the soil's bond strength grows with depth below the surface,
// as in a bin whose lower layers were compacted by the soil above and by earlier passes
// (bulk density and cone resistance rising with depth; paper Fig. 19 shows the measured
// VP resistance climbing faster with depth than the uniform model). Form: an extra linear
// cohesion between particles, F = -g (z_ref - z_c) A n for z_c < z_ref, with A = 4 pi R*
// delta the area of the pair table's linear cohesion for particle pairs (EDEM original,
// contact_law.h; docs/PHYSICS.md §1.4), so g (z_ref - z_c) adds to the pair's energy density k,
// z_c the contact point's height, z_ref the surface height and g the cohesion-energy-density
// gradient [J/m^3 per m of depth]. A first version stiffened the contacts instead; a stiffer
// contact overlaps less, so its linear cohesion fell and the bed swelled: the opposite sign
// of compaction (measured on the small bed: HP force -50 %, sensor lifted 16 mm).
// Signature: VP resistance steepening with depth, HP and sweep forces rising in proportion
// to their depth, little change at the surface. g = 0 is the baseline. LIGGGHTS: none (the
// deck refuses it; docs/LIGGGHTS.md).
#include <algorithm>

#include "soilbin_twin/dem/effects/registry.h"

namespace soilbin_twin::dem {
namespace {

class DepthCompactionEffect : public ContactEffect {
 public:
  std::string type() const override { return "depth_compaction"; }
  std::vector<EffectParameter> parameters() const override {
    return {{"cohesion_gradient_j_per_m4", "extra cohesion energy density per metre of depth g [J/m^3/m]",
             core::Range::closed(0.0, 1.0e10), 0.0},
            {"reference_height_m", "height z_ref where the extra cohesion is zero (the bed surface) [m]",
             core::Range::closed(-100.0, 100.0), 0.0}};
  }
  void configure(const EffectValues& v, const MaterialTable&) override {
    gradient_ = v.at("cohesion_gradient_j_per_m4");
    z_ref_ = v.at("reference_height_m");
  }
  EffectContacts contacts() const override { return EffectContacts::kParticlePairs; }
  LiggghtsCounterpart liggghtsCounterpart() const override {
    return {LiggghtsCounterpart::Kind::kNone, {},
            "LIGGGHTS' cohesionEnergyDensity is one value per atom-type pair (fix property/global peratomtypepair) and no "
            "LIGGGHTS-PUBLIC 3.8 cohesion model varies it with the contact's depth below the surface"};
  }
  void accumulate(const ContactBatch& b, Eigen::Vector3d* force) const override {
    constexpr double kFourPi = 12.566370614359172;
    for (size_t c = 0; c < b.size; ++c) {
      if (b.geometry[c] || b.overlap[c] <= 0.0) continue;
      const double depth = std::max(0.0, z_ref_ - b.point[c].z());
      force[c] -= (gradient_ * depth * kFourPi * b.r_star[c] * b.overlap[c]) * b.normal[c];
    }
  }

 private:
  double gradient_ = 0.0;
  double z_ref_ = 0.0;
};

}  // namespace

std::unique_ptr<ContactEffect> makeDepthCompactionEffect() {
  return std::make_unique<DepthCompactionEffect>();
}

}  // namespace soilbin_twin::dem
