// How long building the arm meshes takes (it runs once per render), at the default options.
#include <benchmark/benchmark.h>

#include "scene/body_mesh.h"

namespace {

void BM_BuildArmMeshes(benchmark::State& state) {
  const ph::solver::ArmModel model(ph::solver::ArmModelOptions{}, ph::solver::Side::kRight);
  size_t triangles = 0;
  for (auto _ : state) {
    const ph::scene::ArmMeshes m = ph::scene::BuildArmMeshes(model);
    triangles = m.skin.indices.size() / 3;
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["skin_triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_BuildArmMeshes)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
