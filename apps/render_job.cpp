// The resumable frame loop of a render job.
#include "apps/render_job.h"

#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <memory>
#include <set>
#include <system_error>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "raytrace/denoiser.h"

namespace ph::apps {
namespace {

namespace fs = std::filesystem;

double SteadySeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

bool IsComplete(const FrameTask& task) {
  std::error_code ec;
  return fs::is_regular_file(task.exr_path, ec) && fs::is_regular_file(task.png_path, ec);
}

// What `name` (a file of the frames' folder) is the temporary of: core/atomic_file.h's
// TemporaryPathFor names ".stem.tmp<pid>.ext", and a staged image's own temporary is a
// temporary of that (WriteVerified). Empty for any other name.
std::string OriginalOfTemporary(const std::string& name) {
  if (name.empty() || name[0] != '.') return "";
  const std::string bare = name.substr(name.find_first_not_of('.'));
  for (size_t at = bare.find(".tmp"); at != std::string::npos; at = bare.find(".tmp", at + 1)) {
    size_t end = at + 4;
    while (end < bare.size() && std::isdigit(static_cast<unsigned char>(bare[end])))
      ++end;
    if (end == at + 4 || (end < bare.size() && bare[end] != '.')) continue;
    const size_t ext = bare.rfind('.');
    return bare.substr(0, at) + (ext >= end ? bare.substr(ext) : "");
  }
  return "";
}

// Removes what a killed run left of the given frames: temporaries are never complete.
void RemoveStaleTemporaries(const OutputPattern& output, const std::vector<FrameTask>& tasks) {
  std::set<std::string> ours;
  std::error_code ec;
  for (const FrameTask& t : tasks) {
    ours.insert(fs::path(t.exr_path).filename().string());
    ours.insert(fs::path(t.png_path).filename().string());
  }
  for (const fs::directory_entry& e : fs::directory_iterator(output.Folder(), ec)) {
    const std::string original = OriginalOfTemporary(e.path().filename().string());
    if (!original.empty() && ours.count(original)) fs::remove(e.path(), ec);
  }
}

void PrintJson(std::FILE* out, const FrameTask& task, double seconds, double eta_s, int done,
               int total) {
  std::fprintf(out,
               "{\"frame\": %d, \"time\": %.6f, \"seconds\": %.3f, \"eta\": %.3f, \"done\": %d, "
               "\"total\": %d}\n",
               task.frame, task.time_s, seconds, eta_s, done, total);
  std::fflush(out);
}

}  // namespace

ProgressFormat ParseProgressFormat(const std::string& name) {
  if (name == "auto") return ProgressFormat::kAuto;
  if (name == "bar") return ProgressFormat::kBar;
  if (name == "lines") return ProgressFormat::kLines;
  if (name == "json") return ProgressFormat::kJson;
  if (name == "quiet") return ProgressFormat::kQuiet;
  throw Error("--progress: expected auto, bar, lines, json or quiet, got '" + name + "'");
}

void PrepareOutputFolder(const OutputPattern& output) {
  const fs::path folder = output.Folder();
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    throw Error(SourceLocation{folder.string()},
                "cannot create the output folder: " + (ec ? ec.message() : "not a folder"));
  if (access(folder.c_str(), W_OK | X_OK) != 0)
    throw Error(SourceLocation{folder.string()}, "the output folder is not writable");
}

RenderJobResult RunRenderJob(const OutputPattern& output, const RenderJobOptions& options,
                             const std::function<void(const FrameTask&)>& render) {
  return RunPipelinedRenderJob(output, options, [&](const FrameTask& task) {
    render(task);
    return FrameFinish();
  });
}

RenderJobResult RunPipelinedRenderJob(const OutputPattern& output, const RenderJobOptions& options,
                                      const std::function<FrameFinish(const FrameTask&)>& render) {
  PrepareOutputFolder(output);
  std::vector<FrameTask> tasks;
  for (int n : options.frames)
    tasks.push_back({n, options.timing.Time(n), output.ExrPath(n), output.PngPath(n)});
  RemoveStaleTemporaries(output, tasks);

  RenderJobResult result;
  std::vector<FrameTask> todo;
  for (const FrameTask& t : tasks) {
    if (!options.overwrite && IsComplete(t)) {
      ++result.skipped;
    } else {
      todo.push_back(t);
    }
  }
  if (result.skipped > 0 && options.progress != ProgressFormat::kQuiet &&
      options.progress != ProgressFormat::kJson)
    std::fprintf(options.progress_out, "render: %d of %zu frames already complete, skipped\n",
                 result.skipped, tasks.size());

  const std::function<double()> clock = options.clock ? options.clock : SteadySeconds;
  ProgressOptions progress;
  progress.clock = clock;
  switch (options.progress) {
    case ProgressFormat::kAuto:
      progress.style = ProgressOptions::Style::kAuto;
      break;
    case ProgressFormat::kBar:
      progress.style = ProgressOptions::Style::kBar;
      break;
    case ProgressFormat::kLines:
      progress.style = ProgressOptions::Style::kLines;
      break;
    default:
      progress.style = ProgressOptions::Style::kQuiet;
      break;
  }
  ProgressReporter reporter("render", static_cast<int64_t>(todo.size()), options.progress_out,
                            progress);
  auto fail = [&](const FrameTask& task, const std::exception& e) {
    reporter.Finish();
    char head[96];
    std::snprintf(head, sizeof head, "frame %d (t = %.3f s): ", task.frame, task.time_s);
    throw Error(head + std::string(e.what()));
  };
  auto done = [&](const FrameTask& task, double start_s) {
    ++result.rendered;
    char label[64];
    std::snprintf(label, sizeof label, "frame %d", task.frame);
    reporter.Step(1, label);
    if (options.progress == ProgressFormat::kJson)
      PrintJson(options.json_out, task, clock() - start_s, reporter.eta_s(), result.rendered,
                static_cast<int>(todo.size()));
  };
  // The finish in flight, of the frame before the one rendering. Its future joins the thread
  // when destroyed, so that no finish outlives the job even when it throws.
  std::future<void> pending;
  const FrameTask* pending_task = nullptr;
  double pending_start_s = 0;
  auto complete_pending = [&] {
    if (!pending.valid()) return;
    try {
      pending.get();
    } catch (const std::exception& e) {
      fail(*pending_task, e);
    }
    done(*pending_task, pending_start_s);
  };
  for (const FrameTask& task : todo) {
    const double start_s = clock();
    FrameFinish finish;
    try {
      finish = render(task);
    } catch (const std::exception& e) {
      complete_pending();  // the earlier frame's own failure comes first
      fail(task, e);
    }
    complete_pending();
    if (finish) {
      pending = std::async(std::launch::async, std::move(finish));
      pending_task = &task;
      pending_start_s = start_s;
    } else {
      done(task, start_s);
    }
  }
  complete_pending();
  reporter.Finish();
  return result;
}

void WriteFrameFiles(const FrameTask& task, const raytrace::Film& film,
                     const raytrace::Camera& camera, const raytrace::DisplayTransform& display,
                     raytrace::ExrMetadata meta) {
  meta.frame = task.frame;
  meta.time_s = task.time_s;
  meta.camera = &camera;
  meta.reproducible = true;
  // The EXR first: a frame counts as complete only when its PNG exists too. Both writers
  // encode in memory and rename a checked write into place, so no read-back is needed.
  raytrace::WriteExr(task.exr_path, film, meta);
  // The picture is the denoised beauty when the film has one (WriteExr stores it as R, G, B).
  const bool denoised = film.denoised.size() == film.beauty.size();
  const std::vector<uint8_t> rgb =
      display.Apply(denoised ? film.denoised : film.beauty, film.width, film.height);
  raytrace::WritePng(task.png_path, film.width, film.height, rgb);
}

const RenderPreset& FindRenderPreset(const std::string& name) {
  static const config::RenderPresets bundled = config::DefaultRenderPresets();
  return FindRenderPreset(bundled, name);
}

const RenderPreset& FindRenderPreset(const config::RenderPresets& presets,
                                     const std::string& name) {
  const auto it = presets.find(name);
  if (it != presets.end()) return it->second;
  std::string choices;
  for (const auto& [known, preset] : presets)
    choices += (choices.empty() ? "" : ", ") + known;
  throw Error("--preset: unknown preset '" + name + "'; use one of " + choices);
}

void ParseImageSize(const std::string& s, int* w, int* h) {
  const size_t x = s.find('x');
  char* end = nullptr;
  const long wl = x == std::string::npos ? 0 : std::strtol(s.c_str(), &end, 10);
  const bool w_ok = x != std::string::npos && end == s.c_str() + x;
  const long hl = w_ok ? std::strtol(s.c_str() + x + 1, &end, 10) : 0;
  if (!w_ok || end != s.c_str() + s.size() || wl <= 0 || hl <= 0 || wl > 16384 || hl > 16384)
    throw Error("--resolution: expected WxH with positive integers, got '" + s + "'");
  *w = static_cast<int>(wl);
  *h = static_cast<int>(hl);
}

void RenderAndWriteFrame(const FrameTask& task, const raytrace::Scene& scene,
                         const raytrace::Camera& camera, raytrace::RenderOptions options,
                         bool denoise, const raytrace::DisplayTransform& display,
                         raytrace::ExrMetadata meta) {
  std::optional<raytrace::DenoiseOptions> denoise_options;
  if (denoise) {
    denoise_options.emplace();
    denoise_options->threads = options.threads;
  }
  RenderFrameThenFinish(task, scene, camera, options, denoise_options, display, std::move(meta))();
}

FrameFinish RenderFrameThenFinish(const FrameTask& task, const raytrace::Scene& scene,
                                  const raytrace::Camera& camera, raytrace::RenderOptions options,
                                  std::optional<raytrace::DenoiseOptions> denoise,
                                  const raytrace::DisplayTransform& display,
                                  raytrace::ExrMetadata meta) {
  options.frame = static_cast<uint32_t>(task.frame);
  raytrace::RenderStats stats;
  // Shared so that the finish stays copyable, as std::function wants.
  auto film = std::make_shared<raytrace::Film>(raytrace::Render(scene, camera, options, &stats));
  meta.non_finite = stats.non_finite;
  return [task, film, &camera, denoise, &display, meta] {
    // PH_FILM_BUFFERS set: the denoiser's whole input beside the frame, as FRAME.film.exr
    // (raytrace::WriteFilmBuffers), for re-running the denoiser without the render.
    if (std::getenv("PH_FILM_BUFFERS")) {
      const fs::path p(task.exr_path);
      raytrace::WriteFilmBuffers((p.parent_path() / p.stem()).string() + ".film.exr", *film);
    }
    if (denoise) film->denoised = raytrace::Denoise(*film, *denoise);
    WriteFrameFiles(task, *film, camera, display, meta);
  };
}

}  // namespace ph::apps
