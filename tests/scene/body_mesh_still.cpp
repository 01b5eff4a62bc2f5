// A tool (not a test): renders the rest-pose arm meshes from above and from the side to PNGs,
// to look at them. Usage: scene_body_mesh_still OUT_DIR [hand_length_mm] [spp] [views]
// [forearm_cell_factor].
#include <cstdio>
#include <cstdlib>
#include <string>

#include "raytrace/camera.h"
#include "raytrace/display.h"
#include "raytrace/image_io.h"
#include "raytrace/render.h"
#include "raytrace/scene.h"
#include "scene/body_mesh.h"
#include "scene/mesh_check.h"
#include "solver/kinematics.h"

namespace {

using ph::raytrace::Vec3;

ph::raytrace::TriangleMesh ToTriangleMesh(const ph::scene::BodyMesh& b, int material) {
  ph::raytrace::TriangleMesh m;
  m.positions = b.positions;
  m.normals = b.normals;
  m.indices = b.indices;
  m.material = material;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [hand_length_mm] [spp] [views, e.g. top,side]\n",
                 argv[0]);
    return 2;
  }
  const std::string out = argv[1];
  ph::solver::ArmModelOptions o;
  if (argc > 2) o.hand_length_mm = std::atof(argv[2]);
  const int spp = argc > 3 ? std::atoi(argv[3]) : 64;
  try {
    const ph::solver::ArmModel model(o, ph::solver::Side::kRight);
    ph::scene::BodyMeshOptions mo;
    if (argc > 5) mo.forearm_cell_factor = std::atof(argv[5]);
    const ph::scene::ArmMeshes arm = ph::scene::BuildArmMeshes(model, mo);
    std::printf("skin %zu triangles, sleeve %zu, nails %zu each\n", arm.skin.indices.size() / 3,
                arm.sleeve.indices.size() / 3, arm.nails[1].indices.size() / 3);
    {
      ph::scene::IndexedMesh skin;
      for (const Vec3& p : arm.skin.positions)
        skin.positions.emplace_back(p.x, p.y, p.z);
      for (size_t i = 0; i < arm.skin.indices.size(); i += 3)
        skin.triangles.push_back(
            {arm.skin.indices[i], arm.skin.indices[i + 1], arm.skin.indices[i + 2]});
      ph::solver::ArmData rest;
      ph::solver::ForwardKinematics(model, model.q_b(), &rest);
      for (int f = 0; f < 5; ++f) {
        std::printf("finger %d: pad %.4f mm from the skin\n", f + 1,
                    ph::scene::FindClosestPoint(skin, rest.p_KP[f]).distance * 1e3);
      }
      std::printf("min triangle quality %.4f\n", ph::scene::MinTriangleQuality(skin));
    }
    ph::raytrace::Scene scene;
    const int skin =
        scene.AddMaterial(ph::raytrace::Material(ph::raytrace::Skin({0.62f, 0.42f, 0.33f})));
    const int nail = scene.AddMaterial(
        ph::raytrace::Material(ph::raytrace::GlossyPlastic({0.75f, 0.55f, 0.5f})));
    ph::raytrace::MaterialParams cloth;
    cloth.name = "sleeve";
    cloth.base_color = {0.25f, 0.32f, 0.45f};
    const int sleeve = scene.AddMaterial(ph::raytrace::Material(cloth));
    scene.AddMesh(ToTriangleMesh(arm.skin, skin));
    for (const auto& n : arm.nails)
      scene.AddMesh(ToTriangleMesh(n, nail));
    scene.AddMesh(ToTriangleMesh(arm.sleeve, sleeve));
    scene.AddLight(ph::raytrace::MakeGradientEnvironment({0.5f, 0.55f, 0.6f}, {0.35f, 0.35f, 0.35f},
                                                         {0.08f, 0.08f, 0.08f}));
    // Frame on the hand: its wrist and middle fingertip at rest.
    ph::solver::ArmData data;
    ph::solver::ForwardKinematics(model, model.q_b(), &data);
    const Eigen::Vector3d mid = 0.5 * (data.p_KP[5] + data.p_KP[2]);
    const Vec3 at = {static_cast<float>(mid.x()), static_cast<float>(mid.y()),
                     static_cast<float>(mid.z())};
    // One softbox 60 cm above the hand, toward the keyboard's back and the bass.
    scene.AddLight(ph::raytrace::MakeRectLight({at.x - 0.5f, at.y + 0.6f, at.z - 0.5f},
                                               {0.6f, 0, 0}, {0, 0, 0.6f}, {14, 14, 13}));
    scene.Commit();
    struct View {
      const char* name;
      Vec3 eye;
      Vec3 up;
      float fov_deg = 26;
      Vec3 at_offset = {0, 0, 0};
    };
    const View views[] = {
        {"top", {at.x, at.y + 0.55f, at.z + 0.12f}, {0, 0, -1}},
        {"side", {at.x + 0.55f, at.y + 0.05f, at.z}, {0, 1, 0}},
        {"front", {at.x - 0.1f, at.y + 0.1f, at.z - 0.55f}, {0, 1, 0}},
        {"palm", {at.x + 0.1f, at.y - 0.5f, at.z - 0.05f}, {0, 0, -1}},
        {"arm", {at.x + 0.2f, at.y + 0.9f, at.z + 0.35f}, {0, 0, -1}, 40},
        {"wrist", {at.x + 0.15f, at.y + 0.2f, at.z + 0.2f}, {0, 1, 0}, 20, {0, 0, 0.12f}},
        {"sleeve", {at.x + 0.3f, at.y + 0.35f, at.z + 0.45f}, {0, 1, 0}, 30, {0, 0, 0.25f}},
        {"tips", {at.x - 0.05f, at.y + 0.04f, at.z - 0.25f}, {0, 1, 0}, 16, {0, -0.03f, -0.05f}},
    };
    const std::string only = argc > 4 ? argv[4] : "";
    const ph::raytrace::DisplayTransform display(ph::raytrace::DisplayOptions{});
    for (const View& v : views) {
      if (!only.empty() && only.find(v.name) == std::string::npos) continue;
      ph::raytrace::CameraParams cp;
      cp.eye = v.eye + v.at_offset;
      cp.look_at = at + v.at_offset;
      cp.up = v.up;
      cp.fov_y_deg = v.fov_deg;
      ph::raytrace::RenderOptions ro;
      ro.width = ro.height = 512;
      ro.spp = spp;
      const ph::raytrace::Camera camera(cp, ro.width, ro.height);
      const ph::raytrace::Film film = ph::raytrace::Render(scene, camera, ro);
      const std::string path = out + "/" + v.name + ".png";
      ph::raytrace::WritePng(path, ro.width, ro.height,
                             display.Apply(film.beauty, ro.width, ro.height));
      std::printf("%s\n", path.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
