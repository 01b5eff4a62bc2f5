// Meshes of prisms with rounded top edges: the piano keys (from solver::Key outlines) and the
// boxes of the case (key slip, cheek blocks, name board, fallboard...).
#pragma once

#include <Eigen/Core>

#include <vector>

#include "raytrace/scene.h"
#include "scene/look.h"
#include "solver/keyboard.h"

namespace ph::scene {

// The four directions an edge of a rectilinear outline can face (its outward normal).
enum OutlineSide { kSidePlusX = 0, kSideMinusX = 1, kSideFront = 2, kSideBack = 3 };

// A horizontal cross-section of a prism: at height y (m), each edge of the outline moved
// inward by the inset of the side it faces, and the surface normal there as (outward
// horizontal, up) components, not necessarily unit.
struct ProfileRing {
  double y = 0;
  double inset[4] = {0, 0, 0, 0};
  Eigen::Vector2d normal[4] = {{1, 0}, {1, 0}, {1, 0}, {1, 0}};
};
// One band of the sweep, from ring `lo` up to ring `hi`; consecutive bands share the ring
// positions (hi of one = lo of the next) but may differ in normals (a crease).
struct ProfileBand {
  ProfileRing lo, hi;
};

// Sweeps a rectilinear outline ((x, z) pairs, m, counter-clockwise seen from +y as
// solver::Key::Outline gives it; consecutive edges perpendicular) through `bands` (bottom to
// top) into a closed mesh: the bands' quads, a bottom cap on the first ring and a top cap on
// the last. Each band has vertices of its own, so shading creases where bands meet. Positions
// in the outline's frame, m; normals outward.
raytrace::TriangleMesh SweepOutline(const std::vector<Eigen::Vector2d>& outline,
                                    const std::vector<ProfileBand>& bands, int material);

// The bands of a prism from bottom_y to top_y (m) with a quarter-round fillet of radius
// `bevel_m` in `segments` bands along its top edges. Walls lean inward toward the top: side s
// (OutlineSide) is inset by lean_m[s] at top_y, linearly from lean_start_y (vertical below).
std::vector<ProfileBand> FilletProfile(double bottom_y, double top_y, double bevel_m, int segments,
                                       const double lean_m[4], double lean_start_y);

// The mesh of one key at rest in frame K, shifted by −anchor_x along x (so that keys of equal
// shape share one mesh): its outline swept from bottom_y to top_y with the top edges rounded;
// a black key tapers from its base outline at the white tops (y = 0) to its top width and
// slopes back at the front by options.black_front_slope_m.
raytrace::TriangleMesh BuildKeyMesh(const solver::Key& key, const solver::KeyboardOptions& layout,
                                    const PianoOptions& options, double anchor_x, int material);

// An axis-aligned box min..max (m) with its four top edges rounded by `bevel_m`.
raytrace::TriangleMesh BuildRoundedBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                                       double bevel_m, int segments, int material);

// A prism over a simple polygon `loop` ((x, z) pairs, m, counter-clockwise seen from +y) from y0
// up to y1 (m): walls, a bottom and a top cap. Walls shade smoothly across a corner where the
// edges turn by less than crease_deg, sharply elsewhere. Closed; normals outward.
raytrace::TriangleMesh BuildPrism(const std::vector<Eigen::Vector2d>& loop, double y0, double y1,
                                  int material, double crease_deg = 30);

// The prism of `outer` from y0 up to y1 hollowed down to y_floor inside `inner` (as many points
// as outer, point i of inner inside point i of outer; both counter-clockwise seen from +y): a
// grand piano's rim around its inside. Closed; normals outward (into the hollow inside it).
raytrace::TriangleMesh BuildTub(const std::vector<Eigen::Vector2d>& outer,
                                const std::vector<Eigen::Vector2d>& inner, double y0,
                                double y_floor, double y1, int material, double crease_deg = 30);

// A round rod of `radius_m` from a to b (m): a prism of `sides` (>= 3) walls about the segment,
// shaded smoothly round, with flat ends. Closed; normals outward. A string, a tuning pin.
raytrace::TriangleMesh BuildRod(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m,
                                int sides, int material);

// Appends `part` (positions, normals, triangles) to *into, which takes part's material when it
// is empty: many small closed parts of one material as one mesh.
void AppendMesh(const raytrace::TriangleMesh& part, raytrace::TriangleMesh* into);

// Applies X (positions and normals) to a mesh in place.
void TransformMesh(const raytrace::Transform& X, raytrace::TriangleMesh* mesh);

}  // namespace ph::scene
