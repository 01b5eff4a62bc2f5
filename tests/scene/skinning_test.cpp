// Tests of skinning: the rest pose returns the rest mesh bit for bit, rigid motions stay rigid,
// dual quaternions keep a twisted limb's volume where linear blending collapses it, the
// antipodality fix, unit normals, and fingertip pads that track the model over random poses.
#include "scene/skinning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "core/error.h"
#include "tests/scene/skin_test_meshes.h"

namespace ph::scene {
namespace {

using raytrace::Vec3;
using testing::AppendTube;
using testing::ModelArmMesh;
using testing::TestMesh;
using testing::ToEigen;

constexpr SkinningMethod kMethods[] = {SkinningMethod::kDualQuaternion,
                                       SkinningMethod::kLinearBlend};

// Uniform in [0, 1) from a Mersenne twister's raw output (the same on every standard library).
double Uniform(std::mt19937* rng) {
  return ((*rng)() + 0.5) / 4294967296.0;
}

solver::JointVector RandomPose(const solver::ArmModel& model, std::mt19937* rng) {
  solver::JointVector q;
  for (int j = 0; j < solver::kNumJoints; ++j)
    q[j] = model.lower()[j] + Uniform(rng) * (model.upper()[j] - model.lower()[j]);
  return q;
}

struct ModelArm {
  explicit ModelArm(solver::Side side)
      : model(solver::ArmModelOptions{}, side),
        rest(ComputeBonePoses(model, RestPose(model))),
        mesh(ModelArmMesh(model)),
        weights(ComputeSkinWeights(mesh.positions, mesh.indices, mesh.bone_hint,
                                   ComputeBoneSegments(model, RestPose(model)))) {}
  BonePoses Transforms(const solver::JointVector& q) const {
    return ComputeSkinningTransforms(rest, ComputeBonePoses(model, q));
  }
  solver::ArmModel model;
  BonePoses rest;
  TestMesh mesh;
  SkinWeights weights;
};

const ModelArm& RightArm() {
  static const ModelArm arm(solver::Side::kRight);
  return arm;
}
const ModelArm& LeftArm() {
  static const ModelArm arm(solver::Side::kLeft);
  return arm;
}

TEST(Skinning, RestPoseReturnsTheRestMeshBitForBit) {
  for (const ModelArm* arm : {&RightArm(), &LeftArm()}) {
    for (SkinningMethod method : kMethods) {
      const Skinner skinner(arm->mesh.positions, arm->mesh.normals, arm->weights, method);
      // The rest transforms recomputed from scratch, as a frame builder would.
      const BonePoses t =
          ComputeSkinningTransforms(arm->rest, ComputeBonePoses(arm->model, RestPose(arm->model)));
      std::vector<Vec3> p, n;
      skinner.Apply(t, &p, &n);
      ASSERT_EQ(p.size(), arm->mesh.positions.size());
      EXPECT_EQ(std::memcmp(p.data(), arm->mesh.positions.data(), p.size() * sizeof(Vec3)), 0);
      EXPECT_EQ(std::memcmp(n.data(), arm->mesh.normals.data(), n.size() * sizeof(Vec3)), 0);
      // A single moved bone leaves every vertex that does not depend on it exactly in place.
      solver::JointVector q = RestPose(arm->model);
      q[14] += 0.5;  // index DIP
      skinner.Apply(arm->Transforms(q), &p, &n);
      for (std::size_t v = 0; v < p.size(); ++v) {
        bool moves = false;
        for (int i = 0; i < kMaxInfluences; ++i)
          moves = moves || (arm->weights.bones[v][i] == 14 && arm->weights.weights[v][i] > 0);
        if (!moves) {
          EXPECT_EQ(p[v].x, arm->mesh.positions[v].x);
          EXPECT_EQ(p[v].y, arm->mesh.positions[v].y);
          EXPECT_EQ(p[v].z, arm->mesh.positions[v].z);
        }
      }
    }
  }
}

TEST(Skinning, RigidMotionOfAllBonesMovesTheMeshRigidly) {
  const ModelArm& arm = RightArm();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -0.8, 0.52).normalized()).matrix();
  X.translation() = Eigen::Vector3d(0.2, -0.1, 0.35);
  BonePoses t;
  t.fill(X);
  for (SkinningMethod method : kMethods) {
    const Skinner skinner(arm.mesh.positions, arm.mesh.normals, arm.weights, method);
    std::vector<Vec3> p, n;
    skinner.Apply(t, &p, &n);
    double max_p = 0, max_n = 0;
    for (std::size_t v = 0; v < p.size(); ++v) {
      max_p = std::max(max_p, (ToEigen(p[v]) - X * ToEigen(arm.mesh.positions[v])).norm());
      max_n = std::max(max_n, (ToEigen(n[v]) - X.linear() * ToEigen(arm.mesh.normals[v])).norm());
    }
    EXPECT_LT(max_p, 2e-6);  // float rounding of metre-sized coordinates
    EXPECT_LT(max_n, 2e-6);
  }
}

