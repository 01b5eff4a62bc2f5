// Tests of the glTF export, read back by a small GLB reader of its own (not tinygltf): the
// nodes, the bind pose, the animation against forward kinematics, skin weights, keys, cameras.
#include "scene/gltf_export.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <cstring>
#include <functional>
#include <map>
#include <numbers>
#include <set>

#include "core/error.h"
#include "scene/gltf_content.h"
#include "scene/skeleton.h"
#include "scores/reader.h"
#include "solver/fingering.h"
#include "solver/kinematics.h"
#include "solver/motion_builder.h"
#include "tests/test_util.h"

namespace ph::scene {
namespace {

using nlohmann::json;
using solver::Side;

// A parsed .glb: the JSON chunk and the binary chunk.
struct Glb {
  json doc;
  std::string bin;

  template <typename T>
  std::vector<T> Read(int accessor) const {
    const json& a = doc["accessors"][accessor];
    const json& view = doc["bufferViews"][a["bufferView"].get<int>()];
    static const std::map<std::string, int> kComponents = {
        {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
    const std::size_t n = a["count"].get<std::size_t>() * kComponents.at(a["type"]);
    EXPECT_FALSE(view.contains("byteStride"));
    const std::size_t offset = view.value("byteOffset", 0) + a.value("byteOffset", 0);
    EXPECT_LE(offset + n * sizeof(T), bin.size());
    std::vector<T> out(n);
    std::memcpy(out.data(), bin.data() + offset, n * sizeof(T));
    return out;
  }
  int Node(const std::string& name) const {
    for (std::size_t i = 0; i < doc["nodes"].size(); ++i)
      if (doc["nodes"][i].value("name", "") == name) return static_cast<int>(i);
    ADD_FAILURE() << "no node " << name;
    return 0;
  }
};

Glb ParseGlb(const std::string& bytes) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  Glb glb;
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  EXPECT_EQ(u32(4), 2u);
  EXPECT_EQ(u32(8), bytes.size());
  const std::uint32_t json_length = u32(12);
  EXPECT_EQ(u32(16), 0x4E4F534Au);  // "JSON"
  glb.doc = json::parse(bytes.substr(20, json_length));
  const std::size_t bin_at = 20 + json_length;
  EXPECT_EQ(u32(bin_at + 4), 0x004E4942u);  // "BIN\0"
  glb.bin = bytes.substr(bin_at + 8, u32(bin_at));
  return glb;
}

// X_K of every node from its TRS, with some nodes' rotations (xyzw) replaced.
std::vector<Eigen::Isometry3d> WorldTransforms(
    const Glb& glb, const std::map<int, Eigen::Quaterniond>& rotations = {}) {
  const json& nodes = glb.doc["nodes"];
  std::vector<int> parent(nodes.size(), -1);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (int c : nodes[i].value("children", std::vector<int>{}))
      parent[c] = static_cast<int>(i);
  std::vector<Eigen::Isometry3d> world(nodes.size());
  std::vector<bool> done(nodes.size(), false);
  std::function<void(int)> visit = [&](int i) {
    if (done[i]) return;
    const json& n = nodes[i];
    EXPECT_FALSE(n.contains("matrix"));
    EXPECT_FALSE(n.contains("scale"));
    const std::vector<double> t = n.value("translation", std::vector<double>{0, 0, 0});
    const std::vector<double> r = n.value("rotation", std::vector<double>{0, 0, 0, 1});
    Eigen::Quaterniond q(r[3], r[0], r[1], r[2]);
    if (rotations.count(i)) q = rotations.at(i);
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translate(Eigen::Vector3d(t[0], t[1], t[2]));
    local.rotate(q.normalized());
    if (parent[i] >= 0) {
      visit(parent[i]);
      world[i] = world[parent[i]] * local;
    } else {
      world[i] = local;
    }
    done[i] = true;
  };
  for (std::size_t i = 0; i < nodes.size(); ++i)
    visit(static_cast<int>(i));
  return world;
}

// A motion of two key poses per arm, 1 s apart: the rest pose and every joint a third of the
// way to its upper limit.
solver::Motion TwoPoseMotion(const solver::ArmModel& left, const solver::ArmModel& right) {
  auto track = [](const solver::ArmModel& m) {
    solver::ArmTrack t;
    t.time_s = {0.5, 1.5};
    t.q = {m.q_b(), m.q_b() + (m.upper() - m.q_b()) / 3};
    t.residual_m = {0, 0};
    t.status = {solver::IkStatus::kConverged, solver::IkStatus::kConverged};
    return t;
  };
  return solver::Motion(track(left), track(right), solver::Interpolation::kLinear);
}

class GltfExport : public ::testing::Test {
 protected:
  const solver::ArmModel left_{solver::ArmModelOptions{}, Side::kLeft};
  const solver::ArmModel right_{solver::ArmModelOptions{}, Side::kRight};
  const solver::Keyboard& keyboard_ = solver::DefaultKeyboard();
  const std::array<const solver::ArmModel*, 2> arms_ = {&left_, &right_};
};

TEST_F(GltfExport, NodesAreTheModelsJointsKeysAndCameras) {
  const solver::Motion motion = TwoPoseMotion(left_, right_);
  GltfContent content;
  content.cameras.push_back({"overhead", {{0.6f, 1.2f, 0.3f}, {0.6f, 0, 0}, {0, 1, 0}, 35}});
  const Glb glb = ParseGlb(EncodeGlb(motion, left_, right_, keyboard_, content));
  std::set<std::string> names;
  for (const json& n : glb.doc["nodes"])
    EXPECT_TRUE(names.insert(n.value("name", "")).second) << n.value("name", "");
  // Per arm: group, base, 27 joints, 5 pads; the keyboard and its 88 keys; one camera.
  EXPECT_EQ(glb.doc["nodes"].size(), 2u * (2 + 27 + 5) + 1 + 88 + 1);
  for (Side side : {Side::kLeft, Side::kRight}) {
    for (int j = 0; j < solver::kNumJoints; ++j)
      EXPECT_TRUE(names.count(JointNodeName(side, j)));
    EXPECT_TRUE(names.count(BaseNodeName(side)));
  }
  EXPECT_TRUE(names.count("R_elbow_flexion"));
  EXPECT_TRUE(names.count("L_little_dip_flexion"));
  for (int p = solver::kLowestPitch; p <= solver::kHighestPitch; ++p)
    EXPECT_TRUE(names.count(KeyNodeName(p)));
  // The skins list every bone in the skeleton's numbering.
  ASSERT_EQ(glb.doc["skins"].size(), 2u);
  for (int s = 0; s < 2; ++s) {
    const json& joints = glb.doc["skins"][s]["joints"];
    ASSERT_EQ(joints.size(), static_cast<std::size_t>(kNumBones));
    const Side side = s == 0 ? Side::kLeft : Side::kRight;
    for (int b = 0; b < solver::kNumJoints; ++b)
      EXPECT_EQ(joints[b].get<int>(), glb.Node(JointNodeName(side, b)));
    EXPECT_EQ(joints[kBaseBone].get<int>(), glb.Node(BaseNodeName(side)));
  }
  EXPECT_EQ(glb.doc["asset"]["version"], "2.0");
}

TEST_F(GltfExport, InverseBindMatricesUndoTheBindPose) {
  const solver::Motion motion = TwoPoseMotion(left_, right_);
  const Glb glb = ParseGlb(EncodeGlb(motion, left_, right_, keyboard_, {}));
  const std::vector<Eigen::Isometry3d> world = WorldTransforms(glb);
  for (int s = 0; s < 2; ++s) {
    const json& skin = glb.doc["skins"][s];
    const std::vector<float> ibm = glb.Read<float>(skin["inverseBindMatrices"].get<int>());
    const BonePoses rest = ComputeBonePoses(*arms_[s], RestPose(*arms_[s]));
    for (int b = 0; b < kNumBones; ++b) {
      const Eigen::Matrix4d inverse_bind =
          Eigen::Map<const Eigen::Matrix4f>(ibm.data() + 16 * b).cast<double>();
      const Eigen::Matrix4d bind = world[skin["joints"][b].get<int>()].matrix();
      EXPECT_LT((inverse_bind * bind - Eigen::Matrix4d::Identity()).norm(), 1e-5) << s << " " << b;
      // The node hierarchy's rest pose is the skeleton's, and every rotation is proper.
      EXPECT_LT((bind - rest[b].matrix()).norm(), 1e-9) << s << " " << b;
      const Eigen::Matrix3d R = bind.topLeftCorner<3, 3>();
      EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
    }
  }
}

// The node rotations of sample k of every animated node.
std::map<int, Eigen::Quaterniond> SampleRotations(const Glb& glb, int k) {
  std::map<int, Eigen::Quaterniond> out;
  const json& animation = glb.doc["animations"][0];
  for (const json& channel : animation["channels"]) {
    EXPECT_EQ(channel["target"]["path"], "rotation");
    const json& sampler = animation["samplers"][channel["sampler"].get<int>()];
    EXPECT_EQ(sampler["interpolation"], "LINEAR");
    const std::vector<float> v = glb.Read<float>(sampler["output"].get<int>());
    out[channel["target"]["node"].get<int>()] =
        Eigen::Quaterniond(v[4 * k + 3], v[4 * k], v[4 * k + 1], v[4 * k + 2]);
  }
  return out;
}

TEST_F(GltfExport, AnimatedJointsReproduceForwardKinematics) {
  const solver::Motion motion = TwoPoseMotion(left_, right_);
  GltfExportOptions options;
  options.fps = 24;
  const Glb glb = ParseGlb(EncodeGlb(motion, left_, right_, keyboard_, {}, options));
  const std::vector<double> times = SampleTimes(motion, options.fps);
  ASSERT_EQ(times.size(), 25u);  // 1 s at 24 fps, both ends
  const json& animation = glb.doc["animations"][0];
  const std::vector<float> input = glb.Read<float>(animation["samplers"][0]["input"].get<int>());
  ASSERT_EQ(input.size(), times.size());
  EXPECT_FLOAT_EQ(input.back(), 1.0f);
  EXPECT_EQ(animation["channels"].size(), 2u * 27 + 88);
  solver::ArmData data;
  for (int k : {0, 7, 13, 24}) {
    const std::vector<Eigen::Isometry3d> world = WorldTransforms(glb, SampleRotations(glb, k));
    for (int s = 0; s < 2; ++s) {
      const Side side = arms_[s]->side();
      solver::ForwardKinematics(*arms_[s], motion.Sample(side, times[k]), &data);
      for (int f = 1; f <= solver::kNumFingers; ++f) {
        const Eigen::Vector3d p = world[glb.Node(PadNodeName(side, f))].translation();
        EXPECT_LT((p - data.p_KP[f - 1]).norm(), 1e-5) << k << " " << s << " " << f;
      }
      for (int j = 0; j < solver::kNumJoints; ++j) {
        const Eigen::Isometry3d& X = world[glb.Node(JointNodeName(side, j))];
        EXPECT_LT((X.translation() - data.p_KJ[j]).norm(), 1e-5);
        EXPECT_LT((X.linear() - data.R_KJ[j]).norm(), 1e-5);
      }
    }
  }
}

TEST_F(GltfExport, RotationSamplesAreUnitAndSignContinuous) {
  const solver::Motion motion = TwoPoseMotion(left_, right_);
  const Glb glb = ParseGlb(EncodeGlb(motion, left_, right_, keyboard_, {}));
  const json& animation = glb.doc["animations"][0];
  for (const json& sampler : animation["samplers"]) {
    const std::vector<float> v = glb.Read<float>(sampler["output"].get<int>());
    for (std::size_t k = 0; k < v.size(); k += 4) {
      const Eigen::Vector4d q(v[k], v[k + 1], v[k + 2], v[k + 3]);
      EXPECT_NEAR(q.norm(), 1.0, 1e-6);
      if (k >= 4) {
        EXPECT_GE(q.dot(Eigen::Vector4d(v[k - 4], v[k - 3], v[k - 2], v[k - 1])), 0);
      }
    }
  }
}

TEST_F(GltfExport, KeysTurnAboutTheirHingeByTheirDepression) {
  scores::Performance p =
      scores::ReadPerformance(testing::SourceDir() / "scores/library/c_major_scale.musicxml");
  solver::AssignFingering(p);
  const solver::BuiltMotion built =
      solver::BuildMotion(p, left_, right_, keyboard_, solver::MotionOptions{});
  const Glb glb = ParseGlb(EncodeGlb(built.motion, left_, right_, keyboard_, {}));
  const std::vector<double> times = SampleTimes(built.motion, 30);
  solver::ArmData data;
  int pressed = 0;
  for (int k = 0; k < static_cast<int>(times.size()); k += 5) {
    std::array<Eigen::Vector3d, 10> pads;
    for (int s = 0; s < 2; ++s) {
      solver::ForwardKinematics(*arms_[s], built.motion.Sample(arms_[s]->side(), times[k]), &data);
      for (int f = 0; f < 5; ++f)
        pads[5 * s + f] = data.p_KP[f];
    }
    const auto depressions = solver::KeyDepressions(keyboard_, pads);
    const std::vector<Eigen::Isometry3d> world = WorldTransforms(glb, SampleRotations(glb, k));
    for (const solver::Key& key : keyboard_.keys()) {
      const double d = depressions[key.pitch - solver::kLowestPitch];
      pressed += d > 0.5;
      // The front edge's centre, carried by the key node, lands where the keyboard says.
      const Eigen::Vector3d front(key.centre_x, key.top_y, key.front_z);
      const Eigen::Isometry3d& X = world[glb.Node(KeyNodeName(key.pitch))];
      const Eigen::Vector3d moved = X * (front - key.pivot_K);
      EXPECT_LT((moved - keyboard_.PressedPoint(key.pitch, front, d)).norm(), 1e-6) << key.pitch;
    }
  }
  EXPECT_GT(pressed, 5);  // the scale does press keys at the sampled frames
}

TEST_F(GltfExport, SkinnedMeshWeightsAreNormalisedAndRigidMeshesFollowTheirBone) {
  const solver::Motion motion = TwoPoseMotion(left_, right_);
  GltfContent content;
  GltfMesh skin;
  skin.name = "skin";
  skin.positions = {{0.1f, 0.2f, 0.3f}, {0.2f, 0.2f, 0.3f}, {0.1f, 0.3f, 0.3f}};
  skin.normals = {{0, 0, 2}, {0, 0, 1}, {0, 0, 1}};
  skin.indices = {0, 1, 2};
  skin.bones = {{3, 4, 0, 0}, {5, 6, 7, 27}, {12, 0, 0, 0}};
  skin.weights = {{0.3f, 0.3f, 0, 0}, {1, 1, 1, 1}, {2, 0, 0, 0}};
  GltfMesh nail = skin;
  nail.name = "nail_2";
  nail.bones.clear();
  nail.weights.clear();
  nail.rigid_bone = 14;
  content.arm_meshes[1] = {skin, nail};
  const Glb glb = ParseGlb(EncodeGlb(motion, left_, right_, keyboard_, content));
  const json& primitive = glb.doc["meshes"][0]["primitives"][0];
  const std::vector<float> w = glb.Read<float>(primitive["attributes"]["WEIGHTS_0"].get<int>());
  const std::vector<std::uint16_t> j =
      glb.Read<std::uint16_t>(primitive["attributes"]["JOINTS_0"].get<int>());
  ASSERT_EQ(w.size(), 12u);
  for (int v = 0; v < 3; ++v)
    EXPECT_NEAR(w[4 * v] + w[4 * v + 1] + w[4 * v + 2] + w[4 * v + 3], 1.0, 1e-7);
  EXPECT_FLOAT_EQ(w[0], 0.5f);
  EXPECT_EQ(j[7], 27);
  EXPECT_FLOAT_EQ(w[8], 1.0f);
  const std::vector<float> n = glb.Read<float>(primitive["attributes"]["NORMAL"].get<int>());
  EXPECT_FLOAT_EQ(n[2], 1.0f);
  // The nail at the last frame is where bone 14's skinning transform takes it.
  const std::vector<double> times = SampleTimes(motion, 30);
  const int last = static_cast<int>(times.size()) - 1;
  const std::vector<Eigen::Isometry3d> world = WorldTransforms(glb, SampleRotations(glb, last));
  const int nail_node = glb.Node("R_nail_2");
  const BonePoses rest = ComputeBonePoses(right_, RestPose(right_));
  const BonePoses posed = ComputeBonePoses(right_, motion.Sample(Side::kRight, times[last]));
  const Eigen::Vector3d p(0.1, 0.2, 0.3);
  EXPECT_LT((world[nail_node] * p - posed[14] * (rest[14].inverse() * p)).norm(), 1e-5);
}

TEST_F(GltfExport, CamerasLookAtTheirTarget) {
  const solver::Motion motion = TwoPoseMotion(left_, right_);
  GltfContent content;
  content.cameras.push_back({"side", {{1.5f, 0.4f, 0.2f}, {0.6f, 0.0f, -0.1f}, {0, 1, 0}, 30}});
  GltfExportOptions options;
  options.aspect = 2.0;
  const Glb glb = ParseGlb(EncodeGlb(motion, left_, right_, keyboard_, content, options));
  const json& camera = glb.doc["cameras"][0];
  EXPECT_EQ(camera["type"], "perspective");
  EXPECT_NEAR(camera["perspective"]["yfov"].get<double>(), 30 * std::numbers::pi / 180, 1e-6);
  EXPECT_DOUBLE_EQ(camera["perspective"]["aspectRatio"].get<double>(), 2.0);
  const Eigen::Isometry3d X = WorldTransforms(glb)[glb.Node("side")];
  const Eigen::Vector3d view = -X.linear().col(2);
  const Eigen::Vector3d want = (Eigen::Vector3d(0.6, 0, -0.1) - Eigen::Vector3d(1.5, 0.4, 0.2));
  EXPECT_LT((view - want.normalized()).norm(), 1e-6);
  EXPECT_GT(X.linear().col(1).y(), 0);  // y up stays up
}

TEST_F(GltfExport, SceneContentGivesThePianosKeysAndTheFourCameras) {
  const solver::Motion motion = TwoPoseMotion(left_, right_);
  GltfContentOptions options;
  options.arm_meshes = false;  // the meshes take seconds; the tool tests export them
  const GltfContent content = BuildGltfContent(motion, left_, right_, keyboard_, options);
  ASSERT_EQ(content.key_meshes.size(), 88u);
  EXPECT_EQ(content.cameras.size(), 4u);
  EXPECT_TRUE(content.arm_meshes[0].empty() && content.arm_meshes[1].empty());
  // Each key mesh lies on its key (in K), the black ones above the white tops.
  for (const solver::Key& key : keyboard_.keys()) {
    const GltfMesh& mesh = content.key_meshes[key.pitch - solver::kLowestPitch];
    float x_min = 1e9f, x_max = -1e9f, y_max = -1e9f;
    for (const raytrace::Vec3& p : mesh.positions) {
      x_min = std::min(x_min, p.x);
      x_max = std::max(x_max, p.x);
      y_max = std::max(y_max, p.y);
    }
    EXPECT_GE(x_min, std::min(key.front_x_min, key.back_x_min) - 1e-4) << key.pitch;
    EXPECT_LE(x_max, std::max(key.front_x_max, key.back_x_max) + 1e-4) << key.pitch;
    EXPECT_NEAR(y_max, key.top_y, 1e-4) << key.pitch;
  }
  const Glb glb = ParseGlb(EncodeGlb(motion, left_, right_, keyboard_, content));
  EXPECT_EQ(glb.doc["cameras"].size(), 4u);
  EXPECT_EQ(glb.doc["meshes"].size(), 88u);
  // The ivory is light and the ebony dark, as in the renderer's look.
  const GltfMaterial ivory = ToGltfMaterial(options.look.piano.ivory);
  const GltfMaterial ebony = ToGltfMaterial(options.look.piano.ebony);
  EXPECT_GT(ivory.base_color[0], 0.5);
  EXPECT_LT(ebony.base_color[0], 0.1);
  EXPECT_NEAR(ivory.roughness, options.look.piano.ivory.roughness, 1e-6);
}

TEST_F(GltfExport, BadInputIsAnError) {
  const solver::Motion motion = TwoPoseMotion(left_, right_);
  GltfExportOptions options;
  options.fps = 0;
  EXPECT_THROW(EncodeGlb(motion, left_, right_, keyboard_, {}, options), Error);
  options.fps = 1e9;
  EXPECT_THROW(EncodeGlb(motion, left_, right_, keyboard_, {}, options), Error);
  EXPECT_THROW(EncodeGlb(motion, right_, left_, keyboard_, {}), Error);
  GltfContent content;
  GltfMesh bad;
  bad.name = "bad";
  bad.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bad.normals = bad.positions;
  bad.indices = {0, 1, 3};
  bad.rigid_bone = 0;
  content.arm_meshes[0] = {bad};
  EXPECT_THROW(EncodeGlb(motion, left_, right_, keyboard_, content), Error);
  content.arm_meshes[0][0].indices = {0, 1, 2};
  content.arm_meshes[0][0].rigid_bone = 28;
  EXPECT_THROW(EncodeGlb(motion, left_, right_, keyboard_, content), Error);
}

}  // namespace
}  // namespace ph::scene
