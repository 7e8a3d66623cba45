// SPDX-License-Identifier: MIT
// Checkpoints: the bed's state (spheres, clumps, planes, contact history and the neighbour
// list) in a versioned binary file, written and read back bit for bit.
#include "soilbin_twin/dem/engine/engine_state.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

namespace soilbin_twin::dem {

using namespace engine;

namespace {

template <class T>
void put(std::ostream& o, const T& v) { o.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
template <class T>
void putVec(std::ostream& o, const std::vector<T>& v) {
  uint64_t n = v.size();
  put(o, n);
  if (n) o.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * n);
}
template <class T>
void get(std::istream& i, T& v) { i.read(reinterpret_cast<char*>(&v), sizeof(T)); }
template <class T>
void getVec(std::istream& i, std::vector<T>& v) {
  uint64_t n = 0;
  get(i, n);
  if (n > (1ull << 34)) throw std::runtime_error("corrupt checkpoint (array size)");
  v.resize(n);
  if (n) i.read(reinterpret_cast<char*>(v.data()), sizeof(T) * n);
}

}  // namespace

void Simulation::saveCheckpoint(const std::string& path, uint64_t key) const {
  const auto& I = *impl_;
  if (!I.meshes.empty()) throw std::runtime_error("saveCheckpoint: tool meshes are present; checkpoints hold beds (spheres, clumps, walls) only");
  if (I.region.enabled || I.frozen_count > 0)
    throw std::runtime_error("saveCheckpoint: an active region is set (" + std::to_string(I.frozen_count) +
                             " spheres frozen); checkpoints do not hold it: disable it and step once first");
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  if (!o) throw std::runtime_error(path + ": cannot write checkpoint");
  o.write("SBDEMCKP", 8);
  put(o, kCheckpointVersion);
  put(o, key);
  const int32_t history_size = I.history_size;
  put(o, history_size);
  put(o, I.time); put(o, I.steps); put(o, I.next_id); put(o, I.rebuilds); put(o, I.max_disp2);
  uint8_t lv = I.list_valid ? 1 : 0;
  put(o, lv);
  putVec(o, I.x); putVec(o, I.v); putVec(o, I.w); putVec(o, I.x_build); putVec(o, I.r); putVec(o, I.m);
  putVec(o, I.inv_m); putVec(o, I.inv_i); putVec(o, I.id); putVec(o, I.mat); putVec(o, I.body); putVec(o, I.fresh);
  {  // the geometry slots per sphere, kGeoSlots keys and histories each (the pool unpacked)
    const size_t N = I.x.size(), hs = static_cast<size_t>(I.history_size);
    std::vector<int64_t> key(N * kGeoSlots, -1);
    std::vector<double> hist(N * kGeoSlots * hs, 0.0);
    for (size_t i = 0; i < N; ++i) {
      const size_t s = static_cast<size_t>(I.gslot[i]);
      if (s == 0) continue;
      std::copy_n(&I.gkey[s * kGeoSlots], kGeoSlots, &key[i * kGeoSlots]);
      std::copy_n(&I.ghist[s * kGeoSlots * hs], kGeoSlots * hs, &hist[i * kGeoSlots * hs]);
    }
    putVec(o, key); putVec(o, hist);
  }
  uint64_t nc = I.clumps.size();
  put(o, nc);
  for (const auto& c : I.clumps) {
    put(o, c.x); put(o, c.v); put(o, c.w);
    Eigen::Vector4d q = c.q.coeffs();
    put(o, q); put(o, c.mass); put(o, c.inertia); put(o, c.material);
    putVec(o, c.element_ids); putVec(o, c.offsets);
  }
  uint64_t np = I.planes.size();
  put(o, np);
  for (const auto& p : I.planes) { put(o, p.p); put(o, p.n); put(o, p.material); }
  putVec(o, I.nb_i); putVec(o, I.nb_j); putVec(o, I.nb_start); putVec(o, I.hist); putVec(o, I.touched);
  putVec(o, I.pending);
  o.write("SBDEMEND", 8);
  if (!o) throw std::runtime_error(path + ": write failed");
}

void Simulation::loadCheckpoint(const std::string& path, uint64_t key) {
  auto& I = *impl_;
  if (I.n() != 0 || !I.planes.empty() || !I.meshes.empty()) throw std::runtime_error("loadCheckpoint: the engine must be empty");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open checkpoint");
  char magic[8];
  in.read(magic, 8);
  if (!in || std::memcmp(magic, "SBDEMCKP", 8) != 0) throw std::runtime_error(path + ": not a soilbin DEM checkpoint");
  uint32_t ver = 0;
  get(in, ver);
  if (ver != kCheckpointVersion)
    throw std::runtime_error(path + ": checkpoint version " + std::to_string(ver) + ", this build reads version " + std::to_string(kCheckpointVersion));
  uint64_t k = 0;
  get(in, k);
  if (k != key) {
    std::ostringstream s;
    s << std::hex << path << ": checkpoint made by configuration key " << k << ", expected " << key;
    throw std::runtime_error(s.str());
  }
  int32_t history_size = 0;
  get(in, history_size);
  if (history_size != I.history_size) throw std::runtime_error(path + ": checkpoint history layout (" + std::to_string(history_size) + " values per contact) does not match the contact model (" + std::to_string(I.history_size) + ")");
  get(in, I.time); get(in, I.steps); get(in, I.next_id); get(in, I.rebuilds); get(in, I.max_disp2);
  uint8_t lv = 0;
  get(in, lv);
  getVec(in, I.x); getVec(in, I.v); getVec(in, I.w); getVec(in, I.x_build); getVec(in, I.r); getVec(in, I.m);
  getVec(in, I.inv_m); getVec(in, I.inv_i); getVec(in, I.id); getVec(in, I.mat); getVec(in, I.body); getVec(in, I.fresh);
  std::vector<int64_t> gkey;  // the geometry slots per sphere (packed into the pool below)
  std::vector<double> ghist;
  getVec(in, gkey); getVec(in, ghist);
  for (int mi : I.mat)
    if (mi < 0 || mi >= I.materials.size()) throw std::runtime_error(path + ": checkpoint refers to material " + std::to_string(mi) + " not in the table");
  uint64_t nc = 0;
  get(in, nc);
  I.clumps.resize(nc);
  for (auto& c : I.clumps) {
    get(in, c.x); get(in, c.v); get(in, c.w);
    Eigen::Vector4d q;
    get(in, q);
    c.q.coeffs() = q;
    get(in, c.mass); get(in, c.inertia); get(in, c.material);
    getVec(in, c.element_ids); getVec(in, c.offsets);
  }
  uint64_t np = 0;
  get(in, np);
  I.planes.resize(np);
  for (auto& p : I.planes) { get(in, p.p); get(in, p.n); get(in, p.material); }
  getVec(in, I.nb_i); getVec(in, I.nb_j); getVec(in, I.nb_start); getVec(in, I.hist); getVec(in, I.touched);
  getVec(in, I.pending);
  in.read(magic, 8);
  if (!in || std::memcmp(magic, "SBDEMEND", 8) != 0) throw std::runtime_error(path + ": checkpoint truncated or corrupt");
  const size_t N = I.x.size();
  const size_t hs = static_cast<size_t>(I.history_size);
  if (I.v.size() != N || I.r.size() != N || I.id.size() != N || gkey.size() != N * kGeoSlots || ghist.size() != N * kGeoSlots * hs)
    throw std::runtime_error(path + ": checkpoint arrays have inconsistent sizes");
  // a pool slot for each sphere with geometry history (the next pair pass or rebuild
  // gives the spheres near geometry theirs)
  I.gslot.assign(N, 0);
  int32_t slots = 1;
  for (size_t i = 0; i < N; ++i)
    if (gkey[i * kGeoSlots] != -1) I.gslot[i] = slots++;
  I.resizeGeometryPool(slots);
  for (size_t i = 0; i < N; ++i) {
    const size_t s = static_cast<size_t>(I.gslot[i]);
    if (s == 0) continue;
    std::copy_n(&gkey[i * kGeoSlots], kGeoSlots, &I.gkey[s * kGeoSlots]);
    std::copy_n(&ghist[i * kGeoSlots * hs], kGeoSlots * hs, &I.ghist[s * kGeoSlots * hs]);
  }
  I.elem_slot.assign(N, -1);
  I.rebuildIdIndex();  // (and the clump elements' slots)
  if (!I.frozen.empty()) { I.frozen.assign(N, 0); I.woke.assign(N, 0); }  // (a region set before: evaluated at the next rebuild)
  I.list_valid = lv != 0;
  if (I.list_valid) {
    const int64_t M = static_cast<int64_t>(I.nb_i.size());
    I.geo_start.assign(N + 1, 0);
    I.geo_tri.clear();
    I.stats.list_entries = M;
  }
  I.force_rebuild = !I.list_valid;
  I.prepared = false;
  I.invalidateCaches();
}

}  // namespace soilbin_twin::dem
