// `pianohands render-obj SCENE.obj ...`: renders a plain Wavefront OBJ, for comparing time and
// image with other renderers on the same scene.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "core/error.h"
#include "raytrace/display.h"
#include "raytrace/image_io.h"
#include "raytrace/obj_loader.h"
#include "raytrace/render.h"

#ifndef PH_VERSION
#define PH_VERSION "unknown"
#endif

namespace ph::apps {
namespace {

namespace rt = ph::raytrace;

struct RenderObjFlags {
  std::string scene;
  std::vector<float> eye, look_at, up{0, 1, 0};
  float fov_deg = 40;
  std::vector<float> env;
  std::string env_map;
  float env_scale = 1;
  int max_depth = 8;
  int spp = 16;
  std::string resolution = "512x512";
  int threads = 0;
  uint32_t seed = 0;
  float aperture_radius_m = 0;
  float focus_distance_m = 0;
  std::string filter = "blackman-harris";
  std::string ocio_config;
  float exposure_stops = 0;
  std::string output;
};

rt::Vec3 ToVec3(const std::vector<float>& v) {
  return {v[0], v[1], v[2]};
}

void ParseResolution(const std::string& s, int* w, int* h) {
  const size_t x = s.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size_t used_w = 0, used_h = 0;
    *w = std::stoi(s.substr(0, x), &used_w);
    *h = std::stoi(s.substr(x + 1), &used_h);
    if (used_w != x || used_h != s.size() - x - 1 || *w <= 0 || *h <= 0) {
      throw std::invalid_argument("bad");
    }
  } catch (const std::logic_error&) {
    throw Error("--resolution: expected WxH with positive integers, got '" + s + "'");
  }
}

void Run(const RenderObjFlags& f) {
  rt::RenderOptions options;
  ParseResolution(f.resolution, &options.width, &options.height);
  options.spp = f.spp;
  options.seed = f.seed;
  options.threads = f.threads;
  options.path.max_depth = f.max_depth;
  if (f.filter == "gaussian") options.filter.kind = rt::FilterParams::Kind::kGaussian;
  if (f.filter == "box") {
    options.filter.kind = rt::FilterParams::Kind::kBox;
    options.filter.radius_px = 0.5f;
  }

  // Scene: the OBJ's meshes and materials, and the environment asked for.
  rt::DeviceOptions device;
  device.build_threads = f.threads;
  rt::Scene scene(device);
  const rt::ObjScene obj = rt::LoadObj(f.scene);
  for (const auto& w : obj.warnings)
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  rt::AddToScene(obj, &scene);
  if (!f.env_map.empty()) {
    scene.AddLight(rt::LoadEnvironmentMap(f.env_map, f.env_scale));
  } else if (!f.env.empty()) {
    const rt::Color c = f.env.size() == 1 ? rt::Color(f.env[0]) : ToVec3(f.env);
    scene.AddLight(rt::MakeUniformEnvironment(c * f.env_scale));
  }
  scene.Commit();
  if (scene.lights().empty()) {
    std::fprintf(stderr, "warning: no lights (no Ke in the .mtl, no --env): the image is black\n");
  }

  rt::CameraParams cp;
  cp.eye = ToVec3(f.eye);
  cp.look_at = ToVec3(f.look_at);
  cp.up = ToVec3(f.up);
  cp.fov_y_deg = f.fov_deg;
  cp.aperture_radius_m = f.aperture_radius_m;
  cp.focus_distance_m = f.focus_distance_m;
  const rt::Camera camera(cp, options.width, options.height);
  // Check the display transform before spending time on the render.
  rt::DisplayOptions display;
  display.ocio_config = f.ocio_config;
  display.exposure_stops = f.exposure_stops;
  const rt::DisplayTransform transform(display);

  rt::RenderStats stats;
  const rt::Film film = rt::Render(scene, camera, options, &stats);

  // Outputs: the EXR always; a PNG as well when -o names one.
  namespace fs = std::filesystem;
  const fs::path out(f.output);
  const bool png = out.extension() == ".png";
  const std::string exr_path = png ? fs::path(out).replace_extension(".exr").string() : f.output;
  rt::ExrMetadata meta;
  meta.spp = options.spp;
  meta.seed = options.seed;
  meta.version = PH_VERSION;
  meta.render_seconds = stats.seconds;
  meta.non_finite = stats.non_finite;
  meta.camera = &camera;
  rt::WriteExr(exr_path, film, meta);
  if (png) {
    rt::WritePng(f.output, film.width, film.height,
                 transform.Apply(film.beauty, film.width, film.height));
  }
  std::fprintf(stderr,
               "render-obj: %zu triangles, %dx%d, %d spp, %.2f s on %d threads, %.2f Mrays/s "
               "(%llu closest-hit + %llu shadow), %llu non-finite samples dropped; %s\n",
               scene.TriangleCount(), options.width, options.height, options.spp, stats.seconds,
               stats.threads, stats.TotalRays() / stats.seconds * 1e-6,
               static_cast<unsigned long long>(stats.rays.extension),
               static_cast<unsigned long long>(stats.rays.shadow),
               static_cast<unsigned long long>(stats.non_finite), transform.description().c_str());
}

}  // namespace

