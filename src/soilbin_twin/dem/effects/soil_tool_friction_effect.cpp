// SPDX-License-Identifier: MIT
// Extra soil-tool friction (a rougher or rusted steel face than the pair table's
// mu_s = 0.7): a sliding force F_t = -dmu K1 delta t on particle-geometry contacts, with
// t = v_t / |v_t| the direction of the tangential slip, K1 delta the elastic normal force
// of the hysteretic spring (K1 = 5 R* min(Y_i, Y_j), docs/PHYSICS.md §1.1; the tool's Y is not
// given, so the particle's is used) and dmu the added friction coefficient. It is applied
// as kinetic friction on top of the base model's tangential spring (no extra history).
// Signature: forces that grow with the tool's sliding area, the sweep's long blade faces
// much more than the HP cone; nothing changes inside the soil. dmu = 0 is the baseline.
// LIGGGHTS: coefficientFriction of the particle-wall and particle-tool pairs raised by dmu
// (the same force in sustained sliding only; docs/LIGGGHTS.md).
#include "soilbin_twin/dem/effects/registry.h"

namespace soilbin_twin::dem {
namespace {

class SoilToolFrictionEffect : public ContactEffect {
 public:
  std::string type() const override { return "soil_tool_friction"; }
  std::vector<EffectParameter> parameters() const override {
    return {{"friction_increase", "added kinetic friction coefficient dmu of soil on tools [-]",
             core::Range::closed(0.0, 2.0), 0.0}};
  }
  void configure(const EffectValues& v, const MaterialTable& materials) override {
    dmu_ = v.at("friction_increase");
    yield_ = PairYieldTable(materials);
  }
  EffectContacts contacts() const override { return EffectContacts::kGeometry; }
  LiggghtsCounterpart liggghtsCounterpart() const override {
    return {LiggghtsCounterpart::Kind::kGeometryFriction,
            {"friction_increase"},
            "LIGGGHTS raises the Coulomb cap of the tangential spring to (mu + dmu) F_n; ours adds dmu K1 delta on any "
            "slip on top of the spring capped at mu F_n: equal in sustained sliding while loading (but LIGGGHTS' F_n "
            "holds its normal dashpot), smaller in LIGGGHTS below the cap (none) and while unloading"};
  }
  void accumulate(const ContactBatch& b, Eigen::Vector3d* force) const override {
    if (dmu_ == 0.0) return;
    for (size_t c = 0; c < b.size; ++c)
      if (b.geometry[c]) force[c] += kineticFriction(b, c, dmu_, yield_);
  }

 private:
  double dmu_ = 0.0;
  PairYieldTable yield_;  // per material pair
};

}  // namespace

std::unique_ptr<ContactEffect> makeSoilToolFrictionEffect() {
  return std::make_unique<SoilToolFrictionEffect>();
}

}  // namespace soilbin_twin::dem