TEST(Skinning, VertexWeightedOneFollowsItsBoneAndNormalsStayUnit) {
  for (const ModelArm* arm : {&RightArm(), &LeftArm()}) {
    std::mt19937 rng(7);
    for (SkinningMethod method : kMethods) {
      const Skinner skinner(arm->mesh.positions, arm->mesh.normals, arm->weights, method);
      std::vector<Vec3> p, n;
      for (int trial = 0; trial < 5; ++trial) {
        const BonePoses t = arm->Transforms(RandomPose(arm->model, &rng));
        skinner.Apply(t, &p, &n);
        int rigid = 0;
        for (std::size_t v = 0; v < p.size(); ++v) {
          EXPECT_NEAR(raytrace::Length(n[v]), 1.0f, 1e-5f);
          if (arm->weights.weights[v][0] != 1.0f) continue;
          const int b = arm->weights.bones[v][0];
          ASSERT_LT((ToEigen(p[v]) - t[b] * ToEigen(arm->mesh.positions[v])).norm(), 2e-6);
          ++rigid;
        }
        EXPECT_GT(rigid, 1000);
      }
    }
  }
}

// Area of the polygon of one ring of a tube along x, projected on the y–z plane (m²).
double RingArea(const std::vector<Vec3>& p, std::size_t first, int sides) {
  double a = 0;
  for (int k = 0; k < sides; ++k) {
    const Vec3& u = p[first + k];
    const Vec3& w = p[first + (k + 1) % sides];
    a += 0.5 * (static_cast<double>(u.y) * w.z - static_cast<double>(w.y) * u.z);
  }
  return std::abs(a);
}

TEST(Skinning, DualQuaternionsKeepATwistedCylinderWhereLinearBlendingCollapsesIt) {
  // A cylinder along x (0 to 0.2 m, radius 3 cm) blended from bone 3 to bone 4 along its
  // length; bone 4 twists 90° about the axis.
  TestMesh m;
  AppendTube(
      {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.2, 0, 0)}, Eigen::Vector3d::UnitZ(), 0.005, 32,
      0.0, [](double) { return 0.03; }, [](double) { return 4; }, &m);
  SkinWeights w;
  for (const Vec3& v : m.positions) {
    const float s = std::clamp(v.x / 0.2f, 0.0f, 1.0f);
    w.bones.push_back({4, 3, 3, 3});
    w.weights.push_back({s, 1.0f - s, 0.0f, 0.0f});
  }
  BonePoses t;
  t.fill(Eigen::Isometry3d::Identity());
  t[4].linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).matrix();
  const double rest_area = RingArea(m.positions, 20 * 32, 32);  // the middle ring, x = 0.1
  ASSERT_NEAR(m.positions[20 * 32].x, 0.1f, 1e-6f);
  double loss[2];
  for (int i = 0; i < 2; ++i) {
    const Skinner skinner(m.positions, m.normals, w, kMethods[i]);
    std::vector<Vec3> p, n;
    skinner.Apply(t, &p, &n);
    loss[i] = 1.0 - RingArea(p, 20 * 32, 32) / rest_area;
  }
  // DQS rotates the middle ring by 45° as a whole; LBS averages the two ends: radius × cos 45°.
  EXPECT_LT(std::abs(loss[0]), 1e-4);
  EXPECT_NEAR(loss[1], 0.5, 0.01);
}

TEST(Skinning, AntipodalQuaternionsBlendTheShortWay) {
  // Bones at +100° and −100° about x are 160° apart the short way, through 180°. Without the
  // hemisphere flip the blend would pass through the identity instead.
  SkinWeights w;
  w.bones = {{3, 4, 4, 4}};
  w.weights = {{0.5f, 0.5f, 0.0f, 0.0f}};
  BonePoses t;
  t.fill(Eigen::Isometry3d::Identity());
  t[3].linear() = Eigen::AngleAxisd(100.0 * M_PI / 180, Eigen::Vector3d::UnitX()).matrix();
  t[4].linear() = Eigen::AngleAxisd(-100.0 * M_PI / 180, Eigen::Vector3d::UnitX()).matrix();
  const Skinner skinner({Vec3(0.5f, 0.1f, 0.0f)}, {Vec3(0, 1, 0)}, w);
  std::vector<Vec3> p, n;
  skinner.Apply(t, &p, &n);
  EXPECT_NEAR(p[0].x, 0.5f, 1e-6f);
  EXPECT_NEAR(p[0].y, -0.1f, 1e-6f);
  EXPECT_NEAR(p[0].z, 0.0f, 1e-6f);
  EXPECT_NEAR(n[0].y, -1.0f, 1e-6f);
}

