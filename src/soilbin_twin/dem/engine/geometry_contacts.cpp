// SPDX-License-Identifier: MIT
// Wall (plane) and tool-mesh contacts: mesh poses of the step, the candidate triangles
// of each sphere at a rebuild, each sphere's geometry contacts (face, edge and vertex
// de-duplication, history slots, the contact law) and the mesh forces and torques.
#include "soilbin_twin/dem/engine/engine_state.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace soilbin_twin::dem {

using namespace engine;

// ---------------------------------------------------------------- meshes
void Simulation::Impl::updateMeshes() {
  mesh_disp = 0.0;
  for (auto& me : meshes) {
    if (me.motion) me.kin = me.motion(time);
    me.kin.orientation.normalize();
    const Eigen::Matrix3d R = me.kin.orientation.toRotationMatrix();
    const auto& vs = me.mesh.vertices();
    me.world.resize(vs.size());
    me.lo = Eigen::Vector3d::Constant(1e300);
    me.hi = -me.lo;
    double d2 = 0.0;
    for (size_t k = 0; k < vs.size(); ++k) {
      me.world[k] = R * vs[k] + me.kin.position;
      me.lo = me.lo.cwiseMin(me.world[k]);
      me.hi = me.hi.cwiseMax(me.world[k]);
      if (me.world_at_build.size() == vs.size()) d2 = std::max(d2, (me.world[k] - me.world_at_build[k]).squaredNorm());
      else d2 = 1e300;
    }
    mesh_disp = std::max(mesh_disp, std::sqrt(d2));
  }
}

// Geometry candidates at a rebuild: the mesh triangles within r + skin of each sphere
// (geo_start, geo_tri), the geometry slots of the spheres near any geometry, and the
// meshes' pose at the rebuild (their displacement since then triggers the next).
void Simulation::Impl::findGeometryCandidates() {
  const int N = n();
  const double skin = cfg.neighbor_skin_m;
  geo_start.assign(N + 1, 0);
  auto geoScan = [&](int i, auto&& emit) {
    const Eigen::Vector3d xi = x[i];
    const double cut = r[i] + skin;
    for (size_t mi = 0; mi < meshes.size(); ++mi) {
      const auto& me = meshes[mi];
      if ((xi.array() < me.lo.array() - cut).any() || (xi.array() > me.hi.array() + cut).any()) continue;
      for (int tI = 0; tI < me.mesh.triangleCount(); ++tI) {
        const auto& tv = me.mesh.triangle(tI);
        const Eigen::Vector3d& a = me.world[tv[0]];
        const Eigen::Vector3d& b = me.world[tv[1]];
        const Eigen::Vector3d& c = me.world[tv[2]];
        const Eigen::Vector3d tlo = a.cwiseMin(b).cwiseMin(c), thi = a.cwiseMax(b).cwiseMax(c);
        if ((xi.array() < tlo.array() - cut).any() || (xi.array() > thi.array() + cut).any()) continue;
        TriangleFeature ft;
        const Eigen::Vector3d cp = closestPointOnTriangle(xi, a, b, c, &ft);
        if ((xi - cp).squaredNorm() < cut * cut) emit(me.tri_offset + tI);
      }
    }
  };
  if (!meshes.empty()) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int i = 0; i < N; ++i) {
      int cnt = 0;
      geoScan(i, [&](int) { ++cnt; });
      geo_start[i + 1] = cnt;
    }
    for (int i = 0; i < N; ++i) geo_start[i + 1] += geo_start[i];
    geo_tri.assign(geo_start[N], 0);
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int i = 0; i < N; ++i) {
      int k = geo_start[i];
      geoScan(i, [&](int g) { geo_tri[k++] = g; });
    }
  } else {
    geo_tri.clear();
  }
  assignGeometrySlots();
  for (auto& me : meshes) me.world_at_build = me.world;
}

