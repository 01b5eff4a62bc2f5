// Tests of the arm meshes: closed, unfolded, outward; pads on the surface; mirror images;
// nails on the dorsal side; the sleeve clear of the skin.
#include "scene/body_mesh.h"

#include <gtest/gtest.h>

#include <map>

#include "core/error.h"
#include "scene/mesh_check.h"
#include "scene/skeleton.h"
#include "solver/kinematics.h"

namespace ph::scene {
namespace {

IndexedMesh ToIndexed(const BodyMesh& b) {
  IndexedMesh m;
  for (const raytrace::Vec3& p : b.positions)
    m.positions.emplace_back(p.x, p.y, p.z);
  for (size_t i = 0; i < b.indices.size(); i += 3)
    m.triangles.push_back({b.indices[i], b.indices[i + 1], b.indices[i + 2]});
  return m;
}

Eigen::Vector3d V(const raytrace::Vec3& v) {
  return {v.x, v.y, v.z};
}

struct Built {
  solver::ArmModel model;
  ArmMeshes meshes;
};

// Built once per (hand length, side): building takes about a second.
const Built& Get(double hand_length_mm, solver::Side side) {
  static std::map<std::pair<double, int>, Built> cache;
  const auto key = std::make_pair(hand_length_mm, static_cast<int>(side));
  auto it = cache.find(key);
  if (it == cache.end()) {
    solver::ArmModelOptions o;
    o.hand_length_mm = hand_length_mm;
    solver::ArmModel model(o, side);
    ArmMeshes meshes = BuildArmMeshes(model);
    it = cache.emplace(key, Built{model, std::move(meshes)}).first;
  }
  return it->second;
}

void ExpectSound(const BodyMesh& b, const char* what) {
  SCOPED_TRACE(what);
  const IndexedMesh m = ToIndexed(b);
  ASSERT_EQ(b.normals.size(), b.positions.size());
  ASSERT_EQ(b.bone_hint.size(), b.positions.size());
  EXPECT_EQ(CheckClosedManifold(m), "");
  EXPECT_GT(SignedVolume(m), 0.0);
  EXPECT_GT(MinTriangleQuality(m), 1e-3);
  for (size_t i = 0; i < b.normals.size(); ++i) {
    EXPECT_NEAR(V(b.normals[i]).norm(), 1.0, 1e-5);
    EXPECT_LT(b.bone_hint[i], kNumBones);
  }
}

TEST(BodyMesh, RightArmMeshesAreClosedOutwardAndUnfolded) {
  const Built& b = Get(190, solver::Side::kRight);
  ExpectSound(b.meshes.skin, "skin");
  ExpectSound(b.meshes.sleeve, "sleeve");
  for (const BodyMesh& n : b.meshes.nails)
    ExpectSound(n, "nail");
  EXPECT_GE(b.meshes.skin.indices.size() / 3, 30000u);
  EXPECT_LE(b.meshes.skin.indices.size() / 3, 40000u);
}

TEST(BodyMesh, SkinAndSleeveDoNotIntersectThemselvesOrEachOther) {
  const Built& b = Get(190, solver::Side::kRight);
  const IndexedMesh skin = ToIndexed(b.meshes.skin), sleeve = ToIndexed(b.meshes.sleeve);
  for (const auto& [f, g] : FindSelfIntersections(skin)) {
    const Eigen::Vector3d c = skin.positions[skin.triangles[f][0]];
    ADD_FAILURE() << "skin triangles " << f << " and " << g << " cross near (" << c.transpose()
                  << ")";
  }
  EXPECT_EQ(CountSelfIntersections(sleeve), 0);
  EXPECT_EQ(CountIntersections(skin, sleeve), 0);
  for (const BodyMesh& n : b.meshes.nails)
    EXPECT_EQ(CountSelfIntersections(ToIndexed(n)), 0);
}

// Pads on the surface within 0.3 mm, facing palmar, for both sides and three hand sizes (and
// the small and large hands closed and free of crossings too).
TEST(BodyMesh, FingertipPadsLieOnThePalmarSurface) {
  for (double hl : {160.0, 190.0, 220.0}) {
    for (solver::Side side : {solver::Side::kRight, solver::Side::kLeft}) {
      const Built& b = Get(hl, side);
      solver::ArmData data;
      solver::ForwardKinematics(b.model, RestPose(b.model), &data);
      const IndexedMesh skin = ToIndexed(b.meshes.skin);
      if (side == solver::Side::kRight) {
        EXPECT_EQ(CheckClosedManifold(skin), "") << "hand " << hl;
        EXPECT_EQ(CountSelfIntersections(skin), 0) << "hand " << hl;
        EXPECT_EQ(CountIntersections(skin, ToIndexed(b.meshes.sleeve)), 0) << "hand " << hl;
      }
      for (int f = 1; f <= 5; ++f) {
        SCOPED_TRACE(testing::Message() << "hand " << hl << " finger " << f);
        const ClosestPoint c = FindClosestPoint(skin, data.p_KP[f - 1]);
        EXPECT_LT(c.distance, 0.3e-3);
        const auto& t = skin.triangles[c.triangle];
        const Eigen::Vector3d n = (skin.positions[t[1]] - skin.positions[t[0]])
                                      .cross(skin.positions[t[2]] - skin.positions[t[0]])
                                      .normalized();
        const int distal = solver::FingerFirstJoint(f) + 3;
        const Eigen::Vector3d palmar = -data.R_KJ[distal].col(2);
        EXPECT_GT(n.dot(palmar), 0.9);
      }
    }
  }
}

TEST(BodyMesh, LeftIsTheMirrorImageOfTheRight) {
  const Built& r = Get(190, solver::Side::kRight);
  const Built& l = Get(190, solver::Side::kLeft);
  const double c = r.model.options().placement.centre_x_m;
  auto check = [&](const BodyMesh& a, const BodyMesh& b) {
    ASSERT_EQ(a.positions.size(), b.positions.size());
    ASSERT_EQ(a.indices.size(), b.indices.size());
    for (size_t i = 0; i < a.positions.size(); ++i) {
      EXPECT_NEAR(b.positions[i].x, 2 * c - a.positions[i].x, 1e-6);
      EXPECT_EQ(b.positions[i].y, a.positions[i].y);
      EXPECT_EQ(b.positions[i].z, a.positions[i].z);
      EXPECT_NEAR(b.normals[i].x, -a.normals[i].x, 1e-6);
      EXPECT_EQ(b.bone_hint[i], a.bone_hint[i]);
    }
    for (size_t i = 0; i < a.indices.size(); i += 3) {
      EXPECT_EQ(b.indices[i], a.indices[i]);
      EXPECT_EQ(b.indices[i + 1], a.indices[i + 2]);
      EXPECT_EQ(b.indices[i + 2], a.indices[i + 1]);
    }
  };
  check(r.meshes.skin, l.meshes.skin);
  check(r.meshes.sleeve, l.meshes.sleeve);
  for (int f = 0; f < 5; ++f)
    check(r.meshes.nails[f], l.meshes.nails[f]);
  EXPECT_GT(SignedVolume(ToIndexed(l.meshes.skin)), 0.0);
}

TEST(BodyMesh, BoneHintsFollowTheBody) {
  const Built& b = Get(190, solver::Side::kRight);
  solver::ArmData data;
  solver::ForwardKinematics(b.model, RestPose(b.model), &data);
  const BodyMesh& skin = b.meshes.skin;
  int near_tip[5] = {};
  for (size_t i = 0; i < skin.positions.size(); ++i) {
    for (int f = 1; f <= 5; ++f) {
      if ((V(skin.positions[i]) - data.p_KP[f - 1]).norm() < 6e-3) {
        EXPECT_EQ(skin.bone_hint[i], solver::FingerFirstJoint(f) + 3) << "finger " << f;
        ++near_tip[f - 1];
      }
    }
    EXPECT_TRUE(skin.bone_hint[i] == solver::kElbowFlexion ||
                skin.bone_hint[i] == solver::kForearmPronation || skin.bone_hint[i] >= 6)
        << static_cast<int>(skin.bone_hint[i]);
  }
  for (int f = 0; f < 5; ++f)
    EXPECT_GT(near_tip[f], 10);
  for (int f = 0; f < 5; ++f) {
    for (uint8_t h : b.meshes.nails[f].bone_hint)
      EXPECT_EQ(h, solver::FingerFirstJoint(f + 1) + 3);
  }
}

TEST(BodyMesh, NailsSitOnTheDorsalSideOfTheDistalPhalanx) {
  const Built& b = Get(190, solver::Side::kRight);
  solver::ArmData data;
  solver::ForwardKinematics(b.model, RestPose(b.model), &data);
  const IndexedMesh skin = ToIndexed(b.meshes.skin);
  for (int f = 1; f <= 5; ++f) {
    const int j = solver::FingerFirstJoint(f) + 3;
    const BodyMesh& nail = b.meshes.nails[f - 1];
    double highest = 0.0;
    for (const raytrace::Vec3& p : nail.positions) {
      const Eigen::Vector3d l = data.R_KJ[j].transpose() * (V(p) - data.p_KJ[j]);
      EXPECT_GT(l.z(), 0.0) << "finger " << f;
      EXPECT_GT(l.x(), 0.0);
      EXPECT_LT(l.x(), (FingertipEnd(b.model, data, f) - data.p_KJ[j]).norm());
    }
    // Every 16th vertex: the distance search is brute force.
    for (size_t i = 0; i < nail.positions.size(); i += 16)
      highest = std::max(highest, FindClosestPoint(skin, V(nail.positions[i])).distance);
    // The plate stands about half a millimetre proud of the skin, no more.
    EXPECT_GT(highest, 0.3e-3);
    EXPECT_LT(highest, 0.8e-3);
  }
}

TEST(BodyMesh, SleeveEndsOnTheForearmAndCoversTheSkinEnd) {
  const Built& b = Get(190, solver::Side::kRight);
  solver::ArmData data;
  solver::ForwardKinematics(b.model, RestPose(b.model), &data);
  const Eigen::Vector3d e = data.p_KJ[solver::kElbowFlexion];
  const Eigen::Vector3d axis = data.R_KJ[solver::kForearmPronation].col(0);
  const double lf = b.model.options().forearm_ratio * b.model.options().stature_m;
  double sleeve_end = -1, skin_start = 1;
  for (const raytrace::Vec3& p : b.meshes.sleeve.positions)
    sleeve_end = std::max(sleeve_end, (V(p) - e).dot(axis) / lf);
  for (const raytrace::Vec3& p : b.meshes.skin.positions)
    skin_start = std::min(skin_start, (V(p) - e).dot(axis) / lf);
  EXPECT_GT(sleeve_end, 0.45);
  EXPECT_LT(sleeve_end, 0.6);
  EXPECT_LT(skin_start, sleeve_end - 0.1);
  EXPECT_GT(skin_start, 0.0);
}

TEST(BodyMesh, RejectsOptionsItCannotHonour) {
  const solver::ArmModel model(solver::ArmModelOptions{}, solver::Side::kRight);
  BodyMeshOptions o;
  o.cell_m = 0;
  EXPECT_THROW(BuildArmMeshes(model, o), Error);
  o = {};
  o.skin_triangles = 10;
  EXPECT_THROW(BuildArmMeshes(model, o), Error);
  o = {};
  o.sleeve_end_fraction = std::nan("");
  EXPECT_THROW(BuildArmMeshes(model, o), Error);
}

}  // namespace
}  // namespace ph::scene
