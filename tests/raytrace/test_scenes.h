// Small scenes and meshes shared by the raytrace tests, golden images and benchmark.
#pragma once

#include <memory>

#include "raytrace/camera.h"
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

}  // namespace ph::raytrace::testing
