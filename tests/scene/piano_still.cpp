// A tool, not a test: renders stills of the piano alone in the studio from each camera preset
// and a close view of a few keys, to look at the piano and the light.
//   piano_still OUT_DIR [--config FILE] [--width PX] [--spp N] [--range LO HI] [--press P...]
//   [--only NAME] [--print-config]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "config/scene_config.h"
#include "core/error.h"
#include "raytrace/display.h"
#include "raytrace/image_io.h"
#include "raytrace/render.h"
#include "scene/camera_rig.h"
#include "scene/piano.h"
#include "scene/studio.h"

namespace {

namespace rt = ph::raytrace;
namespace sc = ph::scene;

struct Still {
  std::string name;
  rt::CameraParams camera;
};

void Render(const rt::Scene& scene, const Still& still, int width, int height, int spp,
            float exposure, const std::filesystem::path& dir) {
  rt::RenderOptions options;
  options.width = width;
  options.height = height;
  options.spp = spp;
  rt::RenderStats stats;
  const rt::Film film = rt::Render(scene, rt::Camera(still.camera, width, height), options, &stats);
  rt::DisplayOptions display;
  display.exposure_stops = exposure;
  const rt::DisplayTransform transform(display);
  const std::string path = (dir / (still.name + ".png")).string();
  rt::WritePng(path, width, height, transform.Apply(film.beauty, width, height));
  std::printf("%s: %dx%d, %d spp, %.1f s\n", path.c_str(), width, height, spp, stats.seconds);
}

int Run(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: piano_still OUT_DIR [--config FILE] [--width PX] [--spp N] "
                 "[--range LO HI] [--press PITCH...] [--only NAME]\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  sc::SceneOptions look = ph::config::DefaultSceneOptions();
  int width = 768, spp = 64, lo = 21, hi = 108;
  std::vector<int> pressed;
  std::string only;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) throw ph::Error(a + " needs a value");
      return std::string(argv[++i]);
    };
    if (a == "--config") {
      look = ph::config::LoadSceneOptions(next());
    } else if (a == "--width") {
      width = std::stoi(next());
    } else if (a == "--spp") {
      spp = std::stoi(next());
    } else if (a == "--range") {
      lo = std::stoi(next());
      hi = std::stoi(next());
    } else if (a == "--press") {
      while (i + 1 < argc && argv[i + 1][0] != '-')
        pressed.push_back(std::stoi(argv[++i]));
    } else if (a == "--only") {
      only = next();
    } else if (a == "--print-config") {
      std::fputs(ph::config::SceneOptionsToToml(look).c_str(), stdout);
      return 0;
    } else {
      throw ph::Error("unknown argument " + a);
    }
  }

  const ph::solver::Keyboard& keyboard = ph::solver::DefaultKeyboard();
  rt::Scene scene;
  sc::Piano piano(keyboard, look.piano, rt::Transform(), &scene);
  sc::AddStudio(look.studio, keyboard, rt::Transform(), &scene);
  std::array<double, ph::solver::kNumKeys> depression{};
  for (int p : pressed) {
    if (ph::solver::Keyboard::HasKey(p)) depression[p - ph::solver::kLowestPitch] = 1;
  }
  piano.SetKeyDepressions(depression);
  scene.Commit();

  const int height = width * 9 / 16;
  const double aspect = static_cast<double>(width) / height;
  std::vector<Still> stills;
  for (auto preset : {sc::CameraPreset::kOverhead, sc::CameraPreset::kPlayer,
                      sc::CameraPreset::kSide, sc::CameraPreset::kCloseupRight}) {
    stills.push_back(
        {sc::CameraPresetName(preset),
         sc::FrameCamera(preset, look.cameras, keyboard, rt::Transform(), lo, hi, aspect)});
  }
  // A few keys around middle C from close, low and to the right: bevels, gaps, felt.
  const ph::solver::Key& c4 = keyboard.key(60);
  rt::CameraParams keys;
  keys.eye = {static_cast<float>(c4.centre_x + 0.09), 0.085f, 0.16f};
  keys.look_at = {static_cast<float>(c4.centre_x + 0.02), 0.0f, -0.07f};
  keys.fov_y_deg = 32;
  stills.push_back({"keys", keys});
  for (const Still& s : stills) {
    if (!only.empty() && s.name != only) continue;
    Render(scene, s, width, height, spp, look.studio.exposure_stops, dir);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "piano_still: %s\n", e.what());
    return 1;
  }
}
