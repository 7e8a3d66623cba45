// SPDX-License-Identifier: MIT
#include "soilbin_twin/dem/triangle_mesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace soilbin_twin::dem {

TriangleMesh TriangleMesh::fromTriangles(const std::vector<std::array<Eigen::Vector3d, 3>>& tris,
                                         double tol) {
  if (tris.empty()) throw std::invalid_argument("triangle mesh has no triangles");
  TriangleMesh m;
  // Vertex merging on a grid of cell `tol` (exact duplicates in STL files share coordinates).
  std::map<std::array<int64_t, 3>, int> index;
  const double inv = 1.0 / std::max(tol, 1e-15);
  auto vid = [&](const Eigen::Vector3d& p) {
    std::array<int64_t, 3> k{static_cast<int64_t>(std::llround(p.x() * inv)),
                             static_cast<int64_t>(std::llround(p.y() * inv)),
                             static_cast<int64_t>(std::llround(p.z() * inv))};
    auto it = index.find(k);
    if (it != index.end()) return it->second;
    int id = static_cast<int>(m.vertices_.size());
    m.vertices_.push_back(p);
    index.emplace(k, id);
    return id;
  };
  for (size_t t = 0; t < tris.size(); ++t) {
    for (const auto& p : tris[t])
      if (!p.allFinite()) throw std::invalid_argument("triangle " + std::to_string(t) + " has a non-finite vertex");
    const double area2 = (tris[t][1] - tris[t][0]).cross(tris[t][2] - tris[t][0]).norm();
    if (!(area2 > 0.0)) throw std::invalid_argument("triangle " + std::to_string(t) + " is degenerate (zero area)");
    m.tri_vertex_.push_back({vid(tris[t][0]), vid(tris[t][1]), vid(tris[t][2])});
  }
  std::map<std::pair<int, int>, int> edges;
  m.vertex_tris_.resize(m.vertices_.size());
  for (size_t t = 0; t < m.tri_vertex_.size(); ++t) {
    std::array<int, 3> te{};
    for (int k = 0; k < 3; ++k) {
      int a = m.tri_vertex_[t][k], b = m.tri_vertex_[t][(k + 1) % 3];
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = edges.find(key);
      int e;
      if (it == edges.end()) {
        e = static_cast<int>(m.edge_vertices_.size());
        edges.emplace(key, e);
        m.edge_vertices_.push_back({key.first, key.second});
        m.edge_tris_.emplace_back();
      } else {
        e = it->second;
      }
      te[k] = e;
      m.edge_tris_[e].push_back(static_cast<int>(t));
      m.vertex_tris_[m.tri_vertex_[t][k]].push_back(static_cast<int>(t));
    }
    m.tri_edge_.push_back(te);
  }
  return m;
}

TriangleMesh TriangleMesh::box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::array<Eigen::Vector3d, 8> v;
  for (int i = 0; i < 8; ++i)
    v[i] = Eigen::Vector3d((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<std::array<Eigen::Vector3d, 3>> t;
  for (const auto& q : quads) {
    t.push_back({v[q[0]], v[q[1]], v[q[2]]});
    t.push_back({v[q[0]], v[q[2]], v[q[3]]});
  }
  return fromTriangles(t);
}

TriangleMesh TriangleMesh::readStl(const std::string& path, double scale) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open STL file");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!(scale > 0)) throw std::runtime_error(path + ": STL scale must be > 0");
  std::vector<std::array<Eigen::Vector3d, 3>> tris;
  bool binary = false;
  if (data.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    if (84ull + 50ull * n == data.size()) binary = true;  // size matches the binary layout
  }
  if (binary) {
    uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    for (uint32_t t = 0; t < n; ++t) {
      const char* p = data.data() + 84 + 50ull * t + 12;  // skip the stored normal
      std::array<Eigen::Vector3d, 3> tri;
      for (int k = 0; k < 3; ++k) {
        float f[3];
        std::memcpy(f, p + 12 * k, 12);
        tri[k] = Eigen::Vector3d(f[0], f[1], f[2]) * scale;
      }
      tris.push_back(tri);
    }
  } else {
    std::istringstream s(data);
    std::string word;
    if (!(s >> word) || word != "solid")
      throw std::runtime_error(path + ": neither a binary STL (size does not match the triangle count) "
                               "nor an ASCII STL (does not start with 'solid')");
    std::array<Eigen::Vector3d, 3> tri;
    int k = 0;
    int line_vertex = 0;
    while (s >> word) {
      if (word == "vertex") {
        double x, y, z;
        if (!(s >> x >> y >> z))
          throw std::runtime_error(path + ": malformed 'vertex' line (vertex " + std::to_string(line_vertex) + ")");
        tri[k++] = Eigen::Vector3d(x, y, z) * scale;
        ++line_vertex;
      } else if (word == "endloop") {
        if (k != 3) throw std::runtime_error(path + ": a facet has " + std::to_string(k) + " vertices, expected 3");
        tris.push_back(tri);
        k = 0;
      }
    }
  }
  if (tris.empty()) throw std::runtime_error(path + ": STL file holds no triangles");
  try {
    return fromTriangles(tris, 1e-9 * std::max(1.0, scale));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                       TriangleFeature* f) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) { *f = TriangleFeature::kVertex0; return a; }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) { *f = TriangleFeature::kVertex1; return b; }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    *f = TriangleFeature::kEdge0;
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) { *f = TriangleFeature::kVertex2; return c; }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    *f = TriangleFeature::kEdge2;  // edge c-a
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    *f = TriangleFeature::kEdge1;
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  *f = TriangleFeature::kFace;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace soilbin_twin::dem
