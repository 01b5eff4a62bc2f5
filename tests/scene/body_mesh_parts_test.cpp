// Tests of the mesh-building steps on shapes with known answers: marching cubes of a sphere and
// a torus, decimation keeping them closed, and the checks themselves.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene/mesh_check.h"
#include "scene/mesh_decimate.h"
#include "scene/polygonize.h"
#include "scene/sdf_body.h"

namespace ph::scene {
namespace {

PolygonGrid Cube(double half, double cell) {
  PolygonGrid g;
  for (auto& axis : g.axes) {
    for (double x = -half; x <= half + 1e-12; x += cell)
      axis.push_back(x);
  }
  return g;
}

TEST(Polygonize, SphereIsClosedOrientedAndHasTheRightVolume) {
  const double r = 0.01;
  const IndexedMesh m =
      Polygonize([&](const Eigen::Vector3d& p) { return p.norm() - r; }, Cube(0.013, 0.0005));
  EXPECT_EQ(CheckClosedManifold(m), "");
  const double v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(SignedVolume(m), v, 0.01 * v);
  for (const Eigen::Vector3d& p : m.positions)
    EXPECT_NEAR(p.norm(), r, 2e-5);
}

TEST(Polygonize, TwoTouchingSpheresStayManifold) {
  // Spheres 0.1 cell apart: faces with four crossings everywhere along the gap.
  const double r = 0.005;
  auto f = [&](const Eigen::Vector3d& p) {
    return std::min((p - Eigen::Vector3d(r + 2e-5, 0.00011, 0)).norm() - r,
                    (p + Eigen::Vector3d(r + 2e-5, -0.00007, 0)).norm() - r);
  };
  const IndexedMesh m = Polygonize(f, Cube(0.012, 0.0004));
  EXPECT_EQ(CheckClosedManifold(m), "");
  EXPECT_GT(SignedVolume(m), 0);
}

TEST(Decimate, TorusStaysClosedAndCloseToTheSurface) {
  const double big = 0.02, small = 0.006;
  auto f = [&](const Eigen::Vector3d& p) {
    return std::hypot(std::hypot(p.x(), p.y()) - big, p.z()) - small;
  };
  IndexedMesh m = Polygonize(f, Cube(0.03, 0.0005));
  ASSERT_EQ(CheckClosedManifold(m), "");
  const double volume = SignedVolume(m);
  DecimateOptions o;
  o.target_triangles = 3000;
  Decimate(&m, o);
  EXPECT_LE(m.triangles.size(), 3000u);
  EXPECT_GT(m.triangles.size(), 2500u);
  EXPECT_EQ(CheckClosedManifold(m), "");
  EXPECT_EQ(CountSelfIntersections(m), 0);
  EXPECT_NEAR(SignedVolume(m), volume, 0.02 * volume);
  EXPECT_GT(MinTriangleQuality(m), 0.05);
  for (const Eigen::Vector3d& p : m.positions)
    EXPECT_LT(std::abs(f(p)), 1e-4);
}

TEST(MeshCheck, FindsHolesCrossingsAndInversion) {
  IndexedMesh tet;
  tet.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_EQ(CheckClosedManifold(tet), "");
  EXPECT_NEAR(SignedVolume(tet), 1.0 / 6.0, 1e-12);
  IndexedMesh open = tet;
  open.triangles.pop_back();
  EXPECT_NE(CheckClosedManifold(open), "");
  IndexedMesh other = tet;
  for (Eigen::Vector3d& p : other.positions)
    p += Eigen::Vector3d(0.2, 0.2, 0.2);
  EXPECT_GT(CountIntersections(tet, other), 0);
  for (Eigen::Vector3d& p : other.positions)
    p += Eigen::Vector3d(2, 0, 0);
  EXPECT_EQ(CountIntersections(tet, other), 0);
  EXPECT_NEAR(FindClosestPoint(tet, Eigen::Vector3d(1, 1, 1)).distance,
              (Eigen::Vector3d(1, 1, 1) - Eigen::Vector3d(1, 1, 1) / 3).norm(), 1e-12);
}

TEST(SmoothMin, IsExactOutsideTheBlendAndBelowTheMinimumInside) {
  EXPECT_EQ(SmoothMin(1.0, 3.0, 1.0), 1.0);
  EXPECT_EQ(SmoothMin(3.0, 1.0, 1.0), 1.0);
  EXPECT_NEAR(SmoothMin(1.0, 1.0, 1.0), 0.75, 1e-15);
}

}  // namespace
}  // namespace ph::scene
