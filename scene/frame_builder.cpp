// The per-frame scene: skin both arms by their bones at q(t), turn the keys, refit, commit.
#include "scene/frame_builder.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "scene/camera_rig.h"
#include "scene/played_range.h"
#include "scene/skeleton.h"
#include "scene/studio.h"
#include "solver/kinematics.h"

namespace ph::scene {
namespace {

raytrace::TriangleMesh ToTriangleMesh(const BodyMesh& body, int material, bool deformable) {
  raytrace::TriangleMesh mesh;
  mesh.positions = body.positions;
  mesh.normals = body.normals;
  mesh.indices = body.indices;
  mesh.material = material;
  mesh.deformable = deformable;
  return mesh;
}

void ToWorld(const raytrace::Transform& X_WK, std::vector<raytrace::Vec3>* p,
             std::vector<raytrace::Vec3>* n) {
  for (raytrace::Vec3& v : *p)
    v = X_WK.Point(v);
  for (raytrace::Vec3& v : *n)
    v = Normalize(X_WK.Vector(v));
}

bool IsIdentity(const raytrace::Transform& X) {
  const raytrace::Transform I;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (X.m[r][c] != I.m[r][c]) return false;
    }
  }
  return true;
}

}  // namespace

raytrace::Transform ToTransform(const Eigen::Isometry3d& X) {
  raytrace::Transform t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      t.m[r][c] = static_cast<float>(X.linear()(r, c));
    t.m[r][3] = static_cast<float>(X.translation()[r]);
  }
  return t;
}

FrameBuilder::FrameBuilder(const solver::Motion& motion, const solver::ArmModel& left,
                           const solver::ArmModel& right, const solver::Keyboard& keyboard,
                           const FrameBuilderOptions& options)
    : motion_(motion),
      keyboard_(keyboard),
      options_(options),
      scene_(std::make_unique<raytrace::Scene>()) {
  PH_CHECK(left.side() == solver::Side::kLeft && right.side() == solver::Side::kRight);
  piano_ = std::make_unique<Piano>(keyboard, options_.look.piano, options_.X_WK, scene_.get());
  AddStudio(options_.look.studio, options_.X_WK, scene_.get());
  AddArm(left, &arms_[0]);
  AddArm(right, &arms_[1]);
  FindPlayedRange();
}

FrameBuilder::~FrameBuilder() = default;

void FrameBuilder::AddArm(const solver::ArmModel& model, Arm* arm) {
  arm->model = &model;
  arm->meshes = BuildArmMeshes(model, options_.mesh);
  const solver::JointVector q_rest = RestPose(model);
  arm->rest = ComputeBonePoses(model, q_rest);
  const auto segments = ComputeBoneSegments(model, q_rest);
  const BodyMesh& skin = arm->meshes.skin;
  const BodyMesh& sleeve = arm->meshes.sleeve;
  arm->weights =
      ComputeSkinWeights(skin.positions, skin.indices, skin.bone_hint, segments, options_.weights);
  arm->skin =
      std::make_unique<Skinner>(skin.positions, skin.normals, arm->weights, options_.skinning);
  arm->sleeve =
      std::make_unique<Skinner>(sleeve.positions, sleeve.normals,
                                ComputeSkinWeights(sleeve.positions, sleeve.indices,
                                                   sleeve.bone_hint, segments, options_.weights),
                                options_.skinning);

  const int skin_material = scene_->AddMaterial(raytrace::Material(options_.look.skin));
  const int nail_material = scene_->AddMaterial(raytrace::Material(options_.look.nail));
  const int sleeve_material = scene_->AddMaterial(raytrace::Material(options_.look.sleeve));
  raytrace::TriangleMesh skin_mesh = ToTriangleMesh(skin, skin_material, true);
  raytrace::TriangleMesh sleeve_mesh = ToTriangleMesh(sleeve, sleeve_material, true);
  if (!IsIdentity(options_.X_WK)) {
    ToWorld(options_.X_WK, &skin_mesh.positions, &skin_mesh.normals);
    ToWorld(options_.X_WK, &sleeve_mesh.positions, &sleeve_mesh.normals);
  }
  arm->skin_mesh = scene_->AddMesh(std::move(skin_mesh));
  arm->sleeve_mesh = scene_->AddMesh(std::move(sleeve_mesh));
  // Nails are rigid on their distal bones: instances of the rest-pose nail moved by the bone's
  // skinning transform.
  for (int f = 0; f < solver::kNumFingers; ++f) {
    const BodyMesh& nail = arm->meshes.nails[f];
    PH_CHECK(!nail.bone_hint.empty());
    const int prototype = scene_->AddPrototype(ToTriangleMesh(nail, nail_material, false));
    arm->nail_instances[f] = scene_->AddInstance(prototype, options_.X_WK);
  }
}

