// Softboxes aimed at the keyboard, the environment light and the floor.
#include "scene/studio.h"

#include "core/error.h"
#include "scene/key_mesh.h"

namespace ph::scene {
namespace {

using raytrace::Vec3;

Vec3 ToVec3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

// A softbox as a one-sided rectangle facing its aim point, its horizontal edge level.
void AddSoftbox(const SoftboxOptions& box, const Vec3& centre_K, const raytrace::Transform& X_WK,
                raytrace::Scene* scene) {
  if (!box.enabled) return;
  if (!(box.width_m > 0 && box.height_m > 0)) throw Error("softbox: width and height must be > 0");
  const Vec3 c_W = X_WK.Point(centre_K + box.centre_m);
  const Vec3 aim_W = X_WK.Point(centre_K + box.aim_m);
  const Vec3 up_W = X_WK.Vector({0, 1, 0});
  const Vec3 to_aim = aim_W - c_W;
  if (!(raytrace::Length(to_aim) > 1e-6f)) throw Error("softbox: centre and aim must differ");
  const Vec3 n = raytrace::Normalize(to_aim);
  Vec3 u = raytrace::Cross(up_W, n);
  // Looking straight down or up: the horizontal edge along K's x instead.
  if (raytrace::Length(u) < 1e-4f) u = raytrace::Cross(n, X_WK.Vector({0, 0, 1}));
  u = raytrace::Normalize(u);
  const Vec3 v = raytrace::Cross(n, u);  // so that Cross(u, v) = n: it emits toward the aim
  const Vec3 edge_u = u * box.width_m, edge_v = v * box.height_m;
  scene->AddLight(
      raytrace::MakeRectLight(c_W - 0.5f * edge_u - 0.5f * edge_v, edge_u, edge_v, box.radiance));
}

}  // namespace

Eigen::Vector3d KeyboardCentre(const solver::Keyboard& keyboard) {
  const solver::Key& first = keyboard.keys().front();
  const solver::Key& last = keyboard.keys().back();
  return {0.5 * (first.front_x_min + last.front_x_max), 0, 0.5 * (first.front_z + first.back_z)};
}

void AddStudio(const StudioOptions& options, const solver::Keyboard& keyboard,
               const raytrace::Transform& X_WK, raytrace::Scene* scene) {
  const Vec3 centre_K = ToVec3(KeyboardCentre(keyboard));
  AddSoftbox(options.key, centre_K, X_WK, scene);
  AddSoftbox(options.fill, centre_K, X_WK, scene);
  AddSoftbox(options.rim, centre_K, X_WK, scene);
  const EnvironmentOptions& env = options.environment;
  if (!env.map.empty()) {
    scene->AddLight(raytrace::LoadEnvironmentMap(env.map, env.scale));
  } else {
    scene->AddLight(raytrace::MakeGradientEnvironment(
        env.zenith * env.scale, env.horizon * env.scale, env.ground * env.scale));
  }
  if (options.floor_enabled) {
    // A floor 8 m square around the keyboard: large enough to fill every preset's view.
    const int material = scene->AddMaterial(raytrace::Material(MakeMaterialParams(options.floor)));
    const double y = options.floor_y_m;
    const Eigen::Vector3d c = KeyboardCentre(keyboard);
    raytrace::TriangleMesh floor = BuildRoundedBox({c.x() - 4, y - 0.02, c.z() - 4},
                                                   {c.x() + 4, y, c.z() + 4}, 0, 1, material);
    TransformMesh(X_WK, &floor);
    scene->AddMesh(std::move(floor));
  }
}

void AddStudio(const StudioOptions& options, const raytrace::Transform& X_WK,
               raytrace::Scene* scene) {
  AddStudio(options, solver::DefaultKeyboard(), X_WK, scene);
}

}  // namespace ph::scene
