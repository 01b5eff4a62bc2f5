// Edge collapses in quadric-error order from a lazy heap, with the link condition (topology),
// a normal-turn and a triangle-quality test (geometry) before each one.
#include "scene/mesh_decimate.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/check.h"

namespace ph::scene {
namespace {

// A symmetric 4×4 quadric: the squared distance to a set of planes, area weighted.
struct Quadric {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double c = 0.0;
  void AddPlane(const Eigen::Vector3d& n, double d, double w) {
    a += w * n * n.transpose();
    b += w * d * n;
    c += w * d * d;
  }
  void operator+=(const Quadric& o) {
    a += o.a;
    b += o.b;
    c += o.c;
  }
  double Error(const Eigen::Vector3d& p) const { return p.dot(a * p) + 2 * b.dot(p) + c; }
};

double Quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double area2 = (b - a).cross(c - a).norm();  // twice the area
  const double l = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return l > 0 ? 2.0 * std::sqrt(3.0) * area2 / l : 0.0;
}

class Decimator {
 public:
  Decimator(IndexedMesh* mesh, const DecimateOptions& options) : m_(*mesh), o_(options) {
    const size_t nv = m_.positions.size();
    faces_of_.resize(nv);
    quadric_.resize(nv);
    stamp_.assign(nv, 0);
    alive_v_.assign(nv, 1);
    mark_.assign(nv, 0);
    alive_f_.assign(m_.triangles.size(), 1);
    for (uint32_t f = 0; f < m_.triangles.size(); ++f) {
      const auto& t = m_.triangles[f];
      const Eigen::Vector3d& p0 = m_.positions[t[0]];
      const Eigen::Vector3d n2 = (m_.positions[t[1]] - p0).cross(m_.positions[t[2]] - p0);
      const double area2 = n2.norm();
      for (uint32_t v : t)
        faces_of_[v].push_back(f);
      if (area2 <= 0) continue;
      const Eigen::Vector3d n = n2 / area2;
      for (uint32_t v : t)
        quadric_[v].AddPlane(n, -n.dot(p0), 0.5 * area2);
    }
    live_faces_ = m_.triangles.size();
  }

  void Run() {
    // Passes over the faces with a rising error threshold (as in Hoppe's and sp4cerat's fast
    // simplifiers): each pass collapses, in face order, the edges cheaper than the threshold,
    // touching each neighbourhood once. Near the greedy order, far cheaper than a heap.
    const size_t target = static_cast<size_t>(o_.target_triangles);
    const size_t nf = m_.triangles.size();
    cost_.resize(nf);
    dirty_.assign(nf, 1);
    pass_of_.assign(nf, 0);
    std::vector<double> sample;
    for (uint32_t f = 0; f < nf; f += 16) {
      Recost(f);
      for (double c : cost_[f])
        if (c < std::numeric_limits<double>::infinity()) sample.push_back(c);
    }
    std::nth_element(sample.begin(), sample.begin() + sample.size() / 50, sample.end());
    double threshold = std::max(sample[sample.size() / 50], 1e-300);
    int idle = 0;
    for (uint32_t pass = 1; live_faces_ > target && idle < 60; ++pass) {
      const size_t before = live_faces_;
      for (uint32_t f = 0; f < nf && live_faces_ > target; ++f) {
        if (!alive_f_[f] || pass_of_[f] == pass) continue;
        if (dirty_[f]) Recost(f);
        for (int i = 0; i < 3; ++i) {
          if (cost_[f][i] > threshold) continue;
          const uint32_t a = m_.triangles[f][i], b = m_.triangles[f][(i + 1) % 3];
          const uint32_t u = std::min(a, b);
          if (!TryCollapse(u, std::max(a, b))) continue;
          for (uint32_t g : faces_of_[u]) {
            pass_of_[g] = pass;
            dirty_[g] = 1;
          }
          break;
        }
      }
      idle = live_faces_ == before ? idle + 1 : 0;
      threshold *= 1.5;
    }
    RemoveSlivers();
    Compact();
  }

  void Recost(uint32_t f) {
    Eigen::Vector3d p;
    const auto& t = m_.triangles[f];
    // Each edge once, from the face where it runs from the lower index to the higher.
    for (int i = 0; i < 3; ++i) {
      cost_[f][i] = t[i] < t[(i + 1) % 3] ? Place(t[i], t[(i + 1) % 3], &p)
                                          : std::numeric_limits<double>::infinity();
    }
    dirty_[f] = 0;
  }

