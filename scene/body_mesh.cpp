// Builds the skin (signed-distance body → marching cubes → quadric decimation), the nails and
// the sleeve of the right arm, and mirrors them for the left.
#include "scene/body_mesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "scene/body_nails.h"
#include "scene/body_sleeve.h"
#include "scene/mesh_decimate.h"
#include "scene/polygonize.h"
#include "scene/sdf_body.h"
#include "scene/skeleton.h"

namespace ph::scene {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw Error("body mesh options: " + what);
}

void Validate(const BodyMeshOptions& o) {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  Require(in(o.cell_m, 1e-4, 2e-3), "cell_m must be between 0.1 mm and 2 mm");
  Require(in(o.forearm_cell_factor, 1.0, 8.0), "forearm_cell_factor must be between 1 and 8");
  Require(o.skin_triangles >= 2000, "skin_triangles must be at least 2000");
  Require(in(o.sleeve_end_fraction, 0.2, 0.8), "sleeve_end_fraction must be between 0.2 and 0.8");
  Require(in(o.skin_into_sleeve_m, 0.02, 0.1), "skin_into_sleeve_m must be between 2 and 10 cm");
  Require(in(o.sleeve_thickness_m, 5e-4, 5e-3), "sleeve_thickness_m must be between 0.5 and 5 mm");
  Require(in(o.sleeve_clearance_m, 1e-3, 0.03), "sleeve_clearance_m must be between 1 and 30 mm");
  Require(in(o.cuff_height_m, 0.0, 0.08), "cuff_height_m must be between 0 and 8 cm");
  Require(in(o.cuff_thickness_m, 0.0, 0.015), "cuff_thickness_m must be between 0 and 15 mm");
  Require(in(o.sleeve_fold_m, 0.0, 0.01) && o.sleeve_fold_m < o.sleeve_clearance_m,
          "sleeve_fold_m must be between 0 and 10 mm and below sleeve_clearance_m");
  Require(in(o.nail_height_m, 1e-4, 2e-3), "nail_height_m must be between 0.1 and 2 mm");
}

// Grid nodes from lo to hi: `cell` apart above `fine_from`, growing by 15 % a step below it up
// to `coarse`.
std::vector<double> Axis(double lo, double hi, double cell, double fine_from, double coarse) {
  std::vector<double> below;
  double x = std::max(lo, std::min(fine_from, hi)), step = cell;
  while (x > lo) {
    below.push_back(x);
    step = std::min(step * 1.15, coarse);
    x -= step;
  }
  below.push_back(x);
  std::vector<double> axis(below.rbegin(), below.rend());
  for (x = axis.back() + cell; x < hi + cell; x += cell)
    axis.push_back(x);
  return axis;
}

