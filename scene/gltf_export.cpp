// Builds the glTF 2.0 document of a motion with tinygltf and writes it as one binary .glb.
#include "scene/gltf_export.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

// tinygltf's implementation lives in this one file. The exporter writes no images, so stb
// (not a dependency) is left out; the header is a SYSTEM include, so its warnings are not ours.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "scene/skeleton.h"
#include "solver/kinematics.h"

namespace ph::scene {
namespace {

using solver::Side;

constexpr std::array<const char*, solver::kNumFingers> kFingerNames = {"thumb", "index", "middle",
                                                                       "ring", "little"};
// Above this many samples the file would be gigabytes: a wrong --fps rather than a movie.
constexpr double kMaxSamples = 1e6;

const char* Prefix(Side side) {
  return side == Side::kLeft ? "L_" : "R_";
}

std::vector<double> Quaternion(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  return {q.x(), q.y(), q.z(), q.w()};
}

std::vector<double> Vector(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// The joint's rotation in its parent's frame at angle q (rad): R_PJ · Rot(axis_J, q), as
// solver/kinematics.cpp composes it.
Eigen::Matrix3d LocalRotation(const solver::Joint& joint, double q) {
  return joint.R_PJ * Eigen::AngleAxisd(q, joint.axis_J).toRotationMatrix();
}

// Appends typed arrays to the one binary buffer and describes them by views and accessors.
class Builder {
 public:
  Builder() {
    model_.asset.version = "2.0";
    model_.asset.generator = "pianohands";
    model_.buffers.emplace_back();
  }

  tinygltf::Model& model() { return model_; }

  // An accessor of `count` elements of `type` (TINYGLTF_TYPE_*) and `component` type over
  // `bytes`; `min_max` (per component) is recorded when given.
  int Add(const void* bytes, std::size_t size, int count, int type, int component, int target,
          const std::vector<double>& min = {}, const std::vector<double>& max = {}) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    // Every view starts 4-byte aligned, as the largest component (float, uint32) needs.
    data.resize((data.size() + 3) / 4 * 4, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = size;
    view.target = target;
    const auto* begin = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), begin, begin + size);
    model_.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model_.bufferViews.size()) - 1;
    accessor.componentType = component;
    accessor.count = static_cast<std::size_t>(count);
    accessor.type = type;
    accessor.minValues = min;
    accessor.maxValues = max;
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  int AddVec3(const std::vector<raytrace::Vec3>& v, bool bounds) {
    std::vector<float> flat;
    flat.reserve(3 * v.size());
    std::vector<double> lo(3, 1e300), hi(3, -1e300);
    for (const raytrace::Vec3& p : v) {
      for (int a = 0; a < 3; ++a) {
        flat.push_back(p[a]);
        lo[a] = std::min(lo[a], double{p[a]});
        hi[a] = std::max(hi[a], double{p[a]});
      }
    }
    return Add(flat.data(), flat.size() * sizeof(float), static_cast<int>(v.size()),
               TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER,
               bounds ? lo : std::vector<double>{}, bounds ? hi : std::vector<double>{});
  }

  int AddMaterial(const GltfMaterial& m) {
    tinygltf::Material material;
    material.name = m.name;
    material.pbrMetallicRoughness.baseColorFactor.assign(m.base_color.begin(), m.base_color.end());
    material.pbrMetallicRoughness.metallicFactor = m.metallic;
    material.pbrMetallicRoughness.roughnessFactor = m.roughness;
    model_.materials.push_back(material);
    return static_cast<int>(model_.materials.size()) - 1;
  }

  int AddNode(tinygltf::Node node) {
    model_.nodes.push_back(std::move(node));
    return static_cast<int>(model_.nodes.size()) - 1;
  }

