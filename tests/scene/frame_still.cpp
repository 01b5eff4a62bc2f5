// A tool (not a test) to look at frames: frame_still SCORE TIME_S PRESET WIDTH SPP OUT.png
// [SCENE.toml] renders the default motion (pattern Cb) of SCORE at TIME_S from a camera preset,
// with the look of SCENE.toml when given.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "config/scene_config.h"
#include "core/error.h"
#include "raytrace/display.h"
#include "raytrace/image_io.h"
#include "raytrace/render.h"
#include "scene/frame_builder.h"
#include "scores/reader.h"
#include "solver/fingering.h"
#include "solver/motion_builder.h"

int main(int argc, char** argv) {
  using namespace ph;
  if (argc != 7 && argc != 8) {
    std::fprintf(stderr, "usage: frame_still SCORE TIME_S PRESET WIDTH SPP OUT.png [SCENE.toml]\n");
    return 2;
  }
  try {
    scores::Performance p = scores::ReadPerformance(argv[1]);
    solver::AssignFingering(p);
    const solver::ArmModelOptions arm;
    const solver::Keyboard& keyboard = solver::DefaultKeyboard();
    const solver::ArmModel left(
        solver::PlacedArmOptions(arm, solver::Side::kLeft, p.notes, keyboard), solver::Side::kLeft);
    const solver::ArmModel right(
        solver::PlacedArmOptions(arm, solver::Side::kRight, p.notes, keyboard),
        solver::Side::kRight);
    solver::MotionOptions options;
    options.key_poses.ik.method = solver::IkMethod::kPrior;
    options.key_poses.hand_clearance = true;  // as scene_frame_test
    options.key_poses.finger_shape = true;
    const solver::BuiltMotion built = solver::BuildMotion(p, left, right, keyboard, options);
    scene::FrameBuilderOptions frame_options;
    if (argc == 8) frame_options.look = config::LoadSceneOptions(argv[7]);
    scene::FrameBuilder builder(built.motion, left, right, keyboard, frame_options);
    const raytrace::Scene& scene = builder.Build(std::atof(argv[2]));
    raytrace::RenderOptions ro;
    ro.width = std::atoi(argv[4]);
    ro.height = ro.width * 9 / 16;
    ro.spp = std::atoi(argv[5]);
    const raytrace::Camera camera(builder.Camera(argv[3], double(ro.width) / ro.height), ro.width,
                                  ro.height);
    raytrace::RenderStats stats;
    const raytrace::Film film = raytrace::Render(scene, camera, ro, &stats);
    const raytrace::DisplayTransform display{raytrace::DisplayOptions{}};
    raytrace::WritePng(argv[6], ro.width, ro.height,
                       display.Apply(film.beauty, ro.width, ro.height));
    std::printf("%s: %zu triangles, %.2f s, keys %d..%d\n", argv[6], scene.TriangleCount(),
                stats.seconds, builder.lowest_pitch(), builder.highest_pitch());
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
