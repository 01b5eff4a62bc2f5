// Checks of a triangle mesh's soundness: closed and oriented, no degenerate triangles, no
// self-intersections, its volume, and point-to-surface distances.
#pragma once

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

#include "scene/mesh_types.h"

namespace ph::scene {

// Every undirected edge used by exactly two triangles, once in each direction, and no vertex
// whose triangles form more than one fan. Returns "" or what is wrong.
std::string CheckClosedManifold(const IndexedMesh& mesh);

// The smallest triangle quality 4√3·area / Σ edge² (1 equilateral, 0 degenerate).
double MinTriangleQuality(const IndexedMesh& mesh);

// Pairs of triangles that cross (those sharing an edge are not tested; those sharing one vertex
// are tested away from it). Uses a uniform grid; a few seconds for 10⁵ triangles.
int CountSelfIntersections(const IndexedMesh& mesh);
std::vector<std::pair<int, int>> FindSelfIntersections(const IndexedMesh& mesh);
// The same between two meshes (every pair).
int CountIntersections(const IndexedMesh& a, const IndexedMesh& b);

// Signed volume (m³): positive when the triangles face outward.
double SignedVolume(const IndexedMesh& mesh);

// The closest point of the mesh to p (K, m), the triangle it lies on, and the distance.
struct ClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int triangle = -1;
  double distance = 0.0;
};
ClosestPoint FindClosestPoint(const IndexedMesh& mesh, const Eigen::Vector3d& p);

}  // namespace ph::scene
