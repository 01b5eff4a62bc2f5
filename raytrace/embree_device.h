// Our types around Embree: the device, BVH scenes of triangle meshes and instances, ray queries.
// This header and its .cpp are the only place where Embree's headers are included.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "raytrace/vec.h"

namespace ph::raytrace {

struct DeviceOptions {
  // Threads Embree may use to build BVHs; 0 lets Embree use all cores. Tracing runs on our
  // own tile threads and never uses Embree's.
  int build_threads = 0;
  // Widest instruction set Embree may use: "avx2", "avx512", "sse4.2" or "" for the default.
  // AVX2 was measured faster than the AVX-512 path on the development machine.
  std::string max_isa = "avx2";
};

// How a geometry's BVH is built. kRefit keeps the topology and refits the boxes when the
// vertices move (deforming meshes); kHigh spends more build time for faster traversal.
enum class BuildQuality { kLow, kMedium, kHigh, kRefit };

// One Embree device. Errors reported by Embree's callback become ph::Error, thrown from the
// call that caused them.
class EmbreeDevice {
 public:
  explicit EmbreeDevice(const DeviceOptions& options = {});
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  void* handle() const { return device_; }
  // Throws the error Embree last reported, if any.
  void ThrowPendingError() const;

 private:
  void* device_ = nullptr;
  std::unique_ptr<struct DeviceErrorState> errors_;
};

// A ray in world space: origin (m), direction (not necessarily unit), parametric range.
// `time` in [0, 1] picks the moment within the shutter for motion-blurred geometry.
struct RawRay {
  Vec3 org;
  Vec3 dir;
  float tnear = 0;
  float tfar = 1e30f;
  float time = 0;
};

// The closest hit: distance along the ray (in units of |dir|), barycentrics (u, v) of vertex 1
// and 2, unnormalised geometric normal Ng in world space, the geometry and primitive hit and
// the instance it was hit through (kNoInstance for the top level).
struct RawHit {
  static constexpr uint32_t kNoInstance = 0xFFFFFFFFu;
  float t = 0;
  float u = 0, v = 0;
  Vec3 ng;
  uint32_t geometry = 0;
  uint32_t primitive = 0;
  uint32_t instance = kNoInstance;
};

// A BVH over triangle meshes and instances of other EmbreeScenes. Not thread-safe to modify;
// Intersect and Occluded may be called from any number of threads after Commit.
class EmbreeScene {
 public:
  explicit EmbreeScene(const EmbreeDevice& device, bool dynamic = false);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Adds a triangle mesh: `positions` (metres, in this scene's frame) and `indices` (three per
  // triangle). Returns its geometry id, counted from 0 in order of attachment.
  uint32_t AddTriangles(const std::vector<Vec3>& positions, const std::vector<uint32_t>& indices,
                        BuildQuality quality);
  // Replaces the vertices of a mesh added before (same count); takes effect at Commit.
  void UpdateVertices(uint32_t geometry, const std::vector<Vec3>& positions);
  // Adds an instance of `child` placed by X_this_child. Returns its geometry id.
  uint32_t AddInstance(const EmbreeScene& child, const Transform& X_this_child);
  void SetInstanceTransform(uint32_t geometry, const Transform& X_this_child);
  // Motion blur: vertices (or an instance's transform) at 2 to 129 evenly spaced times over
  // the shutter, from time 0 to time 1 (Embree's multi-segment motion blur, interpolating
  // linearly between steps). The one-step overloads above go back to static geometry.
  void UpdateVertices(uint32_t geometry, const std::vector<std::vector<Vec3>>& steps);
  void SetInstanceTransform(uint32_t geometry, const std::vector<Transform>& steps);
  // Marks the scene as changing every frame: Embree keeps a BVH per geometry so that moved
  // geometries are refitted or rebuilt alone.
  void SetDynamic();
  // Builds or refits the BVH.
  void Commit();

  bool Intersect(const RawRay& ray, RawHit* hit) const;
  bool Occluded(const RawRay& ray) const;
  // Traces `rays` with plain rtcIntersect1 calls and returns how many hit; for benchmarks.
  size_t IntersectRaw(const std::vector<RawRay>& rays) const;

  void* handle() const { return scene_; }

 private:
  const EmbreeDevice& device_;
  void* scene_ = nullptr;
  std::vector<void*> geometries_;
};

}  // namespace ph::raytrace
