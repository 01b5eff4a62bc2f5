// Poses a rest mesh by its skin weights and the bones' skinning transforms: dual-quaternion
// skinning (Kavan et al. 2008) or linear blend skinning, in float, allocation-free per frame.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "raytrace/vec.h"
#include "scene/dual_quaternion.h"
#include "scene/skeleton.h"
#include "scene/skin_weights.h"

namespace ph::scene {

enum class SkinningMethod { kDualQuaternion, kLinearBlend };

// The per-frame bone data the vertex loop reads, computed once per frame from the skinning
// transforms (about 5 µs for the 28 bones).
struct SkinningFrame {
  std::array<DualQuaternion, kNumBones> dq;
  // Linear blend: A = R − I (unitless, row-major 3×3) and t (m) of each bone, so that a blend of
  // identities adds exactly zero to the rest position.
  std::array<std::array<float, 12>, kNumBones> affine;
  // [R | t] of each bone (row-major 3×4; t in m), for vertices on one bone only.
  std::array<std::array<float, 12>, kNumBones> rigid;
  // sign[a][b] = −1 when bone b's rotation quaternion is antipodal to bone a's (Kavan et al.
  // §4), else +1; the vertex loop flips every influence against its dominant bone a.
  std::array<std::array<float, kNumBones>, kNumBones> sign;
  // Every transform is the identity (within 1e-9 m and 1e-9 rad): the rest mesh is copied.
  bool all_identity = true;
};

// Poses one rest mesh. Positions in K (m) at the rest pose the weights were computed in;
// normals unit. The skinning transforms are ComputeSkinningTransforms(rest, posed).
class Skinner {
 public:
  // Throws ph::Error when the sizes disagree, a bone index is ≥ kNumBones, a weight is negative
  // or not finite, or a vertex's weights do not sum to 1 within 1e-3 (they are renormalised).
  Skinner(std::vector<raytrace::Vec3> rest_positions, std::vector<raytrace::Vec3> rest_normals,
          SkinWeights weights, SkinningMethod method = SkinningMethod::kDualQuaternion);

  // Fills positions/normals (resized as needed; no allocation once sized). Deterministic. When
  // every transform is the identity within 1e-9 (the rest pose) the output is the rest mesh
  // bit for bit; a bone whose own transform is the identity within 1e-9 moves its rigid vertices
  // by exactly nothing.
  void Apply(const BonePoses& skinning_transforms, std::vector<raytrace::Vec3>* positions,
             std::vector<raytrace::Vec3>* normals) const;

  // The two halves of Apply, for callers that split the vertices across threads: build the
  // frame once, then pose the vertices [begin, end) into arrays already sized to size().
  SkinningFrame MakeFrame(const BonePoses& skinning_transforms) const;
  void ApplyRange(const SkinningFrame& frame, std::size_t begin, std::size_t end,
                  raytrace::Vec3* positions, raytrace::Vec3* normals) const;

  std::size_t size() const { return rest_positions_.size(); }
  SkinningMethod method() const { return method_; }
  const SkinWeights& weights() const { return weights_; }

 private:
  std::vector<raytrace::Vec3> rest_positions_, rest_normals_;
  // Influences sorted by decreasing weight (slot 0 is the dominant bone); count_ is the number
  // of non-zero slots, so rigid vertices take the one-bone path.
  SkinWeights weights_;
  std::vector<uint8_t> count_;
  SkinningMethod method_;
};

}  // namespace ph::scene
