// SPDX-License-Identifier: MIT
// The active region (simulation.h, ActiveRegion): which spheres are frozen, evaluated at
// each neighbour-list rebuild, and the contact history of the pairs of two frozen spheres,
// which the list leaves out: kept by particle id ("dormant") from the rebuild that freezes
// the second of them to the one that wakes either, so that the tangential spring and the
// cohesion state resume where they stopped.
//
// Why this is physical enough: a frozen sphere lies in a bed at rest far from the tool,
// where the contact forces balance gravity; holding it fixed replaces that balance by a
// rigid support. Its active neighbours still feel it (the pair is evaluated), so the
// boundary of the region is a rigid granular wall, not a free surface. The accuracy test
// (dem_active_region_test, ActiveRegionAccuracy) bounds what this costs in tool force.
#include "soilbin_twin/dem/engine/engine_state.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace soilbin_twin::dem {

using namespace engine;

std::vector<std::string> ActiveRegion::validate(int mesh_count) const {
  std::vector<std::string> e;
  if (!enabled) return e;
  if (follow_mesh < -1 || follow_mesh >= mesh_count)
    e.push_back("active region follow_mesh = " + std::to_string(follow_mesh) + " must be -1 (fixed box) or a mesh index in [0, " +
                std::to_string(mesh_count - 1) + "]");
  if (!box_min_m.allFinite() || !box_max_m.allFinite() || !((box_max_m - box_min_m).array() > 0).all())
    e.push_back("active region box_min_m = " + fmtVec(box_min_m) + ", box_max_m = " + fmtVec(box_max_m) +
                " must be finite with box_max_m > box_min_m in every axis");
  if (!(wake_margin_m >= 0) || !std::isfinite(wake_margin_m))
    e.push_back("active region wake_margin_m = " + fmt(wake_margin_m) + " must be finite and >= 0");
  if (!(refreeze_below_speed_mps >= 0) || !std::isfinite(refreeze_below_speed_mps))
    e.push_back("active region refreeze_below_speed_mps = " + fmt(refreeze_below_speed_mps) + " must be finite and >= 0 (0: never)");
  if (!(wake_neighbor_speed_mps >= 0) || !std::isfinite(wake_neighbor_speed_mps))
    e.push_back("active region wake_neighbor_speed_mps = " + fmt(wake_neighbor_speed_mps) + " must be finite and >= 0 (0: off)");
  return e;
}

void Simulation::Impl::updateFrozen(bool merge, const std::vector<int32_t>& old_start, const std::vector<int32_t>& old_j,
                                    const std::vector<double>& old_hist, const std::vector<uint8_t>& old_touched) {
  const int N = n();
  if (static_cast<int>(frozen.size()) != N) { frozen.resize(N, 0); woke.resize(N, 0); }
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = lo;
  if (region.enabled) {
    const Eigen::Vector3d origin = region.follow_mesh >= 0 ? meshes[region.follow_mesh].kin.position : Eigen::Vector3d::Zero();
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(region.wake_margin_m);
    lo = origin + region.box_min_m - margin;
    hi = origin + region.box_max_m + margin;
  }
  const double vf2 = region.refreeze_below_speed_mps * region.refreeze_below_speed_mps;
  std::vector<uint8_t> next(N, 0);
  for (int i = 0; i < N; ++i) {
    if (!region.enabled || body[i] >= 0) continue;  // clumps (the sensor) are always active
    const bool inside = (x[i].array() >= lo.array()).all() && (x[i].array() <= hi.array()).all();
    if (inside) continue;
    // outside: frozen ones stay frozen; active ones freeze when the region is new, or
    // when slow (a moving sphere frozen would stop dead and lose its momentum)
    next[i] = frozen[i] || region_fresh || (v[i].squaredNorm() < vf2 && r[i] * r[i] * w[i].squaredNorm() < vf2);
  }
  // the moving zone beyond the box: a sphere touching (in the old list) an active sphere
  // faster than wake_neighbor_speed_mps stays or becomes active
  if (region.enabled && region.wake_neighbor_speed_mps > 0 && !region_fresh) {
    const double vw2 = region.wake_neighbor_speed_mps * region.wake_neighbor_speed_mps;
    auto fast = [&](int j) { return !frozen[j] && v[j].squaredNorm() > vw2; };
    std::vector<uint8_t> pushed(N, 0);
    auto visit = [&](int i, int j) {
      if (fast(j)) pushed[i] = 1;
      if (fast(i)) pushed[j] = 1;
    };
    if (merge) {
      for (int i = 0; i < N; ++i)
        for (int a = old_start[i]; a < old_start[i + 1]; ++a)
          if (old_touched[a]) visit(i, old_j[a]);
    } else {
      for (const KeyedHistory& kh : pending) {
        const int i = idx_of_id[kh.key >> 32], j = idx_of_id[kh.key & 0xffffffffu];
        if (i >= 0 && j >= 0) visit(i, j);
      }
    }
    for (int i = 0; i < N; ++i)
      if (pushed[i]) next[i] = 0;
  }
  // the old list's touching pairs that become frozen-frozen: their history goes dormant
  const size_t dormant0 = dormant.size();
  if (merge) {
    for (int i = 0; i < N; ++i) {
      if (!next[i]) continue;
      for (int a = old_start[i]; a < old_start[i + 1]; ++a)
        if (old_touched[a] && next[old_j[a]])
          dormant.push_back(keyedHistory(id[i], id[old_j[a]], &old_hist[static_cast<size_t>(a) * history_size], history_size));
    }
  } else {  // the old list's history is in `pending` (by id)
    for (const KeyedHistory& kh : pending) {
      const int i = idx_of_id[kh.key >> 32], j = idx_of_id[kh.key & 0xffffffffu];
      if (i >= 0 && j >= 0 && next[i] && next[j]) dormant.push_back(kh);
    }
  }
  if (dormant.size() != dormant0) std::sort(dormant.begin(), dormant.end());
  int64_t count = 0;
  for (int i = 0; i < N; ++i) {
    woke[i] = frozen[i] && !next[i];
    if (next[i] && !frozen[i]) {
      v[i].setZero();
      w[i].setZero();
      if (const int32_t s = gslot[i]) { geo_force[s].setZero(); geo_torque[s].setZero(); geo_rolling[s] = 0.0; }
      if (!region_fresh) ++stats.spheres_refrozen;
    }
    stats.spheres_woken += woke[i];
    frozen[i] = next[i];
    count += next[i];
  }
  frozen_count = count;
  region_fresh = false;
}

