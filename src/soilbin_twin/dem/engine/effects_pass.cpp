// SPDX-License-Identifier: MIT
// Contact effects (effects/contact_effect.h): the batch of the step's touching contacts,
// the effects' forces, applied at the contact points.
#include "soilbin_twin/dem/engine/engine_state.h"

namespace soilbin_twin::dem {

using namespace engine;

void Simulation::Impl::applyEffects() {
  // Batch of every touching contact: pair entries first (entry order), then geometry
  // records (particle order).
  std::vector<int64_t> entries;
  for (int64_t k = 0; k < static_cast<int64_t>(touched.size()); ++k)
    if (touched[k]) entries.push_back(k);
  std::vector<const GeoRecord*> geo;
  for (const auto& rec : records)
    for (const auto& g : rec) geo.push_back(&g);
  const size_t B = entries.size() + geo.size();
  std::vector<int32_t> part(B), mi(B), mj(B);
  std::vector<uint8_t> isg(B);
  std::vector<Eigen::Vector3d> nrm(B), pt(B), vr(B), add(B, Eigen::Vector3d::Zero());
  std::vector<double> ov(B), rst(B);
  for (size_t c = 0; c < entries.size(); ++c) {
    const int64_t k = entries[c];
    const int i = nb_i[k], j = nb_j[k];
    const Eigen::Vector3d d = x[i] - x[j];
    const double dist = d.norm();
    part[c] = i; mi[c] = mat[i]; mj[c] = mat[j]; isg[c] = 0;
    nrm[c] = d / dist;
    ov[c] = r[i] + r[j] - dist;
    rst[c] = r[i] * r[j] / (r[i] + r[j]);
    const Eigen::Vector3d ai = -(r[i] - 0.5 * ov[c]) * nrm[c], aj = (r[j] - 0.5 * ov[c]) * nrm[c];
    pt[c] = x[i] + ai;
    vr[c] = v[i] + w[i].cross(ai) - v[j] - w[j].cross(aj);
  }
  for (size_t q = 0; q < geo.size(); ++q) {
    const size_t c = entries.size() + q;
    const GeoRecord& g = *geo[q];
    part[c] = g.particle; mi[c] = mat[g.particle]; mj[c] = g.material_j; isg[c] = 1;
    nrm[c] = g.n; ov[c] = g.overlap; rst[c] = g.r_star; pt[c] = g.point; vr[c] = g.v_rel;
  }
  ContactBatch b;
  b.size = B;
  b.particle = part.data(); b.material_i = mi.data(); b.material_j = mj.data(); b.geometry = isg.data();
  b.normal = nrm.data(); b.overlap = ov.data(); b.r_star = rst.data(); b.point = pt.data(); b.v_rel = vr.data();
  for (const auto& e : effects) e->accumulate(b, add.data());
  for (size_t c = 0; c < entries.size(); ++c) {
    const int64_t k = entries[c];
    const int i = nb_i[k], j = nb_j[k];
    Acc* A = acc[0].data();
    A[i].f += add[c];
    A[i].t += (pt[c] - x[i]).cross(add[c]);
    A[j].f -= add[c];
    A[j].t -= (pt[c] - x[j]).cross(add[c]);
  }
  for (size_t q = 0; q < geo.size(); ++q) {
    const size_t c = entries.size() + q;
    GeoRecord& g = const_cast<GeoRecord&>(*geo[q]);
    geo_force[g.particle] += add[c];
    geo_torque[g.particle] += (g.point - x[g.particle]).cross(add[c]);
    g.force += add[c];
  }
}

}  // namespace soilbin_twin::dem
