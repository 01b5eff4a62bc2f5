// Sparse marching cubes: blocks of 8³ cells culled by the Lipschitz bound, sub-blocks of 2³
// likewise, one vertex per crossed grid edge, each cell's loops walked from its faces.
#include "scene/polygonize.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.h"

namespace ph::scene {
namespace {

constexpr int kB = 8;  // cells per block side
constexpr int kN = kB + 1;
constexpr float kUnset = std::numeric_limits<float>::quiet_NaN();

struct EdgeDef {
  int a, b, axis;
};
// Corner c of a cell is at (c & 1, c >> 1 & 1, c >> 2 & 1).
constexpr EdgeDef kEdges[12] = {{0, 1, 0}, {2, 3, 0}, {4, 5, 0}, {6, 7, 0}, {0, 2, 1}, {1, 3, 1},
                                {4, 6, 1}, {5, 7, 1}, {0, 4, 2}, {1, 5, 2}, {2, 6, 2}, {3, 7, 2}};

int EdgeOf(int a, int b) {
  if (a > b) std::swap(a, b);
  for (int e = 0; e < 12; ++e) {
    if (kEdges[e].a == a && kEdges[e].b == b) return e;
  }
  PH_CHECK(false);
  return -1;
}

// A face of a cell: its corners in cyclic order (the two free axes in increasing order), the
// edges between them (edge i joins corners i and i+1), and its outward normal.
struct FaceDef {
  int corner[4];
  int edge[4];
  Eigen::Vector3d normal;
};

struct Tables {
  FaceDef faces[6];
  int edge_faces[12] = {};  // bit f set when edge e lies on face f
  Tables() {
    int f = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const int b = axis == 0 ? 1 : 0, c = axis == 2 ? 1 : 2;
      for (int side = 0; side < 2; ++side, ++f) {
        FaceDef& face = faces[f];
        const int q0 = side << axis;
        face.corner[0] = q0;
        face.corner[1] = q0 | 1 << b;
        face.corner[2] = q0 | 1 << b | 1 << c;
        face.corner[3] = q0 | 1 << c;
        for (int i = 0; i < 4; ++i) {
          face.edge[i] = EdgeOf(face.corner[i], face.corner[(i + 1) % 4]);
          edge_faces[face.edge[i]] |= 1 << f;
        }
        face.normal = Eigen::Vector3d::Zero();
        face.normal[axis] = side ? 1.0 : -1.0;
      }
    }
  }
};

Eigen::Vector3d CornerPos(int c) {
  return Eigen::Vector3d(c & 1, c >> 1 & 1, c >> 2 & 1);
}
Eigen::Vector3d EdgeMid(int e) {
  return 0.5 * (CornerPos(kEdges[e].a) + CornerPos(kEdges[e].b));
}

struct Block {
  std::array<int, 3> origin;         // first cell (node) index on each axis
  std::vector<float> f;              // kN³ node values, NaN where not sampled
  std::array<uint64_t, 8> active{};  // bit per cell (x + 8 (y + 8 z)) of the sampled sub-blocks
  std::vector<int32_t> vertex;       // per owned node and axis, the vertex on that edge or −1
};

class Mesher {
 public:
  Mesher(const std::function<double(const Eigen::Vector3d&)>& field, const PolygonGrid& grid)
      : field_(field), grid_(grid) {
    for (int a = 0; a < 3; ++a) {
      PH_CHECK(grid.axes[a].size() >= 2);
      cells_[a] = static_cast<int>(grid.axes[a].size()) - 1;
      blocks_[a] = (cells_[a] + kB - 1) / kB;
    }
    slot_.assign(static_cast<size_t>(blocks_[0]) * blocks_[1] * blocks_[2], -1);
  }

  IndexedMesh Run() {
    SampleBlocks();
    MakeVertices();
    MakeTriangles();
    return std::move(mesh_);
  }

