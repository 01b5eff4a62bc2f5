// The resumable frame loop of a render job.
#include "apps/render_job.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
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

// Writes an image through `write` under a staging name, reads it back whole, and only then
// renames it into place: not every image writer reports a full disk (OpenImageIO's PNG
// writer was seen to close a truncated file without an error).
void WriteVerified(const std::string& path, const std::function<void(const std::string&)>& write) {
  const fs::path staging = TemporaryPathFor(path);
  std::error_code ec;
  try {
    write(staging.string());
    auto in = OIIO::ImageInput::open(staging.string());
    std::vector<float> pixels;
    if (in) pixels.resize(static_cast<size_t>(in->spec().image_pixels()) * in->spec().nchannels);
    if (!in || !in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::FLOAT, pixels.data()))
      throw Error(SourceLocation{path},
                  "the written image does not read back (is the disk full?): " +
                      (in ? in->geterror() : OIIO::geterror()));
  } catch (...) {
    fs::remove(staging, ec);
    throw;
  }
  fs::rename(staging, path, ec);
  if (ec) {
    fs::remove(staging, ec);
    throw Error(SourceLocation{path}, "cannot rename the finished image into place");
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
  for (const FrameTask& task : todo) {
    const double start_s = clock();
    try {
      render(task);
    } catch (const std::exception& e) {
      reporter.Finish();
      char head[96];
      std::snprintf(head, sizeof head, "frame %d (t = %.3f s): ", task.frame, task.time_s);
      throw Error(head + std::string(e.what()));
    }
    ++result.rendered;
    char label[64];
    std::snprintf(label, sizeof label, "frame %d", task.frame);
    reporter.Step(1, label);
    if (options.progress == ProgressFormat::kJson)
      PrintJson(options.json_out, task, clock() - start_s, reporter.eta_s(), result.rendered,
                static_cast<int>(todo.size()));
  }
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
  // The EXR first: a frame counts as complete only when its PNG exists too.
  WriteVerified(task.exr_path, [&](const std::string& p) { raytrace::WriteExr(p, film, meta); });
  // The picture is the denoised beauty when the film has one (WriteExr stores it as R, G, B).
  const bool denoised = film.denoised.size() == film.beauty.size();
  const std::vector<uint8_t> rgb =
      display.Apply(denoised ? film.denoised : film.beauty, film.width, film.height);
  WriteVerified(task.png_path,
                [&](const std::string& p) { raytrace::WritePng(p, film.width, film.height, rgb); });
}

const RenderPreset& FindRenderPreset(const std::string& name) {
  static const std::map<std::string, RenderPreset> presets = {
      {"test", {64, 36, 2, 3, 10}},
      {"preview", {640, 360, 16, 4, 30}},
      {"film", {1920, 1080, 256, 8, 30}},
  };
  const auto it = presets.find(name);
  if (it == presets.end()) throw Error("unknown preset '" + name + "'; use test, preview or film");
  return it->second;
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
  options.frame = static_cast<uint32_t>(task.frame);
  raytrace::RenderStats stats;
  raytrace::Film film = raytrace::Render(scene, camera, options, &stats);
  if (denoise) {
    raytrace::DenoiseOptions denoise_options;
    denoise_options.threads = options.threads;
    film.denoised = raytrace::Denoise(film, denoise_options);
  }
  meta.non_finite = stats.non_finite;
  WriteFrameFiles(task, film, camera, display, meta);
}

}  // namespace ph::apps
