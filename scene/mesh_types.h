// The indexed triangle mesh the mesh-building steps pass between them (double precision).
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace ph::scene {

// Positions in K (m); triangles counter-clockwise seen from outside.
struct IndexedMesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<uint32_t, 3>> triangles;
};

}  // namespace ph::scene
