// The fingernails of a right hand at the rest pose: thin closed shells on the dorsal skin of
// each distal phalanx, their rim tucked into the skin.
#pragma once

#include <array>
#include <vector>

#include "scene/mesh_types.h"
#include "scene/sdf_body.h"
#include "solver/kinematics.h"

namespace ph::scene {

// The nail of finger 1..5 on the body `sdf` (model `model`, a right arm, rest data `rest`):
// its plate stands height_m above the skin at its centre and its rim lies 0.25 mm (of a 190 mm
// hand) under it. Positions in K, m.
IndexedMesh BuildNail(const solver::ArmModel& model, const solver::ArmData& rest,
                      const BodySdf& sdf, int finger, double height_m);

// Area-weighted unit vertex normals of a closed mesh.
std::vector<Eigen::Vector3d> VertexNormals(const IndexedMesh& mesh);

// Reverses every triangle when the signed volume is negative, so triangles face outward.
void OrientOutward(IndexedMesh* mesh);

}  // namespace ph::scene