void Simulation::Impl::restoreDormant() {
  const int64_t M = static_cast<int64_t>(nb_j.size());
  std::vector<uint8_t> used(dormant.size(), 0);
  if (std::find(woke.begin(), woke.end(), 1) != woke.end()) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int64_t k = 0; k < M; ++k) {
      const int i = nb_i[k], j = nb_j[k];
      if (touched[k] || !(woke[i] || woke[j])) continue;
      bool flip;
      KeyedHistory q;
      q.key = pairKey(id[i], id[j], flip);
      auto it = std::lower_bound(dormant.begin(), dormant.end(), q);
      if (it == dormant.end() || it->key != q.key) continue;
      unkeyHistory(*it, flip, &hist[k * history_size], history_size);
      touched[k] = 1;
      used[it - dormant.begin()] = 1;  // (keys are unique: one entry k per element)
    }
  }
  // keep the rest while both spheres exist and are frozen (a woken pair is listed: it was restored above)
  size_t out = 0;
  for (size_t d = 0; d < dormant.size(); ++d) {
    const uint32_t a = static_cast<uint32_t>(dormant[d].key >> 32), b = static_cast<uint32_t>(dormant[d].key & 0xffffffffu);
    const int i = a < idx_of_id.size() ? idx_of_id[a] : -1, j = b < idx_of_id.size() ? idx_of_id[b] : -1;
    if (used[d] || i < 0 || j < 0 || !frozen[i] || !frozen[j]) continue;
    dormant[out++] = dormant[d];
  }
  dormant.resize(out);
}

void Simulation::setActiveRegion(const ActiveRegion& region) {
  auto& I = *impl_;
  const auto e = region.validate(meshCount());
  if (!e.empty()) {
    std::string s;
    for (const auto& x : e) s += (s.empty() ? "" : "; ") + x;
    throw std::invalid_argument("invalid active region: " + s);
  }
  I.region = region;
  I.region_fresh = region.enabled;
  if (I.frozen.empty()) { I.frozen.assign(I.n(), 0); I.woke.assign(I.n(), 0); }
  I.force_rebuild = true;  // the frozen set is evaluated at a rebuild
}

const ActiveRegion& Simulation::activeRegion() const { return impl_->region; }

bool Simulation::isFrozen(int index) const {
  if (index < 0 || index >= sphereCount()) throw std::out_of_range("sphere index " + std::to_string(index));
  return impl_->frozen_count > 0 && impl_->frozen[index] != 0;
}

}  // namespace soilbin_twin::dem
