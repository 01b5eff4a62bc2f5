// Swept rectilinear outlines with filleted top edges: keys and case boxes.
#include "scene/key_mesh.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numeric>

#include "core/check.h"

namespace ph::scene {
namespace {

using raytrace::Vec3;

// The side an edge from a to b faces: its outward normal is (−dz, dx) for a counter-clockwise
// outline seen from +y (x right, z toward the viewer's bottom).
OutlineSide SideOf(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const Eigen::Vector2d n(-e.y(), e.x());
  if (std::abs(n.x()) >= std::abs(n.y())) return n.x() > 0 ? kSidePlusX : kSideMinusX;
  return n.y() > 0 ? kSideFront : kSideBack;
}

Eigen::Vector2d SideNormal(OutlineSide s) {
  switch (s) {
    case kSidePlusX:
      return {1, 0};
    case kSideMinusX:
      return {-1, 0};
    case kSideFront:
      return {0, 1};
    case kSideBack:
      return {0, -1};
  }
  return {0, 0};
}

// The y component of the cross product of the (x, z) vectors u and v embedded in 3-D: positive
// when v turns counter-clockwise from u seen from +y.
double CrossY(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.y() * v.x() - u.x() * v.y();
}

// Ear clipping of a simple polygon, counter-clockwise seen from +y; triangles as index
// triples, counter-clockwise too.
std::vector<uint32_t> Triangulate(const std::vector<Eigen::Vector2d>& p) {
  std::vector<int> left(p.size());
  std::iota(left.begin(), left.end(), 0);
  std::vector<uint32_t> tris;
  while (left.size() > 3) {
    const int m = static_cast<int>(left.size());
    bool clipped = false;
    for (int k = 0; k < m && !clipped; ++k) {
      const int a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
      if (CrossY(p[b] - p[a], p[c] - p[b]) <= 1e-14) continue;  // reflex or flat
      bool empty = true;
      for (int q : left) {
        if (q == a || q == b || q == c) continue;
        if (CrossY(p[b] - p[a], p[q] - p[a]) >= 0 && CrossY(p[c] - p[b], p[q] - p[b]) >= 0 &&
            CrossY(p[a] - p[c], p[q] - p[c]) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      tris.insert(tris.end(),
                  {static_cast<uint32_t>(a), static_cast<uint32_t>(b), static_cast<uint32_t>(c)});
      left.erase(left.begin() + k);
      clipped = true;
    }
    PH_CHECK_MSG(clipped, "the outline is not a simple counter-clockwise polygon");
  }
  tris.insert(tris.end(), {static_cast<uint32_t>(left[0]), static_cast<uint32_t>(left[1]),
                           static_cast<uint32_t>(left[2])});
  return tris;
}

// The outline's corners moved inward by the ring's insets: each corner lies where the two
// offset edges through it meet (exact for perpendicular edges, convex or reflex).
std::vector<Eigen::Vector2d> InsetOutline(const std::vector<Eigen::Vector2d>& outline,
                                          const std::vector<OutlineSide>& sides,
                                          const ProfileRing& ring) {
  const size_t n = outline.size();
  std::vector<Eigen::Vector2d> out(n);
  for (size_t i = 0; i < n; ++i) {
    const OutlineSide in = sides[(i + n - 1) % n], next = sides[i];
    out[i] = outline[i] - ring.inset[in] * SideNormal(in) - ring.inset[next] * SideNormal(next);
  }
  return out;
}

Vec3 ToVec3(const Eigen::Vector2d& xz, double y) {
  return {static_cast<float>(xz.x()), static_cast<float>(y), static_cast<float>(xz.y())};
}

Vec3 RingNormal(const ProfileRing& ring, OutlineSide side) {
  const Eigen::Vector2d h = SideNormal(side) * ring.normal[side].x();
  const Eigen::Vector3d n(h.x(), ring.normal[side].y(), h.y());
  const Eigen::Vector3d u = n.normalized();
  return {static_cast<float>(u.x()), static_cast<float>(u.y()), static_cast<float>(u.z())};
}

void AddCap(const std::vector<Eigen::Vector2d>& ring, double y, bool top,
            raytrace::TriangleMesh* mesh) {
  const uint32_t base = static_cast<uint32_t>(mesh->positions.size());
  for (const auto& p : ring) {
    mesh->positions.push_back(ToVec3(p, y));
    mesh->normals.push_back(Vec3(0, top ? 1.0f : -1.0f, 0));
  }
  const std::vector<uint32_t> tris = Triangulate(ring);
  for (size_t t = 0; t < tris.size(); t += 3) {
    mesh->indices.push_back(base + tris[t]);
    mesh->indices.push_back(base + (top ? tris[t + 1] : tris[t + 2]));
    mesh->indices.push_back(base + (top ? tris[t + 2] : tris[t + 1]));
  }
}

// The walls of a loop (counter-clockwise seen from +y) from ya up to yb, facing away from the
// loop's inside when `outward`, toward it otherwise: one quad an edge, the normal at a corner
// shared by both edges when they turn by less than crease_deg, each edge's own otherwise.
void AddWalls(const std::vector<Eigen::Vector2d>& loop, double ya, double yb, bool outward,
              double crease_deg, raytrace::TriangleMesh* mesh) {
  const size_t n = loop.size();
  const double cos_crease = std::cos(crease_deg * M_PI / 180);
  std::vector<Eigen::Vector2d> edge_n(n);  // outward, (x, z)
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e = loop[(i + 1) % n] - loop[i];
    edge_n[i] = Eigen::Vector2d(-e.y(), e.x()).normalized();
  }
  auto corner = [&](size_t i, size_t edge) {
    const Eigen::Vector2d& a = edge_n[(i + n - 1) % n];
    const Eigen::Vector2d& b = edge_n[i % n];
    const Eigen::Vector2d m = a.dot(b) >= cos_crease ? (a + b).normalized() : edge_n[edge];
    const float sign = outward ? 1.0f : -1.0f;
    return Vec3(sign * static_cast<float>(m.x()), 0, sign * static_cast<float>(m.y()));
  };
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    const uint32_t base = static_cast<uint32_t>(mesh->positions.size());
    mesh->positions.insert(mesh->positions.end(), {ToVec3(loop[i], ya), ToVec3(loop[j], ya),
                                                   ToVec3(loop[j], yb), ToVec3(loop[i], yb)});
    const Vec3 ni = corner(i, i), nj = corner(j, i);
    mesh->normals.insert(mesh->normals.end(), {ni, nj, nj, ni});
    if (outward) {
      mesh->indices.insert(mesh->indices.end(),
                           {base, base + 1, base + 2, base, base + 2, base + 3});
    } else {
      mesh->indices.insert(mesh->indices.end(),
                           {base, base + 2, base + 1, base, base + 3, base + 2});
    }
  }
}

}  // namespace

raytrace::TriangleMesh SweepOutline(const std::vector<Eigen::Vector2d>& outline,
                                    const std::vector<ProfileBand>& bands, int material) {
  PH_CHECK(outline.size() >= 4 && !bands.empty());
  const size_t n = outline.size();
  std::vector<OutlineSide> sides(n);
  for (size_t i = 0; i < n; ++i)
    sides[i] = SideOf(outline[i], outline[(i + 1) % n]);

  raytrace::TriangleMesh mesh;
  mesh.material = material;
  for (const ProfileBand& band : bands) {
    const std::vector<Eigen::Vector2d> lo = InsetOutline(outline, sides, band.lo);
    const std::vector<Eigen::Vector2d> hi = InsetOutline(outline, sides, band.hi);
    for (size_t i = 0; i < n; ++i) {
      const size_t j = (i + 1) % n;
      const OutlineSide s = sides[i];
      const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
      mesh.positions.insert(mesh.positions.end(),
                            {ToVec3(lo[i], band.lo.y), ToVec3(lo[j], band.lo.y),
                             ToVec3(hi[j], band.hi.y), ToVec3(hi[i], band.hi.y)});
      const Vec3 n_lo = RingNormal(band.lo, s), n_hi = RingNormal(band.hi, s);
      mesh.normals.insert(mesh.normals.end(), {n_lo, n_lo, n_hi, n_hi});
      mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  }
  AddCap(InsetOutline(outline, sides, bands.front().lo), bands.front().lo.y, false, &mesh);
  AddCap(InsetOutline(outline, sides, bands.back().hi), bands.back().hi.y, true, &mesh);
  return mesh;
}

std::vector<ProfileBand> FilletProfile(double bottom_y, double top_y, double bevel_m, int segments,
                                       const double lean_m[4], double lean_start_y) {
  PH_CHECK(top_y > bottom_y && bevel_m >= 0 && segments >= 1);
  const double r = std::min(bevel_m, 0.5 * (top_y - bottom_y));
  const double start = std::clamp(lean_start_y, bottom_y, top_y - r);
  double slope[4];
  for (int s = 0; s < 4; ++s)
    slope[s] = top_y > start ? lean_m[s] / (top_y - start) : 0;
  // The ring at height y on the walls, and on the fillet at angle phi (0 at the wall's top,
  // pi/2 on the top face): the fillet is the quarter round sheared along the lean.
  auto ring = [&](double y, double phi, bool leaning) {
    ProfileRing g;
    g.y = y;
    for (int s = 0; s < 4; ++s) {
      const double t = leaning ? slope[s] : 0;
      g.inset[s] = slope[s] * std::max(0.0, y - start) + r * (1 - std::cos(phi));
      g.normal[s] = {std::cos(phi), t * std::cos(phi) + std::sin(phi)};
    }
    return g;
  };
  std::vector<ProfileBand> bands;
  if (start > bottom_y) bands.push_back({ring(bottom_y, 0, false), ring(start, 0, false)});
  if (top_y - r > start) bands.push_back({ring(start, 0, true), ring(top_y - r, 0, true)});
  if (r > 0) {
    for (int k = 0; k < segments; ++k) {
      const double a = 0.5 * M_PI * k / segments, b = 0.5 * M_PI * (k + 1) / segments;
      bands.push_back(
          {ring(top_y - r + r * std::sin(a), a, true), ring(top_y - r + r * std::sin(b), b, true)});
    }
  }
  return bands;
}

raytrace::TriangleMesh BuildKeyMesh(const solver::Key& key, const solver::KeyboardOptions& layout,
                                    const PianoOptions& options, double anchor_x, int material) {
  std::vector<Eigen::Vector2d> outline = key.Outline();
  for (auto& p : outline)
    p.x() -= anchor_x;
  double lean[4] = {0, 0, 0, 0};
  double lean_start = key.bottom_y;
  double bevel = options.white_bevel_m;
  if (key.black) {
    const double taper = 0.5 * (layout.black_width_m - layout.black_top_width_m);
    lean[kSidePlusX] = lean[kSideMinusX] = taper;
    lean[kSideFront] = options.black_front_slope_m;
    lean_start = 0;  // the white tops: below them the black key hides between the white ones
    bevel = options.black_bevel_m;
  }
  return SweepOutline(
      outline,
      FilletProfile(key.bottom_y, key.top_y, bevel, options.bevel_segments, lean, lean_start),
      material);
}

raytrace::TriangleMesh BuildRoundedBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                                       double bevel_m, int segments, int material) {
  PH_CHECK((max - min).minCoeff() > 0);
  const std::vector<Eigen::Vector2d> outline = {
      {min.x(), max.z()}, {max.x(), max.z()}, {max.x(), min.z()}, {min.x(), min.z()}};
  const double lean[4] = {0, 0, 0, 0};
  const double r = std::min({bevel_m, 0.45 * (max.x() - min.x()), 0.45 * (max.z() - min.z())});
  return SweepOutline(outline, FilletProfile(min.y(), max.y(), r, segments, lean, min.y()),
                      material);
}

raytrace::TriangleMesh BuildRod(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m,
                                int sides, int material) {
  const Eigen::Vector3d d = b - a;
  const double length = d.norm();
  PH_CHECK(length > 0 && radius_m > 0 && sides >= 3);
  std::vector<Eigen::Vector2d> loop(sides);
  for (int k = 0; k < sides; ++k) {
    // Counter-clockwise seen from +y: x = cos, z = −sin.
    const double phi = 2 * M_PI * k / sides;
    loop[k] = radius_m * Eigen::Vector2d(std::cos(phi), -std::sin(phi));
  }
  // Smooth across every corner of the polygon (each turns by 360° / sides).
  raytrace::TriangleMesh rod = BuildPrism(loop, 0, length, material, 360.0 / sides + 1);
  // The prism's y onto the segment: a right-handed basis (e1, y, e1 × y), e1 ⟂ the segment.
  const Eigen::Vector3d y = d / length;
  const Eigen::Vector3d e1 = y.unitOrthogonal();
  const Eigen::Vector3d e3 = e1.cross(y);
  raytrace::Transform X;
  for (int r = 0; r < 3; ++r) {
    X.m[r][0] = static_cast<float>(e1[r]);
    X.m[r][1] = static_cast<float>(y[r]);
    X.m[r][2] = static_cast<float>(e3[r]);
    X.m[r][3] = static_cast<float>(a[r]);
  }
  TransformMesh(X, &rod);
  return rod;
}

void AppendMesh(const raytrace::TriangleMesh& part, raytrace::TriangleMesh* into) {
  if (into->positions.empty()) into->material = part.material;
  PH_CHECK(into->material == part.material && part.normals.size() == part.positions.size());
  const uint32_t base = static_cast<uint32_t>(into->positions.size());
  into->positions.insert(into->positions.end(), part.positions.begin(), part.positions.end());
  into->normals.insert(into->normals.end(), part.normals.begin(), part.normals.end());
  for (uint32_t i : part.indices)
    into->indices.push_back(base + i);
}

void TransformMesh(const raytrace::Transform& X, raytrace::TriangleMesh* mesh) {
  const raytrace::Transform X_inv = X.Inverse();
  for (auto& p : mesh->positions)
    p = X.Point(p);
  for (auto& n : mesh->normals)
    n = raytrace::Normalize(X_inv.TransposedVector(n));
}

raytrace::TriangleMesh BuildPrism(const std::vector<Eigen::Vector2d>& loop, double y0, double y1,
                                  int material, double crease_deg) {
  PH_CHECK(loop.size() >= 3 && y1 > y0);
  raytrace::TriangleMesh mesh;
  mesh.material = material;
  AddWalls(loop, y0, y1, true, crease_deg, &mesh);
  AddCap(loop, y0, false, &mesh);
  AddCap(loop, y1, true, &mesh);
  return mesh;
}

raytrace::TriangleMesh BuildTub(const std::vector<Eigen::Vector2d>& outer,
                                const std::vector<Eigen::Vector2d>& inner, double y0,
                                double y_floor, double y1, int material, double crease_deg) {
  PH_CHECK(outer.size() >= 3 && outer.size() == inner.size() && y0 < y_floor && y_floor < y1);
  raytrace::TriangleMesh mesh;
  mesh.material = material;
  AddWalls(outer, y0, y1, true, crease_deg, &mesh);
  AddWalls(inner, y_floor, y1, false, crease_deg, &mesh);
  AddCap(outer, y0, false, &mesh);
  AddCap(inner, y_floor, true, &mesh);
  // The rim's top: the band between the loops, point i of one facing point i of the other.
  const size_t n = outer.size();
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), {ToVec3(outer[i], y1), ToVec3(outer[j], y1),
                                                 ToVec3(inner[j], y1), ToVec3(inner[i], y1)});
    mesh.normals.insert(mesh.normals.end(), 4, Vec3(0, 1, 0));
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return mesh;
}

}  // namespace ph::scene