void AddRenderObjCommand(CLI::App& app) {
  auto f = std::make_shared<RenderObjFlags>();
  CLI::App* cmd = app.add_subcommand(
      "render-obj", "Path-trace a Wavefront OBJ scene (materials from its .mtl) to EXR/PNG");
  cmd->add_option("scene", f->scene, "The .obj file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--eye", f->eye, "Camera position X Y Z (m)")->required()->expected(3);
  cmd->add_option("--look-at", f->look_at, "Point the camera looks at, X Y Z (m)")
      ->required()
      ->expected(3);
  cmd->add_option("--up", f->up, "Up direction X Y Z")->expected(3)->capture_default_str();
  cmd->add_option("--fov", f->fov_deg, "Vertical field of view (degrees)")->required();
  auto* env =
      cmd->add_option("--env", f->env, "Uniform environment radiance: R, or R G B")->expected(1, 3);
  cmd->add_option("--env-map", f->env_map, "Equirectangular HDR/EXR environment map")
      ->excludes(env)
      ->check(CLI::ExistingFile);
  cmd->add_option("--env-scale", f->env_scale, "Multiplier on the environment")
      ->capture_default_str();
  cmd->add_option("--max-depth", f->max_depth, "Longest path in segments from the camera")
      ->capture_default_str();
  cmd->add_option("--spp", f->spp, "Samples per pixel")->required();
  cmd->add_option("--resolution", f->resolution, "Image size WxH")->required();
  cmd->add_option("--threads", f->threads, "Render threads (0: all cores)")->capture_default_str();
  cmd->add_option("--seed", f->seed, "Sampler seed")->capture_default_str();
  cmd->add_option("--aperture-radius", f->aperture_radius_m, "Thin-lens aperture radius (m)");
  cmd->add_option("--focus-distance", f->focus_distance_m, "Focus distance (m; 0: look-at)");
  cmd->add_option("--filter", f->filter, "Pixel filter")
      ->check(CLI::IsMember({"blackman-harris", "gaussian", "box"}))
      ->capture_default_str();
  cmd->add_option("--ocio-config", f->ocio_config, "OpenColorIO config for the PNG ($OCIO)");
  cmd->add_option("--exposure", f->exposure_stops, "Exposure for the PNG (stops)");
  cmd->add_option("-o,--output", f->output, "Output .exr, or .png (with the .exr beside it)")
      ->required();
  cmd->callback([f] {
    if (f->eye.size() != 3 || f->look_at.size() != 3 || f->up.size() != 3) {
      throw Error("--eye, --look-at and --up take three numbers");
    }
    if (f->env.size() == 2) throw Error("--env takes one value (grey) or three (R G B)");
    Run(*f);
  });
}

}  // namespace ph::apps
