// Synthetic meshes for the skinning tests: closed tubes along a bent polyline (a limb around
// a bone chain), tagged with the bone whose part each vertex is.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <vector>

#include "raytrace/vec.h"
#include "scene/skeleton.h"
#include "solver/arm_model.h"

namespace ph::scene::testing {

struct TestMesh {
  std::vector<raytrace::Vec3> positions, normals;
  std::vector<uint32_t> indices;
  std::vector<uint8_t> bone_hint;
};

inline raytrace::Vec3 ToVec3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
inline Eigen::Vector3d ToEigen(const raytrace::Vec3& v) {
  return {v.x, v.y, v.z};
}

// A closed tube through the polyline `points` (m): rings every `step` m of arc length, `sides`
// vertices a ring, radius radius(s) at arc length s, a fan cap at each end. The ring planes turn
// smoothly through each corner (their normal blends the two segment directions within `blend`
// m of it); `up` fixes the roll of the first ring. hint(s) gives the bone of the vertices of
// the ring at arc length s. Appends to `mesh`.
inline void AppendTube(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& up,
                       double step, int sides, double blend,
                       const std::function<double(double)>& radius,
                       const std::function<int(double)>& hint, TestMesh* mesh) {
  std::vector<double> arc(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i)
    arc[i] = arc[i - 1] + (points[i] - points[i - 1]).norm();
  const double total = arc.back();
  const int rings = std::max(2, static_cast<int>(std::ceil(total / step)) + 1);
  auto dir = [&](std::size_t seg) { return (points[seg + 1] - points[seg]).normalized(); };
  const uint32_t base = static_cast<uint32_t>(mesh->positions.size());
  Eigen::Vector3d side_ref = up;
  Eigen::Vector3d first_t = Eigen::Vector3d::UnitX(), last_t = first_t;
  for (int r = 0; r < rings; ++r) {
    const double s = total * r / (rings - 1);
    std::size_t seg = 0;
    while (seg + 2 < points.size() && s > arc[seg + 1])
      ++seg;
    const Eigen::Vector3d c = points[seg] + dir(seg) * (s - arc[seg]);
    // Tangent: blend with the previous/next segment near a corner.
    Eigen::Vector3d t = dir(seg);
    if (seg > 0 && s - arc[seg] < blend) {
      const double a = 0.5 * (1.0 - (s - arc[seg]) / blend);
      t = ((1 - a) * dir(seg) + a * dir(seg - 1)).normalized();
    } else if (seg + 2 < points.size() && arc[seg + 1] - s < blend) {
      const double a = 0.5 * (1.0 - (arc[seg + 1] - s) / blend);
      t = ((1 - a) * dir(seg) + a * dir(seg + 1)).normalized();
    }
    // Parallel transport of the roll reference.
    const Eigen::Vector3d e1 = (side_ref - side_ref.dot(t) * t).normalized();
    const Eigen::Vector3d e2 = t.cross(e1);
    side_ref = e1;
    if (r == 0) first_t = t;
    last_t = t;
    const double rad = radius(s);
    for (int k = 0; k < sides; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / sides;
      const Eigen::Vector3d n = std::cos(phi) * e1 + std::sin(phi) * e2;
      mesh->positions.push_back(ToVec3(c + rad * n));
      mesh->normals.push_back(ToVec3(n));
      mesh->bone_hint.push_back(static_cast<uint8_t>(hint(s)));
    }
  }
  for (int r = 0; r + 1 < rings; ++r) {
    for (int k = 0; k < sides; ++k) {
      const uint32_t a = base + r * sides + k, b = base + r * sides + (k + 1) % sides;
      const uint32_t c = a + sides, d = b + sides;
      mesh->indices.insert(mesh->indices.end(), {a, b, d, a, d, c});
    }
  }
  // Caps: a centre vertex at each end.
  const uint32_t c0 = static_cast<uint32_t>(mesh->positions.size());
  mesh->positions.push_back(ToVec3(points.front()));
  mesh->normals.push_back(ToVec3(-first_t));
  mesh->bone_hint.push_back(static_cast<uint8_t>(hint(0.0)));
  const uint32_t c1 = c0 + 1;
  mesh->positions.push_back(ToVec3(points.back()));
  mesh->normals.push_back(ToVec3(last_t));
  mesh->bone_hint.push_back(static_cast<uint8_t>(hint(total)));
  const uint32_t last = base + (rings - 1) * sides;
  for (int k = 0; k < sides; ++k) {
    const uint32_t k1 = (k + 1) % sides;
    mesh->indices.insert(mesh->indices.end(), {c0, base + k1, base + static_cast<uint32_t>(k)});
    mesh->indices.insert(mesh->indices.end(), {c1, last + static_cast<uint32_t>(k), last + k1});
  }
}

// The segment index of arc length s along a polyline with these cumulative joint arc lengths.
inline int SegmentAt(const std::vector<double>& joint_arc, double s) {
  int i = 0;
  while (i + 1 < static_cast<int>(joint_arc.size()) && s >= joint_arc[i + 1])
    ++i;
  return i;
}

// A tube body around the rest-pose bone segments of a real arm model: one tube shoulder →
// elbow → wrist → middle MCP (hints 27, 2, 4, 6), one per digit from inside the palm to the
// fingertip (hints 6, then the digit's bones; MCP abduction hints 11.. to exercise the stack
// mapping). The distal tubes have the pad depth as radius, so the fingertip pads lie on them.
inline TestMesh ModelArmMesh(const solver::ArmModel& model, double step = 0.001, int sides = 24) {
  const std::array<BoneSegment, kNumBones> s = ComputeBoneSegments(model, RestPose(model));
  const solver::ArmModelOptions& o = model.options();
  const double pad_radius = o.pad_depth_ratio * o.hand_length_mm * 1e-3;
  TestMesh mesh;
  const Eigen::Vector3d shoulder = s[kBaseBone].head;
  const std::vector<Eigen::Vector3d> arm = {shoulder, s[4].head, s[6].head, s[6].tail};
  const double l_upper = (arm[1] - arm[0]).norm();
  const double l_fore = (arm[2] - arm[1]).norm();
  AppendTube(
      arm, Eigen::Vector3d::UnitY(), 2 * step, 2 * sides, 0.02,
      [&](double a) {
        if (a < l_upper) return 0.045 - 0.01 * a / l_upper;
        if (a < l_upper + l_fore) return 0.035 - 0.012 * (a - l_upper) / l_fore;
        return 0.022;
      },
      [&](double a) {
        if (a < 0.01) return kBaseBone;
        if (a < l_upper) return a < 0.1 ? 0 : 2;
        if (a < l_upper + l_fore) return a < l_upper + 0.05 ? 3 : 4;
        return a < l_upper + l_fore + 0.01 ? 5 : 6;
      },
      &mesh);
  for (int digit = 1; digit <= 5; ++digit) {
    const int first = solver::FingerFirstJoint(digit);
    // Thumb: bones 7/8 (CMC), 9, 10; long finger: 11/12 (MCP), 13, 14.
    const int prox = digit == 1 ? 8 : first + 1;
    const Eigen::Vector3d root = s[prox].head;
    const Eigen::Vector3d back = root + (s[6].head - root).normalized() * 0.015;
    std::vector<Eigen::Vector3d> pts = {back, root, s[prox + 1].head, s[prox + 2].head,
                                        s[prox + 2].tail};
    std::vector<double> joint_arc = {0.0};
    for (std::size_t i = 1; i < pts.size(); ++i)
      joint_arc.push_back(joint_arc.back() + (pts[i] - pts[i - 1]).norm());
    const double r0 = digit == 1 ? 0.011 : (digit == 5 ? 0.0075 : 0.0085);
    AppendTube(
        pts, Eigen::Vector3d::UnitY(), step, sides, 0.004,
        [&](double a) {
          const int seg = SegmentAt(joint_arc, a);
          if (seg >= 3) return pad_radius;
          // Taper to the distal tube's radius at the DIP.
          const double u = a / joint_arc[3];
          return r0 + (pad_radius - r0) * u;
        },
        [&](double a) {
          const int seg = SegmentAt(joint_arc, a);
          if (seg == 0) return 6;
          if (seg == 1 && digit != 1 && a < joint_arc[1] + 0.004) return first;
          return prox + seg - 1;
        },
        &mesh);
  }
  return mesh;
}

}  // namespace ph::scene::testing
