// Key prototypes and instances, hinge rotation, and the case boxes of the piano.
#include "scene/piano.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/check.h"
#include "core/error.h"
#include "scene/key_mesh.h"

namespace ph::scene {
namespace {

using raytrace::Transform;

// The strings' bridge lies this far inside the rim's inside (m), and the outermost strings this
// far from its sides at the front.
constexpr double kBridgeInset = 0.04;
constexpr double kStringSideMargin = 0.03;
// Unison strings of a key lie this fraction of the key spacing apart (or 1.5 diameters for
// thick ones); tuning pins stand in three staggered rows this far apart (m); a damper's head
// is this high and long (m) and this fraction of the key spacing wide; the bridge this long.
constexpr double kUnisonSpacing = 0.25;
constexpr double kPinRowSpacing = 0.018;
constexpr double kDamperHeight = 0.02, kDamperLength = 0.03, kDamperWidth = 0.84;
constexpr double kBridgeLength = 0.02;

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
  plate_ = scene_->AddMaterial(raytrace::Material(MakeMaterialParams(options_.plate)));
  if (options_.strings) {
    steel_ = scene_->AddMaterial(raytrace::Material(MakeMaterialParams(options_.steel)));
    copper_ = scene_->AddMaterial(raytrace::Material(MakeMaterialParams(options_.copper)));
    damper_ = scene_->AddMaterial(raytrace::Material(MakeMaterialParams(options_.damper)));
  }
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
  AddGrandBody(board_z0 - o.fallboard_thickness_m -
                   (o.name_board_height_m + o.fallboard_height_m) *
                       std::sin(o.fallboard_tilt_deg * M_PI / 180),
               x_out0, x_out1 - x_out0, 0.5 * width);
}

void Piano::AddGrandBody(double z_front, double x_spine, double full_width, double x_centre) {
  const PianoOptions& o = options_;
  const double length = o.case_depth_m, r_tail = 0.5 * o.tail_width_m;
  const double rim = o.rim_thickness_m, y_top = o.case_height_m;
  ValidatePianoOptions(o);
  if (!(o.tail_width_m <= full_width)) {
    throw Error("piano: tail_width_m must not exceed the case's width at the keyboard, " +
                std::to_string(full_width) + " m");
  }
  const double s_cap = length - r_tail;  // where the rounded tail begins, m behind the front
  const double x_c = x_spine + r_tail;   // the tail's centre
  // The case's width from the spine's outside at s behind the front, before the tail.
  auto width_at = [&](double s) {
    const double t = std::clamp((s - o.bentside_start_m) / (s_cap - o.bentside_start_m), 0.0, 1.0);
    return o.tail_width_m + (full_width - o.tail_width_m) * 0.5 * (1 + std::cos(M_PI * t));
  };
  // The case's outline in plan from s_begin behind the front to the tail, moved inward by
  // `inset`: the treble side front to back (straight, then the bentside's S-curve from the
  // full width to the tail's, then the tail's quarter round), then the spine back to front.
  constexpr int kSide = 24, kTail = 9;
  auto loop = [&](double s_begin, double inset) {
    std::vector<Eigen::Vector2d> right, left;
    for (int k = 0; k < kSide; ++k) {
      const double s = s_begin + (s_cap - s_begin) * k / (kSide - 1);
      right.emplace_back(x_spine + width_at(s) - inset, z_front - s);
      left.emplace_back(x_spine + inset, z_front - s);
    }
    for (int k = 1; k <= kTail; ++k) {
      const double phi = (85.0 * M_PI / 180) * k / kTail, r = r_tail - inset;
      right.emplace_back(x_c + r * std::cos(phi), z_front - s_cap - r * std::sin(phi));
      left.emplace_back(x_c - r * std::cos(phi), z_front - s_cap - r * std::sin(phi));
    }
    std::vector<Eigen::Vector2d> out = right;
    out.insert(out.end(), left.rbegin(), left.rend());
    return out;
  };
  auto add = [&](raytrace::TriangleMesh mesh) {
    TransformMesh(X_WK_, &mesh);
    scene_->AddMesh(mesh);
    case_meshes_.push_back(std::move(mesh));
  };
  const double y_plate = y_top - o.plate_depth_m, y_floor = y_plate - 0.012;
  add(BuildTub(loop(0, 0), loop(rim, rim), o.case_bottom_m, y_floor, y_top, lacquer_));
  add(BuildPrism(loop(rim + 0.006, rim + 0.006), y_floor, y_plate, plate_));
  if (o.strings) {
    // Each string ends on the bridge, this far inside the rim's inside: at the tail's round for
    // the bass half of the case, where the bentside crosses its line for the treble.
    const double inset = rim + kBridgeInset;
    auto string_end = [&](double x) {
      const double r = r_tail - inset, dx = x - x_c;
      if (dx <= r) return s_cap + std::sqrt(std::max(0.0, r * r - dx * dx));
      double lo = o.bentside_start_m, hi = s_cap;  // width_at falls from lo to hi
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (x_spine + width_at(mid) - inset > x ? lo : hi) = mid;
      }
      return lo;
    };
    const double margin = rim + kStringSideMargin;
    AddStrings(z_front, x_spine + margin, x_spine + full_width - margin, y_plate, string_end);
  }

