// SPDX-License-Identifier: MIT
// Rate-dependent (viscous) contact resistance: a normal dashpot F = -eta R* v_n n on every
// touching contact, v_n = v_rel . n the normal relative velocity (negative while the
// contact closes), R* the effective radius, eta a viscosity-like coefficient [Pa s]. It is
// the simplest form of the lubrication / pore-fluid drag of a moist soil (Goldman, Cox &
// Brenner's squeeze-film force scales as mu R^2 v / h; here with h ~ R, docs/PHYSICS.md §6.1
// "rate-dependent damping"). Signature: resistance that grows with the tool speed, so the
// HP and sweep forces at 0.5 m/s rise while the slower vertical push changes less; the
// sensor's drag grows too. eta = 0 is the baseline (the pair table's restitution damping).
// LIGGGHTS: none (the deck refuses it; docs/LIGGGHTS.md).
#include "soilbin_twin/dem/effects/registry.h"

namespace soilbin_twin::dem {
namespace {

class RateDependentDampingEffect : public ContactEffect {
 public:
  std::string type() const override { return "rate_dependent_damping"; }
  std::vector<EffectParameter> parameters() const override {
    return {{"viscosity_pa_s", "viscous coefficient eta of the normal dashpot F = -eta R* v_n [Pa s]",
             core::Range::closed(0.0, 1.0e4), 0.0}};
  }
  void configure(const EffectValues& v, const MaterialTable&) override { eta_ = v.at("viscosity_pa_s"); }
  LiggghtsCounterpart liggghtsCounterpart() const override {
    return {LiggghtsCounterpart::Kind::kNone, {},
            "LIGGGHTS-PUBLIC 3.8's only viscous contact force besides the restitution dashpot is the liquid bridge's "
            "(easo or washino/capillary/viscous): its normal part -6 pi mu R* v_n / s_min comes with a tangential viscous "
            "force that ours lacks, and it acts in pair gran only, so the wall and tool contacts (ours too, where the "
            "force is measured) would have none"};
  }
  void accumulate(const ContactBatch& b, Eigen::Vector3d* force) const override {
    for (size_t c = 0; c < b.size; ++c) {
      if (b.overlap[c] <= 0.0) continue;
      const double v_n = b.v_rel[c].dot(b.normal[c]);
      force[c] -= (eta_ * b.r_star[c] * v_n) * b.normal[c];
    }
  }

 private:
  double eta_ = 0.0;
};

}  // namespace

std::unique_ptr<ContactEffect> makeRateDependentDampingEffect() {
  return std::make_unique<RateDependentDampingEffect>();
}

}  // namespace soilbin_twin::dem