void FrameBuilder::FindPlayedRange() {
  for (int a = 0; a < 2; ++a)
    range_[a] = PlayedPitchRange(motion_, *arms_[a].model, keyboard_);
}

void FrameBuilder::PoseArm(double t_s, solver::Side side, Arm* arm) {
  ArmFrame& frame = arm->frame;
  frame.q = motion_.Sample(side, t_s);
  const BonePoses posed = ComputeBonePoses(*arm->model, frame.q);
  const BonePoses skinning = ComputeSkinningTransforms(arm->rest, posed);
  arm->skin->Apply(skinning, &frame.skin_positions, &frame.skin_normals);
  arm->sleeve->Apply(skinning, &frame.sleeve_positions, &frame.sleeve_normals);
  solver::ArmData data;
  solver::ForwardKinematics(*arm->model, frame.q, &data);
  for (int f = 0; f < solver::kNumFingers; ++f)
    frame.pads_K[f] = data.p_KP[f];

  std::vector<raytrace::Vec3> p = frame.skin_positions, n = frame.skin_normals;
  std::vector<raytrace::Vec3> sp = frame.sleeve_positions, sn = frame.sleeve_normals;
  if (!IsIdentity(options_.X_WK)) {
    ToWorld(options_.X_WK, &p, &n);
    ToWorld(options_.X_WK, &sp, &sn);
  }
  scene_->UpdateMesh(arm->skin_mesh, std::move(p), std::move(n));
  scene_->UpdateMesh(arm->sleeve_mesh, std::move(sp), std::move(sn));
  for (int f = 0; f < solver::kNumFingers; ++f) {
    const int bone = arm->meshes.nails[f].bone_hint.front();
    scene_->SetInstanceTransform(arm->nail_instances[f],
                                 options_.X_WK * ToTransform(skinning[bone]));
  }
}

const raytrace::Scene& FrameBuilder::Build(double t_s) {
  PoseArm(t_s, solver::Side::kLeft, &arms_[0]);
  PoseArm(t_s, solver::Side::kRight, &arms_[1]);
  std::array<Eigen::Vector3d, 2 * solver::kNumFingers> pads;
  for (int f = 0; f < solver::kNumFingers; ++f) {
    pads[f] = arms_[0].frame.pads_K[f];
    pads[solver::kNumFingers + f] = arms_[1].frame.pads_K[f];
  }
  depressions_ = solver::KeyDepressions(keyboard_, pads);
  piano_->SetKeyDepressions(depressions_);
  scene_->Commit();
  return *scene_;
}

raytrace::CameraParams FrameBuilder::Camera(const std::string& preset, double aspect) const {
  const CameraPreset p = ParseCameraPreset(preset);
  // The close-up frames the right hand's keys; the other presets all the keys played.
  const std::array<int, 2> range =
      p == CameraPreset::kCloseupRight ? range_[1] : Union(range_[0], range_[1]);
  return FrameCamera(p, options_.look.cameras, keyboard_, options_.X_WK, range[0], range[1],
                     aspect);
}

}  // namespace ph::scene