void Simulation::Impl::resizeGeometryPool(size_t slots) {
  // new vectors, not assign(): their capacity is this size (memoryAccount() counts it)
  std::vector<int64_t>(slots * kGeoSlots, -1).swap(gkey);
  std::vector<double>(slots * kGeoSlots * history_size, 0.0).swap(ghist);
  std::vector<Eigen::Vector3d>(slots, Eigen::Vector3d::Zero()).swap(geo_force);
  std::vector<Eigen::Vector3d>(slots, Eigen::Vector3d::Zero()).swap(geo_torque);
  std::vector<double>(slots, 0.0).swap(geo_rolling);
}

void Simulation::Impl::assignGeometrySlots() {
  const int N = n();
  const double skin = cfg.neighbor_skin_m;
  const bool candidates = geo_start.size() == static_cast<size_t>(N) + 1;
  const bool any_frozen = frozen_count > 0;
  std::vector<int32_t> next(N, 0);
  int32_t slots = 1;  // slot 0: the spheres without one
  for (int i = 0; i < N; ++i) {
    bool near = gkey[static_cast<size_t>(gslot[i]) * kGeoSlots] != -1;  // geometry history (slot 0: none)
    if (!near && !(any_frozen && frozen[i])) {  // a frozen sphere has no geometry contacts (active_region.cpp)
      near = candidates && geo_start[i + 1] > geo_start[i];
      for (size_t p = 0; p < planes.size() && !near; ++p) near = (x[i] - planes[p].p).dot(planes[p].n) < r[i] + skin;
    }
    if (near) next[i] = slots++;
  }
  std::vector<int64_t> old_key;
  std::vector<double> old_hist;
  std::vector<Eigen::Vector3d> old_force, old_torque;
  std::vector<double> old_rolling;
  old_key.swap(gkey); old_hist.swap(ghist); old_force.swap(geo_force); old_torque.swap(geo_torque); old_rolling.swap(geo_rolling);
  resizeGeometryPool(slots);
  const size_t hs = static_cast<size_t>(history_size);
  for (int i = 0; i < N; ++i) {
    const size_t from = static_cast<size_t>(gslot[i]), to = static_cast<size_t>(next[i]);
    if (from == 0 || to == 0) continue;  // a new slot stays empty; a sphere without one had no history
    std::copy_n(&old_key[from * kGeoSlots], kGeoSlots, &gkey[to * kGeoSlots]);
    std::copy_n(&old_hist[from * kGeoSlots * hs], kGeoSlots * hs, &ghist[to * kGeoSlots * hs]);
    geo_force[to] = old_force[from];
    geo_torque[to] = old_torque[from];
    geo_rolling[to] = old_rolling[from];
  }
  gslot.swap(next);
  geo_slots_valid = true;
}