 private:
  // The best place for the merged vertex and its cost.
  double Place(uint32_t u, uint32_t v, Eigen::Vector3d* p) const {
    Quadric q = quadric_[u];
    q += quadric_[v];
    const Eigen::Vector3d& pu = m_.positions[u];
    const Eigen::Vector3d& pv = m_.positions[v];
    const double len2 = (pu - pv).squaredNorm();
    const Eigen::Vector3d mid = 0.5 * (pu + pv);
    double best = std::numeric_limits<double>::infinity();
    auto consider = [&](const Eigen::Vector3d& x) {
      const double e = q.Error(x);
      if (e < best) {
        best = e;
        *p = x;
      }
    };
    // The optimum only when well conditioned and close to the edge.
    const double scale = q.a.trace();
    Eigen::Matrix3d inverse;
    double det = 0;
    bool invertible = false;
    q.a.computeInverseAndDetWithCheck(inverse, det, invertible, 0.0);
    if (scale > 0 && invertible && std::abs(det) > 1e-6 * scale * scale * scale) {
      const Eigen::Vector3d x = -(inverse * q.b);
      if ((x - mid).squaredNorm() <= len2) consider(x);
    }
    consider(mid);
    consider(pu);
    consider(pv);
    return std::max(0.0, best) + o_.length_weight * len2 * len2;
  }

  bool TryCollapse(uint32_t u, uint32_t v, const Eigen::Vector3d* forced = nullptr) {
    // Link condition: u and v share exactly the two vertices opposite their edge.
    ++token_;
    for (uint32_t f : faces_of_[u]) {
      for (uint32_t w : m_.triangles[f])
        mark_[w] = token_;
    }
    const uint32_t seen = ++token_;
    int common = 0, shared_faces = 0;
    for (uint32_t f : faces_of_[v]) {
      const auto& t = m_.triangles[f];
      bool has_u = false;
      for (uint32_t w : t) {
        has_u |= w == u;
        if (w == u || w == v) continue;
        if (mark_[w] == seen - 1) {
          ++common;
          mark_[w] = seen;
        }
      }
      shared_faces += has_u;
    }
    if (common != 2 || shared_faces != 2) return false;

    Eigen::Vector3d p;
    Place(u, v, &p);
    if (forced) p = *forced;
    // Geometry: no triangle folds over, and the worst triangle is no worse than before or
    // than min_quality.
    double q_min_old = 1.0, q_min_new = 1.0;
    // The ring's mean normal (area weighted): every new triangle must face its way too, which
    // catches slivers that would flip over.
    Eigen::Vector3d ring = Eigen::Vector3d::Zero();
    for (uint32_t x : {u, v}) {
      for (uint32_t f : faces_of_[x]) {
        const auto& t = m_.triangles[f];
        ring += (m_.positions[t[1]] - m_.positions[t[0]])
                    .cross(m_.positions[t[2]] - m_.positions[t[0]]);
      }
    }
    const double ring_norm = ring.norm();
    for (uint32_t x : {u, v}) {
      for (uint32_t f : faces_of_[x]) {
        const auto& t = m_.triangles[f];
        if ((t[0] == u || t[1] == u || t[2] == u) && (t[0] == v || t[1] == v || t[2] == v))
          continue;
        Eigen::Vector3d q[3], r[3];
        for (int i = 0; i < 3; ++i) {
          q[i] = m_.positions[t[i]];
          r[i] = t[i] == x ? p : q[i];
        }
        const Eigen::Vector3d n_old = (q[1] - q[0]).cross(q[2] - q[0]);
        const Eigen::Vector3d n_new = (r[1] - r[0]).cross(r[2] - r[0]);
        const double nn = n_new.norm(), no = n_old.norm();
        if (nn <= 0 || ring.dot(n_new) < 0.2 * ring_norm * nn) return false;
        const double q_old = Quality(q[0], q[1], q[2]);
        // A sliver's own normal says little; well-shaped triangles must keep theirs.
        if (q_old > 0.05 && n_old.dot(n_new) < o_.min_normal_cos * no * nn) return false;
        q_min_old = std::min(q_min_old, q_old);
        q_min_new = std::min(q_min_new, Quality(r[0], r[1], r[2]));
      }
    }
    if (q_min_new < std::min(o_.min_quality, q_min_old)) return false;

    // Apply: v's faces either die (they hold u) or pass to u.
    for (uint32_t f : faces_of_[v]) {
      auto& t = m_.triangles[f];
      const bool has_u = t[0] == u || t[1] == u || t[2] == u;
      if (has_u) {
        alive_f_[f] = 0;
        --live_faces_;
        for (uint32_t w : t) {
          if (w == u || w == v) continue;
          auto& list = faces_of_[w];
          list.erase(std::find(list.begin(), list.end(), f));
        }
      } else {
        for (uint32_t& w : t) {
          if (w == v) w = u;
        }
        faces_of_[u].push_back(f);
      }
    }
    auto& fu = faces_of_[u];
    fu.erase(std::remove_if(fu.begin(), fu.end(), [&](uint32_t f) { return !alive_f_[f]; }),
             fu.end());
    faces_of_[v].clear();
    faces_of_[v].shrink_to_fit();
    alive_v_[v] = 0;
    m_.positions[u] = p;
    quadric_[u] += quadric_[v];
    ++stamp_[u];
    return true;
  }

