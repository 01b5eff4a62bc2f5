// Per-frame cost of the scene: skinning both arms and refitting their BVHs (issue 5's target is
// under 5 ms a frame at the default mesh density), and the whole Build(t) with the keys, without
// and with motion blur; and the renderer's rays per second against Embree's raw rate on a frame.
#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <thread>
#include <vector>

#include "raytrace/render.h"
#include "scene/frame_builder.h"
#include "scene/key_contact.h"
#include "scores/reader.h"
#include "solver/fingering.h"
#include "solver/motion_builder.h"
#include "tests/raytrace/test_scenes.h"
#include "tests/test_util.h"

namespace ph::scene {
namespace {

struct Fixture {
  scores::Performance performance;
  solver::ArmModel left{solver::ArmModelOptions{}, solver::Side::kLeft};
  solver::ArmModel right{solver::ArmModelOptions{}, solver::Side::kRight};
  std::unique_ptr<solver::BuiltMotion> built;
  const FrameBuilderOptions options;
  std::unique_ptr<FrameBuilder> builder;

  Fixture() {
    performance = scores::ReadPerformance(
        (ph::testing::SourceDir() / "scores/library/fur_elise.musicxml").string());
    solver::AssignFingering(performance);
    built = std::make_unique<solver::BuiltMotion>(
        solver::BuildMotion(performance, left, right, solver::DefaultKeyboard(), {}));
    builder = std::make_unique<FrameBuilder>(built->motion, left, right, solver::DefaultKeyboard(),
                                             options);
  }
};

Fixture& Shared() {
  static Fixture fixture;
  return fixture;
}

// Build(t) over successive frames at 30 fps: FK, skinning of skin and sleeve of both arms, nail
// instances, 88 key instances, and the Embree commit that refits the deformed meshes.
void BM_BuildFrame(benchmark::State& state) {
  Fixture& f = Shared();
  const solver::Motion& motion = f.built->motion;
  double t = motion.start_s();
  size_t triangles = 0;
  for (auto _ : state) {
    triangles = f.builder->Build(t).TriangleCount();
    t += 1.0 / 30;
    if (t > motion.end_s()) t = motion.start_s();
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["skin_vertices"] =
      static_cast<double>(f.builder->meshes(solver::Side::kLeft).skin.positions.size() +
                          f.builder->meshes(solver::Side::kRight).skin.positions.size());
}
BENCHMARK(BM_BuildFrame)->Unit(benchmark::kMillisecond);

// The skin's contact with the keys alone (part of Build): both arms' skinned skin, copied and
// scanned against the keys at rest, over a frame a second of the motion (the skin Build left,
// already out of the keys: the scan is the cost, and the copy is counted with it).
void BM_KeyContact(benchmark::State& state) {
  Fixture& f = Shared();
  const solver::Motion& motion = f.built->motion;
  const KeyContact contact(solver::DefaultKeyboard());
  std::vector<std::vector<raytrace::Vec3>> skins;
  std::vector<std::array<double, solver::kNumKeys>> depressions;
  for (double t = motion.start_s(); t <= motion.end_s(); t += 1.0) {
    f.builder->Build(t);
    for (const solver::Side side : {solver::Side::kLeft, solver::Side::kRight})
      skins.push_back(f.builder->arm(side).skin_positions);
    depressions.push_back(f.builder->key_depressions());
  }
  size_t i = 0;
  int moved = 0;
  for (auto _ : state) {
    for (int a = 0; a < 2; ++a) {
      std::vector<raytrace::Vec3> skin = skins[2 * i + a];
      moved += contact.Resolve(depressions[i], f.options.key_contact_m, &skin);
      benchmark::DoNotOptimize(skin.data());
    }
    i = (i + 1) % depressions.size();
  }
  state.counters["moved_per_frame"] = benchmark::Counter(moved, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_KeyContact)->Unit(benchmark::kMillisecond);

// Build(t, shutter): the same over a 180° shutter centred on each frame, posed at N steps (1 is
// Build(t)); the skinning is N times, the refit of the arms and keys that move multi-step.
void BM_BuildFrameBlurred(benchmark::State& state) {
  Fixture& f = Shared();
  const solver::Motion& motion = f.built->motion;
  raytrace::ShutterOptions shutter;
  shutter.enabled = true;
  const int steps = static_cast<int>(state.range(0));
  double t = motion.start_s();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        f.builder->Build(t, MakeFrameShutter(shutter, t, 30, steps)).TriangleCount());
    t += 1.0 / 30;
    if (t > motion.end_s()) t = motion.start_s();
  }
}
BENCHMARK(BM_BuildFrameBlurred)->Arg(1)->Arg(2)->Arg(3)->Arg(5)->Unit(benchmark::kMillisecond);

// The one-off cost of a builder: both arms' meshes, skin weights, the piano and the first BVH.
void BM_Setup(benchmark::State& state) {
  Fixture& f = Shared();
  for (auto _ : state) {
    const FrameBuilderOptions options;
    FrameBuilder builder(f.built->motion, f.left, f.right, solver::DefaultKeyboard(), options);
    benchmark::DoNotOptimize(builder.Build(f.built->motion.start_s()).TriangleCount());
  }
}
BENCHMARK(BM_Setup)->Unit(benchmark::kSecond)->Iterations(1);

// Issue 9's measure on the frame the renderer exists for: Für Elise at 5 s from the overhead
// camera, with the default look (the skin's random walk, the softboxes and the studio
// environment), the whole renderer's rays (closest-hit and shadow) per CPU second against
// Embree's raw rtcIntersect1 on diffuse rays of the same scene (raytrace::testing::DiffuseRays),
// taken before and after the render on as many threads. Arguments: image side, samples a pixel.
void BM_RendererVsRawFrame(benchmark::State& state) {
  Fixture& f = Shared();
  const raytrace::Scene& scene = f.builder->Build(5.0);
  raytrace::RenderOptions o;
  o.width = o.height = static_cast<int>(state.range(0));
  o.spp = static_cast<int>(state.range(1));
  const raytrace::Camera camera(f.builder->Camera("overhead", 1.0), o.width, o.height);
  raytrace::testing::RawRateBracket raw{scene,
                                        raytrace::testing::DiffuseRays(scene, camera, 1 << 20, 5),
                                        static_cast<int>(std::thread::hardware_concurrency())};
  raw.Before();
  raytrace::RenderStats stats;
  double cpu = 0;
  for (auto _ : state) {
    const double cpu0 = raytrace::testing::CpuSeconds();
    benchmark::DoNotOptimize(raytrace::Render(scene, camera, o, &stats));
    cpu = raytrace::testing::CpuSeconds() - cpu0;
  }
  double spread = 0;
  const double raw_rate = raw.After(&spread);
  const double renderer = static_cast<double>(stats.TotalRays()) / cpu;
  state.counters["triangles"] = static_cast<double>(scene.TriangleCount());
  state.counters["renderer_Mrays_cpu_s"] = renderer * 1e-6;
  state.counters["raw_Mrays_cpu_s"] = raw_rate * 1e-6;
  state.counters["raw_spread"] = spread;
  state.counters["cpu_ratio"] = renderer / raw_rate;
  state.counters["shadow_fraction"] = static_cast<double>(stats.rays.shadow) / stats.TotalRays();
}
BENCHMARK(BM_RendererVsRawFrame)->Args({512, 64})->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace ph::scene

BENCHMARK_MAIN();
