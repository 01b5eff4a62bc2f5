// Dual-quaternion and linear blend skinning of a rest mesh.
#include "scene/skinning.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/check.h"
#include "core/error.h"

namespace ph::scene {
namespace {

using raytrace::Vec3;

// A rigid transform within 1e-9 of the identity (rotation entries and translation in m) is
// snapped to it, so the rest pose and the fixed base bone move nothing at all.
bool NearIdentity(const Eigen::Isometry3d& X) {
  return (X.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
         X.translation().cwiseAbs().maxCoeff() < 1e-9;
}

// Sorts a vertex's influences by decreasing weight (ties by bone index, for determinism),
// clears the bone of zero slots and renormalises; returns the number of non-zero slots.
int Canonicalise(std::array<uint8_t, kMaxInfluences>* bones,
                 std::array<float, kMaxInfluences>* weights) {
  std::array<int, kMaxInfluences> order = {0, 1, 2, 3};
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if ((*weights)[a] != (*weights)[b]) return (*weights)[a] > (*weights)[b];
    return (*bones)[a] < (*bones)[b];
  });
  std::array<uint8_t, kMaxInfluences> b;
  std::array<float, kMaxInfluences> w;
  float sum = 0;
  int count = 0;
  for (int i = 0; i < kMaxInfluences; ++i) {
    b[i] = (*bones)[order[i]];
    w[i] = (*weights)[order[i]];
    sum += w[i];
    if (w[i] > 0) ++count;
  }
  for (int i = 0; i < kMaxInfluences; ++i) {
    w[i] /= sum;
    if (w[i] == 0) b[i] = b[0];
  }
  *bones = b;
  *weights = w;
  return count;
}

}  // namespace

Skinner::Skinner(std::vector<Vec3> rest_positions, std::vector<Vec3> rest_normals,
                 SkinWeights weights, SkinningMethod method)
    : rest_positions_(std::move(rest_positions)),
      rest_normals_(std::move(rest_normals)),
      weights_(std::move(weights)),
      method_(method) {
  const std::size_t n = rest_positions_.size();
  if (rest_normals_.size() != n || weights_.bones.size() != n || weights_.weights.size() != n)
    throw Error(
        "Skinner: " + std::to_string(n) + " positions but " + std::to_string(rest_normals_.size()) +
        " normals, " + std::to_string(weights_.bones.size()) + " bone sets and " +
        std::to_string(weights_.weights.size()) + " weight sets; give one of each a vertex");
  count_.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    float sum = 0;
    for (int i = 0; i < kMaxInfluences; ++i) {
      const float w = weights_.weights[v][i];
      if (weights_.bones[v][i] >= kNumBones || !std::isfinite(w) || w < 0)
        throw Error("Skinner: vertex " + std::to_string(v) + " has bone " +
                    std::to_string(weights_.bones[v][i]) + " with weight " + std::to_string(w) +
                    "; bones are 0.." + std::to_string(kNumBones - 1) +
                    " and weights non-negative");
      sum += w;
    }
    if (!(std::abs(sum - 1.0f) < 1e-3f))
      throw Error("Skinner: the weights of vertex " + std::to_string(v) + " sum to " +
                  std::to_string(sum) + ", not 1");
    if (!IsFinite(rest_positions_[v]) || !IsFinite(rest_normals_[v]))
      throw Error("Skinner: vertex " + std::to_string(v) + " has a non-finite position or normal");
    count_[v] = static_cast<uint8_t>(Canonicalise(&weights_.bones[v], &weights_.weights[v]));
  }
}

