// What the render job adds to each frame: writing the EXR and PNG (WriteFrameFiles) and the
// renderer's writers alone, at the preview and film sizes.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "apps/render_job.h"
#include "raytrace/image_io.h"

namespace {

namespace fs = std::filesystem;
namespace rt = ph::raytrace;

rt::Film PatternFilm(int w, int h) {
  rt::Film film(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = film.Index(x, y);
      film.beauty[i] = {0.5f + 0.4f * ((x * 7 + y * 3) % 17) / 17.0f, 0.3f, x / float(w)};
      film.albedo[i] = {0.8f, 0.7f, 0.6f};
      film.normal[i] = {0, 1, 0};
      film.depth[i] = 1.0f + y * 1e-3f;
    }
  return film;
}

void BM_WriteFrameFiles(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = w * 9 / 16;
  const rt::Film film = PatternFilm(w, h);
  const rt::Camera camera(rt::CameraParams{}, w, h);
  const rt::DisplayTransform display(rt::DisplayOptions{});
  const fs::path dir = fs::temp_directory_path() / "render_job_benchmark";
  fs::create_directories(dir);
  ph::apps::FrameTask task{1, 0.0, (dir / "b.exr").string(), (dir / "b.png").string()};
  for (auto _ : state)
    ph::apps::WriteFrameFiles(task, film, camera, display, rt::ExrMetadata{});
  fs::remove_all(dir);
}
BENCHMARK(BM_WriteFrameFiles)->Arg(640)->Arg(1920)->Unit(benchmark::kMillisecond);

// The same two files written by the renderer's own writers.
void BM_WriteExrAndPngOnly(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = w * 9 / 16;
  const rt::Film film = PatternFilm(w, h);
  const rt::DisplayTransform display(rt::DisplayOptions{});
  const fs::path dir = fs::temp_directory_path() / "render_job_benchmark_plain";
  fs::create_directories(dir);
  for (auto _ : state) {
    rt::WriteExr((dir / "b.exr").string(), film, rt::ExrMetadata{});
    rt::WritePng((dir / "b.png").string(), w, h, display.Apply(film.beauty, w, h));
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_WriteExrAndPngOnly)->Arg(640)->Arg(1920)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
