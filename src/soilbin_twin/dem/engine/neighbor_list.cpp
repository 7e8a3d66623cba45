// SPDX-License-Identifier: MIT
// The Verlet neighbour list (half list with a skin, rows sorted by partner): when to
// rebuild, the cell grid, the spatial sort, carrying the contact history over to the new
// list (row merge, or by particle id through a sort), the initial-overlap check; and the
// partition of its rows among the threads.
#include "soilbin_twin/dem/engine/engine_state.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace soilbin_twin::dem {

using namespace engine;

namespace {

template <class T>
void permuteVec(std::vector<T>& v, const std::vector<int>& new_to_old, size_t stride = 1) {
  std::vector<T> out(new_to_old.size() * stride);
  for (size_t i = 0; i < new_to_old.size(); ++i)
    for (size_t s = 0; s < stride; ++s) out[i * stride + s] = v[new_to_old[i] * stride + s];
  v.swap(out);
}

}  // namespace

bool Simulation::Impl::needRebuild() const {
  if (!list_valid || force_rebuild) return true;
  const double d = std::sqrt(max_disp2);
  return 2.0 * d > cfg.neighbor_skin_m || d + mesh_disp > cfg.neighbor_skin_m;
}

// ---------------------------------------------------------------- neighbour list
void Simulation::Impl::collectHistory() {
  pending.clear();
  const size_t M = nb_i.size();
  for (size_t k = 0; k < M; ++k) {
    if (!touched[k]) continue;
    const int i = nb_i[k], j = nb_j[k];
    if (i >= n() || j >= n()) continue;
    pending.push_back(keyedHistory(id[i], id[j], &hist[k * history_size], history_size));
  }
  std::sort(pending.begin(), pending.end());
}

void Simulation::Impl::permute(const std::vector<int>& new_to_old) {
  permuteVec(x, new_to_old); permuteVec(v, new_to_old); permuteVec(w, new_to_old);
  permuteVec(x_build, new_to_old);
  permuteVec(r, new_to_old); permuteVec(m, new_to_old); permuteVec(inv_m, new_to_old);
  permuteVec(inv_i, new_to_old); permuteVec(elem_slot, new_to_old);
  permuteVec(id, new_to_old); permuteVec(mat, new_to_old); permuteVec(body, new_to_old);
  permuteVec(fresh, new_to_old);
  if (!frozen.empty()) { permuteVec(frozen, new_to_old); permuteVec(woke, new_to_old); }
  permuteVec(gslot, new_to_old);  // (the pool stays: a removed sphere's slot is dropped at the next rebuild)
  rebuildIdIndex();
  list_valid = false;
  nb_i.clear(); nb_j.clear(); touched.clear(); hist.clear();
  invalidateCaches();
}

