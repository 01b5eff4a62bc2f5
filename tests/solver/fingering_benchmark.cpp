// Speed of the fingering fallback: the full Für Elise (corpus, ~850 notes, and the bundled
// arrangement) with every finger stripped, and a generated 5,000-note two-hand piece.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "scores/reader.h"
#include "solver/fingering.h"
#include "tests/solver/fingering_test_util.h"
#include "tests/test_util.h"

namespace {

namespace fs = std::filesystem;
using ph::scores::Hand;

// The score with no fingers, so every one of them is chosen.
ph::scores::Performance Stripped(const fs::path& path) {
  ph::scores::Performance p = ph::scores::ReadPerformance(path);
  for (auto& n : p.notes)
    n.finger.reset();
  return p;
}

void Run(benchmark::State& state, const ph::scores::Performance& stripped) {
  for (auto _ : state) {
    ph::scores::Performance p = stripped;
    benchmark::DoNotOptimize(ph::solver::AssignFingering(p));
  }
  state.counters["notes"] = static_cast<double>(stripped.notes.size());
}

void BM_FurEliseCorpus(benchmark::State& state) {
  const fs::path path = ph::testing::CorpusDir() / "BeiwenLiu-MusicAlgorithms/FurElise.xml";
  if (ph::testing::CorpusDir().empty() || !fs::exists(path)) {
    state.SkipWithError("shared corpus not found");
    return;
  }
  Run(state, Stripped(path));
}
BENCHMARK(BM_FurEliseCorpus)->Unit(benchmark::kMillisecond);

void BM_FurEliseLibrary(benchmark::State& state) {
  Run(state, Stripped(ph::testing::SourceDir() / "scores/library/fur_elise.musicxml"));
}
BENCHMARK(BM_FurEliseLibrary)->Unit(benchmark::kMillisecond);

// Melody with thirds in the right hand over broken chords in the left, 0.125 s a step.
void BM_Generated5000(benchmark::State& state) {
  ph::scores::Performance p;
  for (int i = 0; i < 2500; ++i) {
    const double t = 0.125 * i;
    const int step = (i * 7) % 15;
    ph::solver::testing::AddNote(p, 60 + step, t, 0.125, Hand::kRight);
    if (i % 4 == 0) ph::solver::testing::AddNote(p, 64 + step, t, 0.125, Hand::kRight);
    ph::solver::testing::AddNote(p, 40 + (i * 5) % 12, t, 0.25, Hand::kLeft);
  }
  ph::solver::testing::SortNotes(p);
  Run(state, p);
}
BENCHMARK(BM_Generated5000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
