// SPDX-License-Identifier: MIT
// Triangle meshes: STL reading, topology, face/edge/vertex contacts counted once across
// shared features, prescribed motion, force and torque on the body.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>

#include "dem_test_util.h"
#include "soilbin_twin/dem/triangle_mesh.h"

namespace soilbin_twin::dem {
namespace {
using namespace test;

void writeAsciiStl(const std::string& path, const TriangleMesh& m) {
  std::ofstream o(path);
  o << "solid t\n";
  for (int t = 0; t < m.triangleCount(); ++t) {
    o << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const auto& v = m.vertices()[m.triangle(t)[k]];
      o << "   vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    o << "  endloop\n endfacet\n";
  }
  o << "endsolid t\n";
}

void writeBinaryStl(const std::string& path, const TriangleMesh& m) {
  std::ofstream o(path, std::ios::binary);
  char header[80] = {0};
  o.write(header, 80);
  uint32_t n = m.triangleCount();
  o.write(reinterpret_cast<const char*>(&n), 4);
  for (int t = 0; t < m.triangleCount(); ++t) {
    float buf[12] = {0};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) buf[3 + 3 * k + c] = static_cast<float>(m.vertices()[m.triangle(t)[k]][c]);
    o.write(reinterpret_cast<const char*>(buf), 48);
    uint16_t attr = 0;
    o.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

TEST(TriangleMesh, BoxTopology) {
  auto m = TriangleMesh::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0.05, 0.3));
  EXPECT_EQ(m.triangleCount(), 12);
  EXPECT_EQ(m.vertexCount(), 8);
  EXPECT_EQ(m.edgeCount(), 18);  // 12 box edges + 6 face diagonals
  for (int e = 0; e < m.edgeCount(); ++e) EXPECT_EQ(m.edgeTriangles(e).size(), 2u);  // closed
}

TEST(TriangleMesh, StlAsciiAndBinaryRoundTrip) {
  auto m = TriangleMesh::box(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.2, 0.25, 0.6));
  writeAsciiStl("/tmp/dem_test_box_ascii.stl", m);
  writeBinaryStl("/tmp/dem_test_box_binary.stl", m);
  for (const char* p : {"/tmp/dem_test_box_ascii.stl", "/tmp/dem_test_box_binary.stl"}) {
    auto r = TriangleMesh::readStl(p);
    EXPECT_EQ(r.triangleCount(), 12) << p;
    EXPECT_EQ(r.vertexCount(), 8) << p;
    EXPECT_EQ(r.edgeCount(), 18) << p;
  }
  auto mm = TriangleMesh::readStl("/tmp/dem_test_box_ascii.stl", 1e-3);
  EXPECT_NEAR(mm.vertices()[0].norm(), m.vertices()[0].norm() * 1e-3, 1e-9);
}

TEST(TriangleMesh, SharedFixtureTineStl) {
  auto m = TriangleMesh::readStl(std::string(SOILBIN_SOURCE_DIR) + "/test/data/dem/tine_ascii.stl");
  EXPECT_EQ(m.triangleCount(), 12);
  EXPECT_EQ(m.vertexCount(), 8);
}

TEST(TriangleMesh, BadStlRejected) {
  {
    std::ofstream o("/tmp/dem_test_bad.stl");
    o << "this is not an stl";
  }
  EXPECT_THROW(TriangleMesh::readStl("/tmp/dem_test_bad.stl"), std::runtime_error);
  EXPECT_THROW(TriangleMesh::readStl("/tmp/does_not_exist.stl"), std::runtime_error);
  {
    std::ofstream o("/tmp/dem_test_bad2.stl");
    o << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n";
  }
  EXPECT_THROW(TriangleMesh::readStl("/tmp/dem_test_bad2.stl"), std::runtime_error);
}

TEST(TriangleMesh, ClosestPointFeatures) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  TriangleFeature f;
  EXPECT_TRUE(closestPointOnTriangle(Eigen::Vector3d(0.2, 0.2, 1), a, b, c, &f).isApprox(Eigen::Vector3d(0.2, 0.2, 0)));
  EXPECT_EQ(f, TriangleFeature::kFace);
  closestPointOnTriangle(Eigen::Vector3d(-1, -1, 0), a, b, c, &f);
  EXPECT_EQ(f, TriangleFeature::kVertex0);
  closestPointOnTriangle(Eigen::Vector3d(0.5, -1, 0), a, b, c, &f);
  EXPECT_EQ(f, TriangleFeature::kEdge0);
  closestPointOnTriangle(Eigen::Vector3d(1, 1, 0), a, b, c, &f);
  EXPECT_EQ(f, TriangleFeature::kEdge1);
  closestPointOnTriangle(Eigen::Vector3d(-1, 0.5, 0), a, b, c, &f);
  EXPECT_EQ(f, TriangleFeature::kEdge2);
}