  // Slivers the collapses left (marching cubes makes many): collapse one of their edges or
  // flip their longest edge, whichever the checks allow.
  void RemoveSlivers() {
    for (int pass = 0; pass < 4; ++pass) {
      int fixed = 0, left = 0;
      for (uint32_t f = 0; f < m_.triangles.size(); ++f) {
        if (!alive_f_[f]) continue;
        const auto t = m_.triangles[f];
        const Eigen::Vector3d* p[3] = {&m_.positions[t[0]], &m_.positions[t[1]],
                                       &m_.positions[t[2]]};
        if (Quality(*p[0], *p[1], *p[2]) >= kSliver) continue;
        ++left;
        if (Flip(f)) {
          ++fixed;
          continue;
        }
        bool done = false;
        for (int i = 0; i < 3 && !done; ++i) {
          const uint32_t a = t[i], b = t[(i + 1) % 3];
          for (const Eigen::Vector3d& x : {*p[i], *p[(i + 1) % 3]}) {
            if (TryCollapse(std::min(a, b), std::max(a, b), &x)) {
              done = true;
              break;
            }
          }
        }
        fixed += done;
      }
      if (left == 0 || fixed == 0) break;
    }
  }

  // Flips the longest edge of face f when both new triangles are better than the worse old one
  // and the two faces are nearly coplanar.
  bool Flip(uint32_t f) {
    const auto t = m_.triangles[f];
    int longest = 0;
    double best = -1;
    for (int i = 0; i < 3; ++i) {
      const double l = (m_.positions[t[i]] - m_.positions[t[(i + 1) % 3]]).squaredNorm();
      if (l > best) {
        best = l;
        longest = i;
      }
    }
    const uint32_t a = t[longest], b = t[(longest + 1) % 3], c = t[(longest + 2) % 3];
    uint32_t g = UINT32_MAX, d = UINT32_MAX;
    for (uint32_t h : faces_of_[a]) {
      const auto& s = m_.triangles[h];
      for (int i = 0; i < 3; ++i) {
        if (s[i] == b && s[(i + 1) % 3] == a) {
          g = h;
          d = s[(i + 2) % 3];
        }
      }
    }
    if (g == UINT32_MAX || d == c) return false;
    for (uint32_t h : faces_of_[c]) {
      for (uint32_t w : m_.triangles[h])
        if (w == d) return false;  // the edge c–d exists already
    }
    const Eigen::Vector3d &pa = m_.positions[a], &pb = m_.positions[b], &pc = m_.positions[c],
                          &pd = m_.positions[d];
    const double q_old = std::min(Quality(pa, pb, pc), Quality(pb, pa, pd));
    const double q_new = std::min(Quality(pc, pa, pd), Quality(pd, pb, pc));
    if (q_new <= q_old) return false;
    const Eigen::Vector3d n1 = (pa - pc).cross(pd - pc), n2 = (pb - pd).cross(pc - pd);
    const Eigen::Vector3d n_old = (pb - pa).cross(pc - pa) + (pa - pb).cross(pd - pb);
    if (n1.dot(n_old) <= 0.5 * n1.norm() * n_old.norm() ||
        n2.dot(n_old) <= 0.5 * n2.norm() * n_old.norm())
      return false;
    m_.triangles[f] = {c, a, d};
    m_.triangles[g] = {d, b, c};
    auto drop = [&](uint32_t v, uint32_t face) {
      auto& list = faces_of_[v];
      list.erase(std::find(list.begin(), list.end(), face));
    };
    drop(a, g);
    drop(b, f);
    faces_of_[c].push_back(g);
    faces_of_[d].push_back(f);
    return true;
  }

  static constexpr double kSliver = 0.05;

  void Compact() {
    std::vector<uint32_t> remap(m_.positions.size(), UINT32_MAX);
    std::vector<Eigen::Vector3d> positions;
    std::vector<std::array<uint32_t, 3>> triangles;
    for (uint32_t f = 0; f < m_.triangles.size(); ++f) {
      if (!alive_f_[f]) continue;
      std::array<uint32_t, 3> t = m_.triangles[f];
      for (uint32_t& w : t) {
        if (remap[w] == UINT32_MAX) {
          remap[w] = static_cast<uint32_t>(positions.size());
          positions.push_back(m_.positions[w]);
        }
        w = remap[w];
      }
      triangles.push_back(t);
    }
    m_.positions = std::move(positions);
    m_.triangles = std::move(triangles);
  }

  IndexedMesh& m_;
  const DecimateOptions& o_;
  std::vector<std::vector<uint32_t>> faces_of_;
  std::vector<Quadric> quadric_;
  std::vector<uint32_t> stamp_;
  std::vector<uint8_t> alive_v_, alive_f_;
  std::vector<uint32_t> mark_;
  uint32_t token_ = 0;
  size_t live_faces_ = 0;
  std::vector<std::array<double, 3>> cost_;  // per face, of the edge from corner i to i+1
  std::vector<uint8_t> dirty_;
  std::vector<uint32_t> pass_of_;  // the last pass that changed the face
};

}  // namespace

void Decimate(IndexedMesh* mesh, const DecimateOptions& options) {
  Decimator(mesh, options).Run();
}

}  // namespace ph::scene
