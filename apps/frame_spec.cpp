// Frame lists, Slurm chunks, output patterns and thread counts of a render job.
#include "apps/frame_spec.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "core/error.h"

namespace ph::apps {
namespace {

// A decimal integer of at least `min` filling all of `s`, or nothing.
std::optional<int> ParseInt(std::string_view s, int min) {
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty() || v < min) return std::nullopt;
  return v;
}

std::optional<int> ParsePositive(std::string_view s) {
  return ParseInt(s, 1);
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

}  // namespace

int FrameTiming::FrameCount() const {
  const double span_s = std::max(0.0, end_s - start_s) + lead_in_s + tail_s;
  // A small tolerance keeps an exact multiple of the frame time from gaining a frame.
  return static_cast<int>(std::ceil(span_s * fps - 1e-9)) + 1;
}

std::vector<int> ParseFrameList(const std::string& spec, int frame_count) {
  std::vector<int> frames;
  if (Trim(spec).empty()) {
    for (int n = 1; n <= frame_count; ++n)
      frames.push_back(n);
    return frames;
  }
  size_t begin = 0;
  while (begin <= spec.size()) {
    const size_t comma = std::min(spec.find(',', begin), spec.size());
    const std::string token = Trim(spec.substr(begin, comma - begin));
    begin = comma + 1;
    const size_t dash = token.find('-');
    const std::optional<int> first = ParsePositive(token.substr(0, dash));
    const std::optional<int> last =
        dash == std::string::npos ? first : ParsePositive(token.substr(dash + 1));
    if (!first || !last || *last < *first) {
      throw Error("--frames: '" + token +
                  "' is not a frame (N) or range (N-M, N <= M) of frames counted from 1");
    }
    if (*last > frame_count) {
      throw Error("--frames: '" + token + "' is past the last frame of the piece (" +
                  std::to_string(frame_count) + ")");
    }
    for (int n = *first; n <= *last; ++n)
      frames.push_back(n);
  }
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

std::vector<int> ChunkOfFrames(const std::vector<int>& frames, int task, int chunk) {
  if (task < 0) throw Error("SLURM_ARRAY_TASK_ID: must be 0 or more, got " + std::to_string(task));
  if (chunk < 1) throw Error("--chunk: must be 1 or more, got " + std::to_string(chunk));
  const size_t first = static_cast<size_t>(task) * static_cast<size_t>(chunk);
  if (first >= frames.size()) return {};
  const size_t last = std::min(frames.size(), first + static_cast<size_t>(chunk));
  return {frames.begin() + static_cast<std::ptrdiff_t>(first),
          frames.begin() + static_cast<std::ptrdiff_t>(last)};
}

std::vector<int> JobFrames(const std::string& spec, int frame_count, int chunk, int task,
                           const std::function<const char*(const char*)>& getenv) {
  std::vector<int> frames = ParseFrameList(spec, frame_count);
  if (chunk <= 0) return frames;
  if (task < 0) {
    const char* id = getenv("SLURM_ARRAY_TASK_ID");
    const std::optional<int> n = id ? ParseInt(Trim(id), 0) : std::nullopt;
    if (!n)
      throw Error(
          "--chunk needs the array task: SLURM_ARRAY_TASK_ID (a Slurm array job) or --task");
    task = *n;
  }
  return ChunkOfFrames(frames, task, chunk);
}

OutputPattern::OutputPattern(const std::string& pattern) : pattern_(pattern) {
  const std::string where = "--output '" + pattern + "': ";
  if (pattern.size() < 4 || pattern.compare(pattern.size() - 4, 4, ".exr") != 0)
    throw Error(where + "must end in .exr (the PNG is written beside it)");
  const std::string stem = pattern.substr(0, pattern.size() - 4);
  // The frame number: %d / %0Nd, or a run of #.
  size_t at = std::string::npos, length = 0;
  const size_t percent = stem.find('%');
  const size_t hash = stem.find('#');
  if (percent != std::string::npos) {
    size_t i = percent + 1;
    while (i < stem.size() && std::isdigit(static_cast<unsigned char>(stem[i])))
      ++i;
    if (i >= stem.size() || stem[i] != 'd')
      throw Error(where + "a frame number is %d or %0Nd (or ####)");
    const std::string digits = stem.substr(percent + 1, i - percent - 1);
    width_ = digits.empty() ? 0 : std::stoi(digits);
    if (width_ > 9) throw Error(where + "at most 9 digits in the frame number");
    at = percent;
    length = i + 1 - percent;
  } else if (hash != std::string::npos) {
    length = stem.find_first_not_of('#', hash);
    length = (length == std::string::npos ? stem.size() : length) - hash;
    if (length > 9) throw Error(where + "at most 9 digits in the frame number");
    width_ = static_cast<int>(length);
    at = hash;
  } else {
    throw Error(where + "no frame number: put %04d or #### where it goes");
  }
  head_ = stem.substr(0, at);
  tail_ = stem.substr(at + length);
  if (head_.find_first_of("%#") != std::string::npos ||
      tail_.find_first_of("%#") != std::string::npos)
    throw Error(where + "one frame number only (and no other % or #)");
  if (tail_.find('/') != std::string::npos)
    throw Error(where + "the frame number must be in the file name, not a folder");
}

std::string OutputPattern::ExrPath(int frame) const {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%0*d", width_, frame);
  return head_ + digits + tail_ + ".exr";
}

std::string OutputPattern::PngPath(int frame) const {
  std::string exr = ExrPath(frame);
  return exr.substr(0, exr.size() - 4) + ".png";
}

std::string OutputPattern::Folder() const {
  const std::string folder = std::filesystem::path(head_ + "0").parent_path().string();
  return folder.empty() ? "." : folder;
}

std::string OutputPattern::PngFfmpegPattern() const {
  const std::string name = std::filesystem::path(head_ + "0").filename().string();
  std::string head = name.substr(0, name.size() - 1);
  std::string out;
  // ffmpeg's image2 demuxer reads % as a pattern character: a literal one is %%.
  for (char c : head + std::string("\x01") + tail_) {
    if (c == '\x01') {
      out += width_ > 0 ? "%0" + std::to_string(width_) + "d" : "%d";
    } else {
      if (c == '%') out += '%';
      out += c;
    }
  }
  return out + ".png";
}

int DefaultThreadCount(int requested, const std::function<const char*(const char*)>& getenv) {
  if (requested > 0) return requested;
  for (const char* name : {"SLURM_CPUS_PER_TASK", "OMP_NUM_THREADS"}) {
    const char* value = getenv(name);
    if (!value) continue;
    // OMP_NUM_THREADS may be a list ("4,2") for nested levels: the first is ours.
    std::string v(value);
    v = v.substr(0, v.find(','));
    if (const std::optional<int> n = ParsePositive(Trim(v))) return *n;
  }
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace ph::apps