  const float lid_rad = static_cast<float>(o.lid_angle_deg * M_PI / 180);
  {
    raytrace::TriangleMesh lid =
        BuildPrism(loop(o.lid_front_m, 0), y_top, y_top + o.lid_thickness_m, lacquer_);
    const raytrace::Vec3 hinge(static_cast<float>(x_spine), static_cast<float>(y_top), 0);
    TransformMesh(Transform::Translate(hinge) * Transform::Rotate({0, 0, 1}, lid_rad) *
                      Transform::Translate(-hinge),
                  &lid);
    add(std::move(lid));
  }
  using V = Eigen::Vector3d;
  if (o.lid_angle_deg > 1) {
    // The prop stick, upright on the bentside's rim a little behind where it starts curving.
    const double s = o.bentside_start_m + 0.25 * (s_cap - o.bentside_start_m);
    const double x = x_spine + width_at(s) - 0.5 * rim, z = z_front - s, h = 0.012;
    // The lid's underside above the stick's side nearer the hinge; the far side ends inside it.
    const double top = y_top + (x - h - x_spine) * std::tan(lid_rad);
    add(BuildRoundedBox(V(x - h, y_top, z - h), V(x + h, top, z + h), 0, 1, lacquer_));
  }
  if (o.music_desk) {
    const double z = z_front - o.desk_setback_m, hw = 0.5 * o.desk_width_m;
    add(BuildRoundedBox(V(x_centre - hw, y_top, z - 0.03),
                        V(x_centre + hw, y_top + 0.022, z + 0.025), 0.004, o.bevel_segments,
                        lacquer_));
    raytrace::TriangleMesh desk = BuildRoundedBox(V(x_centre - hw, 0, -o.desk_thickness_m),
                                                  V(x_centre + hw, o.desk_height_m, 0),
                                                  o.case_bevel_m, o.bevel_segments, lacquer_);
    TransformMesh(
        Transform::Translate({0, static_cast<float>(y_top + 0.022), static_cast<float>(z)}) *
            Transform::Rotate({1, 0, 0}, static_cast<float>(-o.desk_tilt_deg * M_PI / 180)),
        &desk);
    add(std::move(desk));
  }
  if (o.leg_length_m > 0) {
    const double lw = o.leg_width_m, y0 = o.case_bottom_m - o.leg_length_m;
    const double z0 = z_front - 0.03 - lw;
    for (const V& corner : {V(x_spine + 0.03, y0, z0), V(x_spine + full_width - 0.03 - lw, y0, z0),
                            V(x_c - 0.5 * lw, y0, z_front - s_cap - 0.05)}) {
      add(BuildRoundedBox(corner, V(corner.x() + lw, o.case_bottom_m, corner.z() + lw),
                          o.case_bevel_m, o.bevel_segments, lacquer_));
    }
  }
}

void Piano::AddStrings(double z_front, double x0, double x1, double y_plate,
                       const std::function<double(double)>& string_end) {
  const PianoOptions& o = options_;
  using V = Eigen::Vector3d;
  const double pitch_x = (x1 - x0) / solver::kNumKeys;
  const double y_string = y_plate + o.string_height_m;
  raytrace::TriangleMesh steel, copper, pins, dampers, bridge;
  int string_index = 0;
  for (int n = 0; n < solver::kNumKeys; ++n) {
    const int pitch = solver::kLowestPitch + n;
    const int count = pitch < o.lowest_bichord_pitch ? 1 : pitch < o.lowest_trichord_pitch ? 2 : 3;
    const bool wound = pitch < o.lowest_trichord_pitch;
    // Wound strings thin from the lowest key up to the last wound one (to 60%).
    const double t = wound ? double(o.lowest_trichord_pitch - 1 - pitch) /
                                 std::max(1, o.lowest_trichord_pitch - 1 - solver::kLowestPitch)
                           : 0;
    const double radius = 0.5 * (wound ? o.wound_diameter_m * (0.6 + 0.4 * t) : o.steel_diameter_m);
    const double spacing = std::max(kUnisonSpacing * pitch_x, 3 * radius);
    const double x_key = x0 + (n + 0.5) * pitch_x;
    // The key's strings share one end on the bridge: the nearest of theirs.
    double s_end = 1e30;
    for (int k = 0; k < count; ++k)
      s_end = std::min(s_end, string_end(x_key + (k - 0.5 * (count - 1)) * spacing));
    const double z_end = z_front - s_end;
    for (int k = 0; k < count; ++k, ++string_index) {
      const double x = x_key + (k - 0.5 * (count - 1)) * spacing;
      const double z_pin = z_front - o.pin_setback_m - kPinRowSpacing * (string_index % 3);
      AppendMesh(BuildRod(V(x, y_plate - 0.002, z_pin), V(x, y_plate + o.pin_height_m, z_pin),
                          0.5 * o.pin_diameter_m, 8, steel_),
                 &pins);
      AppendMesh(BuildRod(V(x, y_string, z_pin), V(x, y_string, z_end), radius, 6,
                          wound ? copper_ : steel_),
                 wound ? &copper : &steel);
    }
    // The bridge under the strings' ends, and the damper's head resting on them.
    AppendMesh(
        BuildRoundedBox(V(x_key - 0.5 * pitch_x, y_plate - 0.002, z_end - 0.5 * kBridgeLength),
                        V(x_key + 0.5 * pitch_x, y_string - radius, z_end + 0.5 * kBridgeLength), 0,
                        1, key_bed_),
        &bridge);
    if (pitch <= o.highest_damped_pitch) {
      const double hw = 0.5 * kDamperWidth * pitch_x, z = z_front - o.damper_setback_m;
      AppendMesh(
          BuildRoundedBox(V(x_key - hw, y_string + radius, z - 0.5 * kDamperLength),
                          V(x_key + hw, y_string + radius + kDamperHeight, z + 0.5 * kDamperLength),
                          0.002, 2, damper_),
          &dampers);
    }
  }
  for (raytrace::TriangleMesh* mesh : {&steel, &copper, &pins, &dampers, &bridge}) {
    if (mesh->positions.empty()) continue;
    TransformMesh(X_WK_, mesh);
    scene_->AddMesh(*mesh);
    case_meshes_.push_back(std::move(*mesh));
  }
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
