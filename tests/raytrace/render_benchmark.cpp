// Speed: the whole renderer's rays per second against Embree's raw rtcIntersect1 rate on the
// same ~100k-triangle scene, BVH build, and per-frame refit of a deforming 50k-triangle mesh.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <thread>

#include "raytrace/render.h"
#include "tests/raytrace/test_scenes.h"

namespace ph::raytrace {
namespace {

using testing::CpuSeconds;
using testing::MakeSphere;

// The Cornell box with six spheres of 16k triangles each: ~98k triangles, an area light (the
// ceiling lamp) and a gradient environment seen through the open front.
void BuildBenchmarkScene(Scene* scene, const DeviceOptions&) {
  testing::LoadCornellBox(scene);
  MaterialParams p = GlossyPlastic({0.6f, 0.6f, 0.2f});
  const int m = scene->AddMaterial(Material(p));
  for (int i = 0; i < 6; ++i) {
    const Vec3 c(0.2f + 0.3f * (i % 3), 0.12f + 0.45f * (i / 3), -0.25f - 0.1f * (i % 2));
    scene->AddMesh(MakeSphere(c, 0.1f, 128, 64, m));
  }
  scene->AddLight(MakeGradientEnvironment({0.3f, 0.35f, 0.5f}, Color(0.4f), Color(0.1f)));
  scene->Commit();
}

// Rays from uniformly random points inside the box in uniformly random directions: the raw
// baseline before DiffuseRays, kept as a second figure (volume_cpu_ratio). They start in open
// space, mostly far from any surface, and reach the walls sooner than rays leaving a wall do:
// Embree traces them about 1.3 times as fast as the diffuse rays of a path's bounces.
std::vector<RawRay> VolumeRays(size_t n) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uni(0, 1);
  std::vector<RawRay> rays(n);
  for (RawRay& r : rays) {
    r.org = {uni(rng), uni(rng), -uni(rng)};
    const float z = 1 - 2 * uni(rng), phi = 2 * kPi * uni(rng);
    const float s = std::sqrt(1 - z * z);
    r.dir = {s * std::cos(phi), s * std::sin(phi), z};
  }
  return rays;
}

// The whole renderer's rays (closest-hit and shadow) per CPU second against Embree's raw
// rtcIntersect1 on incoherent rays of the same scene, on as many threads as the renderer: the
// diffuse rays of ray-traversal benchmarks (testing::DiffuseRays, from the benchmark camera's
// first hits; cpu_ratio, the figure of issue 9's target) and the volume rays (volume_cpu_ratio).
void RendererVsRaw(benchmark::State& state, const char* isa) {
  DeviceOptions device;
  device.max_isa = isa;
  device.build_threads = static_cast<int>(state.range(2));
  Scene scene(device);
  BuildBenchmarkScene(&scene, device);
  RenderOptions o;
  o.width = o.height = static_cast<int>(state.range(0));
  o.spp = static_cast<int>(state.range(1));
  const int threads = static_cast<int>(std::thread::hardware_concurrency());
  const Camera camera(testing::CornellCamera(), o.width, o.height);
  testing::RawRateBracket diffuse{scene, testing::DiffuseRays(scene, camera, 1 << 21, 5), threads};
  testing::RawRateBracket volume{scene, VolumeRays(1 << 21), threads};
  diffuse.Before();
  volume.Before();
  RenderStats stats;
  double cpu = 0;
  for (auto _ : state) {
    const double cpu0 = CpuSeconds();
    benchmark::DoNotOptimize(Render(scene, camera, o, &stats));
    cpu = CpuSeconds() - cpu0;
  }
  double spread = 0, volume_spread = 0;
  const double raw = diffuse.After(&spread);
  const double raw_volume = volume.After(&volume_spread);
  const double renderer = stats.TotalRays() / cpu;
  state.counters["renderer_Mrays_cpu_s"] = renderer * 1e-6;
  state.counters["renderer_Mrays_s"] = stats.TotalRays() / stats.seconds * 1e-6;
  state.counters["raw_Mrays_cpu_s"] = raw * 1e-6;
  state.counters["raw_spread"] = spread;
  state.counters["cpu_ratio"] = renderer / raw;
  state.counters["raw_volume_Mrays_cpu_s"] = raw_volume * 1e-6;
  state.counters["volume_spread"] = volume_spread;
  state.counters["volume_cpu_ratio"] = renderer / raw_volume;
  state.counters["triangles"] = static_cast<double>(scene.TriangleCount());
  state.counters["shadow_fraction"] = static_cast<double>(stats.rays.shadow) / stats.TotalRays();
  state.counters["nonfinite"] = static_cast<double>(stats.non_finite);
}

void BM_RendererVsRawAvx2(benchmark::State& s) {
  RendererVsRaw(s, "avx2");
}
void BM_RendererVsRawDefaultIsa(benchmark::State& s) {
  RendererVsRaw(s, "");
}
// Arguments: image side (pixels), samples per pixel, Embree build threads (0: all cores).
BENCHMARK(BM_RendererVsRawAvx2)->Args({512, 64, 0})->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_RendererVsRawDefaultIsa)->Args({256, 16, 0})->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_RendererVsRawAvx2)->Args({256, 16, 0})->Iterations(1)->Unit(benchmark::kSecond);

