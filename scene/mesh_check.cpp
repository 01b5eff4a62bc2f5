// Mesh soundness checks: edge maps for topology, a uniform grid for triangle pairs.
#include "scene/mesh_check.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>
#include <vector>

namespace ph::scene {
namespace {

// Whether segment [p, q] crosses the interior of triangle (a, b, c) (Möller & Trumbore).
bool SegmentCrosses(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  constexpr double kEps = 1e-9;
  const Eigen::Vector3d d = q - p, e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  const double scale = e1.norm() * e2.norm() * d.norm();
  if (std::abs(det) <= 1e-12 * scale) return false;  // parallel or coplanar
  const Eigen::Vector3d s = p - a;
  const double u = s.dot(h) / det;
  if (u <= kEps || u >= 1 - kEps) return false;
  const Eigen::Vector3d g = s.cross(e1);
  const double v = d.dot(g) / det;
  if (v <= kEps || u + v >= 1 - kEps) return false;
  const double t = e2.dot(g) / det;
  return t > kEps && t < 1 - kEps;
}

bool TrianglesCross(const IndexedMesh& ma, int fa, const IndexedMesh& mb, int fb, bool same) {
  const auto& ta = ma.triangles[fa];
  const auto& tb = mb.triangles[fb];
  int shared = 0, sa = -1, sb = -1;
  if (same) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (ta[i] == tb[j]) {
          ++shared;
          sa = i;
          sb = j;
        }
      }
    }
  }
  if (shared >= 2) return false;
  const Eigen::Vector3d* A[3] = {&ma.positions[ta[0]], &ma.positions[ta[1]], &ma.positions[ta[2]]};
  const Eigen::Vector3d* B[3] = {&mb.positions[tb[0]], &mb.positions[tb[1]], &mb.positions[tb[2]]};
  for (int i = 0; i < 3; ++i) {
    // With a shared vertex only the edges away from it can cross the other triangle.
    if (shared == 1 && (i == sa || (i + 1) % 3 == sa)) continue;
    if (SegmentCrosses(*A[i], *A[(i + 1) % 3], *B[0], *B[1], *B[2])) return true;
  }
  for (int i = 0; i < 3; ++i) {
    if (shared == 1 && (i == sb || (i + 1) % 3 == sb)) continue;
    if (SegmentCrosses(*B[i], *B[(i + 1) % 3], *A[0], *A[1], *A[2])) return true;
  }
  return false;
}

struct Box {
  Eigen::Vector3d lo, hi;
};
Box TriangleBox(const IndexedMesh& m, int f) {
  Box b{Eigen::Vector3d::Constant(1e30), Eigen::Vector3d::Constant(-1e30)};
  for (uint32_t v : m.triangles[f]) {
    b.lo = b.lo.cwiseMin(m.positions[v]);
    b.hi = b.hi.cwiseMax(m.positions[v]);
  }
  return b;
}

// Calls visit(i, j) once for every pair of a's triangle i and b's triangle j whose boxes meet.
template <typename Visit>
void ForEachNearPair(const IndexedMesh& a, const IndexedMesh& b, bool same, Visit visit) {
  if (a.triangles.empty() || b.triangles.empty()) return;
  double mean = 0.0;
  for (size_t f = 0; f < a.triangles.size(); ++f) {
    const Box bx = TriangleBox(a, static_cast<int>(f));
    mean += (bx.hi - bx.lo).maxCoeff();
  }
  const double cell = std::max(2.0 * mean / a.triangles.size(), 1e-9);
  auto key = [](int x, int y, int z) {
    return (static_cast<int64_t>(x) * 73856093) ^ (static_cast<int64_t>(y) * 19349663) ^
           (static_cast<int64_t>(z) * 83492791);
  };
  auto range = [&](const Box& bx, Eigen::Vector3i* lo, Eigen::Vector3i* hi) {
    for (int i = 0; i < 3; ++i) {
      (*lo)[i] = static_cast<int>(std::floor(bx.lo[i] / cell));
      (*hi)[i] = static_cast<int>(std::floor(bx.hi[i] / cell));
    }
  };
  std::unordered_map<int64_t, std::vector<int>> grid;
  std::vector<Box> boxes_b(b.triangles.size());
  for (size_t f = 0; f < b.triangles.size(); ++f) {
    boxes_b[f] = TriangleBox(b, static_cast<int>(f));
    Eigen::Vector3i lo, hi;
    range(boxes_b[f], &lo, &hi);
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int z = lo[2]; z <= hi[2]; ++z)
          grid[key(x, y, z)].push_back(static_cast<int>(f));
  }
  for (size_t f = 0; f < a.triangles.size(); ++f) {
    const Box ba = TriangleBox(a, static_cast<int>(f));
    Eigen::Vector3i lo, hi;
    range(ba, &lo, &hi);
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int z = lo[2]; z <= hi[2]; ++z) {
          auto it = grid.find(key(x, y, z));
          if (it == grid.end()) continue;
          for (int g : it->second) {
            if (same && g <= static_cast<int>(f)) continue;
            const Box& bb = boxes_b[g];
            if ((ba.lo.array() > bb.hi.array()).any() || (bb.lo.array() > ba.hi.array()).any())
              continue;
            // Visit the pair only in the cell holding the low corner of the boxes' overlap.
            const Eigen::Vector3d o = ba.lo.cwiseMax(bb.lo);
            if (static_cast<int>(std::floor(o[0] / cell)) != x ||
                static_cast<int>(std::floor(o[1] / cell)) != y ||
                static_cast<int>(std::floor(o[2] / cell)) != z)
              continue;
            visit(static_cast<int>(f), g);
          }
        }
  }
}

}  // namespace