 private:
  tinygltf::Model model_;
};

void RequireFinite(double v, const std::string& what) {
  if (!std::isfinite(v)) throw Error("glTF export: " + what + " is not finite");
}

// Checks a mesh's sizes, indices, bones and values (ph::Error naming the mesh).
void ValidateMesh(const GltfMesh& mesh, bool arm) {
  const std::string what = "glTF export: mesh '" + mesh.name + "' ";
  const std::size_t n = mesh.positions.size();
  if (n == 0 || mesh.indices.empty() || mesh.indices.size() % 3 != 0)
    throw Error(what + "needs vertices and a whole number of triangles");
  if (mesh.normals.size() != n) throw Error(what + "needs one normal per position");
  for (std::uint32_t i : mesh.indices)
    if (i >= n) throw Error(what + "has an index past its vertices");
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(mesh.positions[i][a]) || !std::isfinite(mesh.normals[i][a]))
        throw Error(what + "has a non-finite position or normal");
    }
  }
  const bool skinned = !mesh.bones.empty() || !mesh.weights.empty();
  if (!arm && (skinned || mesh.rigid_bone >= 0))
    throw Error(what + "is a key mesh and cannot be skinned");
  if (skinned && (mesh.bones.size() != n || mesh.weights.size() != n))
    throw Error(what + "needs four bones and weights per vertex");
  if (arm && !skinned && (mesh.rigid_bone < 0 || mesh.rigid_bone >= kNumBones))
    throw Error(what + "is neither skinned nor carried by a bone 0.." +
                std::to_string(kNumBones - 1));
  for (std::size_t i = 0; i < mesh.bones.size(); ++i) {
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      const float w = mesh.weights[i][k];
      if (!std::isfinite(w) || w < 0) throw Error(what + "has a negative or non-finite weight");
      if (w > 0 && (mesh.bones[i][k] < 0 || mesh.bones[i][k] >= kNumBones))
        throw Error(what + "has a bone out of range 0.." + std::to_string(kNumBones - 1));
      sum += w;
    }
    if (!(sum > 0)) throw Error(what + "has a vertex without weight");
  }
}

// A box [lo, hi] (m) with outward face normals: 24 vertices, 12 triangles.
void AppendBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, GltfMesh* mesh) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const double sign = side == 0 ? -1.0 : 1.0;
      const auto base = static_cast<std::uint32_t>(mesh->positions.size());
      for (int corner = 0; corner < 4; ++corner) {
        Eigen::Vector3d p;
        p[axis] = side == 0 ? lo[axis] : hi[axis];
        // Counter-clockwise seen from outside: (u, v) runs 00, 10, 11, 01 on the + face.
        const bool cu = corner == 1 || corner == 2;
        const bool cv = corner >= 2;
        p[u] = (cu != (side == 0)) ? hi[u] : lo[u];
        p[v] = cv ? hi[v] : lo[v];
        mesh->positions.push_back(
            {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
        raytrace::Vec3 n;
        n[axis] = static_cast<float>(sign);
        mesh->normals.push_back(n);
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u})
        mesh->indices.push_back(base + i);
    }
  }
}

// The key as one (black) or two (white: front and back part) boxes, in K at rest.
GltfMesh KeyBox(const solver::Key& key) {
  GltfMesh mesh;
  mesh.name = KeyNodeName(key.pitch);
  if (key.black) {
    AppendBox({key.front_x_min, key.bottom_y, key.back_z},
              {key.front_x_max, key.top_y, key.front_z}, &mesh);
  } else {
    AppendBox({key.front_x_min, key.bottom_y, key.notch_z},
              {key.front_x_max, key.top_y, key.front_z}, &mesh);
    if (key.notch_z > key.back_z)
      AppendBox({key.back_x_min, key.bottom_y, key.back_z},
                {key.back_x_max, key.top_y, key.notch_z}, &mesh);
  }
  return mesh;
}

