// The renderer's scene: triangle meshes (static or deforming), instances, materials, lights,
// all in world space W (metres, y up), with the Embree BVHs that trace them.
#pragma once

#include <bit>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "raytrace/embree_device.h"
#include "raytrace/light.h"
#include "raytrace/material.h"

namespace ph::raytrace {

// A triangle mesh in its own frame: positions (m), optional unit per-vertex normals and
// uvs (same count as positions, or empty), three indices a triangle, one material id.
// Normals point to the outside, which for dielectrics is where the IOR is 1.
struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<Vec2> uvs;
  std::vector<uint32_t> indices;
  // Optional rest positions (m, the frame the mesh was modelled in; same count as positions, or
  // empty), fixed for the mesh's life (UpdateMesh leaves them): what procedural detail that moves
  // with a deforming surface is looked up at (SurfaceHit::p_rest, bump mapping).
  std::vector<Vec3> rest_positions;
  int material = 0;
  // Vertices change every frame: the BVH is refitted rather than rebuilt.
  bool deformable = false;
};

// A ray in W: origin (m), unit direction, the largest distance to look at (m), and the
// moment within the shutter in [0, 1] (motion-blurred geometry is seen as it is then).
struct Ray {
  Vec3 o;
  Vec3 d;
  float tmax = 1e30f;
  float time = 0;
};

// What a ray hit: the point p (m, in W), unit geometric normal ng and shading normal ns
// (ns on ng's side), uv, distance t (m), material, object id (the top-level geometry) and
// the light index of an emissive mesh (-1 otherwise).
struct SurfaceHit {
  Vec3 p;
  Vec3 ng;
  Vec3 ns;
  Vec2 uv;
  float t = 0;
  int material = 0;
  int object = 0;
  int light = -1;
  float time = 0;  // the ray's time, for the rays that continue from here
  // The triangle hit (primitive within top-level geometry `object`, or within the instanced
  // prototype) and the barycentrics of v1 and v2 at p: what Scene::HitEdges recomputes the
  // triangle's edges from, so that hits which never need them (no bump) do not carry them.
  uint32_t primitive = 0;
  float b1 = 0, b2 = 0;
  // When the mesh has rest positions: the hit's rest position (m, rest frame); has_rest false
  // (and p_rest zero) otherwise.
  bool has_rest = false;
  Vec3 p_rest;
};

// A hit triangle's edges v1 − v0 and v2 − v0 in the mesh's rest frame (m) and in W (m) at the
// ray's time: the rest-to-world tangent map bump mapping takes (raytrace/bump.h).
struct HitEdges {
  Vec3 rest_edge[2];
  Vec3 edge[2];
};

// Moves p off its surface along ng (Wächter & Binder, "A Fast and Robust Method for Avoiding
// Self-Intersection", Ray Tracing Gems, ch. 6): robust at any scale, no epsilons in t.
// Inline: it runs twice per path vertex (shadow ray and continuation).
inline Vec3 OffsetRayOrigin(const Vec3& p, const Vec3& ng_in, const Vec3& dir) {
  constexpr float kOrigin = 1.0f / 32, kFloatScale = 1.0f / 65536, kIntScale = 256;
  const Vec3 n = Dot(ng_in, dir) < 0 ? -ng_in : ng_in;
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    const int of = static_cast<int>(kIntScale * n[i]);
    const int32_t bits = std::bit_cast<int32_t>(p[i]) + (p[i] < 0 ? -of : of);
    const float pi = std::bit_cast<float>(bits);
    out[i] = std::abs(p[i]) < kOrigin ? p[i] + kFloatScale * n[i] : pi;
  }
  return out;
}

class Scene {
 public:
  explicit Scene(const DeviceOptions& device = {});
  ~Scene();

