// Key prototypes and instances, hinge rotation, and the case boxes of the piano.
#include "scene/piano.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "scene/key_mesh.h"

namespace ph::scene {
namespace {

using raytrace::Transform;

// Two keys share a prototype when their outlines relative to their anchors and their heights
// agree to this (m): far below a float's resolution at 1 m.
constexpr double kSameShapeTolerance = 1e-7;

bool SameShape(const solver::Key& a, double anchor_a, const solver::Key& b, double anchor_b) {
  if (a.black != b.black || std::abs(a.top_y - b.top_y) > kSameShapeTolerance ||
      std::abs(a.bottom_y - b.bottom_y) > kSameShapeTolerance) {
    return false;
  }
  const auto oa = a.Outline(), ob = b.Outline();
  if (oa.size() != ob.size()) return false;
  for (size_t i = 0; i < oa.size(); ++i) {
    const Eigen::Vector2d d =
        (oa[i] - Eigen::Vector2d(anchor_a, 0)) - (ob[i] - Eigen::Vector2d(anchor_b, 0));
    if (d.cwiseAbs().maxCoeff() > kSameShapeTolerance) return false;
  }
  return true;
}

// a · b for 3×4 affine matrices held in double (the float Transform's precision would lose
// ~1e-7 m per product at keyboard scale).
using Affine = std::array<std::array<double, 4>, 3>;
Affine Multiply(const Affine& a, const Affine& b) {
  Affine c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      double s = j == 3 ? a[i][3] : 0;
      for (int k = 0; k < 3; ++k)
        s += a[i][k] * b[k][j];
      c[i][j] = s;
    }
  }
  return c;
}

Affine FromTransform(const Transform& X) {
  Affine a{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j)
      a[i][j] = X.m[i][j];
  }
  return a;
}

Transform ToTransform(const Affine& a) {
  Transform X;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j)
      X.m[i][j] = static_cast<float>(a[i][j]);
  }
  return X;
}

}  // namespace

Piano::Piano(const solver::Keyboard& keyboard, const PianoOptions& options,
             const raytrace::Transform& X_WK, raytrace::Scene* scene)
    : keyboard_(keyboard), options_(options), X_WK_(X_WK), scene_(scene) {
  PH_CHECK(scene_ != nullptr);
  ivory_ = scene_->AddMaterial(raytrace::Material(MakeMaterialParams(options_.ivory)));
  ebony_ = scene_->AddMaterial(raytrace::Material(MakeMaterialParams(options_.ebony)));
  lacquer_ = scene_->AddMaterial(raytrace::Material(MakeMaterialParams(options_.lacquer)));
  felt_ = scene_->AddMaterial(raytrace::Material(MakeMaterialParams(options_.felt)));
  key_bed_ = scene_->AddMaterial(raytrace::Material(MakeMaterialParams(options_.key_bed)));
  AddKeys();
  AddCase();
}

void Piano::AddKeys() {
  std::vector<int> representative;  // the first key of each prototype, index into keys()
  for (int i = 0; i < solver::kNumKeys; ++i) {
    const solver::Key& key = keyboard_.keys()[i];
    anchor_x_[i] = key.front_x_min;
    int proto = -1;
    for (size_t p = 0; p < representative.size() && proto < 0; ++p) {
      const int r = representative[p];
      if (SameShape(key, anchor_x_[i], keyboard_.keys()[r], anchor_x_[r])) {
        proto = static_cast<int>(p);
      }
    }
    if (proto < 0) {
      proto = static_cast<int>(representative.size());
      representative.push_back(i);
      prototype_meshes_.push_back(BuildKeyMesh(key, keyboard_.options(), options_, anchor_x_[i],
                                               key.black ? ebony_ : ivory_));
      prototype_ids_.push_back(scene_->AddPrototype(prototype_meshes_.back()));
    }
    prototype_of_[i] = proto;
    instance_[i] = scene_->AddInstance(prototype_ids_[proto], KeyTransform(key.pitch, 0.0), -1);
  }
}

