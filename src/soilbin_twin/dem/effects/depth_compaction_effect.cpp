// SPDX-License-Identifier: MIT
// Depth-dependent compaction surrogate: particle-particle contacts below a reference height
// z_ref get an extra elastic normal force F = g (z_ref - z_c) delta n for z_c < z_ref, with
// g the stiffness gradient [N/m per m of depth] and z_c the contact point height. It makes
// the bed stiffer with depth, one of the nested extensions of PHYSICS.md 5.3 / 6.1 (signature:
// slope and curvature of penetration resistance versus depth). g = 0 is the baseline.
#include <algorithm>

#include "soilbin_twin/dem/effects/registry.h"

namespace soilbin_twin::dem {
namespace {

class DepthCompactionEffect : public ContactEffect {
 public:
  std::string type() const override { return "depth_compaction"; }
  std::vector<EffectParameter> parameters() const override {
    return {{"stiffness_gradient_n_per_m2", "extra normal stiffness per metre of depth [N/m/m]",
             core::Range::closed(0.0, 1.0e9), 0.0},
            {"reference_height_m", "height z_ref where the extra stiffness is zero [m]",
             core::Range::closed(-100.0, 100.0), 0.0}};
  }
  void configure(const EffectValues& v, const MaterialTable&) override {
    gradient_ = v.at("stiffness_gradient_n_per_m2");
    z_ref_ = v.at("reference_height_m");
  }
  void accumulate(const ContactBatch& b, Eigen::Vector3d* force) const override {
    for (size_t c = 0; c < b.size; ++c) {
      if (b.geometry[c]) continue;
      const double depth = std::max(0.0, z_ref_ - b.point[c].z());
      force[c] += (gradient_ * depth * b.overlap[c]) * b.normal[c];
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