std::string CheckClosedManifold(const IndexedMesh& mesh) {
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  const uint64_t n = mesh.positions.size();
  for (const auto& t : mesh.triangles) {
    for (int i = 0; i < 3; ++i) {
      if (t[i] >= n) return "an index out of range";
      if (t[i] == t[(i + 1) % 3]) return "a triangle with a repeated vertex";
      if (++directed[t[i] * n + t[(i + 1) % 3]] > 1) return "an edge used twice in one direction";
    }
  }
  for (const auto& [k, count] : directed) {
    if (!directed.count((k % n) * n + k / n)) return "an edge with one triangle (a hole)";
  }
  // One fan per vertex: walk the triangles around each vertex by their edges.
  std::vector<std::vector<uint32_t>> around(n);
  for (uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    for (uint32_t v : mesh.triangles[f])
      around[v].push_back(f);
  }
  for (uint32_t v = 0; v < n; ++v) {
    if (around[v].empty()) return "a vertex no triangle uses";
    // next[w] = the vertex after w around v, from each triangle (v, w, x) in winding order.
    std::map<uint32_t, uint32_t> next;
    for (uint32_t f : around[v]) {
      const auto& t = mesh.triangles[f];
      const int i = t[0] == v ? 0 : t[1] == v ? 1 : 2;
      next[t[(i + 1) % 3]] = t[(i + 2) % 3];
    }
    uint32_t w = next.begin()->first;
    size_t steps = 0;
    do {
      w = next[w];
      ++steps;
    } while (w != next.begin()->first && steps <= next.size());
    if (steps != next.size()) return "a vertex where two fans of triangles meet";
  }
  return "";
}

double MinTriangleQuality(const IndexedMesh& mesh) {
  double q_min = 1.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.positions[t[0]], &b = mesh.positions[t[1]],
                          &c = mesh.positions[t[2]];
    const double l = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
    const double q = l > 0 ? 2.0 * std::sqrt(3.0) * (b - a).cross(c - a).norm() / l : 0.0;
    q_min = std::min(q_min, q);
  }
  return q_min;
}

std::vector<std::pair<int, int>> FindSelfIntersections(const IndexedMesh& mesh) {
  std::vector<std::pair<int, int>> pairs;
  ForEachNearPair(mesh, mesh, true, [&](int f, int g) {
    if (TrianglesCross(mesh, f, mesh, g, true)) pairs.emplace_back(f, g);
  });
  return pairs;
}

int CountSelfIntersections(const IndexedMesh& mesh) {
  return static_cast<int>(FindSelfIntersections(mesh).size());
}

int CountIntersections(const IndexedMesh& a, const IndexedMesh& b) {
  int count = 0;
  ForEachNearPair(a, b, false, [&](int f, int g) { count += TrianglesCross(a, f, b, g, false); });
  return count;
}

double SignedVolume(const IndexedMesh& mesh) {
  double v = 0.0;
  for (const auto& t : mesh.triangles)
    v += mesh.positions[t[0]].dot(mesh.positions[t[1]].cross(mesh.positions[t[2]]));
  return v / 6.0;
}

ClosestPoint FindClosestPoint(const IndexedMesh& mesh, const Eigen::Vector3d& p) {
  // Ericson, Real-Time Collision Detection, §5.1.5.
  auto closest = [](const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& c) -> Eigen::Vector3d {
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = x - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Eigen::Vector3d bp = x - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    const Eigen::Vector3d cp = x - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
      return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
  };
  ClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    const Eigen::Vector3d q =
        closest(p, mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
    const double d = (q - p).norm();
    if (d < best.distance) {
      best = {q, static_cast<int>(f), d};
    }
  }
  return best;
}

}  // namespace ph::scene