SkinningFrame Skinner::MakeFrame(const BonePoses& skinning_transforms) const {
  SkinningFrame f;
  for (int b = 0; b < kNumBones; ++b) {
    const Eigen::Isometry3d& X = skinning_transforms[b];
    std::array<float, 12>& a = f.affine[b];
    std::array<float, 12>& r = f.rigid[b];
    if (NearIdentity(X)) {
      f.dq[b] = DualQuaternion{};
      a.fill(0.0f);
      r = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
      continue;
    }
    f.all_identity = false;
    f.dq[b] = DualQuaternion::FromIsometry(X);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        a[4 * i + j] = static_cast<float>(X.linear()(i, j) - (i == j ? 1.0 : 0.0));
        r[4 * i + j] = static_cast<float>(X.linear()(i, j));
      }
      a[4 * i + 3] = r[4 * i + 3] = static_cast<float>(X.translation()[i]);
    }
  }
  for (int a = 0; a < kNumBones; ++a) {
    for (int b = 0; b < kNumBones; ++b)
      f.sign[a][b] = f.dq[a].RotationDot(f.dq[b]) < 0 ? -1.0f : 1.0f;
  }
  return f;
}

void Skinner::ApplyRange(const SkinningFrame& frame, std::size_t begin, std::size_t end,
                         Vec3* positions, Vec3* normals) const {
  PH_CHECK(begin <= end && end <= size());
  if (frame.all_identity) {
    std::copy(rest_positions_.begin() + begin, rest_positions_.begin() + end, positions + begin);
    std::copy(rest_normals_.begin() + begin, rest_normals_.begin() + end, normals + begin);
    return;
  }
  const auto* bones = weights_.bones.data();
  const auto* weights = weights_.weights.data();
  const uint8_t* count = count_.data();
  const bool dual_quaternion = method_ == SkinningMethod::kDualQuaternion;
  for (std::size_t v = begin; v < end; ++v) {
    const Vec3& p = rest_positions_[v];
    const Vec3& n = rest_normals_[v];
    const int b0 = bones[v][0];
    const int c = count[v];
    // Rigid vertices (weight 1 on one bone, most of a hand) take the bone's [R | t] directly.
    if (c == 1) {
      const float* m = frame.rigid[b0].data();
      positions[v] = {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3],
                      m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
                      m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
      normals[v] = {m[0] * n.x + m[1] * n.y + m[2] * n.z, m[4] * n.x + m[5] * n.y + m[6] * n.z,
                    m[8] * n.x + m[9] * n.y + m[10] * n.z};
      continue;
    }
    if (dual_quaternion) {
      // Kavan et al. 2008, Eq. (4): Σ w_i q_i, each q_i on the dominant bone's hemisphere.
      DualQuaternion q;
      q.w = q.x = q.y = q.z = q.dw = q.dx = q.dy = q.dz = 0;
      const float* sign = frame.sign[b0].data();
      for (int i = 0; i < c; ++i) {
        const int b = bones[v][i];
        q.AddScaled(weights[v][i] * sign[b], frame.dq[b]);
      }
      TransformByBlend(q, p, n, &positions[v], &normals[v]);
      continue;
    }
    // Linear blend: A = Σ w_i (R_i − I) and t = Σ w_i t_i; p' = p + A p + t.
    std::array<float, 12> m{};
    for (int i = 0; i < c; ++i) {
      const float w = weights[v][i];
      const float* a = frame.affine[bones[v][i]].data();
      for (int k = 0; k < 12; ++k)
        m[k] += w * a[k];
    }
    positions[v] = {p.x + (m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3]),
                    p.y + (m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7]),
                    p.z + (m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11])};
    // The blended matrix is not a rotation: its normal is renormalised (the inverse transpose
    // is not worth its cost for blends of rotations).
    const Vec3 nn = {n.x + (m[0] * n.x + m[1] * n.y + m[2] * n.z),
                     n.y + (m[4] * n.x + m[5] * n.y + m[6] * n.z),
                     n.z + (m[8] * n.x + m[9] * n.y + m[10] * n.z)};
    const float len2 = raytrace::LengthSquared(nn);
    normals[v] = len2 > 1e-20f ? nn * (1.0f / std::sqrt(len2)) : n;
  }
}

void Skinner::Apply(const BonePoses& skinning_transforms, std::vector<Vec3>* positions,
                    std::vector<Vec3>* normals) const {
  PH_CHECK(positions != nullptr && normals != nullptr);
  positions->resize(size());
  normals->resize(size());
  const SkinningFrame frame = MakeFrame(skinning_transforms);
  ApplyRange(frame, 0, size(), positions->data(), normals->data());
}

}  // namespace ph::scene
