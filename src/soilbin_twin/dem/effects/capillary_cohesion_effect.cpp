// SPDX-License-Identifier: MIT
// Capillary (liquid-bridge) cohesion of a moist soil between touching particles: the
// contact limit of the pendular bridge force, F = 2 pi R* gamma cos(theta), attractive along
// the normal (Lian, Thornton & Adams 1993; Willett et al. 2000, their s -> 0 limit), with
// gamma the liquid's surface tension and theta the contact angle. Unlike the pair table's
// linear cohesion (F = k A grows with the overlap, so with the confining pressure), the
// bridge force is the same at every depth: it adds strength where the soil is loose and
// shallow. The paper's sand holds 4.1 % water (dry basis), which EDEM's linear cohesion
// stands in for. Coarse-grained particles (7 mm for sub-millimetre sand) carry the bridges
// of many grains, so the calibrated gamma is an effective value far above water's
// 0.072 N/m. Limitation: the batch holds touching contacts only, so a bridge ruptures at
// separation s = 0 instead of Willett's s_rup = (1 + theta/2) V^(1/3). Signature: higher
// HP/sweep forces and VP resistance, most near the surface; less sensor rebound.
// gamma = 0 is the baseline. LIGGGHTS: `cohesion washino/capillary/viscous` (Rabinovich's
// bridge at separation 0 is this force, plus a small overlap term; docs/LIGGGHTS.md).
#include <cmath>

#include "soilbin_twin/dem/effects/registry.h"

namespace soilbin_twin::dem {
namespace {

class CapillaryCohesionEffect : public ContactEffect {
 public:
  std::string type() const override { return "capillary_cohesion"; }
  std::vector<EffectParameter> parameters() const override {
    return {{"surface_tension_n_per_m", "effective surface tension gamma of the bridges [N/m]",
             core::Range::closed(0.0, 1000.0), 0.0},
            {"contact_angle_deg", "liquid-solid contact angle theta [deg]", core::Range::closed(0.0, 89.0), 0.0}};
  }
  void configure(const EffectValues& v, const MaterialTable&) override {
    constexpr double kTwoPi = 6.283185307179586;
    constexpr double kDegToRad = 0.017453292519943295;
    force_per_radius_n_per_m_ = kTwoPi * v.at("surface_tension_n_per_m") * std::cos(kDegToRad * v.at("contact_angle_deg"));
  }
  EffectContacts contacts() const override { return EffectContacts::kParticlePairs; }
  LiggghtsCounterpart liggghtsCounterpart() const override {
    return {LiggghtsCounterpart::Kind::kCapillaryBridge,
            {"surface_tension_n_per_m", "contact_angle_deg"},
            "washino/capillary/viscous in contact: 2 pi R* gamma cos(theta) (1 + delta sqrt(pi R* / (2 V_b))), V_b its "
            "bridge volume: ours plus a term growing with the overlap delta; between particles only and ruptured at "
            "separation (maxSeparationDistanceRatio 1), as ours; no viscous part (fluidViscosity 0)"};
  }
  void accumulate(const ContactBatch& b, Eigen::Vector3d* force) const override {
    for (size_t c = 0; c < b.size; ++c) {
      if (b.geometry[c] || b.overlap[c] <= 0.0) continue;
      force[c] -= (force_per_radius_n_per_m_ * b.r_star[c]) * b.normal[c];
    }
  }

 private:
  double force_per_radius_n_per_m_ = 0.0;  // 2 pi gamma cos(theta) [N/m]
};

}  // namespace

std::unique_ptr<ContactEffect> makeCapillaryCohesionEffect() {
  return std::make_unique<CapillaryCohesionEffect>();
}

}  // namespace soilbin_twin::dem
