// ProgressReporter: terminal bar or plain lines.
#include "core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace ph {
namespace {

double SteadySeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string FormatDuration(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "?";
  char buf[32];
  if (seconds < 60) {
    std::snprintf(buf, sizeof buf, "%.1fs", seconds);
  } else if (seconds < 3600) {
    const int s = static_cast<int>(seconds);
    std::snprintf(buf, sizeof buf, "%dm%02ds", s / 60, s % 60);
  } else {
    const int m = static_cast<int>(seconds / 60);
    std::snprintf(buf, sizeof buf, "%dh%02dm", m / 60, m % 60);
  }
  return buf;
}

ProgressReporter::ProgressReporter(std::string title, int64_t total, std::FILE* out,
                                   ProgressOptions options)
    : title_(std::move(title)), total_(std::max<int64_t>(total, 0)), out_(out),
      options_(std::move(options)) {
  if (!options_.clock) options_.clock = SteadySeconds;
  start_s_ = options_.clock();
  switch (options_.style) {
    case ProgressOptions::Style::kAuto: bar_ = out_ && isatty(fileno(out_)); break;
    case ProgressOptions::Style::kBar: bar_ = true; break;
    default: bar_ = false; break;
  }
  if (bar_) Draw("");
}

ProgressReporter::~ProgressReporter() { Finish(); }

double ProgressReporter::elapsed_s() const { return options_.clock() - start_s_; }

double ProgressReporter::eta_s() const {
  if (done_ <= 0 || total_ <= 0) return -1;
  return elapsed_s() / static_cast<double>(done_) * static_cast<double>(total_ - done_);
}

void ProgressReporter::Step(int64_t steps, const std::string& label) {
  if (finished_) return;
  done_ = std::min(total_, done_ + std::max<int64_t>(steps, 0));
  Draw(label);
}

void ProgressReporter::Finish() {
  if (finished_) return;
  finished_ = true;
  if (bar_ && out_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
}

void ProgressReporter::Draw(const std::string& label) {
  if (!out_ || options_.style == ProgressOptions::Style::kQuiet) return;
  const double fraction = total_ > 0 ? static_cast<double>(done_) / total_ : 1.0;
  const double per_step = done_ > 0 ? elapsed_s() / static_cast<double>(done_) : -1;
  if (bar_) {
    const int filled = static_cast<int>(fraction * options_.bar_width + 0.5);
    std::string bar(filled, '#');
    bar.resize(options_.bar_width, '-');
    std::fprintf(out_, "\r%s [%s] %lld/%lld %3.0f%% %s/step ETA %s\033[K", title_.c_str(),
                 bar.c_str(), static_cast<long long>(done_), static_cast<long long>(total_),
                 100 * fraction, FormatDuration(per_step).c_str(), FormatDuration(eta_s()).c_str());
  } else {
    std::fprintf(out_, "%s: %lld/%lld%s%s (%s elapsed, ETA %s)\n", title_.c_str(),
                 static_cast<long long>(done_), static_cast<long long>(total_),
                 label.empty() ? "" : " ", label.c_str(), FormatDuration(elapsed_s()).c_str(),
                 FormatDuration(eta_s()).c_str());
  }
  std::fflush(out_);
}

}  // namespace ph