BodyMesh ToBodyMesh(const IndexedMesh& m, const std::vector<Eigen::Vector3d>& normals,
                    const std::vector<int>& bones) {
  BodyMesh b;
  b.positions.reserve(m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const Eigen::Vector3d& p = m.positions[i];
    const Eigen::Vector3d& n = normals[i];
    b.positions.push_back(
        {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
    const Eigen::Vector3f nf = n.cast<float>().normalized();
    b.normals.push_back({nf.x(), nf.y(), nf.z()});
    b.bone_hint.push_back(static_cast<uint8_t>(bones[i]));
  }
  for (const auto& t : m.triangles)
    b.indices.insert(b.indices.end(), t.begin(), t.end());
  return b;
}

// Mirror through the plane x = c (K): positions and normals reflected, winding reversed.
void Mirror(IndexedMesh* m, std::vector<Eigen::Vector3d>* normals, double c) {
  for (Eigen::Vector3d& p : m->positions)
    p.x() = 2 * c - p.x();
  for (Eigen::Vector3d& n : *normals)
    n.x() = -n.x();
  for (auto& t : m->triangles)
    std::swap(t[1], t[2]);
}

}  // namespace

ArmMeshes BuildArmMeshes(const solver::ArmModel& model, const BodyMeshOptions& options) {
  Validate(options);
  // Everything is built for the right arm; the left is its mirror image.
  const solver::ArmModel right(model.options(), solver::Side::kRight);
  const bool mirror = model.side() == solver::Side::kLeft;
  const double centre_x = model.options().placement.centre_x_m;
  solver::ArmData rest;
  solver::ForwardKinematics(right, RestPose(right), &rest);
  const double lf = right.options().forearm_ratio * right.options().stature_m;
  const double cuff_from_elbow = options.sleeve_end_fraction * lf;
  const BodySdf sdf(right, cuff_from_elbow - options.skin_into_sleeve_m);

  // Skin: polygonise in the hand frame, fine over the hand, coarser along the forearm.
  IndexedMesh skin;
  {
    PolygonGrid grid;
    grid.R_KG = sdf.R_KH();
    grid.p_KG = sdf.p_KH();
    const double margin = 3 * options.cell_m * options.forearm_cell_factor;
    const Eigen::Vector3d lo = sdf.lower_H().array() - margin, hi = sdf.upper_H().array() + margin;
    const double hl = right.options().hand_length_mm * 1e-3;
    grid.axes[0] = Axis(lo.x(), hi.x(), options.cell_m, -0.1 * hl,
                        options.cell_m * options.forearm_cell_factor);
    for (int a = 1; a < 3; ++a)
      grid.axes[a] = Axis(lo[a], hi[a], options.cell_m, lo[a], options.cell_m);
    skin = Polygonize([&](const Eigen::Vector3d& p) { return sdf.Eval(p); }, grid);
    DecimateOptions d;
    d.target_triangles = options.skin_triangles;
    Decimate(&skin, d);
    // Back onto the smooth surface: quadric placement drifts a little in concave creases.
    for (Eigen::Vector3d& p : skin.positions) {
      for (int it = 0; it < 2; ++it) {
        const Eigen::Vector3d g = sdf.Gradient(p);
        const double g2 = g.squaredNorm();
        if (g2 < 1e-6) break;
        p -= g * (sdf.Eval(p) / g2);
      }
    }
  }
  std::vector<Eigen::Vector3d> skin_normals(skin.positions.size());
  std::vector<int> skin_bones(skin.positions.size());
  for (size_t i = 0; i < skin.positions.size(); ++i) {
    skin_normals[i] = sdf.Gradient(skin.positions[i]).normalized();
    skin_bones[i] = sdf.NearestBone(skin.positions[i]);
  }

  // Sleeve: sized to the skin inside it.
  SleeveShape shape;
  shape.end_from_elbow_m = cuff_from_elbow;
  shape.thickness_m = options.sleeve_thickness_m;
  shape.cuff_height_m = options.cuff_height_m;
  shape.cuff_thickness_m = options.cuff_thickness_m;
  shape.fold_m = options.sleeve_fold_m;
  {
    const Eigen::Matrix3d& R4 = rest.R_KJ[solver::kForearmPronation];
    const Eigen::Vector3d& e = rest.p_KJ[solver::kElbowFlexion];
    double y_max = 0, z_max = 0;
    for (const Eigen::Vector3d& p : skin.positions) {
      const Eigen::Vector3d l = R4.transpose() * (p - e);
      if (l.x() > cuff_from_elbow + 0.01) continue;
      y_max = std::max(y_max, std::abs(l.y()));
      z_max = std::max(z_max, std::abs(l.z()));
    }
    // The ellipse through (y_max, z_max) scaled until it holds every skin point.
    double scale = 1.0;
    for (const Eigen::Vector3d& p : skin.positions) {
      const Eigen::Vector3d l = R4.transpose() * (p - e);
      if (l.x() > cuff_from_elbow + 0.01) continue;
      scale = std::max(scale, std::hypot(l.y() / y_max, l.z() / z_max));
    }
    shape.forearm_half_y_m = y_max * scale + options.sleeve_clearance_m;
    shape.forearm_half_z_m = z_max * scale + options.sleeve_clearance_m;
  }
  SleeveMesh sleeve = BuildSleeve(right, rest, shape);
  std::vector<Eigen::Vector3d> sleeve_normals = VertexNormals(sleeve.mesh);

  ArmMeshes out;
  for (int f = 1; f <= 5; ++f) {
    IndexedMesh nail = BuildNail(right, rest, sdf, f, options.nail_height_m);
    std::vector<Eigen::Vector3d> n = VertexNormals(nail);
    if (mirror) Mirror(&nail, &n, centre_x);
    out.nails[f - 1] = ToBodyMesh(
        nail, n, std::vector<int>(nail.positions.size(), solver::FingerFirstJoint(f) + 3));
  }
  if (mirror) {
    Mirror(&skin, &skin_normals, centre_x);
    Mirror(&sleeve.mesh, &sleeve_normals, centre_x);
  }
  out.skin = ToBodyMesh(skin, skin_normals, skin_bones);
  out.sleeve = ToBodyMesh(sleeve.mesh, sleeve_normals, sleeve.bone_hint);
  return out;
}

}  // namespace ph::scene
