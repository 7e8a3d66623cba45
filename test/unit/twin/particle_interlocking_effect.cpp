// SPDX-License-Identifier: MIT
// The worked example of README "Add a physical effect": one new file, one registration line.
//
// Particle interlocking: real sand grains are angular and lock into each other; spheres roll
// and slide too easily, which a shape model (clumps) or rolling friction only partly fixes.
// A surrogate of the extra shear resistance: a sliding force F_t = -dmu K1 delta t between
// touching particles, t = v_t / |v_t| the direction of tangential slip, K1 delta the elastic
// normal force of the hysteretic spring (K1 = 5 R* min(Y_i, Y_j), docs/PHYSICS.md §1.1), dmu the
// added coefficient (a kinetic friction on top of the pair table's tangential spring).
// Signature: more shear strength inside the soil — higher HP, sweep and VP resistance and a
// sensor dragged further — but nothing at the tool faces. dmu = 0 is the baseline.
#include "soilbin_twin/dem/effects/registry.h"

namespace soilbin_twin::dem {
namespace {

class ParticleInterlockingEffect : public ContactEffect {
 public:
  std::string type() const override { return "particle_interlocking"; }
  std::vector<EffectParameter> parameters() const override {
    return {{"friction_increase", "added kinetic friction dmu between particles [-]", core::Range::closed(0.0, 2.0), 0.0}};
  }
  void configure(const EffectValues& v, const MaterialTable& materials) override {
    dmu_ = v.at("friction_increase");
    yield_ = PairYieldTable(materials);
  }
  EffectContacts contacts() const override { return EffectContacts::kParticlePairs; }
  void accumulate(const ContactBatch& b, Eigen::Vector3d* force) const override {
    if (dmu_ == 0.0) return;
    for (size_t c = 0; c < b.size; ++c)
      if (!b.geometry[c]) force[c] += kineticFriction(b, c, dmu_, yield_);  // particle pairs only
  }

 private:
  double dmu_ = 0.0;
  PairYieldTable yield_;  // per material pair
};

}  // namespace

std::unique_ptr<ContactEffect> makeParticleInterlockingEffect() { return std::make_unique<ParticleInterlockingEffect>(); }

// The one registration line (in-tree effects add a row to effects/registry.cpp instead).
static const bool kRegistered = registerContactEffect(
    {"particle_interlocking", &makeParticleInterlockingEffect, "added kinetic friction between particles (angular grains)"});

}  // namespace soilbin_twin::dem
