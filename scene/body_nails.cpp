// Nails as lens-shaped shells: an outer and an inner sheet over a superelliptic outline on the
// dorsal skin, sharing their rim.
#include "scene/body_nails.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

#include "core/check.h"
#include "scene/mesh_check.h"
#include "scene/skeleton.h"

namespace ph::scene {
namespace {

// The skin point under local (x, y) of the distal frame, found by sphere tracing along −Z.
Eigen::Vector3d SkinBelow(const BodySdf& sdf, const Eigen::Matrix3d& R, const Eigen::Vector3d& o,
                          double x, double y, double start_z) {
  const Eigen::Vector3d down = -R.col(2);
  Eigen::Vector3d p = o + R * Eigen::Vector3d(x, y, start_z);
  double f = sdf.Eval(p);
  PH_CHECK(f > 0);
  for (int i = 0; i < 200 && f > 1e-7; ++i) {
    p += down * f;
    f = sdf.Eval(p);
  }
  // Polish with secant steps along the ray (the field is not exactly a distance).
  for (int i = 0; i < 3; ++i) {
    const double g = (sdf.Eval(p + down * 1e-6) - f) / 1e-6;
    if (std::abs(g) < 1e-3) break;
    p -= down * (f / g);
    f = sdf.Eval(p);
  }
  return p;
}

int DistalJoint(int finger) {
  return solver::FingerFirstJoint(finger) + 3;
}

}  // namespace

IndexedMesh BuildNail(const solver::ArmModel& model, const solver::ArmData& rest,
                      const BodySdf& sdf, int finger, double height_m) {
  const solver::ArmModelOptions& o = model.options();
  const double hl = o.hand_length_mm * 1e-3;
  const double s = hl / 0.19;
  const int j = DistalJoint(finger);
  const Eigen::Matrix3d& R = rest.R_KJ[j];
  const Eigen::Vector3d& origin = rest.p_KJ[j];
  const double dl = (FingertipEnd(model, rest, finger) - origin).norm();
  // Outline: a superellipse over the distal 55 % of the phalanx, about 70 % of its width.
  constexpr double kBreadth[5] = {0.0195, 0.0150, 0.0155, 0.0145, 0.0130};
  const double x_c = 0.57 * dl, a = 0.28 * dl, b = 0.36 * kBreadth[finger - 1] * s;
  const double tuck = 0.25e-3 * s;
  constexpr int kRings = 10, kAround = 48;
  constexpr double kExponent = 3.0;

  IndexedMesh m;
  auto ring_rho = [&](int i) { return 1.0 - std::pow(1.0 - static_cast<double>(i) / kRings, 1.5); };
  auto point = [&](double rho, double phi, double offset) {
    const double c = std::cos(phi), sn = std::sin(phi);
    const double x = x_c + a * rho * std::copysign(std::pow(std::abs(c), 2.0 / kExponent), c);
    const double y = b * rho * std::copysign(std::pow(std::abs(sn), 2.0 / kExponent), sn);
    const Eigen::Vector3d p = SkinBelow(sdf, R, origin, x, y, 0.02 * s);
    return Eigen::Vector3d(p + sdf.Gradient(p).normalized() * offset);
  };
  auto outer = [&](double rho) {
    return -tuck + (height_m + tuck) * std::sqrt(std::max(0.0, 1.0 - std::pow(rho, 6)));
  };
  // Vertices: outer centre, outer rings 1..kRings−1, the shared rim, inner rings, inner centre.
  m.positions.push_back(point(0, 0, outer(0)));
  for (int i = 1; i < kRings; ++i) {
    for (int k = 0; k < kAround; ++k)
      m.positions.push_back(
          point(ring_rho(i), 2 * std::numbers::pi * k / kAround, outer(ring_rho(i))));
  }
  for (int k = 0; k < kAround; ++k)
    m.positions.push_back(point(1.0, 2 * std::numbers::pi * k / kAround, -tuck));
  for (int i = kRings - 1; i >= 1; --i) {
    for (int k = 0; k < kAround; ++k)
      m.positions.push_back(point(ring_rho(i), 2 * std::numbers::pi * k / kAround, -tuck));
  }
  m.positions.push_back(point(0, 0, -tuck));
  const uint32_t last = static_cast<uint32_t>(m.positions.size() - 1);
  // Rings 0 .. 2·kRings−2 in order (ring r starts at 1 + r·kAround).
  auto ring = [&](int r, int k) { return static_cast<uint32_t>(1 + r * kAround + (k % kAround)); };
  const int rings = 2 * kRings - 1;
  for (int k = 0; k < kAround; ++k) {
    m.triangles.push_back({0, ring(0, k), ring(0, k + 1)});
    m.triangles.push_back({last, ring(rings - 1, k + 1), ring(rings - 1, k)});
  }
  for (int r = 0; r + 1 < rings; ++r) {
    for (int k = 0; k < kAround; ++k) {
      m.triangles.push_back({ring(r, k), ring(r + 1, k), ring(r + 1, k + 1)});
      m.triangles.push_back({ring(r, k), ring(r + 1, k + 1), ring(r, k + 1)});
    }
  }
  OrientOutward(&m);
  return m;
}

std::vector<Eigen::Vector3d> VertexNormals(const IndexedMesh& mesh) {
  std::vector<Eigen::Vector3d> n(mesh.positions.size(), Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d fn = (mesh.positions[t[1]] - mesh.positions[t[0]])
                                   .cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (uint32_t v : t)
      n[v] += fn;
  }
  for (Eigen::Vector3d& v : n) {
    const double l = v.norm();
    v = l > 0 ? Eigen::Vector3d(v / l) : Eigen::Vector3d::UnitY();
  }
  return n;
}

void OrientOutward(IndexedMesh* mesh) {
  if (SignedVolume(*mesh) >= 0) return;
  for (auto& t : mesh->triangles)
    std::swap(t[1], t[2]);
}

}  // namespace ph::scene