// A mesh primitive: positions shifted by −offset (m), normals re-normalised in float (the
// validator checks unit length), skin attributes when skinned.
int AddMesh(Builder& b, const GltfMesh& mesh, const Eigen::Vector3d& offset, int material) {
  std::vector<raytrace::Vec3> positions = mesh.positions, normals = mesh.normals;
  for (raytrace::Vec3& p : positions)
    for (int a = 0; a < 3; ++a)
      p[a] = static_cast<float>(p[a] - offset[a]);
  for (raytrace::Vec3& n : normals) {
    const float length = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    n = length > 0 ? raytrace::Vec3(n.x / length, n.y / length, n.z / length)
                   : raytrace::Vec3(0, 1, 0);
  }
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.material = material;
  primitive.attributes["POSITION"] = b.AddVec3(positions, true);
  primitive.attributes["NORMAL"] = b.AddVec3(normals, false);
  primitive.indices =
      b.Add(mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t),
            static_cast<int>(mesh.indices.size()), TINYGLTF_TYPE_SCALAR,
            TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  if (!mesh.bones.empty()) {
    // Weights normalised in float, the rounding put on the largest; unused slots are bone 0
    // with weight 0, so no bone index repeats with a weight.
    std::vector<std::uint16_t> joints;
    std::vector<float> weights;
    for (std::size_t i = 0; i < mesh.bones.size(); ++i) {
      float sum = 0;
      for (float w : mesh.weights[i])
        sum += w;
      std::array<float, 4> w{};
      int largest = 0;
      for (int k = 0; k < 4; ++k) {
        w[k] = mesh.weights[i][k] / sum;
        if (w[k] > w[largest]) largest = k;
      }
      w[largest] = 1.0f - (w[0] + w[1] + w[2] + w[3] - w[largest]);
      for (int k = 0; k < 4; ++k) {
        joints.push_back(w[k] > 0 ? static_cast<std::uint16_t>(mesh.bones[i][k]) : 0);
        weights.push_back(w[k] > 0 ? w[k] : 0.0f);
      }
    }
    const int count = static_cast<int>(mesh.bones.size());
    primitive.attributes["JOINTS_0"] =
        b.Add(joints.data(), joints.size() * sizeof(std::uint16_t), count, TINYGLTF_TYPE_VEC4,
              TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TARGET_ARRAY_BUFFER);
    primitive.attributes["WEIGHTS_0"] =
        b.Add(weights.data(), weights.size() * sizeof(float), count, TINYGLTF_TYPE_VEC4,
              TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  tinygltf::Mesh m;
  m.name = mesh.name;
  m.primitives.push_back(std::move(primitive));
  b.model().meshes.push_back(std::move(m));
  return static_cast<int>(b.model().meshes.size()) - 1;
}

// The nodes of one arm, the base first; bone b's node index is nodes[b].
struct ArmNodes {
  std::array<int, kNumBones> bone_node{};
  int skin = -1;
};

ArmNodes AddArm(Builder& b, const solver::ArmModel& model, const std::vector<GltfMesh>& meshes,
                std::vector<int>* roots) {
  const Side side = model.side();
  const solver::JointVector q_rest = RestPose(model);
  const BonePoses rest = ComputeBonePoses(model, q_rest);
  ArmNodes arm;

  // The base B: the shoulder centre, never animated.
  tinygltf::Node base;
  base.name = BaseNodeName(side);
  base.translation = Vector(model.p_KS());
  base.rotation = Quaternion(model.R_KB());
  arm.bone_node[kBaseBone] = b.AddNode(base);
  // An identity group above the base, so that importers make one armature per arm (Blender's
  // armature is the deepest common ancestor of a skin's joints that is not itself a joint).
  tinygltf::Node group;
  group.name = std::string(Prefix(side)) + "arm";
  group.children = {arm.bone_node[kBaseBone]};
  roots->push_back(b.AddNode(group));

  // The joint frames, in their rest pose; parents precede children in the model's table.
  for (int j = 0; j < solver::kNumJoints; ++j) {
    const solver::Joint& joint = model.joint(j);
    tinygltf::Node node;
    node.name = JointNodeName(side, j);
    node.translation = Vector(joint.p_PJ);
    node.rotation = Quaternion(LocalRotation(joint, q_rest[j]));
    arm.bone_node[j] = b.AddNode(node);
    const int parent = joint.parent < 0 ? kBaseBone : joint.parent;
    b.model().nodes[arm.bone_node[parent]].children.push_back(arm.bone_node[j]);
  }

  // The fingertip pads (the key-contact points of the solver), fixed in their distal frames.
  for (int finger = 1; finger <= solver::kNumFingers; ++finger) {
    const solver::BodyPoint& pad = model.point(finger - 1);
    tinygltf::Node node;
    node.name = PadNodeName(side, finger);
    node.translation = Vector(pad.p_JP);
    const int index = b.AddNode(node);
    b.model().nodes[arm.bone_node[pad.joint]].children.push_back(index);
  }

  // The skin: every bone a joint, in the skeleton's numbering, bound at the rest pose.
  tinygltf::Skin skin;
  skin.name = std::string(Prefix(side)) + "arm";
  skin.skeleton = arm.bone_node[kBaseBone];
  std::vector<float> inverse_bind;
  for (int bone = 0; bone < kNumBones; ++bone) {
    skin.joints.push_back(arm.bone_node[bone]);
    const Eigen::Matrix4d inv = rest[bone].inverse().matrix();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        inverse_bind.push_back(static_cast<float>(inv(r, c)));  // column-major
  }
  skin.inverseBindMatrices = b.Add(inverse_bind.data(), inverse_bind.size() * sizeof(float),
                                   kNumBones, TINYGLTF_TYPE_MAT4, TINYGLTF_COMPONENT_TYPE_FLOAT, 0);
  b.model().skins.push_back(skin);
  arm.skin = static_cast<int>(b.model().skins.size()) - 1;

  // Meshes: skinned ones at the scene root (their node transform is ignored), rigid ones under
  // their bone, placed so that the rest-pose vertices in K land where they were modelled.
  for (const GltfMesh& mesh : meshes) {
    ValidateMesh(mesh, true);
    const int mesh_index = AddMesh(b, mesh, Eigen::Vector3d::Zero(), b.AddMaterial(mesh.material));
    tinygltf::Node node;
    node.name = std::string(Prefix(side)) + mesh.name;
    node.mesh = mesh_index;
    if (!mesh.bones.empty()) {
      node.skin = arm.skin;
      roots->push_back(b.AddNode(node));
    } else {
      const Eigen::Isometry3d X_JK = rest[mesh.rigid_bone].inverse();
      node.translation = Vector(X_JK.translation());
      node.rotation = Quaternion(X_JK.linear());
      const int index = b.AddNode(node);
      b.model().nodes[arm.bone_node[mesh.rigid_bone]].children.push_back(index);
    }
  }
  return arm;
}

// The camera node: at the eye, −z toward look_at, y toward up.
int AddCamera(Builder& b, const GltfCamera& camera, const GltfExportOptions& options) {
  const raytrace::CameraParams& p = camera.params;
  const Eigen::Vector3d eye(p.eye.x, p.eye.y, p.eye.z), at(p.look_at.x, p.look_at.y, p.look_at.z),
      up(p.up.x, p.up.y, p.up.z);
  const Eigen::Vector3d back = (eye - at).normalized();
  const Eigen::Vector3d right = up.cross(back).normalized();
  if (!back.allFinite() || !right.allFinite() || !(p.fov_y_deg > 0 && p.fov_y_deg < 180))
    throw Error("glTF export: camera '" + camera.name + "' has a degenerate view");
  Eigen::Matrix3d R;
  R << right, back.cross(right), back;
  tinygltf::Camera c;
  c.name = camera.name;
  c.type = "perspective";
  c.perspective.yfov = p.fov_y_deg * std::numbers::pi / 180.0;
  c.perspective.aspectRatio = options.aspect;
  c.perspective.znear = options.camera_znear_m;
  c.perspective.zfar = options.camera_zfar_m;
  b.model().cameras.push_back(c);
  tinygltf::Node node;
  node.name = camera.name;
  node.camera = static_cast<int>(b.model().cameras.size()) - 1;
  node.translation = Vector(eye);
  node.rotation = Quaternion(R);
  return b.AddNode(node);
}

// A LINEAR rotation channel of `node` from flat xyzw samples, each made the same hemisphere as
// the previous one so that the interpolation takes the short way.
void AddRotationChannel(Builder& b, tinygltf::Animation* animation, int input, int node,
                        std::vector<float> xyzw) {
  for (std::size_t k = 4; k < xyzw.size(); k += 4) {
    float dot = 0;
    for (int a = 0; a < 4; ++a)
      dot += xyzw[k + a] * xyzw[k - 4 + a];
    if (dot < 0)
      for (int a = 0; a < 4; ++a)
        xyzw[k + a] = -xyzw[k + a];
  }
  tinygltf::AnimationSampler sampler;
  sampler.input = input;
  sampler.interpolation = "LINEAR";
  sampler.output =
      b.Add(xyzw.data(), xyzw.size() * sizeof(float), static_cast<int>(xyzw.size() / 4),
            TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT, 0);
  animation->samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = static_cast<int>(animation->samplers.size()) - 1;
  channel.target_node = node;
  channel.target_path = "rotation";
  animation->channels.push_back(channel);
}

void PushQuaternion(const Eigen::Quaterniond& q, std::vector<float>* out) {
  const Eigen::Quaterniond n = q.normalized();
  for (double v : {n.x(), n.y(), n.z(), n.w()})
    out->push_back(static_cast<float>(v));
}

}  // namespace

std::string JointNodeName(Side side, int joint) {
  return Prefix(side) + std::string(solver::kJointNames.at(static_cast<std::size_t>(joint)));
}
std::string BaseNodeName(Side side) {
  return std::string(Prefix(side)) + "base";
}
std::string PadNodeName(Side side, int finger) {
  return Prefix(side) + std::string(kFingerNames.at(static_cast<std::size_t>(finger - 1))) + "_pad";
}
std::string KeyNodeName(int pitch) {
  return "key_" + std::to_string(pitch);
}

std::vector<double> SampleTimes(const solver::Motion& motion, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw Error("glTF export: fps must be positive");
  const double span = motion.end_s() - motion.start_s();
  if (span * fps > kMaxSamples)
    throw Error("glTF export: " + std::to_string(span) + " s at " + std::to_string(fps) +
                " fps is more than a million samples; lower --fps");
  const int count = static_cast<int>(std::floor(span * fps)) + 1;
  std::vector<double> t(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k)
    t[k] = motion.start_s() + k / fps;
  return t;
}

std::string EncodeGlb(const solver::Motion& motion, const solver::ArmModel& left,
                      const solver::ArmModel& right, const solver::Keyboard& keyboard,
                      const GltfContent& content, const GltfExportOptions& options) {
  if (left.side() != Side::kLeft || right.side() != Side::kRight)
    throw Error("glTF export: needs the left arm model first, then the right");
  if (!(options.aspect > 0) || !std::isfinite(options.aspect))
    throw Error("glTF export: the camera aspect must be positive");
  if (!(options.camera_znear_m > 0) || !(options.camera_zfar_m > options.camera_znear_m))
    throw Error("glTF export: the cameras need 0 < znear < zfar");
  if (!content.key_meshes.empty() && content.key_meshes.size() != solver::kNumKeys)
    throw Error("glTF export: key meshes must be none or one per key (88)");
  const std::vector<double> times = SampleTimes(motion, options.fps);

  Builder b;
  std::vector<int> roots;
  const std::array<const solver::ArmModel*, 2> models = {&left, &right};
  std::array<ArmNodes, 2> arms;
  for (int s = 0; s < 2; ++s)
    arms[s] = AddArm(b, *models[s], content.arm_meshes[s], &roots);

  // The keys: a node at each hinge, rotating about +x; the mesh relative to the hinge.
  tinygltf::Node keyboard_node;
  keyboard_node.name = "keyboard";
  const int keyboard_index = b.AddNode(keyboard_node);
  roots.push_back(keyboard_index);
  const int white = b.AddMaterial(content.white_key), black = b.AddMaterial(content.black_key);
  std::array<int, solver::kNumKeys> key_nodes{};
  for (int i = 0; i < solver::kNumKeys; ++i) {
    const solver::Key& key = keyboard.keys()[i];
    const GltfMesh mesh = content.key_meshes.empty() ? KeyBox(key) : content.key_meshes[i];
    ValidateMesh(mesh, false);
    tinygltf::Node node;
    node.name = KeyNodeName(key.pitch);
    node.translation = Vector(key.pivot_K);
    node.mesh = AddMesh(b, mesh, key.pivot_K, key.black ? black : white);
    key_nodes[i] = b.AddNode(node);
    b.model().nodes[keyboard_index].children.push_back(key_nodes[i]);
  }

  for (const GltfCamera& camera : content.cameras)
    roots.push_back(AddCamera(b, camera, options));

  // The animation, sampled at the frame times: joint rotations of both arms, key hinges.
  const std::size_t count = times.size();
  std::array<std::vector<std::vector<float>>, 2> joint_samples;
  std::vector<std::vector<float>> key_samples(solver::kNumKeys);
  for (auto& arm : joint_samples)
    arm.assign(solver::kNumJoints, {});
  solver::ArmData data;
  std::vector<float> input;
  for (std::size_t k = 0; k < count; ++k) {
    const double t = times[k];
    input.push_back(static_cast<float>(t - times.front()));
    std::array<Eigen::Vector3d, 2 * solver::kNumFingers> pads;
    for (int s = 0; s < 2; ++s) {
      const solver::ArmModel& model = *models[s];
      const solver::JointVector q = motion.Sample(model.side(), t);
      for (int j = 0; j < solver::kNumJoints; ++j) {
        RequireFinite(q[j], "joint angle " + JointNodeName(model.side(), j));
        PushQuaternion(Eigen::Quaterniond(LocalRotation(model.joint(j), q[j])),
                       &joint_samples[s][j]);
      }
      solver::ForwardKinematics(model, q, &data);
      for (int f = 0; f < solver::kNumFingers; ++f)
        pads[static_cast<std::size_t>(s * solver::kNumFingers + f)] = data.p_KP[f];
    }
    const std::array<double, solver::kNumKeys> depression = solver::KeyDepressions(keyboard, pads);
    for (int i = 0; i < solver::kNumKeys; ++i) {
      const double angle = depression[i] * keyboard.keys()[i].max_angle_rad;
      PushQuaternion(Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX())),
                     &key_samples[i]);
    }
  }
  tinygltf::Animation animation;
  animation.name = "motion";
  tinygltf::Value::Object extras;
  extras["start_s"] = tinygltf::Value(times.front());
  extras["fps"] = tinygltf::Value(options.fps);
  animation.extras = tinygltf::Value(extras);
  const int time_input = b.Add(input.data(), input.size() * sizeof(float), static_cast<int>(count),
                               TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT, 0,
                               {input.front()}, {input.back()});
  for (int s = 0; s < 2; ++s)
    for (int j = 0; j < solver::kNumJoints; ++j)
      AddRotationChannel(b, &animation, time_input, arms[s].bone_node[j],
                         std::move(joint_samples[s][j]));
  for (int i = 0; i < solver::kNumKeys; ++i)
    AddRotationChannel(b, &animation, time_input, key_nodes[i], std::move(key_samples[i]));
  b.model().animations.push_back(std::move(animation));

  tinygltf::Scene scene;
  scene.name = "pianohands";
  scene.nodes = roots;
  b.model().scenes.push_back(scene);
  b.model().defaultScene = 0;
  b.model().buffers[0].data.resize((b.model().buffers[0].data.size() + 3) / 4 * 4, 0);

  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&b.model(), out, false, true))
    throw Error("glTF export: tinygltf could not serialise the model");
  return out.str();
}

void WriteGlb(const std::filesystem::path& path, const solver::Motion& motion,
              const solver::ArmModel& left, const solver::ArmModel& right,
              const solver::Keyboard& keyboard, const GltfContent& content,
              const GltfExportOptions& options) {
  const std::string bytes = EncodeGlb(motion, left, right, keyboard, content, options);
  WriteFileAtomically(path, bytes);
}

}  // namespace ph::scene
