// Camera presets: a direction per preset, and the distance and aim that fit the used keys.
#include "scene/camera_rig.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace ph::scene {
namespace {

using raytrace::Vec3;

// The widest view a preset may widen to when its distance is capped: 120 degrees vertically.
const double kMaxTanY = std::tan(60 * M_PI / 180);

Vec3 ToVec3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

// The camera basis of raytrace::Camera for a view direction: right, up, forward (unit, W).
struct Basis {
  Eigen::Vector3d right, up, forward;
};

Basis MakeBasis(const Eigen::Vector3d& forward, const Eigen::Vector3d& world_up) {
  Basis b;
  b.forward = forward.normalized();
  b.right = b.forward.cross(world_up).normalized();
  b.up = b.right.cross(b.forward);
  return b;
}

// The largest |NDC| coordinate over the corners seen from `eye` (x scaled by the aspect), or
// infinity when a corner is behind the eye; and the centre of their image's bounding box.
double Extent(const std::array<Eigen::Vector3d, 8>& corners, const Eigen::Vector3d& eye,
              const Basis& b, double tan_y, double aspect, Eigen::Vector2d* centre) {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  if (centre != nullptr) centre->setZero();
  for (const auto& p : corners) {
    const Eigen::Vector3d d = p - eye;
    const double z = d.dot(b.forward);
    if (z <= 1e-3) return INFINITY;
    const Eigen::Vector2d ndc(d.dot(b.right) / (z * tan_y * aspect), d.dot(b.up) / (z * tan_y));
    lo = lo.cwiseMin(ndc);
    hi = hi.cwiseMax(ndc);
  }
  if (centre != nullptr) *centre = 0.5 * (lo + hi);
  return std::max(hi.cwiseAbs().maxCoeff(), lo.cwiseAbs().maxCoeff());
}

}  // namespace

CameraPreset ParseCameraPreset(const std::string& name) {
  if (name == "overhead") return CameraPreset::kOverhead;
  if (name == "player") return CameraPreset::kPlayer;
  if (name == "side") return CameraPreset::kSide;
  if (name == "closeup-right") return CameraPreset::kCloseupRight;
  throw Error("unknown camera preset '" + name +
              "'; choose overhead, player, side or closeup-right");
}

std::string CameraPresetName(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::kOverhead:
      return "overhead";
    case CameraPreset::kPlayer:
      return "player";
    case CameraPreset::kSide:
      return "side";
    case CameraPreset::kCloseupRight:
      return "closeup-right";
  }
  return "overhead";
}

const CameraPresetOptions& PresetOptions(const CameraRigOptions& options, CameraPreset preset) {
  switch (preset) {
    case CameraPreset::kOverhead:
      return options.overhead;
    case CameraPreset::kPlayer:
      return options.player;
    case CameraPreset::kSide:
      return options.side;
    case CameraPreset::kCloseupRight:
      return options.closeup_right;
  }
  return options.overhead;
}

std::array<Eigen::Vector3d, 8> FramedBox(CameraPreset preset, const CameraRigOptions& options,
                                         const solver::Keyboard& keyboard, int lowest_pitch,
                                         int highest_pitch) {
  int lo = std::clamp(std::min(lowest_pitch, highest_pitch), solver::kLowestPitch,
                      solver::kHighestPitch);
  int hi = std::clamp(std::max(lowest_pitch, highest_pitch), solver::kLowestPitch,
                      solver::kHighestPitch);
  if (preset == CameraPreset::kCloseupRight) {
    lo = std::max(lo, hi - std::max(0, options.closeup_span_semitones));
  }
  lo = std::max(solver::kLowestPitch, lo - std::max(0, options.margin_semitones));
  hi = std::min(solver::kHighestPitch, hi + std::max(0, options.margin_semitones));
  const CameraPresetOptions& p = PresetOptions(options, preset);
  double x0 = 1e300, x1 = -1e300, z0 = 0, z1 = 0, y1 = 0;
  for (int pitch = lo; pitch <= hi; ++pitch) {
    const solver::Key& k = keyboard.key(pitch);
    x0 = std::min({x0, k.front_x_min, k.back_x_min});
    x1 = std::max({x1, k.front_x_max, k.back_x_max});
    z0 = std::min(z0, k.back_z);
    z1 = std::max(z1, k.front_z);
    y1 = std::max(y1, k.top_y);
  }
  // The box starts a little below the white tops so that the key fronts are in.
  const double y0 = -0.5 * keyboard.options().white_height_m;
  y1 = std::max(y1, p.reach_above_m);
  z1 += p.reach_toward_player_m;
  z0 -= p.reach_behind_m;
  std::array<Eigen::Vector3d, 8> corners;
  for (int i = 0; i < 8; ++i) {
    corners[i] = {i & 1 ? x1 : x0, i & 2 ? y1 : y0, i & 4 ? z1 : z0};
  }
  return corners;
}

