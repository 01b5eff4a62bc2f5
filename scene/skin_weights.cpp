// Skin weights by heat diffusion on the rest mesh, confined to body parts, then the rules of
// the anatomy: rigid distal phalanges, knuckle cut-offs, the forearm twist, four influences.
#include "scene/skin_weights.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/check.h"
#include "core/error.h"

namespace ph::scene {
namespace {

using Eigen::Vector3d;

constexpr int kBones = kNumBones;

// The proximal, middle and distal bone of digit 1..5 (the thumb's metacarpal, proximal and
// distal phalanx).
std::array<int, 3> DigitBones(int digit) {
  if (digit == 1) return {8, 9, 10};
  const int j = solver::FingerFirstJoint(digit);
  return {j + 1, j + 2, j + 3};
}

double Smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Distance from p to the segment [a, b], m.
double SegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Unit direction of a segment (its head → tail), or +x for a zero segment.
Vector3d Direction(const BoneSegment& s) {
  const Vector3d d = s.tail - s.head;
  return d.norm() > 0 ? Vector3d(d.normalized()) : Vector3d::UnitX();
}

// The skin bones a vertex bound to skin bone `b` may take weight from (see MayInfluence).
// Bone 3 is not listed: it only appears when the forearm's weight is split for the twist.
std::vector<int> AllowedBones(int b) {
  switch (b) {
    case kBaseBone:
      return {kBaseBone, 2};
    case 2:
      return {kBaseBone, 2, 4};
    case 4:
      return {2, 4, 6};
    case 6:
      return {4, 6, 8, 12, 16, 20, 24};
    case 8:
      return {6, 8, 9};
    case 9:
      return {6, 8, 9, 10};
    case 10:
      return {9, 10};
    default:
      break;
  }
  const int digit = DigitOfBone(b);
  PH_CHECK(digit >= 2);
  const std::array<int, 3> d = DigitBones(digit);
  if (b == d[0]) return {6, d[0], d[1]};
  if (b == d[1]) return {d[0], d[1], d[2]};
  PH_CHECK(b == d[2]);
  return {d[1], d[2]};
}

bool Contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// The skin bones (carriers) a mesh can be bound to.
constexpr std::array<int, 19> kSkinBones = {kBaseBone, 2,  4,  6,  8,  9,  10, 12, 13, 14,
                                            16,        17, 18, 20, 21, 22, 24, 25, 26};

// Cotangent Laplacian (Pinkall & Polthier 1993) as a stiffness matrix L (sum of ½(cot α +
// cot β) per edge, clamped at zero so that L stays an M-matrix and the weights non-negative),
// and lumped vertex areas (m²). Edges between vertices that must not exchange heat (two digits,
// or parts that share no joint) are left out, which cuts touching fingers apart.
void AssembleLaplacian(const std::vector<Vector3d>& p, const std::vector<uint32_t>& indices,
                       const std::vector<int>& skin_bone, Eigen::SparseMatrix<double>* L,
                       std::vector<double>* area) {
  const int n = static_cast<int>(p.size());
  area->assign(n, 0.0);
  std::vector<Eigen::Triplet<double>> upper;
  upper.reserve(indices.size());
  auto connected = [&](int a, int b) {
    const int sa = skin_bone[a], sb = skin_bone[b];
    if (sa == sb) return true;
    const int da = DigitOfBone(sa), db = DigitOfBone(sb);
    if (da != 0 && da == db) return true;
    return Contains(AllowedBones(sa), sb) || Contains(AllowedBones(sb), sa);
  };
  for (std::size_t f = 0; f + 2 < indices.size(); f += 3) {
    const int v[3] = {static_cast<int>(indices[f]), static_cast<int>(indices[f + 1]),
                      static_cast<int>(indices[f + 2])};
    const double twice_area = (p[v[1]] - p[v[0]]).cross(p[v[2]] - p[v[0]]).norm();
    if (!(twice_area > 1e-14)) continue;  // degenerate: no angle to speak of
    for (int c = 0; c < 3; ++c)
      (*area)[v[c]] += twice_area / 6.0;
    for (int c = 0; c < 3; ++c) {
      // The angle at corner c is opposite the edge (a, b).
      const int a = v[(c + 1) % 3], b = v[(c + 2) % 3];
      if (!connected(a, b)) continue;
      const double cot = (p[a] - p[v[c]]).dot(p[b] - p[v[c]]) / twice_area;
      upper.emplace_back(std::min(a, b), std::max(a, b), 0.5 * std::min(cot, 1e3));
    }
  }
  Eigen::SparseMatrix<double> w(n, n);
  w.setFromTriplets(upper.begin(), upper.end());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(4 * w.nonZeros() + n);
  std::vector<double> diagonal(n, 0.0);
  for (int k = 0; k < w.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(w, k); it; ++it) {
      const double e = std::max(it.value(), 0.0);
      if (e == 0) continue;
      t.emplace_back(it.row(), it.col(), -e);
      t.emplace_back(it.col(), it.row(), -e);
      diagonal[it.row()] += e;
      diagonal[it.col()] += e;
    }
  }
  for (int i = 0; i < n; ++i)
    t.emplace_back(i, i, diagonal[i]);
  L->resize(n, n);
  L->setFromTriplets(t.begin(), t.end());
}

// `iterations` Jacobi steps x ← ½ x + ½ mean(x over the neighbours), the neighbours being the
// off-diagonal entries of the symmetric Laplacian L (the edges that may exchange heat).
void SmoothOverEdges(const Eigen::SparseMatrix<double>& L, int iterations, Eigen::VectorXd* x) {
  Eigen::VectorXd y(x->size());
  for (int it = 0; it < iterations; ++it) {
    for (int k = 0; k < L.outerSize(); ++k) {
      double sum = 0;
      int count = 0;
      for (Eigen::SparseMatrix<double>::InnerIterator e(L, k); e; ++e) {
        if (e.row() == k) continue;
        sum += (*x)[e.row()];
        ++count;
      }
      y[k] = count > 0 ? 0.5 * (*x)[k] + 0.5 * sum / count : (*x)[k];
    }
    x->swap(y);
  }
}

// Radius of the limb at the head of each skin bone: the median distance from the bone's axis
// of its own vertices within 5 mm past the joint (m), or the default where there are too few.
std::array<double, kBones> JointRadii(const std::vector<Vector3d>& p,
                                      const std::vector<int>& skin_bone,
                                      const std::array<BoneSegment, kBones>& segs,
                                      double default_radius) {
  std::array<std::vector<double>, kBones> samples;
  for (std::size_t v = 0; v < p.size(); ++v) {
    const BoneSegment& s = segs[skin_bone[v]];
    const Vector3d u = Direction(s);
    const double axial = (p[v] - s.head).dot(u);
    if (axial < 0 || axial > 0.005) continue;
    samples[skin_bone[v]].push_back((p[v] - s.head - axial * u).norm());
  }
  std::array<double, kBones> r;
  for (int b = 0; b < kBones; ++b) {
    std::vector<double>& x = samples[b];
    if (x.size() < 8) {
      r[b] = default_radius;
      continue;
    }
    std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
    r[b] = x[x.size() / 2];
  }
  return r;
}

// Distance from a vertex to the skeleton of its skin bone: the segment, or for the palm the
// fan of metacarpals from the wrist to each MCP and to the thumb's CMC.
double DistanceToBone(const Vector3d& p, int b, const std::array<BoneSegment, kBones>& segs) {
  if (b != 6) return SegmentDistance(p, segs[b].head, segs[b].tail);
  double d = SegmentDistance(p, segs[6].head, segs[8].head);
  for (int digit = 2; digit <= 5; ++digit)
    d = std::min(d, SegmentDistance(p, segs[6].head, segs[DigitBones(digit)[0]].head));
  return d;
}

}  // namespace

