// Speed of notes to motion: the full corpus Für Elise (~850 notes, automatic fingering) through
// fingering, key frames, IK (method C, group b) and 60 fps sampling with key depression.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "scores/reader.h"
#include "solver/fingering.h"
#include "solver/kinematics.h"
#include "solver/motion_builder.h"
#include "tests/test_util.h"

namespace {

namespace fs = std::filesystem;
using namespace ph::solver;

bool LoadCorpus(benchmark::State& state, ph::scores::Performance* p) {
  const fs::path path = ph::testing::CorpusDir() / "BeiwenLiu-MusicAlgorithms/FurElise.xml";
  if (ph::testing::CorpusDir().empty() || !fs::exists(path)) {
    state.SkipWithError("shared corpus not found");
    return false;
  }
  *p = ph::scores::ReadPerformance(path);
  for (auto& n : p->notes)
    n.finger.reset();
  return true;
}

// Samples every frame: both arms' q, their pads and all 88 key depressions.
double SampleAll(const Motion& motion, const ArmModel& left, const ArmModel& right, double fps) {
  ArmData data;
  std::array<Eigen::Vector3d, 10> pads;
  double sum = 0;
  const int frames = static_cast<int>(std::floor((motion.end_s() - motion.start_s()) * fps)) + 1;
  for (int k = 0; k < frames; ++k) {
    const double t = motion.start_s() + k / fps;
    for (int s = 0; s < 2; ++s) {
      const ArmModel& model = s == 0 ? left : right;
      ForwardKinematics(model, motion.Sample(model.side(), t), &data);
      for (int f = 0; f < kNumFingers; ++f)
        pads[s * kNumFingers + f] = data.p_KP[f];
    }
    sum += KeyDepressions(DefaultKeyboard(), pads)[39];
  }
  return sum;
}

void Pipeline(benchmark::State& state, IkMethod method, bool pre_keying,
              bool hand_clearance = false) {
  ph::scores::Performance stripped;
  if (!LoadCorpus(state, &stripped)) return;
  MotionOptions o;
  o.key_poses.ik.method = method;
  o.key_frames.pre_keying = pre_keying;
  o.key_poses.hand_clearance = hand_clearance;
  o.key_poses.finger_shape = hand_clearance;
  std::size_t poses = 0;
  for (auto _ : state) {
    ph::scores::Performance p = stripped;
    AssignFingering(p);
    const ArmModel left(PlacedArmOptions({}, Side::kLeft, p.notes, DefaultKeyboard()), Side::kLeft);
    const ArmModel right(PlacedArmOptions({}, Side::kRight, p.notes, DefaultKeyboard()),
                         Side::kRight);
    const BuiltMotion built = BuildMotion(p, left, right, DefaultKeyboard(), o);
    benchmark::DoNotOptimize(SampleAll(built.motion, left, right, 60));
    poses = built.poses[0].size() + built.poses[1].size();
  }
  state.counters["notes"] = static_cast<double>(stripped.notes.size());
  state.counters["key_poses"] = static_cast<double>(poses);
}

void BM_FurEliseCorpusCb(benchmark::State& state) {
  Pipeline(state, IkMethod::kPrior, true);
}
BENCHMARK(BM_FurEliseCorpusCb)->Unit(benchmark::kMillisecond);

void BM_FurEliseCorpusAb(benchmark::State& state) {
  Pipeline(state, IkMethod::kSimple, true);
}
BENCHMARK(BM_FurEliseCorpusAb)->Unit(benchmark::kMillisecond);

// With the free fingers' clearance capsules held out of the keys (KeyPoseOptions).
void BM_FurEliseCorpusCbClear(benchmark::State& state) {
  Pipeline(state, IkMethod::kPrior, true, true);
}
BENCHMARK(BM_FurEliseCorpusCbClear)->Unit(benchmark::kMillisecond);

void BM_FurEliseCorpusDbClear(benchmark::State& state) {
  Pipeline(state, IkMethod::kWeightedPrior, true, true);
}
BENCHMARK(BM_FurEliseCorpusDbClear)->Unit(benchmark::kMillisecond);

void BM_FurEliseCorpusDb(benchmark::State& state) {
  Pipeline(state, IkMethod::kWeightedPrior, true);
}
BENCHMARK(BM_FurEliseCorpusDb)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
