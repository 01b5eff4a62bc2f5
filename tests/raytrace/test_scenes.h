// Small scenes and meshes shared by the raytrace tests, golden images and benchmark.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "raytrace/camera.h"
#include "raytrace/embree_device.h"
#include "raytrace/scene.h"

namespace ph::raytrace::testing {

// A UV sphere of `radius` (m) about `center` with outward vertex normals; 2·nu·(nv−1)
// triangles.
TriangleMesh MakeSphere(const Vec3& center, float radius, int nu, int nv, int material);
// An axis-aligned box from lo to hi (m), outward faces, no vertex normals.
TriangleMesh MakeBox(const Vec3& lo, const Vec3& hi, int material);
// A square in the plane y = height (m), side `size`, facing +y.
TriangleMesh MakeFloor(float size, float height, int material);

// The Cornell-like box of tests/raytrace/data/cornell_box.obj (1 m cube, light in the
// ceiling) loaded from the OBJ, and its camera.
void LoadCornellBox(Scene* scene);
CameraParams CornellCamera();

// Spheres of every material kind on a wood floor under a softbox, a disc and a gradient sky.
void BuildMaterialSpheres(Scene* scene);
CameraParams MaterialSpheresCamera();

// The denoiser's measurement scene: a glossy coated sphere, a diffuse and a skin sphere on a
// noise-textured diffuse plane, lit by one rectangular softbox and a dim sky.
void BuildDenoiseScene(Scene* scene);
CameraParams DenoiseSceneCamera();

// Incoherent rays as ray-traversal benchmarks take them, the "diffuse" rays of Aila & Laine
// ("Understanding the Efficiency of Ray Traversal on GPUs", HPG 2009): from the first hits of
// camera rays through uniformly random points of the image (a ray that misses is drawn again),
// moved off the surface (OffsetRayOrigin), cosine-distributed about the geometric normal on the
// camera's side: the rays a path tracer's bounces trace. The same rays for the same seed.
std::vector<RawRay> DiffuseRays(const Scene& scene, const Camera& camera, size_t n, uint32_t seed);

// CPU seconds of the process so far (all threads), the clock the ray rates are measured by.
double CpuSeconds();

// Embree's raw rtcIntersect1 over `rays`, `repeats` times on each of `threads` threads at once:
// rays per wall-clock second, and in *per_cpu_s rays per CPU second of the process (all threads:
// the fairer figure on a machine shared with other jobs).
double RawRayRate(const Scene& scene, const std::vector<RawRay>& rays, int threads, int repeats,
                  double* per_cpu_s);

// RawRayRate before and after a measurement, averaged (rays per CPU second), so that a change in
// the machine's load during it moves both sides alike; `spread` is how much the rate moved, of
// the mean (runs with a spread of more than a few percent are not worth quoting).
struct RawRateBracket {
  const Scene& scene;
  std::vector<RawRay> rays;
  int threads;
  double before = 0, after = 0;
  void Before() { RawRayRate(scene, rays, threads, 4, &before); }
  double After(double* spread) {
    RawRayRate(scene, rays, threads, 4, &after);
    const double mean = 0.5 * (before + after);
    *spread = std::abs(after - before) / mean;
    return mean;
  }
};

}  // namespace ph::raytrace::testing