 private:
  Eigen::Vector3d GridPoint(const Eigen::Vector3d& u) const { return grid_.p_KG + grid_.R_KG * u; }
  double Coord(int axis, int i) const { return grid_.axes[axis][i]; }
  // Whether the cells [lo, hi) may hold the surface: |F(centre)| within the half diagonal.
  bool MayCross(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const {
    Eigen::Vector3d c, half;
    for (int a = 0; a < 3; ++a) {
      c[a] = 0.5 * (Coord(a, lo[a]) + Coord(a, hi[a]));
      half[a] = 0.5 * (Coord(a, hi[a]) - Coord(a, lo[a]));
    }
    return std::abs(field_(GridPoint(c))) <= half.norm() * (1.0 + 1e-9) + 1e-12;
  }

  void SampleBlocks() {
    for (int bz = 0; bz < blocks_[2]; ++bz) {
      for (int by = 0; by < blocks_[1]; ++by) {
        for (int bx = 0; bx < blocks_[0]; ++bx) {
          const std::array<int, 3> lo = {bx * kB, by * kB, bz * kB};
          std::array<int, 3> hi;
          for (int a = 0; a < 3; ++a)
            hi[a] = std::min(lo[a] + kB, cells_[a]);
          if (!MayCross(lo, hi)) continue;
          Block block;
          block.origin = lo;
          block.f.assign(kN * kN * kN, kUnset);
          bool any = false;
          for (int sz = lo[2]; sz < hi[2]; sz += 2) {
            for (int sy = lo[1]; sy < hi[1]; sy += 2) {
              for (int sx = lo[0]; sx < hi[0]; sx += 2) {
                const std::array<int, 3> slo = {sx, sy, sz};
                const std::array<int, 3> shi = {std::min(sx + 2, hi[0]), std::min(sy + 2, hi[1]),
                                                std::min(sz + 2, hi[2])};
                if (!MayCross(slo, shi)) continue;
                any = true;
                for (int z = slo[2]; z < shi[2]; ++z) {
                  for (int y = slo[1]; y < shi[1]; ++y) {
                    for (int x = slo[0]; x < shi[0]; ++x) {
                      const int cell = (x - lo[0]) + kB * ((y - lo[1]) + kB * (z - lo[2]));
                      block.active[cell >> 6] |= uint64_t{1} << (cell & 63);
                    }
                  }
                }
                for (int z = slo[2]; z <= shi[2]; ++z) {
                  for (int y = slo[1]; y <= shi[1]; ++y) {
                    for (int x = slo[0]; x <= shi[0]; ++x) {
                      float& v = block.f[(x - lo[0]) + kN * ((y - lo[1]) + kN * (z - lo[2]))];
                      if (!std::isnan(v)) continue;
                      v = static_cast<float>(field_(
                          GridPoint(Eigen::Vector3d(Coord(0, x), Coord(1, y), Coord(2, z)))));
                    }
                  }
                }
              }
            }
          }
          if (!any) continue;
          slot_[BlockIndex(bx, by, bz)] = static_cast<int>(store_.size());
          store_.push_back(std::move(block));
        }
      }
    }
  }

  size_t BlockIndex(int bx, int by, int bz) const {
    return static_cast<size_t>(bx) + static_cast<size_t>(blocks_[0]) * (by + blocks_[1] * bz);
  }
  static bool Inside(float v) { return v < 0.0f; }

  void MakeVertices() {
    for (Block& block : store_) {
      block.vertex.assign(kB * kB * kB * 3, -1);
      for (int z = 0; z < kB; ++z) {
        for (int y = 0; y < kB; ++y) {
          for (int x = 0; x < kB; ++x) {
            const int n[3] = {x, y, z};
            const float f0 = block.f[x + kN * (y + kN * z)];
            if (std::isnan(f0)) continue;
            for (int a = 0; a < 3; ++a) {
              int m[3] = {x, y, z};
              ++m[a];
              if (block.origin[a] + m[a] > cells_[a]) continue;
              const float f1 = block.f[m[0] + kN * (m[1] + kN * m[2])];
              if (std::isnan(f1) || Inside(f0) == Inside(f1)) continue;
              const double t = static_cast<double>(f0) / (static_cast<double>(f0) - f1);
              Eigen::Vector3d u;
              for (int b = 0; b < 3; ++b)
                u[b] = Coord(b, block.origin[b] + n[b]);
              u[a] += t * (Coord(a, block.origin[a] + n[a] + 1) - u[a]);
              block.vertex[(x + kB * (y + kB * z)) * 3 + a] =
                  static_cast<int32_t>(mesh_.positions.size());
              mesh_.positions.push_back(GridPoint(u));
            }
          }
        }
      }
    }
  }

  // The vertex on the grid edge from node g along `axis`.
  uint32_t VertexAt(const std::array<int, 3>& g, int axis) const {
    const int s = slot_[BlockIndex(g[0] / kB, g[1] / kB, g[2] / kB)];
    PH_CHECK(s >= 0);
    const Block& b = store_[s];
    const int l = (g[0] % kB) + kB * ((g[1] % kB) + kB * (g[2] % kB));
    const int32_t v = b.vertex[l * 3 + axis];
    PH_CHECK_MSG(v >= 0, "a crossed edge without its vertex: the surface leaves the grid");
    return static_cast<uint32_t>(v);
  }

  void MakeTriangles() {
    for (const Block& block : store_) {
      for (int cell = 0; cell < kB * kB * kB; ++cell) {
        if (!(block.active[cell >> 6] >> (cell & 63) & 1)) continue;
        const int x = cell % kB, y = cell / kB % kB, z = cell / (kB * kB);
        float f[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          f[c] = block.f[(x + (c & 1)) + kN * ((y + (c >> 1 & 1)) + kN * (z + (c >> 2 & 1)))];
          PH_CHECK(!std::isnan(f[c]));
          inside += Inside(f[c]);
        }
        if (inside == 0 || inside == 8) continue;
        Cell(block, {x, y, z}, f);
      }
    }
  }

  void Cell(const Block& block, const std::array<int, 3>& local, const float* f) {
    int next[12];
    std::fill(next, next + 12, -1);
    auto segment = [&](int face, int ea, int eb) {
      // Orient a -> b so that the positive side lies to the left of the outward face normal.
      const EdgeDef& da = kEdges[ea];
      const int pos = Inside(f[da.a]) ? da.b : da.a;
      const Eigen::Vector3d ma = EdgeMid(ea), mb = EdgeMid(eb);
      if (tables_.faces[face].normal.cross(mb - ma).dot(CornerPos(pos) - ma) < 0) std::swap(ea, eb);
      PH_CHECK(next[ea] < 0);
      next[ea] = eb;
    };
    for (int fi = 0; fi < 6; ++fi) {
      const FaceDef& face = tables_.faces[fi];
      int crossed[4], n = 0;
      for (int i = 0; i < 4; ++i) {
        const EdgeDef& e = kEdges[face.edge[i]];
        if (Inside(f[e.a]) != Inside(f[e.b])) crossed[n++] = i;
      }
      if (n == 2) {
        segment(fi, face.edge[crossed[0]], face.edge[crossed[1]]);
      } else if (n == 4) {
        // Asymptotic decider: the inside diagonal is joined when its product dominates.
        const float* c = f;
        const int q[4] = {face.corner[0], face.corner[1], face.corner[2], face.corner[3]};
        const bool even_inside = Inside(c[q[0]]);
        const double in =
            std::abs(static_cast<double>(c[q[even_inside ? 0 : 1]]) * c[q[even_inside ? 2 : 3]]);
        const double out =
            std::abs(static_cast<double>(c[q[even_inside ? 1 : 0]]) * c[q[even_inside ? 3 : 2]]);
        const bool joined = in > out;
        // Isolate the odd corners (1, 3) or the even ones (0, 2).
        const bool isolate_odd = joined == even_inside;
        if (isolate_odd) {
          segment(fi, face.edge[0], face.edge[1]);
          segment(fi, face.edge[2], face.edge[3]);
        } else {
          segment(fi, face.edge[3], face.edge[0]);
          segment(fi, face.edge[1], face.edge[2]);
        }
      }
    }
    const std::array<int, 3> g = {block.origin[0] + local[0], block.origin[1] + local[1],
                                  block.origin[2] + local[2]};
    bool seen[12] = {};
    for (int start = 0; start < 12; ++start) {
      if (next[start] < 0 || seen[start]) continue;
      int loop[12], n = 0;
      for (int e = start; !seen[e]; e = next[e]) {
        PH_CHECK(next[e] >= 0 && n < 12);
        seen[e] = true;
        loop[n++] = e;
      }
      uint32_t v[12];
      for (int i = 0; i < n; ++i) {
        const EdgeDef& e = kEdges[loop[i]];
        std::array<int, 3> node = g;
        for (int a = 0; a < 3; ++a)
          node[a] += e.a >> a & 1;
        v[i] = VertexAt(node, e.axis);
      }
      Triangulate(loop, v, n);
    }
  }

  // A fan from a loop vertex none of whose diagonals lies in a cell face (a face diagonal
  // could be made by the neighbouring cell too); else a fan from a new centre vertex.
  void Triangulate(const int* loop, const uint32_t* v, int n) {
    if (n == 3) {
      mesh_.triangles.push_back({v[0], v[1], v[2]});
      return;
    }
    int apex = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < (n == 4 ? 2 : n); ++k) {
      bool ok = true;
      for (int j = 0; j < n && ok; ++j) {
        if (j == k || j == (k + 1) % n || j == (k + n - 1) % n) continue;
        ok = (tables_.edge_faces[loop[k]] & tables_.edge_faces[loop[j]]) == 0;
      }
      if (!ok) continue;
      const double len =
          n == 4 ? (mesh_.positions[v[k]] - mesh_.positions[v[k + 2]]).squaredNorm() : 0.0;
      if (len < best) {
        best = len;
        apex = k;
      }
      if (n > 4) break;
    }
    if (apex >= 0) {
      for (int i = 1; i + 1 < n; ++i)
        mesh_.triangles.push_back({v[apex], v[(apex + i) % n], v[(apex + i + 1) % n]});
      return;
    }
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i)
      c += mesh_.positions[v[i]];
    const uint32_t centre = static_cast<uint32_t>(mesh_.positions.size());
    mesh_.positions.push_back(c / n);
    for (int i = 0; i < n; ++i)
      mesh_.triangles.push_back({centre, v[i], v[(i + 1) % n]});
  }

  const std::function<double(const Eigen::Vector3d&)>& field_;
  const PolygonGrid& grid_;
  Tables tables_;
  int cells_[3] = {};
  int blocks_[3] = {};
  std::vector<int> slot_;
  std::vector<Block> store_;
  IndexedMesh mesh_;
};

}  // namespace

IndexedMesh Polygonize(const std::function<double(const Eigen::Vector3d&)>& field,
                       const PolygonGrid& grid) {
  return Mesher(field, grid).Run();
}

}  // namespace ph::scene