raytrace::CameraParams FrameCamera(CameraPreset preset, const CameraRigOptions& options,
                                   const solver::Keyboard& keyboard,
                                   const raytrace::Transform& X_WK, int lowest_pitch,
                                   int highest_pitch, double aspect) {
  const CameraPresetOptions& p = PresetOptions(options, preset);
  if (!(aspect > 0) || !(p.fov_y_deg > 1 && p.fov_y_deg < 170) ||
      !(p.margin >= 0 && p.margin < 0.5) || !(std::abs(p.elevation_deg) < 89)) {
    throw Error("camera preset " + CameraPresetName(preset) +
                ": needs aspect > 0, fov_y_deg in (1, 170), margin in [0, 0.5) and "
                "|elevation_deg| < 89");
  }
  // Everything in W from here on.
  std::array<Eigen::Vector3d, 8> corners =
      FramedBox(preset, options, keyboard, lowest_pitch, highest_pitch);
  auto to_W = [&](const Eigen::Vector3d& v, bool point) {
    const Vec3 w = point ? X_WK.Point(ToVec3(v)) : X_WK.Vector(ToVec3(v));
    return Eigen::Vector3d(w.x, w.y, w.z);
  };
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (auto& c : corners) {
    c = to_W(c, true);
    centre += c / 8;
  }
  const double az = p.azimuth_deg * M_PI / 180, el = p.elevation_deg * M_PI / 180;
  const Eigen::Vector3d to_eye =
      to_W({std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)}, false)
          .normalized();
  const Eigen::Vector3d world_up = to_W({0, 1, 0}, false);
  const Basis b = MakeBasis(-to_eye, world_up);
  double tan_y = std::tan(0.5 * p.fov_y_deg * M_PI / 180);
  const double limit = 1 - p.margin;

  // Alternate: the nearest distance that fits (bisection; the extent shrinks with distance),
  // or at the preset's least or greatest distance the view that just fits (the extent scales
  // as 1 / tan_y); then a shift of the aim that centres the image of the box.
  const double tan_y0 = tan_y;
  const double min_distance = std::max(p.min_distance_m, 1e-3);
  const double max_distance = std::max(p.max_distance_m, min_distance);
  Eigen::Vector3d target = centre;
  double distance = 1;
  auto fit = [&] {
    double near = 1e-3, far = 1e3;
    for (int it = 0; it < 100; ++it) {
      const double mid = std::sqrt(near * far);
      const double e = Extent(corners, target + mid * to_eye, b, tan_y0, aspect, nullptr);
      (e <= limit ? far : near) = mid;
    }
    distance = far;
    tan_y = tan_y0;
    if (distance < min_distance || distance > max_distance) {
      distance = std::clamp(distance, min_distance, max_distance);
      const double e = Extent(corners, target + distance * to_eye, b, tan_y0, aspect, nullptr);
      if (std::isfinite(e)) tan_y = std::min(tan_y0 * e / limit, kMaxTanY);
    }
  };
  fit();
  for (int round = 0; round < 50; ++round) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    Extent(corners, target + distance * to_eye, b, tan_y, aspect, &c);
    if (c.cwiseAbs().maxCoeff() < 1e-6) break;
    target += c.x() * distance * tan_y * aspect * b.right + c.y() * distance * tan_y * b.up;
    fit();
  }

  raytrace::CameraParams params;
  params.eye = ToVec3(target + distance * to_eye);
  params.look_at = ToVec3(target);
  params.up = ToVec3(world_up);
  params.fov_y_deg = static_cast<float>(2 * std::atan(tan_y) * 180 / M_PI);
  params.aperture_radius_m = static_cast<float>(p.aperture_radius_m);
  params.focus_distance_m = 0;
  return params;
}

}  // namespace ph::scene
