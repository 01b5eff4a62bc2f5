// The shirt sleeve of a right arm at the rest pose: a closed cloth shell from a rounded cap at
// the shoulder down the upper arm, round the elbow and along the forearm, gathered into a cuff.
#pragma once

#include <vector>

#include "scene/mesh_types.h"
#include "solver/kinematics.h"

namespace ph::scene {

struct SleeveShape {
  double end_from_elbow_m = 0.128;  // cuff edge along the forearm axis from the elbow
  double thickness_m = 0.002;
  double cuff_height_m = 0.035;
  double cuff_thickness_m = 0.005;
  double fold_m = 0.0035;  // amplitude of the cloth's folds (both surfaces move together)
  // The inner surface's half-axes along the forearm's Y and Z (bone 4 at rest) at the cuff,
  // large enough for the skin inside with clearance; the sleeve widens toward the shoulder.
  double forearm_half_y_m = 0.05;
  double forearm_half_z_m = 0.045;
};

struct SleeveMesh {
  IndexedMesh mesh;
  std::vector<int> bone_hint;
};

// Throws ph::Error when the shape cannot be built (cuff inside the elbow bend).
SleeveMesh BuildSleeve(const solver::ArmModel& model, const solver::ArmData& rest,
                       const SleeveShape& shape);

}  // namespace ph::scene