// Force on a static sphere pressed by `delta` into a mesh at `p` along -`dir`; one step,
// no gravity, so the force is exactly one hysteretic contact K1 delta if counted once.
Eigen::Vector3d pressForce(const TriangleMesh& mesh, const Eigen::Vector3d& surface_point, const Eigen::Vector3d& dir,
                           double delta, int* contacts) {
  const double r = 0.007;
  Simulation sim(paperTable(2900, bare(0.6), bare(0.6)), noGravity(1e-6));
  const int mi = sim.addMesh(mesh, 1);
  sim.addSphere(surface_point + dir.normalized() * (r - delta), r, 0);
  sim.step();
  *contacts = static_cast<int>(sim.stats().geometry_contacts);
  return -sim.meshForce(mi);  // force on the sphere
}

TEST(MeshContact, FaceEdgeVertexCountedOnce) {
  const auto box = TriangleMesh::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.1, 0.1));
  const double delta = 1e-4, k1 = 5 * 0.007 * 1e7;
  int n = 0;
  // on the diagonal shared by the two triangles of the top face
  Eigen::Vector3d f = pressForce(box, Eigen::Vector3d(0.05, 0.05, 0.1), Eigen::Vector3d::UnitZ(), delta, &n);
  EXPECT_EQ(n, 1);
  EXPECT_NEAR(f.z(), k1 * delta, 1e-6 * k1 * delta);
  // on a box edge (two faces, four triangles)
  const Eigen::Vector3d edge_dir(1, 0, 1);
  f = pressForce(box, Eigen::Vector3d(0.1, 0.05, 0.1), edge_dir, delta, &n);
  EXPECT_EQ(n, 1);
  EXPECT_NEAR(f.norm(), k1 * delta, 1e-6 * k1 * delta);
  EXPECT_NEAR(f.normalized().dot(edge_dir.normalized()), 1.0, 1e-9);
  // on a corner (three faces, up to six triangles)
  const Eigen::Vector3d corner_dir(1, 1, 1);
  f = pressForce(box, Eigen::Vector3d(0.1, 0.1, 0.1), corner_dir, delta, &n);
  EXPECT_EQ(n, 1);
  EXPECT_NEAR(f.norm(), k1 * delta, 1e-6 * k1 * delta);
  EXPECT_NEAR(f.normalized().dot(corner_dir.normalized()), 1.0, 1e-9);
}

TEST(MeshContact, ConcaveCornerCountsBothFaces) {
  // an L-shaped floor + wall: a sphere in the inner corner touches two faces: two contacts
  std::vector<std::array<Eigen::Vector3d, 3>> t;
  const double L = 0.1;
  t.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(L, 0, 0), Eigen::Vector3d(L, L, 0)});
  t.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(L, L, 0), Eigen::Vector3d(0, L, 0)});
  t.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, L, 0), Eigen::Vector3d(0, L, L)});
  t.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, L, L), Eigen::Vector3d(0, 0, L)});
  auto mesh = TriangleMesh::fromTriangles(t);
  const double r = 0.007, delta = 1e-4, k1 = 5 * r * 1e7;
  Simulation sim(paperTable(2900, bare(0.6), bare(0.6)), noGravity(1e-6));
  const int mi = sim.addMesh(mesh, 1);
  sim.addSphere(Eigen::Vector3d(r - delta, 0.05, r - delta), r, 0);
  sim.step();
  EXPECT_EQ(sim.stats().geometry_contacts, 2);
  EXPECT_NEAR(-sim.meshForce(mi).x(), k1 * delta, 1e-6 * k1 * delta);
  EXPECT_NEAR(-sim.meshForce(mi).z(), k1 * delta, 1e-6 * k1 * delta);
}

TEST(MeshContact, MeshAgreesWithPlane) {
  // a sphere dropped on a 2-triangle floor mesh bounces exactly like on a plane
  const auto floor = TriangleMesh::fromTriangles({{Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, -1, 0), Eigen::Vector3d(1, 1, 0)},
                                                  {Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(-1, 1, 0)}});
  SimulationConfig cfg;
  cfg.time_step_s = 5e-6;
  cfg.threads = 1;
  Simulation a(paperTable(), cfg), b(paperTable(), cfg);
  a.addMesh(floor, 1);
  b.addPlane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1);
  for (auto* s : {&a, &b}) s->addSphere(Eigen::Vector3d(0.0, 0.0, 0.03), 0.007, 0, Eigen::Vector3d(0.2, 0.1, 0));
  a.step(20000);
  b.step(20000);
  EXPECT_NEAR((a.positions()[0] - b.positions()[0]).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a.velocities()[0] - b.velocities()[0]).norm(), 0.0, 1e-9);
}

