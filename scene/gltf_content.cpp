// The glTF export's meshes, cameras and materials from the mesh, skin-weight, piano and camera
// parts of the scene, built as the frame builder builds them for the renderer.
#include "scene/gltf_content.h"

#include <cmath>

#include "scene/camera_rig.h"
#include "scene/key_mesh.h"
#include "scene/played_range.h"
#include "scene/skeleton.h"
#include "solver/kinematics.h"

namespace ph::scene {
namespace {

GltfMesh FromBodyMesh(const BodyMesh& body, const std::string& name, const GltfMaterial& material) {
  GltfMesh mesh;
  mesh.name = name;
  mesh.positions = body.positions;
  mesh.normals = body.normals;
  mesh.indices = body.indices;
  mesh.material = material;
  return mesh;
}

void SetWeights(const SkinWeights& w, GltfMesh* mesh) {
  mesh->bones.resize(w.bones.size());
  mesh->weights = w.weights;
  for (std::size_t i = 0; i < w.bones.size(); ++i)
    for (int k = 0; k < kMaxInfluences; ++k)
      mesh->bones[i][k] = w.bones[i][k];
}

}  // namespace

GltfMaterial ToGltfMaterial(const MaterialSpec& spec) {
  GltfMaterial m;
  m.name = spec.name.empty() ? "material" : spec.name;
  raytrace::Color c = spec.base_color;
  if (spec.texture.kind == TextureSpec::Kind::kNoise ||
      spec.texture.kind == TextureSpec::Kind::kWood)
    c = {0.5f * (spec.texture.a.x + spec.texture.b.x), 0.5f * (spec.texture.a.y + spec.texture.b.y),
         0.5f * (spec.texture.a.z + spec.texture.b.z)};
  m.base_color = {c.x, c.y, c.z, 1.0};
  m.roughness = spec.roughness;
  m.metallic = spec.kind == raytrace::MaterialKind::kConductor ? 1.0 : 0.0;
  return m;
}

GltfContent BuildGltfContent(const solver::Motion& motion, const solver::ArmModel& left,
                             const solver::ArmModel& right, const solver::Keyboard& keyboard,
                             const GltfContentOptions& options) {
  GltfContent content;
  const SceneOptions& look = options.look;
  content.white_key = ToGltfMaterial(look.piano.ivory);
  content.black_key = ToGltfMaterial(look.piano.ebony);

  // The arms: skin and sleeve skinned with the renderer's weights, nails rigid on their bone.
  if (options.arm_meshes) {
    for (const solver::ArmModel* model : {&left, &right}) {
      const ArmMeshes meshes = BuildArmMeshes(*model, options.mesh);
      const auto segments = ComputeBoneSegments(*model, RestPose(*model));
      std::vector<GltfMesh>& out = content.arm_meshes[model->side() == solver::Side::kLeft ? 0 : 1];
      for (const auto& [body, name, spec] : {std::tuple{&meshes.skin, "skin", &look.skin},
                                             std::tuple{&meshes.sleeve, "sleeve", &look.sleeve}}) {
        GltfMesh mesh = FromBodyMesh(*body, name, ToGltfMaterial(*spec));
        SetWeights(ComputeSkinWeights(body->positions, body->indices, body->bone_hint, segments,
                                      options.weights),
                   &mesh);
        out.push_back(std::move(mesh));
      }
      for (int f = 0; f < solver::kNumFingers; ++f) {
        const BodyMesh& nail = meshes.nails[f];
        if (nail.positions.empty()) continue;
        GltfMesh mesh =
            FromBodyMesh(nail, "nail_" + std::to_string(f + 1), ToGltfMaterial(look.nail));
        mesh.rigid_bone =
            nail.bone_hint.empty() ? solver::FingerFirstJoint(f + 1) + 3 : nail.bone_hint.front();
        out.push_back(std::move(mesh));
      }
    }
  }

  // The piano's own key meshes, in K (anchored at x = 0).
  for (const solver::Key& key : keyboard.keys()) {
    const raytrace::TriangleMesh m = BuildKeyMesh(key, keyboard.options(), look.piano, 0.0, 0);
    GltfMesh mesh;
    mesh.name = KeyNodeName(key.pitch);
    mesh.positions = m.positions;
    mesh.normals = m.normals;
    mesh.indices = m.indices;
    content.key_meshes.push_back(std::move(mesh));
  }

  // The four presets, framing the keys the motion plays.
  const auto [lowest, highest] =
      Union(PlayedPitchRange(motion, left, keyboard), PlayedPitchRange(motion, right, keyboard));
  for (const char* name : {"overhead", "player", "side", "closeup-right"}) {
    const raytrace::CameraParams params =
        FrameCamera(ParseCameraPreset(name), look.cameras, keyboard, raytrace::Transform{}, lowest,
                    highest, options.aspect);
    content.cameras.push_back({name, params});
  }
  return content;
}

}  // namespace ph::scene
