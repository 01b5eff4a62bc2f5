// Progress of a long job: a bar with ETA on a terminal, one plain line per step otherwise.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

namespace ph {

struct ProgressOptions {
  enum class Style { kAuto, kBar, kLines, kQuiet };
  // kAuto draws a bar when the stream is a terminal and writes lines otherwise.
  Style style = Style::kAuto;
  // Width of the bar itself in characters.
  int bar_width = 30;
  // Seconds since an arbitrary start; the steady clock unless a test supplies its own.
  std::function<double()> clock;
};

// Reports `done` of `total` steps of one job. Not thread-safe: call Step from one thread.
class ProgressReporter {
 public:
  ProgressReporter(std::string title, int64_t total, std::FILE* out = stderr,
                   ProgressOptions options = {});
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // Marks `steps` more steps as done; `label` names the step just finished (a frame, a file).
  void Step(int64_t steps = 1, const std::string& label = "");
  // Ends the report (also done by the destructor): the bar gets its final line.
  void Finish();

  int64_t done() const { return done_; }
  int64_t total() const { return total_; }
  double elapsed_s() const;
  // Estimated seconds left from the mean time per step so far; negative when not known yet.
  double eta_s() const;

 private:
  void Draw(const std::string& label);

  std::string title_;
  int64_t total_;
  int64_t done_ = 0;
  std::FILE* out_;
  ProgressOptions options_;
  bool bar_ = false;
  bool finished_ = false;
  double start_s_ = 0;
};

// "1h02m", "3m05s", "12.3s": a duration for people.
std::string FormatDuration(double seconds);

}  // namespace ph
