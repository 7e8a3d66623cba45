// SPDX-License-Identifier: MIT
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace soilbin_twin::dem {

/// Rigid triangle surface in its own body frame [m], with shared vertices and edges
/// identified so that a sphere touching an edge or a vertex shared by several triangles is
/// counted once (see Simulation's mesh contact rule).
class TriangleMesh {
 public:
  /// Builds the topology from a triangle soup: vertices closer than `merge_tolerance_m`
  /// are merged. Throws std::invalid_argument for an empty mesh or degenerate triangles.
  static TriangleMesh fromTriangles(const std::vector<std::array<Eigen::Vector3d, 3>>& tris,
                                    double merge_tolerance_m = 1e-9);
  /// Reads an ASCII or binary STL file (units: metres unless `scale` converts, e.g. 1e-3
  /// for millimetres). Throws std::runtime_error naming the file and the problem.
  static TriangleMesh readStl(const std::string& path, double scale = 1.0);
  /// Closed axis-aligned box [lo, hi] as 12 triangles with outward normals.
  static TriangleMesh box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

  int triangleCount() const { return static_cast<int>(tri_vertex_.size()); }
  int vertexCount() const { return static_cast<int>(vertices_.size()); }
  int edgeCount() const { return static_cast<int>(edge_vertices_.size()); }
  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  /// Vertex indices of triangle t (counter-clockwise seen from the outward side).
  const std::array<int, 3>& triangle(int t) const { return tri_vertex_[t]; }
  /// Edge ids of triangle t: edge k joins corners k and (k+1)%3.
  const std::array<int, 3>& triangleEdges(int t) const { return tri_edge_[t]; }
  const std::vector<int>& edgeTriangles(int e) const { return edge_tris_[e]; }
  const std::vector<int>& vertexTriangles(int v) const { return vertex_tris_[v]; }

 private:
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<std::array<int, 3>> tri_vertex_;
  std::vector<std::array<int, 3>> tri_edge_;
  std::vector<std::array<int, 2>> edge_vertices_;
  std::vector<std::vector<int>> edge_tris_;
  std::vector<std::vector<int>> vertex_tris_;
};

/// Feature of a triangle that holds the closest point.
enum class TriangleFeature { kFace, kEdge0, kEdge1, kEdge2, kVertex0, kVertex1, kVertex2 };

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection,
/// 2005, sec. 5.1.5), and the feature (face interior, edge k = corners k..k+1, vertex k)
/// that holds it.
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                       TriangleFeature* feature);

}  // namespace soilbin_twin::dem