TEST(Skinning, ForearmPronationKeepsTheForearmRound) {
  const ModelArm& arm = RightArm();
  const std::array<BoneSegment, kNumBones> s = ComputeBoneSegments(arm.model, RestPose(arm.model));
  // Pronation to its lower limit: 165° from the rest pose's 80°.
  solver::JointVector q = RestPose(arm.model);
  q[solver::kForearmPronation] = arm.model.lower()[solver::kForearmPronation];
  const BonePoses t = arm.Transforms(q);
  const std::array<BoneSegment, kNumBones> posed = ComputeBoneSegments(arm.model, q);
  const Eigen::Vector3d a0 = s[4].head, a1 = s[4].tail;
  const Eigen::Vector3d b0 = posed[4].head, b1 = posed[4].tail;
  double ratio_min[2] = {1e9, 1e9}, ratio_max[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const Skinner skinner(arm.mesh.positions, arm.mesh.normals, arm.weights, kMethods[i]);
    std::vector<Vec3> p, n;
    skinner.Apply(t, &p, &n);
    for (std::size_t v = 0; v < p.size(); ++v) {
      const Eigen::Vector3d x = ToEigen(arm.mesh.positions[v]);
      const double u = (x - a0).dot(a1 - a0) / (a1 - a0).squaredNorm();
      if (arm.mesh.bone_hint[v] != 4 || u < 0.3 || u > 0.8) continue;
      auto radial = [](const Eigen::Vector3d& y, const Eigen::Vector3d& h,
                       const Eigen::Vector3d& e) {
        const Eigen::Vector3d d = (e - h).normalized();
        return (y - h - (y - h).dot(d) * d).norm();
      };
      const double ratio = radial(ToEigen(p[v]), b0, b1) / radial(x, a0, a1);
      ratio_min[i] = std::min(ratio_min[i], ratio);
      ratio_max[i] = std::max(ratio_max[i], ratio);
    }
  }
  EXPECT_GT(ratio_min[0], 0.99);
  EXPECT_LT(ratio_max[0], 1.01);
  EXPECT_LT(ratio_min[1], 0.5);  // linear blending wrings the forearm
}

TEST(Skinning, FingertipPadsTrackTheModelOverRandomPoses) {
  for (const ModelArm* arm : {&RightArm(), &LeftArm()}) {
    const Skinner skinner(arm->mesh.positions, arm->mesh.normals, arm->weights);
    const std::array<BoneSegment, kNumBones> s =
        ComputeBoneSegments(arm->model, RestPose(arm->model));
    std::mt19937 rng(arm->model.side() == solver::Side::kLeft ? 11 : 12);
    std::vector<Vec3> p, n;
    solver::ArmData data;
    double worst = 0;
    // 60 poses an arm here; the real meshes' test (skin_body_mesh_test) runs 200.
    for (int trial = 0; trial < 60; ++trial) {
      const solver::JointVector q = RandomPose(arm->model, &rng);
      skinner.Apply(arm->Transforms(q), &p, &n);
      solver::ForwardKinematics(arm->model, q, &data);
      for (int f = 0; f < solver::kNumFingers; ++f) {
        double best = 1e9;
        for (std::size_t v = 0; v < p.size(); ++v) {
          if (DigitOfBone(SkinBoneOfHint(arm->mesh.bone_hint[v], s)) != f + 1) continue;
          best = std::min(best, (ToEigen(p[v]) - data.p_KP[f]).norm());
        }
        worst = std::max(worst, best);
      }
    }
    EXPECT_LT(worst, 1e-3);
  }
}

TEST(Skinning, RangesSplitAcrossThreadsGiveTheSameBytes) {
  const ModelArm& arm = RightArm();
  std::mt19937 rng(3);
  const BonePoses t = arm.Transforms(RandomPose(arm.model, &rng));
  for (SkinningMethod method : kMethods) {
    const Skinner skinner(arm.mesh.positions, arm.mesh.normals, arm.weights, method);
    std::vector<Vec3> p, n;
    skinner.Apply(t, &p, &n);
    std::vector<Vec3> p2(skinner.size()), n2(skinner.size());
    const SkinningFrame frame = skinner.MakeFrame(t);
    const std::size_t half = skinner.size() / 2;
    std::thread other(
        [&] { skinner.ApplyRange(frame, half, skinner.size(), p2.data(), n2.data()); });
    skinner.ApplyRange(frame, 0, half, p2.data(), n2.data());
    other.join();
    EXPECT_EQ(std::memcmp(p.data(), p2.data(), p.size() * sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(n.data(), n2.data(), n.size() * sizeof(Vec3)), 0);
  }
}

TEST(Skinning, BadInputThrows) {
  SkinWeights w;
  w.bones = {{3, 4, 4, 4}};
  w.weights = {{0.5f, 0.25f, 0.0f, 0.0f}};
  EXPECT_THROW(Skinner({Vec3(0, 0, 0)}, {Vec3(0, 1, 0)}, w), Error);
  w.weights = {{0.5f, 0.5f, 0.0f, 0.0f}};
  EXPECT_THROW(Skinner({Vec3(0, 0, 0)}, {}, w), Error);
  w.bones = {{3, kNumBones, 4, 4}};
  EXPECT_THROW(Skinner({Vec3(0, 0, 0)}, {Vec3(0, 1, 0)}, w), Error);
  w.bones = {{3, 4, 4, 4}};
  w.weights = {{1.5f, -0.5f, 0.0f, 0.0f}};
  EXPECT_THROW(Skinner({Vec3(0, 0, 0)}, {Vec3(0, 1, 0)}, w), Error);
}

}  // namespace
}  // namespace ph::scene