// One thread, no raw run: the renderer alone, small enough to run under callgrind, where the
// instructions per ray are the steady figure on a loaded machine. Collect everything and read
// Render's inclusive count (`callgrind_annotate --inclusive=yes`): --toggle-collect=
// 'ph::raytrace::Render*' also matches Render's worker lambda, whose entry toggles collection
// off again (it counted 455k instructions of the render's 687M).
void BM_RendererOnly(benchmark::State& state) {
  Scene scene;
  BuildBenchmarkScene(&scene, {});
  RenderOptions o;
  o.width = o.height = static_cast<int>(state.range(0));
  o.spp = static_cast<int>(state.range(1));
  o.threads = 1;
  const Camera camera(testing::CornellCamera(), o.width, o.height);
  RenderStats stats;
  for (auto _ : state)
    benchmark::DoNotOptimize(Render(scene, camera, o, &stats));
  state.counters["rays"] = static_cast<double>(stats.TotalRays());
  state.counters["extension"] = static_cast<double>(stats.rays.extension);
  state.counters["shadow"] = static_cast<double>(stats.rays.shadow);
}
BENCHMARK(BM_RendererOnly)->Args({96, 8})->Iterations(1)->Unit(benchmark::kSecond);

// Embree's raw rtcIntersect1 on 2^16 volume rays on one thread, for callgrind
// (`--toggle-collect='ph::raytrace::EmbreeScene::IntersectRaw*'`).
void BM_RawOnly(benchmark::State& state) {
  Scene scene;
  BuildBenchmarkScene(&scene, {});
  const std::vector<RawRay> rays = VolumeRays(1 << 16);
  for (auto _ : state)
    benchmark::DoNotOptimize(scene.bvh().IntersectRaw(rays));
}
BENCHMARK(BM_RawOnly)->Iterations(1)->Unit(benchmark::kMillisecond);

// Next-event estimation of one light (chosen uniformly) against every light at each vertex:
// the relative MSE against a high-spp reference times the CPU seconds it took (lower is
// better: the noise at equal CPU time), on the benchmark scene, both at the same spp.
// Arguments: image side, samples per pixel; the reference takes 128 times as many.
double RelMse(const Film& a, const Film& ref) {
  double e = 0;
  for (size_t i = 0; i < a.beauty.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double d = a.beauty[i][c] - ref.beauty[i][c];
      e += d * d / (ref.beauty[i][c] * ref.beauty[i][c] + 1e-2);
    }
  }
  return e / (3.0 * a.beauty.size());
}

void BM_LightSamplingEfficiency(benchmark::State& state) {
  Scene scene;
  BuildBenchmarkScene(&scene, {});
  RenderOptions o;
  o.width = o.height = static_cast<int>(state.range(0));
  const Camera camera(testing::CornellCamera(), o.width, o.height);
  o.spp = static_cast<int>(state.range(1)) * 128;
  o.seed = 99;
  o.path.sample_all_lights = true;
  const Film ref = Render(scene, camera, o);
  o.spp = static_cast<int>(state.range(1));
  double eff[2] = {0, 0};
  for (auto _ : state) {
    for (int all = 0; all < 2; ++all) {
      o.path.sample_all_lights = all == 1;
      double mse = 0, cpu = 0;
      RenderStats stats;
      constexpr int kSeeds = 4;
      for (uint32_t seed = 1; seed <= kSeeds; ++seed) {
        o.seed = seed;
        const double cpu0 = CpuSeconds();
        const Film f = Render(scene, camera, o, &stats);
        cpu += CpuSeconds() - cpu0;
        mse += RelMse(f, ref) / kSeeds;
      }
      const char* name = all ? "all" : "one";
      state.counters[std::string("relmse_") + name] = mse;
      state.counters[std::string("cpu_s_") + name] = cpu / kSeeds;
      state.counters[std::string("rays_per_sample_") + name] =
          static_cast<double>(stats.TotalRays()) / (o.width * o.height * o.spp);
      eff[all] = mse * cpu;
    }
  }
  // Below 1: sampling every light gives less noise per CPU second.
  state.counters["all_over_one"] = eff[1] / eff[0];
}
BENCHMARK(BM_LightSamplingEfficiency)->Args({128, 16})->Iterations(1)->Unit(benchmark::kSecond);

void BM_BuildScene100k(benchmark::State& state) {
  for (auto _ : state) {
    Scene scene;
    BuildBenchmarkScene(&scene, {});
    benchmark::DoNotOptimize(scene.TriangleCount());
  }
}
BENCHMARK(BM_BuildScene100k)->Unit(benchmark::kMillisecond);

// A 50k-triangle sphere rippling every frame: refit (BuildQuality::kRefit) vs full rebuild.
void DeformingMesh(benchmark::State& state, bool refit) {
  Scene scene;
  MaterialParams p;
  p.name = "skin";
  const int m = scene.AddMaterial(Material(p));
  TriangleMesh mesh = MakeSphere({0, 0, 0}, 1, 250, 101, m);
  const std::vector<Vec3> rest = mesh.positions;
  mesh.deformable = refit;
  const int id = scene.AddMesh(mesh);
  scene.Commit();
  state.counters["triangles"] = static_cast<double>(scene.TriangleCount());
  const EmbreeDevice device;
  int frame = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<Vec3> moved = rest;
    for (Vec3& v : moved)
      v *= 1 + 0.05f * std::sin(10 * v.y + 0.3f * frame);
    ++frame;
    state.ResumeTiming();
    if (refit) {
      scene.UpdateMesh(id, std::move(moved));
      scene.Commit();
    } else {
      // A full build of a fresh BVH on the same device.
      EmbreeScene fresh(device);
      fresh.AddTriangles(moved, mesh.indices, BuildQuality::kMedium);
      fresh.Commit();
    }
  }
}
void BM_Refit50k(benchmark::State& s) {
  DeformingMesh(s, true);
}
void BM_Rebuild50k(benchmark::State& s) {
  DeformingMesh(s, false);
}
BENCHMARK(BM_Refit50k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rebuild50k)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ph::raytrace

BENCHMARK_MAIN();
