// Marching cubes on a sparse, narrow-band rectilinear grid, with face ambiguities decided by
// the asymptotic decider so that the surface is always a closed, consistently oriented manifold.
#pragma once

#include <Eigen/Core>

#include <array>
#include <functional>
#include <vector>

#include "scene/mesh_types.h"

namespace ph::scene {

// A rectilinear grid placed in K by (R_KG, p_KG): node coordinates along each grid axis (m,
// strictly increasing). Cells may differ in size from one row to the next.
struct PolygonGrid {
  Eigen::Matrix3d R_KG = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_KG = Eigen::Vector3d::Zero();
  std::array<std::vector<double>, 3> axes;
};

// The zero set of `field` (negative inside, 1-Lipschitz in K, m) on `grid`: a closed manifold
// mesh whose triangles face the positive side, provided the surface stays two cells inside the
// grid. Only blocks of cells the Lipschitz bound cannot rule out are sampled. Deterministic.
IndexedMesh Polygonize(const std::function<double(const Eigen::Vector3d&)>& field,
                       const PolygonGrid& grid);

}  // namespace ph::scene