void Piano::AddCase() {
  const PianoOptions& o = options_;
  const solver::KeyboardOptions& k = keyboard_.options();
  const solver::Key& any = keyboard_.keys()[0];
  const double width = solver::kNumWhiteKeys * k.white_pitch_m;
  const double x_in0 = -o.cheek_gap_m, x_in1 = width + o.cheek_gap_m;
  const double x_out0 = x_in0 - o.cheek_width_m, x_out1 = x_in1 + o.cheek_width_m;
  const double back_z = any.back_z;
  const double felt_z1 = back_z - o.felt_gap_m, felt_z0 = felt_z1 - o.felt_thickness_m;
  const double board_z0 = felt_z0 - o.name_board_thickness_m;
  const double slip_z0 = o.key_slip_gap_m, slip_z1 = slip_z0 + o.key_slip_depth_m;
  const double bed_y1 = any.bottom_y - o.key_bed_gap_m, bed_y0 = bed_y1 - o.key_bed_thickness_m;
  const double slip_y0 = o.key_slip_top_m - o.key_slip_height_m;
  const int seg = o.bevel_segments;
  using V = Eigen::Vector3d;

  auto add = [&](raytrace::TriangleMesh mesh) {
    TransformMesh(X_WK_, &mesh);
    scene_->AddMesh(mesh);
    case_meshes_.push_back(std::move(mesh));
  };
  // The key bed spans the whole key frame; the gaps between keys show it.
  add(BuildRoundedBox(V(x_out0, bed_y0, board_z0), V(x_out1, bed_y1, slip_z1), 0, 1, key_bed_));
  add(BuildRoundedBox(V(x_in0, slip_y0, slip_z0), V(x_in1, o.key_slip_top_m, slip_z1),
                      0.5 * o.cheek_bevel_m, seg, lacquer_));
  for (const auto& [x0, x1] : {std::pair{x_out0, x_in0}, std::pair{x_in1, x_out1}}) {
    add(BuildRoundedBox(V(x0, std::min(slip_y0, bed_y0), board_z0),
                        V(x1, o.cheek_height_m, slip_z1), o.cheek_bevel_m, seg, lacquer_));
  }
  add(BuildRoundedBox(V(x_in0, bed_y1, felt_z0), V(x_in1, o.felt_height_m, felt_z1), 0.001, seg,
                      felt_));
  add(BuildRoundedBox(V(x_in0, bed_y1, board_z0), V(x_in1, o.name_board_height_m, felt_z0), 0.003,
                      seg, lacquer_));
  // The fallboard stands behind the name board and leans back about its bottom back edge.
  {
    raytrace::TriangleMesh fall = BuildRoundedBox(
        V(x_in0, bed_y1, board_z0 - o.fallboard_thickness_m),
        V(x_in1, o.name_board_height_m + o.fallboard_height_m, board_z0), 0.004, seg, lacquer_);
    const raytrace::Vec3 hinge(0, static_cast<float>(bed_y1),
                               static_cast<float>(board_z0 - o.fallboard_thickness_m));
    const Transform lean =
        Transform::Translate(hinge) *
        Transform::Rotate({1, 0, 0}, static_cast<float>(-o.fallboard_tilt_deg * M_PI / 180)) *
        Transform::Translate(-hinge);
    TransformMesh(lean, &fall);
    add(std::move(fall));
  }
  // The case: the rim's top around and behind the keyboard, at the cheeks' outer width.
  const double case_z1 =
      board_z0 - o.fallboard_thickness_m -
      (o.name_board_height_m + o.fallboard_height_m) * std::sin(o.fallboard_tilt_deg * M_PI / 180);
  add(BuildRoundedBox(V(x_out0, bed_y0, case_z1 - o.case_depth_m),
                      V(x_out1, o.case_height_m, case_z1), o.case_bevel_m, seg, lacquer_));
}

void Piano::SetKeyDepressions(const std::array<double, solver::kNumKeys>& depression) {
  for (int i = 0; i < solver::kNumKeys; ++i) {
    scene_->SetInstanceTransform(instance_[i],
                                 KeyTransform(solver::kLowestPitch + i, depression[i]));
  }
}

raytrace::Transform Piano::KeyTransform(int pitch, double depression) const {
  const solver::Key& key = keyboard_.key(pitch);
  const double d = std::isfinite(depression) ? std::clamp(depression, 0.0, 1.0) : 0.0;
  const double angle = d * key.max_angle_rad;
  const double c = std::cos(angle), s = std::sin(angle);
  // X_KM = T(pivot) · R_x(angle) · T(anchor − pivot): the hinge turn of the keyboard's
  // PressedPoint (a positive angle about +x sends the front, +z of the hinge, down).
  const Eigen::Vector3d arm = Eigen::Vector3d(anchor_x(pitch), 0, 0) - key.pivot_K;
  const Eigen::Vector3d t(key.pivot_K.x() + arm.x(), key.pivot_K.y() + c * arm.y() - s * arm.z(),
                          key.pivot_K.z() + s * arm.y() + c * arm.z());
  const Affine X_KM = {{{1, 0, 0, t.x()}, {0, c, -s, t.y()}, {0, s, c, t.z()}}};
  return ToTransform(Multiply(FromTransform(X_WK_), X_KM));
}

double Piano::anchor_x(int pitch) const {
  PH_CHECK(solver::Keyboard::HasKey(pitch));
  return anchor_x_[pitch - solver::kLowestPitch];
}

const raytrace::TriangleMesh& Piano::KeyMesh(int pitch) const {
  PH_CHECK(solver::Keyboard::HasKey(pitch));
  return prototype_meshes_[prototype_of_[pitch - solver::kLowestPitch]];
}

int Piano::instance(int pitch) const {
  PH_CHECK(solver::Keyboard::HasKey(pitch));
  return instance_[pitch - solver::kLowestPitch];
}

}  // namespace ph::scene
