// The per-frame scene: skin both arms by their bones at q(t) (at each shutter step when blurred),
// turn the keys, refit, commit.
#include "scene/frame_builder.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/check.h"
#include "core/error.h"
#include "scene/camera_rig.h"
#include "scene/played_range.h"
#include "scene/skeleton.h"
#include "scene/skin_relief.h"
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

// Bitwise equality: a mesh whose vertices are the same bits at every step does not move.
bool SameBits(const std::vector<raytrace::Vec3>& a, const std::vector<raytrace::Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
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

double FrameShutter::StepTime(int k) const {
  PH_CHECK(k >= 0 && k < steps);
  if (steps == 1) return open_s;
  // The last step is the close exactly, not open + (close − open) rounded.
  return k == steps - 1 ? close_s : open_s + (close_s - open_s) * k / (steps - 1);
}

FrameShutter MakeFrameShutter(const raytrace::ShutterOptions& shutter, double t_s, double fps,
                              int steps) {
  if (!shutter.enabled || steps < 2) return {t_s, t_s, 1};
  PH_CHECK(fps > 0);
  return {shutter.Open(t_s, fps), shutter.Close(t_s, fps), steps};
}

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
      scene_(std::make_unique<raytrace::Scene>()),
      key_contact_(keyboard) {
  if (!(options_.key_contact_m >= 0 && options_.key_contact_m <= 0.02)) {
    throw Error("frame builder: key_contact_m must be between 0 and 0.02 m");
  }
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

  // The skin's wrinkles, creases and pores: a height field over the rest mesh, bump-mapped.
  raytrace::MaterialParams skin_params = options_.look.skin;
  const bool relief = options_.look.skin_relief.enabled;
  if (relief) {
    auto height = std::make_shared<const SkinRelief>(model, options_.look.skin_relief);
    if (options_.look.skin_relief.cavity_darkening > 0) {
      skin_params.base = MakeCreasedSkinTexture(skin_params.base, skin_params.base_color, height);
    }
    skin_params.bump = std::move(height);
  }
  const int skin_material = scene_->AddMaterial(raytrace::Material(skin_params));
  const int nail_material = scene_->AddMaterial(raytrace::Material(options_.look.nail));
  const int sleeve_material = scene_->AddMaterial(raytrace::Material(options_.look.sleeve));
  raytrace::TriangleMesh skin_mesh = ToTriangleMesh(skin, skin_material, true);
  raytrace::TriangleMesh sleeve_mesh = ToTriangleMesh(sleeve, sleeve_material, true);
  // Skin and nail detail baked on the rest meshes rides along as uv (scene/look.h).
  skin_mesh.uvs = SkinDetailCoordinates(skin, segments, options_.look.skin.texture);
  if (relief) skin_mesh.rest_positions = skin.positions;  // K, where SkinRelief lives
  sleeve_mesh.uvs = SleeveCoordinates(sleeve, segments, options_.look.sleeve.texture);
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
    raytrace::TriangleMesh nail_mesh = ToTriangleMesh(nail, nail_material, false);
    if (options_.look.nail.texture.kind == TextureSpec::Kind::kNail) {
      nail_mesh.uvs = NailCoordinates(nail, segments[nail.bone_hint.front()]);
    }
    const int prototype = scene_->AddPrototype(std::move(nail_mesh));
    arm->nail_instances[f] = scene_->AddInstance(prototype, options_.X_WK);
  }
}

void FrameBuilder::FindPlayedRange() {
  for (int a = 0; a < 2; ++a)
    range_[a] = PlayedPitchRange(motion_, *arms_[a].model, keyboard_);
}

void FrameBuilder::PoseArm(double t_s, solver::Side side, const Arm& arm, ArmFrame* frame,
                           NailTransforms* nails) const {
  frame->q = motion_.Sample(side, t_s);
  const BonePoses posed = ComputeBonePoses(*arm.model, frame->q);
  const BonePoses skinning = ComputeSkinningTransforms(arm.rest, posed);
  arm.skin->Apply(skinning, &frame->skin_positions, &frame->skin_normals);
  arm.sleeve->Apply(skinning, &frame->sleeve_positions, &frame->sleeve_normals);
  solver::ArmData data;
  solver::ForwardKinematics(*arm.model, frame->q, &data);
  for (int f = 0; f < solver::kNumFingers; ++f) {
    frame->pads_K[f] = data.p_KP[f];
    const int bone = arm.meshes.nails[f].bone_hint.front();
    (*nails)[f] = options_.X_WK * ToTransform(skinning[bone]);
  }
}