int DigitOfBone(int bone) {
  if (bone >= 7 && bone <= 10) return 1;
  if (bone >= 11 && bone <= 26) return 2 + (bone - 11) / 4;
  return 0;
}

int SkinBoneOfHint(int hint, const std::array<BoneSegment, kNumBones>& rest_segments) {
  PH_CHECK(hint >= 0 && hint < kNumBones);
  const int c = rest_segments[hint].carrier;
  // The thumb's CMC flexion hinge carries only the 5 mm between the two CMC axes: its part is
  // the metacarpal's.
  return c == 7 ? 8 : c;
}

bool MayInfluence(int hint, int bone, const std::array<BoneSegment, kNumBones>& rest_segments) {
  const std::vector<int> allowed = AllowedBones(SkinBoneOfHint(hint, rest_segments));
  return Contains(allowed, bone) || (bone == 3 && Contains(allowed, 4));
}

SkinWeights ComputeSkinWeights(const std::vector<raytrace::Vec3>& positions,
                               const std::vector<uint32_t>& indices,
                               const std::vector<uint8_t>& bone_hint,
                               const std::array<BoneSegment, kNumBones>& rest_segments,
                               const SkinWeightOptions& options) {
  const std::size_t n = positions.size();
  if (bone_hint.size() != n)
    throw Error("ComputeSkinWeights: " + std::to_string(n) + " positions but " +
                std::to_string(bone_hint.size()) + " bone hints; give one hint a vertex");
  if (indices.size() % 3 != 0)
    throw Error("ComputeSkinWeights: " + std::to_string(indices.size()) +
                " indices is not a whole number of triangles");
  for (uint32_t i : indices) {
    if (i >= n)
      throw Error("ComputeSkinWeights: triangle index " + std::to_string(i) + " is past the " +
                  std::to_string(n) + " vertices");
  }
  std::vector<Vector3d> p(n);
  std::vector<int> skin_bone(n);
  for (std::size_t v = 0; v < n; ++v) {
    if (bone_hint[v] >= kNumBones)
      throw Error("ComputeSkinWeights: vertex " + std::to_string(v) + " has bone hint " +
                  std::to_string(bone_hint[v]) + "; hints are 0.." + std::to_string(kNumBones - 1));
    if (!IsFinite(positions[v]))
      throw Error("ComputeSkinWeights: vertex " + std::to_string(v) + " is not finite");
    p[v] = Vector3d(positions[v].x, positions[v].y, positions[v].z);
    skin_bone[v] = SkinBoneOfHint(bone_hint[v], rest_segments);
  }
  SkinWeights out;
  out.bones.resize(n);
  out.weights.resize(n);
  if (n == 0) return out;
  const std::array<BoneSegment, kBones>& segs = rest_segments;

  // 1. Heat diffusion, Baran & Popović 2007 §4: (−Δ + H) w_i = H p_i, with Δ = M⁻¹L the
  // cotangent Laplace–Beltrami operator; multiplied by the lumped areas M it is the symmetric
  // (L + M H) w_i = M H p_i. p_i is 1 on the vertices bound to bone i (the bone_hint stands in
  // for the nearest visible bone; its ragged borders smoothed) and H = c / d², d the distance
  // to that bone. The weights of
  // all bones sum to one because L·1 = 0.
  Eigen::SparseMatrix<double> A;
  std::vector<double> area;
  AssembleLaplacian(p, indices, skin_bone, &A, &area);
  double mean_area = 0;
  for (double a : area)
    mean_area += a / static_cast<double>(n);
  std::vector<double> mh(n);
  for (std::size_t v = 0; v < n; ++v) {
    const double d =
        std::max(DistanceToBone(p[v], skin_bone[v], segs), options.min_bone_distance_m);
    const double m = std::max(area[v], 1e-3 * mean_area + 1e-18);
    mh[v] = m * options.heat_constant / (d * d);
    A.coeffRef(static_cast<int>(v), static_cast<int>(v)) += mh[v];
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  PH_CHECK_MSG(ldlt.info() == Eigen::Success, "L + MH is symmetric positive definite");
  std::vector<std::array<float, kBones>> w(n);
  for (auto& row : w)
    row.fill(0.0f);
  Eigen::VectorXd source(n), rhs(n);
  for (int b : kSkinBones) {
    bool used = false;
    for (std::size_t v = 0; v < n; ++v) {
      source[v] = skin_bone[v] == b ? 1.0 : 0.0;
      used = used || skin_bone[v] == b;
    }
    if (!used) continue;
    // The smoothed sources still sum to one over the bones at every vertex.
    SmoothOverEdges(A, options.source_smoothing_iterations, &source);
    rhs = source.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(mh.data(), static_cast<int>(n)));
    const Eigen::VectorXd x = ldlt.solve(rhs);
    for (std::size_t v = 0; v < n; ++v)
      w[v][b] = static_cast<float>(std::isfinite(x[v]) ? std::clamp(x[v], 0.0, 1.0) : 0.0);
  }

  // 2. The anatomy's rules, vertex by vertex.
  const std::array<double, kBones> radius =
      JointRadii(p, skin_bone, segs, options.default_joint_radius_m);
  const double cutoff = options.knuckle_cutoff_radii;
  for (std::size_t v = 0; v < n; ++v) {
    std::array<double, kBones> x;
    for (int b = 0; b < kBones; ++b)
      x[b] = w[v][b];
    const int sb = skin_bone[v];
    // Only the bones of the vertex's own part and the parts it shares a joint with.
    const std::vector<int> allowed = AllowedBones(sb);
    for (int b = 0; b < kBones; ++b) {
      if (!Contains(allowed, b)) x[b] = 0;
    }
    // The knuckle: no palm weight a finger beyond its MCP, no finger weight in the palm behind.
    for (int digit = 2; digit <= 5; ++digit) {
      const int prox = DigitBones(digit)[0];
      const double r = cutoff * radius[prox];
      const double s = (p[v] - segs[prox].head).dot(Direction(segs[prox]));
      if (DigitOfBone(sb) == digit) x[6] *= 1.0 - Smoothstep(0.0, r, s);
      if (sb == 6) x[prox] *= Smoothstep(-r, 0.0, s);
    }
    // The distal phalanx is rigid from rigid_distal_offset_m past the DIP (thumb: IP) on; the
    // blend with the middle phalanx takes the joint's radius before that.
    const int digit = DigitOfBone(sb);
    if (digit != 0) {
      const std::array<int, 3> d = DigitBones(digit);
      if (sb == d[1] || sb == d[2]) {
        const double s = (p[v] - segs[d[2]].head).dot(Direction(segs[d[2]]));
        const double off = options.rigid_distal_offset_m;
        const double alpha = Smoothstep(off - radius[d[2]], off, s);
        for (int b = 0; b < kBones; ++b)
          x[b] *= 1.0 - alpha;
        x[d[2]] += alpha;
      }
    }
    // The forearm twist: elbow flexion near the elbow, pronation toward the wrist.
    if (x[4] > 0) {
      const BoneSegment& f = segs[4];
      const double len = (f.tail - f.head).norm();
      const double t = len > 0 ? (p[v] - f.head).dot(f.tail - f.head) / (len * len) : 1.0;
      const double tau = Smoothstep(options.twist_start, options.twist_end, t);
      x[3] = x[4] * (1.0 - tau);
      x[4] *= tau;
    }
    // The four largest after the tails are cut (ties to the lower bone, for determinism),
    // renormalised.
    std::array<int, kBones> order;
    for (int b = 0; b < kBones; ++b) {
      order[b] = b;
      x[b] = std::max(x[b] - options.min_weight, 0.0);
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return x[a] > x[b]; });
    double sum = 0;
    for (int i = 0; i < kMaxInfluences; ++i)
      sum += x[order[i]];
    std::array<uint8_t, kMaxInfluences>& bones = out.bones[v];
    std::array<float, kMaxInfluences>& weights = out.weights[v];
    if (!(sum > 0)) {
      // Nothing reached the vertex (every weight masked away): it follows its own bone.
      bones.fill(static_cast<uint8_t>(sb));
      weights = {1.0f, 0.0f, 0.0f, 0.0f};
      continue;
    }
    for (int i = 0; i < kMaxInfluences; ++i) {
      bones[i] = static_cast<uint8_t>(x[order[i]] > 0 ? order[i] : order[0]);
      weights[i] = static_cast<float>(x[order[i]] / sum);
    }
  }
  return out;
}

}  // namespace ph::scene