void Simulation::Impl::rebuild() {
  invalidateCaches();
  // Contact history carried to the new list. Between spatial sorts the storage order is
  // unchanged, so a row-by-row merge of the old and the new list (both sorted by j)
  // moves it, in parallel; otherwise (sort due, spheres removed) it goes through the
  // id-keyed table (collectHistory). Both give the same values.
  const bool sort_due = cfg.spatial_sort_interval > 0 && rebuilds % cfg.spatial_sort_interval == 0;
  const bool merge = list_valid && pending.empty() && !sort_due && static_cast<int>(nb_start.size()) == n() + 1 &&
                     touched.size() == nb_j.size() && hist.size() == nb_j.size() * static_cast<size_t>(history_size);
  std::vector<int32_t> old_start, old_j;
  std::vector<double> old_hist;
  std::vector<uint8_t> old_touched;
  if (merge) {
    old_start.swap(nb_start);
    old_j.swap(nb_j);
    old_hist.swap(hist);
    old_touched.swap(touched);
  } else if (list_valid) {
    collectHistory();
  }
  // the active region: who is frozen in the new list (frozen-frozen pairs are not listed)
  if (region.enabled || frozen_count > 0) updateFrozen(merge, old_start, old_j, old_hist, old_touched);
  const int N = n();
  stats.active_spheres = N - frozen_count;
  const double skin = cfg.neighbor_skin_m;
  double rmax = 0.0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int i = 0; i < N; ++i) {
    rmax = std::max(rmax, r[i]);
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
  }
  if (N == 0) { lo.setZero(); hi.setZero(); }
  double h = 2.0 * rmax + skin;
  Eigen::Vector3d ext = hi - lo;
  auto dims = [&](double hh) {
    return Eigen::Vector3i(std::max(1, static_cast<int>(ext.x() / hh) + 1), std::max(1, static_cast<int>(ext.y() / hh) + 1),
                           std::max(1, static_cast<int>(ext.z() / hh) + 1));
  };
  Eigen::Vector3i nc = dims(h);
  while (static_cast<double>(nc.x()) * nc.y() * nc.z() > 4.0 * N + 1000.0) { h *= 1.26; nc = dims(h); }
  const double inv_h = 1.0 / h;
  auto cellOf = [&](const Eigen::Vector3d& p) {
    int cx = std::min(nc.x() - 1, static_cast<int>((p.x() - lo.x()) * inv_h));
    int cy = std::min(nc.y() - 1, static_cast<int>((p.y() - lo.y()) * inv_h));
    int cz = std::min(nc.z() - 1, static_cast<int>((p.z() - lo.z()) * inv_h));
    return (cz * nc.y() + cy) * nc.x() + cx;
  };
  const int ncell = nc.x() * nc.y() * nc.z();
  std::vector<int> cell_start(ncell + 1, 0), cell_list(N), cell(N);
  auto bin = [&]() {
    std::fill(cell_start.begin(), cell_start.end(), 0);
    for (int i = 0; i < N; ++i) { cell[i] = cellOf(x[i]); ++cell_start[cell[i] + 1]; }
    for (int c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
    std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
    for (int i = 0; i < N; ++i) cell_list[fill[cell[i]]++] = i;
  };
  bin();
  if (cfg.spatial_sort_interval > 0 && rebuilds % cfg.spatial_sort_interval == 0 && N > 0) {
    std::vector<int> perm(cell_list);
    bool identity = true;
    for (int i = 0; i < N; ++i) identity = identity && perm[i] == i;
    if (!identity) {
      permute(perm);
      bin();
    }
  }
  // candidate pairs: count, prefix, fill (same loop order both times: deterministic)
  nb_start.assign(N + 1, 0);
  auto scan = [&](int i, auto&& emit) {
    const Eigen::Vector3d xi = x[i];
    const int c = cell[i];
    const int cx = c % nc.x(), cy = (c / nc.x()) % nc.y(), cz = c / (nc.x() * nc.y());
    for (int dz = -1; dz <= 1; ++dz) {
      const int zz = cz + dz;
      if (zz < 0 || zz >= nc.z()) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int yy = cy + dy;
        if (yy < 0 || yy >= nc.y()) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = cx + dx;
          if (xx < 0 || xx >= nc.x()) continue;
          const int cc = (zz * nc.y() + yy) * nc.x() + xx;
          for (int s = cell_start[cc]; s < cell_start[cc + 1]; ++s) {
            const int j = cell_list[s];
            if (j <= i) continue;
            if (body[i] >= 0 && body[i] == body[j]) continue;
            if (!listsPair(i, j)) continue;
            const double cut = r[i] + r[j] + skin;
            if ((xi - x[j]).squaredNorm() < cut * cut) emit(j);
          }
        }
      }
    }
  };
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int i = 0; i < N; ++i) {
    int cnt = 0;
    scan(i, [&](int) { ++cnt; });
    nb_start[i + 1] = cnt;
  }
  for (int i = 0; i < N; ++i) nb_start[i + 1] += nb_start[i];
  const int64_t M = nb_start[N];
  nb_i.assign(M, 0);
  nb_j.assign(M, 0);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int i = 0; i < N; ++i) {
    int k = nb_start[i];
    scan(i, [&](int j) { nb_i[k] = i; nb_j[k] = j; ++k; });
    // sort each row by partner index so the order does not depend on the cell grid
    std::sort(nb_j.begin() + nb_start[i], nb_j.begin() + nb_start[i + 1]);
  }
  hist.assign(M * history_size, 0.0);
  touched.assign(M, 0);
  if (merge) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int i = 0; i < N; ++i) {
      int a = old_start[i];
      const int ae = old_start[i + 1];
      for (int k = nb_start[i]; k < nb_start[i + 1]; ++k) {
        const int j = nb_j[k];
        while (a < ae && old_j[a] < j) ++a;
        if (a < ae && old_j[a] == j && old_touched[a]) {
          histCopy(&old_hist[static_cast<size_t>(a) * history_size], &hist[static_cast<size_t>(k) * history_size], history_size);
          touched[k] = 1;
        }
      }
    }
  }
  if (!pending.empty()) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int64_t k = 0; k < M; ++k) {
      bool flip;
      KeyedHistory q;
      q.key = pairKey(id[nb_i[k]], id[nb_j[k]], flip);
      auto it = std::lower_bound(pending.begin(), pending.end(), q);
      if (it == pending.end() || it->key != q.key) continue;
      unkeyHistory(*it, flip, &hist[k * history_size], history_size);
      touched[k] = 1;
    }
  }
  pending.clear();
  if (!dormant.empty()) restoreDormant();
  // initial-overlap check of newly added spheres
  for (int64_t k = 0; k < M; ++k) {
    const int i = nb_i[k], j = nb_j[k];
    if (!fresh[i] && !fresh[j]) continue;
    const double d = (x[i] - x[j]).norm();
    const double ov = r[i] + r[j] - d;
    if (ov > cfg.initial_overlap_tolerance_m && !touched[k])
      throw std::invalid_argument("initial spheres overlap: particle ids " + std::to_string(id[i]) + " at " + fmtVec(x[i]) +
                                  " and " + std::to_string(id[j]) + " at " + fmtVec(x[j]) + " overlap by " + fmt(ov) +
                                  " m (tolerance " + fmt(cfg.initial_overlap_tolerance_m) + " m)");
  }
  std::fill(fresh.begin(), fresh.end(), 0);
  findGeometryCandidates();
  x_build = x;
  max_disp2 = 0.0;
  mesh_disp = 0.0;
  list_valid = true;
  force_rebuild = false;
  ++rebuilds;
  stats.neighbor_rebuilds = rebuilds;
  stats.list_entries = M;
}

