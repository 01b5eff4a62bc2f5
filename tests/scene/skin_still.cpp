// A tool (not a test): skins the real arm meshes into a flexed pose and renders the knuckles,
// the wrist and the thumb base to PNGs, to look at the weights' work. Also prints the mesh's
// influence counts and the worst fingertip-pad distance of the pose.
// Usage: scene_skin_still OUT_DIR [pose: fist|spread|rest|pronate|elbow] [spp] [lbs|bones]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "raytrace/camera.h"
#include "raytrace/display.h"
#include "raytrace/image_io.h"
#include "raytrace/render.h"
#include "raytrace/scene.h"
#include "scene/body_mesh.h"
#include "scene/skinning.h"
#include "solver/kinematics.h"

namespace {

using ph::raytrace::Vec3;
namespace scene = ph::scene;
namespace solver = ph::solver;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

solver::JointVector Pose(const solver::ArmModel& model, const std::string& name) {
  solver::JointVector q = scene::RestPose(model);
  if (name == "fist") {
    q[solver::kWristFlexion] = 30 * kDeg;
    q[7] = 30 * kDeg;  // thumb CMC flexion
    q[9] = 45 * kDeg;
    q[10] = 50 * kDeg;
    for (int f = 2; f <= 5; ++f) {
      const int j = solver::FingerFirstJoint(f);
      q[j + 1] = 85 * kDeg;
      q[j + 2] = 100 * kDeg;
      q[j + 3] = 70 * kDeg;
    }
  } else if (name == "spread") {
    q[solver::kWristFlexion] = -40 * kDeg;
    q[solver::kWristDeviation] = 15 * kDeg;
    q[8] = 0;
    for (int f = 2; f <= 5; ++f) {
      const int j = solver::FingerFirstJoint(f);
      q[j] = model.lower()[j] + 0.9 * (model.upper()[j] - model.lower()[j]) * (f == 2 ? 1 : 0.2);
      q[j + 1] = -20 * kDeg;
      q[j + 2] = 0;
      q[j + 3] = 0;
    }
  } else if (name == "elbow") {
    q[solver::kElbowFlexion] = model.upper()[solver::kElbowFlexion];
    q[0] = 60 * kDeg;
    q[2] = -30 * kDeg;
  } else if (name == "pronate") {
    q[solver::kForearmPronation] = model.lower()[solver::kForearmPronation];
  }
  return q;
}

ph::raytrace::TriangleMesh Mesh(const std::vector<Vec3>& p, const std::vector<Vec3>& n,
                                const std::vector<uint32_t>& indices, int material) {
  ph::raytrace::TriangleMesh m;
  m.positions = p;
  m.normals = n;
  m.indices = indices;
  m.material = material;
  return m;
}

// Proximal links red, middle green, distal blue, alternating light and dark from digit to
// digit; the palm grey, the forearm's two bones olive and dark green, the upper arm brown.
Vec3 BoneColor(int b) {
  const int digit = scene::DigitOfBone(b);
  if (digit == 0) {
    if (b == 6) return {0.55f, 0.55f, 0.6f};
    if (b == 4) return {0.55f, 0.55f, 0.15f};
    if (b == 3) return {0.1f, 0.35f, 0.1f};
    return {0.4f, 0.25f, 0.1f};
  }
  const int link = digit == 1 ? b - 8 : (b - solver::FingerFirstJoint(digit)) - 1;
  const float lo = digit % 2 == 0 ? 0.15f : 0.05f, hi = digit % 2 == 0 ? 0.9f : 0.5f;
  if (link == 0) return {hi, lo, lo};
  if (link == 1) return {lo, hi, lo};
  return {lo, lo, hi};
}

Vec3 ToVec3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [fist|spread|rest|pronate|elbow] [spp] [lbs|bones]\n",
                 argv[0]);
    return 2;
  }
  const std::string out = argv[1];
  const std::string pose = argc > 2 ? argv[2] : "fist";
  const int spp = argc > 3 ? std::atoi(argv[3]) : 32;
  const std::string mode = argc > 4 ? argv[4] : "";
  const scene::SkinningMethod method =
      mode == "lbs" ? scene::SkinningMethod::kLinearBlend : scene::SkinningMethod::kDualQuaternion;
  const bool bone_map = mode == "bones";
  try {
    const solver::ArmModel model(solver::ArmModelOptions{}, solver::Side::kRight);
    const scene::ArmMeshes arm = scene::BuildArmMeshes(model);
    const auto segments = scene::ComputeBoneSegments(model, scene::RestPose(model));
    const scene::BodyMesh& skin = arm.skin;
    const scene::SkinWeights w =
        scene::ComputeSkinWeights(skin.positions, skin.indices, skin.bone_hint, segments);
    int histogram[scene::kMaxInfluences + 1] = {};
    for (const auto& x : w.weights) {
      int c = 0;
      for (float v : x)
        c += v > 0;
      ++histogram[c];
    }
    std::printf("skin: %zu vertices, influences 1..4: %d %d %d %d\n", skin.positions.size(),
                histogram[1], histogram[2], histogram[3], histogram[4]);
    const scene::Skinner skinner(skin.positions, skin.normals, w, method);
    const scene::SkinWeights sleeve_w = scene::ComputeSkinWeights(
        arm.sleeve.positions, arm.sleeve.indices, arm.sleeve.bone_hint, segments);
    int sleeve_bones[scene::kNumBones] = {}, sleeve_hints[scene::kNumBones] = {};
    for (std::size_t v = 0; v < sleeve_w.bones.size(); ++v) {
      ++sleeve_bones[sleeve_w.bones[v][0]];
      ++sleeve_hints[arm.sleeve.bone_hint[v]];
    }
    for (int b = 0; b < scene::kNumBones; ++b) {
      if (sleeve_bones[b] + sleeve_hints[b] > 0)
        std::printf("sleeve bone %d: hint of %d vertices, dominant in %d\n", b, sleeve_hints[b],
                    sleeve_bones[b]);
    }
    const scene::Skinner sleeve(arm.sleeve.positions, arm.sleeve.normals, sleeve_w, method);
    const solver::JointVector q = Pose(model, pose);
    const scene::BonePoses t = scene::ComputeSkinningTransforms(
        scene::ComputeBonePoses(model, scene::RestPose(model)), scene::ComputeBonePoses(model, q));
    std::vector<Vec3> p, n, sp, sn;
    skinner.Apply(t, &p, &n);
    sleeve.Apply(t, &sp, &sn);
    solver::ArmData data;
    solver::ForwardKinematics(model, q, &data);
    for (int f = 0; f < 5; ++f) {
      double best = 1e9;
      for (const Vec3& v : p)
        best = std::min(best, (Eigen::Vector3d(v.x, v.y, v.z) - data.p_KP[f]).norm());
      std::printf("finger %d: pad %.3f mm from the skin\n", f + 1, best * 1e3);
    }

    ph::raytrace::Scene s;
    const int skin_m =
        s.AddMaterial(ph::raytrace::Material(ph::raytrace::Skin({0.62f, 0.42f, 0.33f})));
    const int nail_m =
        s.AddMaterial(ph::raytrace::Material(ph::raytrace::GlossyPlastic({0.75f, 0.55f, 0.5f})));
    ph::raytrace::MaterialParams cloth;
    cloth.name = "sleeve";
    cloth.base_color = {0.25f, 0.32f, 0.45f};
    const int sleeve_m = s.AddMaterial(ph::raytrace::Material(cloth));
    if (bone_map) {
      // Each triangle in a flat colour of its first vertex's dominant bone, to see where the
      // weights put each part.
      std::array<std::vector<uint32_t>, scene::kNumBones> by_bone;
      for (std::size_t i = 0; i < skin.indices.size(); i += 3) {
        const int b = w.bones[skin.indices[i]][0];
        by_bone[b].insert(by_bone[b].end(),
                          {skin.indices[i], skin.indices[i + 1], skin.indices[i + 2]});
      }
      for (int b = 0; b < scene::kNumBones; ++b) {
        if (by_bone[b].empty()) continue;
        ph::raytrace::MaterialParams m;
        m.name = "bone";
        m.base_color = BoneColor(b);
        s.AddMesh(Mesh(p, n, by_bone[b], s.AddMaterial(ph::raytrace::Material(m))));
      }
    } else {
      s.AddMesh(Mesh(p, n, skin.indices, skin_m));
    }
    s.AddMesh(Mesh(sp, sn, arm.sleeve.indices, sleeve_m));
    for (int f = 0; f < 5; ++f) {
      // Nails are rigid on the distal bone.
      const scene::BodyMesh& nail = arm.nails[f];
      std::vector<Vec3> np, nn;
      const Eigen::Isometry3d& X = t[nail.bone_hint.empty() ? 0 : nail.bone_hint[0]];
      for (std::size_t i = 0; i < nail.positions.size(); ++i) {
        const Vec3& a = nail.positions[i];
        const Vec3& b = nail.normals[i];
        np.push_back(ToVec3(X * Eigen::Vector3d(a.x, a.y, a.z)));
        nn.push_back(ToVec3(X.linear() * Eigen::Vector3d(b.x, b.y, b.z)));
      }
      s.AddMesh(Mesh(np, nn, nail.indices, nail_m));
    }
    s.AddLight(ph::raytrace::MakeGradientEnvironment({0.5f, 0.55f, 0.6f}, {0.35f, 0.35f, 0.35f},
                                                     {0.08f, 0.08f, 0.08f}));
    const Vec3 knuckles = ToVec3(data.p_KJ[16]);
    const Vec3 wrist = ToVec3(data.p_KJ[6]);
    const Vec3 thumb = ToVec3(data.p_KJ[8]);
    s.AddLight(ph::raytrace::MakeRectLight({wrist.x - 0.5f, wrist.y + 0.6f, wrist.z - 0.5f},
                                           {0, 0, 0.6f}, {0.6f, 0, 0}, {14, 14, 13}));
    s.Commit();
    struct View {
      const char* name;
      Vec3 at, eye, up;
      float fov_deg;
    };
    // Directions from the hand frame: dorsal (z of the wrist frame) and radial (y).
    const Eigen::Matrix3d& R = data.R_KJ[6];
    const Vec3 dorsal = ToVec3(R.col(2)), radial = ToVec3(R.col(1)), distal = ToVec3(R.col(0));
    const View views[] = {
        {"knuckles", knuckles, knuckles + 0.25f * dorsal + 0.12f * distal, distal, 30},
        {"wrist", wrist, wrist + 0.3f * radial + 0.1f * dorsal, dorsal, 35},
        {"thumb", thumb, thumb + 0.2f * radial - 0.15f * dorsal, distal, 35},
        {"palm", knuckles, knuckles - 0.3f * dorsal, distal, 40},
        {"forearm", wrist, wrist + 0.5f * dorsal - 0.1f * distal, distal, 50},
        {"elbow", ToVec3(data.p_KJ[3]), ToVec3(data.p_KJ[3]) + 0.8f * ToVec3(data.R_KJ[3].col(2)),
         ToVec3(data.R_KJ[3].col(0)), 50},
        {"index", ToVec3(data.p_KJ[12]), ToVec3(data.p_KJ[12]) + 0.2f * radial + 0.05f * dorsal,
         dorsal, 25},
        {"little", ToVec3(data.p_KJ[24]), ToVec3(data.p_KJ[24]) - 0.2f * radial + 0.05f * dorsal,
         dorsal, 25},
    };
    const ph::raytrace::DisplayTransform display(ph::raytrace::DisplayOptions{});
    for (const View& v : views) {
      ph::raytrace::CameraParams cp;
      cp.eye = v.eye;
      cp.look_at = v.at;
      cp.up = v.up;
      cp.fov_y_deg = v.fov_deg;
      ph::raytrace::RenderOptions ro;
      ro.width = ro.height = 400;
      ro.spp = spp;
      const ph::raytrace::Camera camera(cp, ro.width, ro.height);
      const ph::raytrace::Film film = ph::raytrace::Render(s, camera, ro);
      const std::string path = out + "/" + pose + "_" + v.name + ".png";
      ph::raytrace::WritePng(path, ro.width, ro.height,
                             display.Apply(film.beauty, ro.width, ro.height));
      std::printf("%s\n", path.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
