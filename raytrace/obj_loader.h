// Wavefront OBJ + MTL reading, for comparisons with other renderers on the same scene.
#pragma once

#include <string>
#include <vector>

#include "raytrace/material.h"
#include "raytrace/scene.h"

namespace ph::raytrace {

// One mesh per material used; mesh.material indexes `materials`. OBJ units are taken as
// metres. Materials come from the .mtl's Kd, Ks, Ns, Ni, Ke, d, illum and map_Kd.
struct ObjScene {
  std::vector<TriangleMesh> meshes;
  std::vector<MaterialParams> materials;
  std::vector<std::string> warnings;  // "file:line:col: ..." for ignored statements
};

// Throws ph::Error with file:line:col for malformed input (bad numbers, indices out of
// range, missing files).
ObjScene LoadObj(const std::string& path);

// MTL statements to our parameters: Ke → emission; Ni with illum 4/6/7 or d < 1 → dielectric;
// Ks without Kd → conductor of reflectance Ks; Kd with Ks → clear coat of IOR Ni over Kd;
// Kd alone → diffuse. Roughness from the Phong exponent: alpha = sqrt(2 / (Ns + 2)).
struct MtlValues {
  std::string name;
  Color kd{0.8f, 0.8f, 0.8f}, ks{0, 0, 0}, ke{0, 0, 0};
  float ns = 0, ni = 1.5f, d = 1;
  int illum = 2;
  std::string map_kd;
};
MaterialParams ToMaterialParams(const MtlValues& m);

// Adds the meshes and materials to `scene`; returns the ids of the meshes added.
std::vector<int> AddToScene(const ObjScene& obj, Scene* scene);

}  // namespace ph::raytrace
