// Skinning speed: Skinner::Apply on a ~50k-vertex arm of tubes around the model's bones and on
// the real arm mesh (dual quaternions and linear blend, one thread), and the one-off weight
// computation.
#include <benchmark/benchmark.h>

#include <random>

#include "scene/body_mesh.h"
#include "scene/skinning.h"
#include "tests/scene/skin_test_meshes.h"

namespace ph::scene {
namespace {

struct Fixture {
  Fixture()
      : model(solver::ArmModelOptions{}, solver::Side::kRight),
        rest(ComputeBonePoses(model, RestPose(model))),
        mesh(testing::ModelArmMesh(model, 0.0007, 32)),
        weights(ComputeSkinWeights(mesh.positions, mesh.indices, mesh.bone_hint,
                                   ComputeBoneSegments(model, RestPose(model)))) {
    std::mt19937 rng(3);
    solver::JointVector q;
    for (int j = 0; j < solver::kNumJoints; ++j)
      q[j] =
          model.lower()[j] + (rng() + 0.5) / 4294967296.0 * (model.upper()[j] - model.lower()[j]);
    transforms = ComputeSkinningTransforms(rest, ComputeBonePoses(model, q));
  }
  solver::ArmModel model;
  BonePoses rest;
  testing::TestMesh mesh;
  SkinWeights weights;
  BonePoses transforms;
};

const Fixture& GetFixture() {
  static const Fixture f;
  return f;
}

void BM_Skin(benchmark::State& state, SkinningMethod method) {
  const Fixture& f = GetFixture();
  const Skinner skinner(f.mesh.positions, f.mesh.normals, f.weights, method);
  std::vector<raytrace::Vec3> p, n;
  skinner.Apply(f.transforms, &p, &n);
  for (auto _ : state) {
    skinner.Apply(f.transforms, &p, &n);
    benchmark::DoNotOptimize(p.data());
    benchmark::DoNotOptimize(n.data());
    benchmark::ClobberMemory();
  }
  state.counters["vertices"] = static_cast<double>(skinner.size());
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(skinner.size()));
}
BENCHMARK_CAPTURE(BM_Skin, DualQuaternion, SkinningMethod::kDualQuaternion)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Skin, LinearBlend, SkinningMethod::kLinearBlend)
    ->Unit(benchmark::kMicrosecond);

// The real skin of one arm (BuildArmMeshes' default density) in the same random pose.
struct RealArm {
  RealArm() : meshes(BuildArmMeshes(GetFixture().model)) {
    const Fixture& f = GetFixture();
    const std::array<BoneSegment, kNumBones> s = ComputeBoneSegments(f.model, RestPose(f.model));
    weights =
        ComputeSkinWeights(meshes.skin.positions, meshes.skin.indices, meshes.skin.bone_hint, s);
  }
  ArmMeshes meshes;
  SkinWeights weights;
};

void BM_SkinRealArm(benchmark::State& state, SkinningMethod method) {
  static const RealArm arm;
  const Skinner skinner(arm.meshes.skin.positions, arm.meshes.skin.normals, arm.weights, method);
  std::vector<raytrace::Vec3> p, n;
  skinner.Apply(GetFixture().transforms, &p, &n);
  for (auto _ : state) {
    skinner.Apply(GetFixture().transforms, &p, &n);
    benchmark::DoNotOptimize(p.data());
    benchmark::DoNotOptimize(n.data());
    benchmark::ClobberMemory();
  }
  state.counters["vertices"] = static_cast<double>(skinner.size());
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(skinner.size()));
}
BENCHMARK_CAPTURE(BM_SkinRealArm, DualQuaternion, SkinningMethod::kDualQuaternion)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SkinRealArm, LinearBlend, SkinningMethod::kLinearBlend)
    ->Unit(benchmark::kMicrosecond);

void BM_ComputeSkinWeights(benchmark::State& state) {
  const Fixture& f = GetFixture();
  const std::array<BoneSegment, kNumBones> s = ComputeBoneSegments(f.model, RestPose(f.model));
  for (auto _ : state) {
    SkinWeights w = ComputeSkinWeights(f.mesh.positions, f.mesh.indices, f.mesh.bone_hint, s);
    benchmark::DoNotOptimize(w.weights.data());
  }
  state.counters["vertices"] = static_cast<double>(f.mesh.positions.size());
}
BENCHMARK(BM_ComputeSkinWeights)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace ph::scene

BENCHMARK_MAIN();