TEST(MeshContact, MovingToolPushesSphereNewtonThirdLaw) {
  const auto tine = TriangleMesh::box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.01, 0.05, 0.1));
  SimulationConfig cfg = noGravity(2e-6);
  Simulation sim(paperTable(), cfg);
  BodyKinematics k;
  k.position = Eigen::Vector3d(-0.02, -0.025, -0.05);
  const int mi = sim.addMesh(tine, 1, k);
  sim.setMeshMotion(mi, [k](double t) {
    BodyKinematics q = k;
    q.velocity = Eigen::Vector3d(0.5, 0, 0);
    q.position = k.position + q.velocity * t;
    return q;
  });
  sim.addSphere(Eigen::Vector3d(0.0, 0.003, 0.01), 0.007, 0);
  const double m = sphereMass(2900, 0.007);
  Eigen::Vector3d impulse_on_tool = Eigen::Vector3d::Zero();
  for (int s = 0; s < 40000; ++s) {
    sim.step();
    impulse_on_tool += sim.meshForce(mi) * 2e-6;
  }
  // the callback runs at the start of each step: the last one saw t = 39999 dt
  EXPECT_NEAR(sim.meshKinematics(mi).position.x(), -0.02 + 0.5 * 39999 * 2e-6, 1e-12);
  EXPECT_GT(sim.velocities()[0].x(), 0.5);  // pushed ahead of the tool
  // impulse on the tool is minus the momentum the sphere gained
  EXPECT_NEAR((impulse_on_tool + m * sim.velocities()[0]).norm(), 0.0, 1e-9);
}

TEST(MeshContact, TorqueAboutBodyOrigin) {
  const auto plate = TriangleMesh::fromTriangles({{Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, -1, 0), Eigen::Vector3d(1, 1, 0)},
                                                  {Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(-1, 1, 0)}});
  Simulation sim(paperTable(2900, bare(0.6), bare(0.6)), noGravity(1e-6));
  const int mi = sim.addMesh(plate, 1);
  sim.addSphere(Eigen::Vector3d(0.3, 0, 0.007 - 1e-4), 0.007, 0);
  sim.step();
  const Eigen::Vector3d F = sim.meshForce(mi);
  EXPECT_LT(F.z(), 0);
  // force at x = 0.3 on the plate: torque = r x F about the origin
  EXPECT_NEAR(sim.meshTorque(mi).y(), -0.3 * F.z(), 1e-9);
}

}  // namespace
}  // namespace soilbin_twin::dem

#include "soilbin_twin/dem/motion_profile.h"

namespace soilbin_twin::dem {
namespace {

TEST(MotionProfile, InterpolatesPositionVelocityAndRotation) {
  const Eigen::Quaterniond q1(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  MotionProfile p({{0.0, Eigen::Vector3d(0, 0, 0)}, {2.0, Eigen::Vector3d(1, 0, 0), q1}, {3.0, Eigen::Vector3d(1, 1, 0), q1}});
  auto k = p.at(1.0);
  EXPECT_NEAR((k.position - Eigen::Vector3d(0.5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((k.velocity - Eigen::Vector3d(0.5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(k.angular_velocity.z(), 0.25, 1e-12);
  EXPECT_NEAR(k.orientation.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ()))), 0.0, 1e-12);
  EXPECT_NEAR((p.at(2.5).velocity - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(p.at(5.0).velocity.norm(), 0.0);
  EXPECT_THROW(MotionProfile({}), std::invalid_argument);
  EXPECT_THROW(MotionProfile({{1.0, Eigen::Vector3d::Zero()}, {1.0, Eigen::Vector3d::Zero()}}), std::invalid_argument);
}

TEST(MotionProfile, DrivesAMeshInTheEngine) {
  Simulation sim(test::paperTable(), test::noGravity(1e-5));
  const auto plate = TriangleMesh::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0.01, 0.01));
  const int mi = sim.addMesh(plate, 1);
  const auto prof = MotionProfile::linear(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, 0, 0), 0.0, 1.0);
  sim.setMeshMotion(mi, [prof](double t) { return prof.at(t); });
  sim.addSphere(Eigen::Vector3d(1, 1, 1), 0.007, 0);
  sim.step(101);
  EXPECT_NEAR(sim.meshKinematics(mi).position.x(), 0.5 * 100 * 1e-5, 1e-12);
}

}  // namespace
}  // namespace soilbin_twin::dem