  int AddMaterial(const Material& m);
  // A mesh placed directly in W (drawn). Returns its mesh id. Throws ph::Error on bad data.
  int AddMesh(TriangleMesh mesh);
  // A mesh drawn only through instances (e.g. one piano key for all 88). Returns its id.
  int AddPrototype(TriangleMesh mesh);
  // Places prototype `mesh` in W by X_WM; material -1 keeps the mesh's own. Returns its id.
  int AddInstance(int mesh, const Transform& X_WM, int material = -1);
  void SetInstanceTransform(int instance, const Transform& X_WM);
  // New vertices (and normals, or empty) for a deformable mesh; takes effect at Commit.
  void UpdateMesh(int mesh, std::vector<Vec3> positions, std::vector<Vec3> normals = {});
  // Motion blur: a deformable mesh's vertices (and normals, or empty) at 2 to 129 evenly
  // spaced times from shutter open (ray time 0) to close (time 1), interpolated linearly.
  void UpdateMesh(int mesh, std::vector<std::vector<Vec3>> positions_per_step,
                  std::vector<std::vector<Vec3>> normals_per_step);
  // Motion blur of an instance: X_WM at evenly spaced times over the shutter (2 to 129).
  void SetInstanceTransform(int instance, const std::vector<Transform>& X_WM_per_step);
  // Lights; the environment and distant lights are lights too.
  void AddLight(std::unique_ptr<Light> light);

  // Builds the BVHs (or refits them after UpdateMesh) and the emissive-mesh lights.
  void Commit();

  std::optional<SurfaceHit> Intersect(const Ray& ray) const;
  // The edges of the triangle `hit` (from Intersect, with has_rest) lies on. Only bump mapping
  // needs them, so Intersect leaves them out and this recomputes them from the same numbers.
  HitEdges Edges(const SurfaceHit& hit) const;
  bool Occluded(const Ray& ray) const;

  const Material& material(int id) const { return materials_[id]; }
  const std::vector<std::unique_ptr<Light>>& lights() const { return lights_; }
  const std::vector<const Light*>& infinite_lights() const { return infinite_; }
  // Indices into lights() of those not in the BVH that rays can hit (rectangles, discs).
  const std::vector<int>& analytic_lights() const { return analytic_; }
  size_t TriangleCount() const;
  const EmbreeScene& bvh() const { return *top_; }

 private:
  // A static triangle's vertex data in one place, so that a hit reads one or two cache lines
  // instead of the index line and one line per vertex for each of positions, normals and uvs
  // (those misses were a third of Intersect's time), at 96 bytes a triangle on top of the
  // mesh. Positions, normals (zero when the mesh has none) and uvs (zero when none), in the
  // mesh frame.
  struct HitTriangle {
    Vec3 p[3];
    Vec3 n[3];
    Vec2 uv[3];
  };
  struct MeshEntry {
    TriangleMesh mesh;
    // Built at the first Commit for meshes that are not deformable (they never change).
    std::vector<HitTriangle> triangles;
    bool prototype = false;
    std::unique_ptr<EmbreeScene> own;  // prototypes' BVH
    uint32_t geometry = 0;             // id within the scene holding it
    // Motion blur: vertices (and normals, or none) per time step; empty when static.
    std::vector<std::vector<Vec3>> steps, normal_steps;
  };
  struct InstanceEntry {
    int mesh;
    int material;
    Transform X_WM, X_MW;
    uint32_t geometry = 0;
    std::vector<Transform> X_WM_steps;  // motion blur; empty when static
  };
  struct TopGeometry {
    bool instance;
    int index;
  };
  // What Intersect needs of a top-level geometry, flattened at Commit so that a hit costs one
  // lookup instead of four (geometry → instance → mesh entry → vectors).
  struct HitTarget {
    const Vec3* positions;
    const Vec3* normals;  // null when the mesh has none
    const Vec2* uvs;      // null when the mesh has none
    const uint32_t* indices;
    const HitTriangle* triangles;  // the static mesh's records, or null (deformable meshes)
    int instance;                  // index into instances_, -1 for meshes placed directly in W
    int material;
    int light;
    const MeshEntry* motion = nullptr;  // set when the mesh has time steps
    const Vec3* rest = nullptr;         // the mesh's rest positions, null when it has none
  };
  void Validate(const TriangleMesh& mesh) const;
  void BuildMeshLights();
  void BuildHitTargets();

  std::unique_ptr<EmbreeDevice> device_;
  std::unique_ptr<EmbreeScene> top_;
  std::vector<Material> materials_;
  std::vector<MeshEntry> meshes_;
  std::vector<InstanceEntry> instances_;
  std::vector<TopGeometry> top_geometries_;
  std::vector<HitTarget> hit_targets_;  // per top-level geometry id
  std::vector<std::unique_ptr<Light>> lights_;
  std::vector<const Light*> infinite_;
  std::vector<int> analytic_;
  std::vector<int> mesh_light_;  // light index per mesh, -1 when not emissive
  size_t user_lights_ = 0;
  bool committed_ = false;
};

}  // namespace ph::raytrace