void FrameBuilder::UploadArm(Arm* arm) {
  const std::vector<ArmFrame>& steps = arm->steps;
  const size_t n = steps.size();
  // Skin and sleeve move together with the bones, but a resting hand under a moving forearm
  // would not: each is checked on its own, and what stays put stays single-step (cheaper to
  // build and to trace).
  bool skin_moves = false, sleeve_moves = false;
  for (size_t k = 1; k < n; ++k) {
    skin_moves |= !SameBits(steps[k].skin_positions, steps[0].skin_positions);
    sleeve_moves |= !SameBits(steps[k].sleeve_positions, steps[0].sleeve_positions);
  }
  auto upload = [&](int mesh, bool moves, std::vector<raytrace::Vec3> ArmFrame::*positions,
                    std::vector<raytrace::Vec3> ArmFrame::*normals) {
    std::vector<std::vector<raytrace::Vec3>> p(moves ? n : 1), nn(moves ? n : 1);
    for (size_t k = 0; k < p.size(); ++k) {
      p[k] = steps[k].*positions;
      nn[k] = steps[k].*normals;
      if (!IsIdentity(options_.X_WK)) ToWorld(options_.X_WK, &p[k], &nn[k]);
    }
    if (moves) {
      scene_->UpdateMesh(mesh, std::move(p), std::move(nn));
    } else {
      scene_->UpdateMesh(mesh, std::move(p[0]), std::move(nn[0]));
    }
  };
  upload(arm->skin_mesh, skin_moves, &ArmFrame::skin_positions, &ArmFrame::skin_normals);
  upload(arm->sleeve_mesh, sleeve_moves, &ArmFrame::sleeve_positions, &ArmFrame::sleeve_normals);
  for (int f = 0; f < solver::kNumFingers; ++f) {
    std::vector<raytrace::Transform> X_WN(n);
    bool moves = false;
    for (size_t k = 0; k < n; ++k) {
      X_WN[k] = arm->nail_steps[k][f];
      moves |= std::memcmp(&X_WN[k], &X_WN[0], sizeof(raytrace::Transform)) != 0;
    }
    if (moves) {
      scene_->SetInstanceTransform(arm->nail_instances[f], X_WN);
    } else {
      scene_->SetInstanceTransform(arm->nail_instances[f], X_WN[0]);
    }
  }
}

void FrameBuilder::TurnKeys() {
  const size_t n = depression_steps_.size();
  for (int i = 0; i < solver::kNumKeys; ++i) {
    const int pitch = solver::kLowestPitch + i;
    bool moves = false;
    for (size_t k = 1; k < n; ++k)
      moves |= depression_steps_[k][i] != depression_steps_[0][i];
    if (!moves) {
      scene_->SetInstanceTransform(piano_->instance(pitch),
                                   piano_->KeyTransform(pitch, depression_steps_[0][i]));
      continue;
    }
    std::vector<raytrace::Transform> X_WM(n);
    for (size_t k = 0; k < n; ++k)
      X_WM[k] = piano_->KeyTransform(pitch, depression_steps_[k][i]);
    scene_->SetInstanceTransform(piano_->instance(pitch), X_WM);
  }
}

const raytrace::Scene& FrameBuilder::Build(double t_s) {
  return Build(t_s, FrameShutter{t_s, t_s, 1});
}

const raytrace::Scene& FrameBuilder::Build(double t_s, const FrameShutter& shutter) {
  if (shutter.steps < 1 || shutter.steps > 129 || !std::isfinite(shutter.open_s) ||
      !std::isfinite(shutter.close_s) || !(shutter.close_s >= shutter.open_s)) {
    throw Error("frame shutter: 1 to 129 steps over a finite interval with close >= open");
  }
  // The step times. A step within a nanosecond of the frame's time is taken at it exactly, so
  // that the frame's own pose is one of the steps when the shutter is centred (odd steps) or
  // opens at the frame: then arm() and key_depressions() cost nothing more.
  const int n = shutter.steps;
  step_times_.resize(n);
  int frame_step = -1;
  for (int k = 0; k < n; ++k) {
    step_times_[k] = n == 1 ? t_s : shutter.StepTime(k);
    if (std::abs(step_times_[k] - t_s) <= 1e-9) {
      step_times_[k] = t_s;
      frame_step = k;
    }
  }

  // Pose both arms at every step, and at the frame's time when it is not one of them.
  for (int a = 0; a < 2; ++a) {
    const solver::Side side = a == 0 ? solver::Side::kLeft : solver::Side::kRight;
    Arm& arm = arms_[a];
    arm.steps.resize(n);
    arm.nail_steps.resize(n);
    for (int k = 0; k < n; ++k)
      PoseArm(step_times_[k], side, arm, &arm.steps[k], &arm.nail_steps[k]);
    if (frame_step < 0) {
      NailTransforms unused;
      PoseArm(t_s, side, arm, &arm.frame, &unused);
    }
  }

  // The keys under the pads of both hands at every step.
  auto depressions = [&](const ArmFrame& l, const ArmFrame& r) {
    std::array<Eigen::Vector3d, 2 * solver::kNumFingers> pads;
    for (int f = 0; f < solver::kNumFingers; ++f) {
      pads[f] = l.pads_K[f];
      pads[solver::kNumFingers + f] = r.pads_K[f];
    }
    return solver::KeyDepressions(keyboard_, pads);
  };
  depression_steps_.resize(n);
  for (int k = 0; k < n; ++k)
    depression_steps_[k] = depressions(arms_[0].steps[k], arms_[1].steps[k]);
  depressions_ =
      frame_step >= 0 ? depression_steps_[frame_step] : depressions(arms_[0].frame, arms_[1].frame);
  // The skin gives where it grazes a key it does not press, at each step against that step's
  // keys; then the arms go to the scene.
  for (Arm& arm : arms_) {
    for (int k = 0; k < n; ++k) {
      arm.steps[k].contact_vertices = key_contact_.Resolve(
          depression_steps_[k], options_.key_contact_m, &arm.steps[k].skin_positions);
    }
    if (frame_step >= 0) {
      arm.frame = arm.steps[frame_step];
    } else {
      arm.frame.contact_vertices =
          key_contact_.Resolve(depressions_, options_.key_contact_m, &arm.frame.skin_positions);
    }
    UploadArm(&arm);
  }
  TurnKeys();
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