// Geometry (wall and mesh) contacts of sphere i (it has a geometry slot): forces into its
// slot's geo_force/geo_torque/geo_rolling, its contact keys and history, mesh contact
// records. Returns the number of geometry contacts.
int64_t Simulation::Impl::geometryOf(int i, Flag& fl, std::vector<GeoRecord>& rec, GeoScratch& sc) {
  const auto& opt = cfg.model;
  const bool record_planes = geometry_effects;
  GeoCandidate* cand = sc.cand;
  int32_t* covered = sc.covered;
  int64_t* new_key = sc.new_key;
  double* new_hist = sc.new_hist;
  int64_t count = 0;
  if (frozen_count > 0 && frozen[i]) return 0;  // a frozen sphere has no wall or mesh contacts (active_region.cpp)
  const size_t slot = static_cast<size_t>(gslot[i]);  // > 0: only spheres near geometry come here
  Eigen::Vector3d& gf = geo_force[slot];
  Eigen::Vector3d& gt = geo_torque[slot];
  double& gr = geo_rolling[slot];
  gf.setZero();
  gt.setZero();
  gr = 0.0;
  const Eigen::Vector3d xi = x[i];
  const double ri = r[i];
  int nc = 0;
  for (size_t p = 0; p < planes.size(); ++p) {
    const double s = (xi - planes[p].p).dot(planes[p].n);
    if (s < ri && nc < 48) cand[nc++] = GeoCandidate{kPlaneKeyBit | p, xi - s * planes[p].n, -1, static_cast<int>(p), 3, 0, true};
  }
  if (!meshes.empty()) {
    for (int q = geo_start[i]; q < geo_start[i + 1]; ++q) {
      const int gt = geo_tri[q];
      const int mi = tri_mesh[gt], tI = tri_local[gt];
      const auto& me = meshes[mi];
      const auto& tv = me.mesh.triangle(tI);
      TriangleFeature ft;
      const Eigen::Vector3d cp = closestPointOnTriangle(xi, me.world[tv[0]], me.world[tv[1]], me.world[tv[2]], &ft);
      if ((xi - cp).squaredNorm() >= ri * ri || nc >= 48) continue;
      GeoCandidate c{0, cp, mi, tI, 0, tI, true};
      switch (ft) {
        case TriangleFeature::kFace: c.type = 0; c.feature = tI; break;
        case TriangleFeature::kEdge0: c.type = 1; c.feature = me.mesh.triangleEdges(tI)[0]; break;
        case TriangleFeature::kEdge1: c.type = 1; c.feature = me.mesh.triangleEdges(tI)[1]; break;
        case TriangleFeature::kEdge2: c.type = 1; c.feature = me.mesh.triangleEdges(tI)[2]; break;
        case TriangleFeature::kVertex0: c.type = 2; c.feature = tv[0]; break;
        case TriangleFeature::kVertex1: c.type = 2; c.feature = tv[1]; break;
        case TriangleFeature::kVertex2: c.type = 2; c.feature = tv[2]; break;
      }
      c.key = (static_cast<uint64_t>(mi + 1) << 40) | (static_cast<uint64_t>(c.type) << 36) | static_cast<uint64_t>(c.feature);
      cand[nc++] = c;
    }
    // De-duplication across shared edges and vertices: faces always count; an edge
    // counts once and only if no face of a triangle sharing it touches; a vertex counts
    // once and only if no touching face or edge belongs to a triangle around it.
    int ncov = 0;
    for (int a = 0; a < nc; ++a)
      if (cand[a].type == 0 && ncov < 96) covered[ncov++] = meshes[cand[a].mesh].tri_offset + cand[a].tri;
    const int nface_cov = ncov;
    for (int a = 0; a < nc; ++a) {
      if (cand[a].type != 1) continue;
      const auto& me = meshes[cand[a].mesh];
      bool drop = false;
      for (int b = 0; b < a && !drop; ++b) drop = cand[b].keep && cand[b].key == cand[a].key;
      for (int et : me.mesh.edgeTriangles(cand[a].feature))
        for (int q = 0; q < nface_cov && !drop; ++q) drop = covered[q] == me.tri_offset + et;
      cand[a].keep = !drop;
      if (!drop)
        for (int et : me.mesh.edgeTriangles(cand[a].feature))
          if (ncov < 96) covered[ncov++] = me.tri_offset + et;
    }
    for (int a = 0; a < nc; ++a) {
      if (cand[a].type != 2) continue;
      const auto& me = meshes[cand[a].mesh];
      bool drop = false;
      for (int b = 0; b < a && !drop; ++b) drop = cand[b].keep && cand[b].key == cand[a].key;
      for (int vt : me.mesh.vertexTriangles(cand[a].feature))
        for (int q = 0; q < ncov && !drop; ++q) drop = covered[q] == me.tri_offset + vt;
      cand[a].keep = !drop;
    }
  }
  int nk = 0;
  const int64_t* old_key = &gkey[slot * kGeoSlots];
  const double* old_hist = &ghist[slot * kGeoSlots * history_size];
  for (int a = 0; a < nc; ++a) {
    if (!cand[a].keep) continue;
    if (nk >= kGeoSlots) { fl.set(i, kGeoOverflow, nc); break; }
    const GeoCandidate& c = cand[a];
    double* h = &new_hist[nk * history_size];
    histZero(h, history_size);
    for (int s = 0; s < kGeoSlots && old_key[s] != -1; ++s)  // the used slots come first
      if (old_key[s] == static_cast<int64_t>(c.key)) { histCopy(old_hist + s * history_size, h, history_size); break; }
    new_key[nk] = static_cast<int64_t>(c.key);
    ++nk;
    Eigen::Vector3d dvec = xi - c.c;
    const double dist = dvec.norm();
    ContactGeometry g;
    int gmat;
    Eigen::Vector3d vgeo, wgeo;
    if (c.type == 3) {
      g.n = planes[c.tri].n;
      g.delta = ri - (xi - planes[c.tri].p).dot(g.n);
      gmat = planes[c.tri].material;
      vgeo.setZero();
      wgeo.setZero();
    } else {
      const auto& me = meshes[c.mesh];
      if (!(dist > 1e-12 * ri)) { fl.set(i, kOverlap, ri, kPartnerMesh, c.mesh); continue; }
      g.n = dvec / dist;
      g.delta = ri - dist;
      gmat = me.material;
      wgeo = me.kin.angular_velocity;
      vgeo = me.kin.velocity + wgeo.cross(c.c - me.kin.position);
    }
    if (beyondGuard(mat[i] * material_count + gmat, g.delta, ri))
      fl.set(i, kOverlap, g.delta, c.type == 3 ? kPartnerPlane : kPartnerMesh, c.type == 3 ? c.tri : c.mesh);
    const Eigen::Vector3d ai = c.c - xi;
    g.r_star = ri;
    g.m_star = m[i];
    g.geometry = true;
    g.arm_i = armTo(i, c.c, ai.norm());
    g.arm_j = 0.0;
    g.v_rel = v[i] + w[i].cross(ai) - vgeo;
    g.w_rel = w[i] - wgeo;
    ContactResult out;
    const LawConstants& lc = law[mat[i] * material_count + gmat];
    contactForce(lc, tangentialDamping(lc, g.r_star, g.m_star), opt, g, dt, h, out);
    gf += out.force;
    gt += ai.cross(out.force) + out.torque_i;
    gr += out.rolling_i;
    ++count;
    if (c.mesh >= 0 || record_planes)
      rec.push_back(GeoRecord{i, c.mesh, gmat, g.n, c.c, out.force, out.torque_i, g.v_rel, g.delta, ri});
  }
  int64_t* ok = &gkey[slot * kGeoSlots];
  double* oh = &ghist[slot * kGeoSlots * history_size];
  if (nk == 0 && ok[0] == -1) return count;  // no geometry contact before or now: nothing to write
  // The slots are always written as [nk keys, then -1 with zero history]: beyond the old
  // and the new count they already hold -1 and zeros (no stores there: they were up to
  // 8 cache lines per sphere, mostly misses)
  int old_n = 0;
  while (old_n < kGeoSlots && ok[old_n] != -1) ++old_n;
  const int ns = std::max(nk, old_n);
  for (int s = 0; s < ns; ++s) {
    ok[s] = s < nk ? new_key[s] : -1;
    if (s < nk) histCopy(new_hist + s * history_size, oh + s * history_size, history_size);
    else histZero(oh + s * history_size, history_size);
  }
  return count;
}

void Simulation::Impl::reduceMeshForces() {
  for (auto& me : meshes) { me.force.setZero(); me.torque.setZero(); }
  for (const auto& rec : records)
    for (const auto& g : rec) {
      if (g.mesh < 0) continue;
      auto& me = meshes[g.mesh];
      me.force -= g.force;
      me.torque += (g.point - me.kin.position).cross(-g.force) - g.torque_i;
    }
}

}  // namespace soilbin_twin::dem