// Row blocks of the threads and the index range [acc_lo, acc_hi) each thread's
// accumulator can receive (its rows and their partners j > i); the integration adds only
// those ranges (the rest is +0, adding it changes nothing). The SIMD path balances the
// blocks by a cost estimate per row (3 + list entries; a frozen row: its entries), a
// function of the neighbour list and the frozen set only (so a run continued from a
// checkpoint splits as the uninterrupted one), and the
// results depend only on the state and the thread count. The scalar path keeps omp for
// schedule(static) with full ranges, unless it runs in the SIMD path's place (row_blocks).
void Simulation::Impl::makePartition(int T) {
  const int N = n();
  if (part_rebuild == rebuilds && part_threads == T && static_cast<int>(part.size()) == T + 1 && part[T] == N) return;
  part_rebuild = rebuilds;
  part_threads = T;
  part.assign(T + 1, 0);
  acc_lo.assign(T, 0);
  acc_hi.assign(T, N);
  if (!row_blocks) {  // not used for rows; the accumulators are full
    part[T] = N;
    return;
  }
  std::vector<int64_t> cum(N + 1, 0);
  // a frozen sphere (active region) is neither integrated nor in wall contact: its row costs
  // only its list entries (its pairs with active spheres)
  const bool any_frozen = frozen_count > 0;
  for (int i = 0; i < N; ++i)
    cum[i + 1] = cum[i] + (any_frozen && frozen[i] ? 0 : 3) + (nb_start[i + 1] - nb_start[i]);
  for (int t = 1; t < T; ++t) {
    const int64_t target = cum[N] * t / T;
    part[t] = static_cast<int>(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
    part[t] = std::max(part[t - 1], std::min(part[t], N));
  }
  part[T] = N;
  for (int t = 0; t < T; ++t) {
    const int b = part[t], e = part[t + 1];
    int hi = e;
    for (int i = b; i < e; ++i)
      if (nb_start[i + 1] > nb_start[i]) hi = std::max(hi, nb_j[nb_start[i + 1] - 1] + 1);  // rows are sorted
    acc_lo[t] = b;
    acc_hi[t] = hi;
  }
}

void Simulation::Impl::usePartition(int T) {
  acc_used = T;
  makePartition(T);
  acc_ptr.resize(T);
  for (int a = 0; a < T; ++a) acc_ptr[a] = acc[a].data();
}

// Rows [part[t], deferredEnd(t)) of block t are covered by an earlier block's
// accumulator too: integrated after the pair phase (integrateDeferred()).
int Simulation::Impl::deferredEnd(int t) const {
  int end = part[t];
  for (int a = 0; a < t; ++a) end = std::max(end, acc_hi[a]);
  return std::min(end, part[t + 1]);
}

}  // namespace soilbin_twin::dem
