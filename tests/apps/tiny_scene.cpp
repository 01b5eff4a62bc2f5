// The render-job tests' tiny scene.
#include "tests/apps/tiny_scene.h"

#include "raytrace/render.h"
#include "raytrace/scene.h"

namespace ph::apps::testing {
namespace {

namespace rt = ph::raytrace;

rt::TriangleMesh Box(const rt::Vec3& lo, const rt::Vec3& hi, int material) {
  rt::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  // Two triangles a face, wound outwards.
  m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
               2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  m.material = material;
  return m;
}

}  // namespace

void RenderTinyFrame(const FrameTask& task, const TinyFrameOptions& options) {
  rt::DeviceOptions device;
  device.build_threads = options.threads;
  rt::Scene scene(device);
  rt::MaterialParams grey, red;
  grey.base_color = {0.5f, 0.5f, 0.5f};
  red.base_color = {0.8f, 0.1f, 0.1f};
  const int floor = scene.AddMaterial(rt::Material(grey));
  const int box = scene.AddMaterial(rt::Material(red));
  scene.AddMesh(Box({-2, -0.1f, -2}, {2, 0, 2}, floor));
  const float x = -0.3f + 0.2f * static_cast<float>(task.time_s);
  scene.AddMesh(Box({x, 0, -0.1f}, {x + 0.2f, 0.2f, 0.1f}, box));
  scene.AddLight(rt::MakeUniformEnvironment({1, 1, 1}));
  scene.Commit();

  rt::CameraParams cp;
  cp.eye = {0, 0.8f, 1.5f};
  cp.look_at = {0, 0.1f, 0};
  rt::RenderOptions ro;
  ro.width = options.width;
  ro.height = options.height;
  ro.spp = options.spp;
  ro.threads = options.threads;
  ro.frame = static_cast<uint32_t>(task.frame);
  const rt::Camera camera(cp, ro.width, ro.height);
  rt::RenderStats stats;
  const rt::Film film = rt::Render(scene, camera, ro, &stats);
  rt::ExrMetadata meta;
  meta.spp = ro.spp;
  meta.render_seconds = stats.seconds;
  meta.version = "test";
  meta.attributes = {{"resolution", std::to_string(ro.width) + "x" + std::to_string(ro.height)}};
  WriteFrameFiles(task, film, camera, rt::DisplayTransform(rt::DisplayOptions{}), meta);
}

}  // namespace ph::apps::testing
