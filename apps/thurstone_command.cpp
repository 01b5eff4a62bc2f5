// `pianohands thurstone RESPONSES.csv`: Thurstone Case V scale values of paired comparisons.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "solver/thurstone.h"

namespace ph::apps {
namespace {

struct ThurstoneFlags {
  std::string responses;
  std::string method = "lsq";
  int bootstrap = 1000;
  std::uint64_t seed = 1;
  double confidence = 0.95;
  std::string png;
  std::string csv;
};

// Indices of the patterns from the best (largest value) to the worst.
std::vector<int> BestFirst(const solver::ThurstoneResult& r) {
  std::vector<int> order(r.patterns.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return r.scale(a) > r.scale(b); });
  return order;
}

bool HasCi(const solver::ThurstoneResult& r) {
  return r.ci_low.size() == r.scale.size();
}

void PrintTable(const solver::ThurstoneResult& r, const ThurstoneFlags& f, int judges) {
  std::printf(
      "Thurstone Case V (%s), %zu patterns, %d judges; values in units of the SD of a "
      "discriminal difference, mean 0\n",
      f.method == "ml" ? "maximum likelihood" : "least squares", r.patterns.size(), judges);
  int width = 12;
  for (const std::string& name : r.patterns)
    width = std::max(width, static_cast<int>(name.size()));
  std::printf("%-4s %-*s %8s", "rank", width, "pattern", "value");
  if (HasCi(r)) {
    std::printf("   %.0f%% interval (bootstrap over judges, %d of %d)", 100 * f.confidence,
                r.bootstrap_used, f.bootstrap);
  }
  std::printf("\n");
  // Values within printing precision of 0 print as 0.000, never -0.000.
  const auto tidy = [](double v) { return std::abs(v) < 5e-4 ? 0.0 : v; };
  int rank = 1;
  for (int i : BestFirst(r)) {
    std::printf("%-4d %-*s %8.3f", rank++, width, r.patterns[i].c_str(), tidy(r.scale(i)));
    if (HasCi(r)) std::printf("   [%6.3f, %6.3f]", tidy(r.ci_low(i)), tidy(r.ci_high(i)));
    std::printf("\n");
  }
  std::printf("Mosteller's test of Case V: chi2 = %.3f, df = %d, p = %.4g%s\n", r.mosteller_chi2,
              r.mosteller_dof, r.mosteller_p,
              r.mosteller_dof == 0   ? " (no degrees of freedom)"
              : r.mosteller_p < 0.05 ? " (Case V rejected at 5%)"
                                     : " (Case V not rejected at 5%)");
  if (r.unanimous_pairs > 0) {
    std::printf("unanimous pairs: %d (%s)\n", r.unanimous_pairs,
                f.method == "ml" ? "kept finite by the ridge"
                                 : "proportions clamped to "
                                   "[1/(2N), 1-1/(2N)]");
  }
}

void WriteCsv(const solver::ThurstoneResult& r, const std::string& path) {
  std::string text = "pattern,scale,ci_low,ci_high\n";
  char line[256];
  for (size_t i = 0; i < r.patterns.size(); ++i) {
    const double lo = HasCi(r) ? r.ci_low(i) : r.scale(i);
    const double hi = HasCi(r) ? r.ci_high(i) : r.scale(i);
    std::snprintf(line, sizeof line, ",%.6f,%.6f,%.6f\n", r.scale(i), lo, hi);
    text += r.patterns[i] + line;
  }
  WriteFileAtomically(path, text);
}

// An 8-bit RGB canvas with the few primitives the plot needs.
class Canvas {
 public:
  Canvas(int width, int height) : width_(width), height_(height), rgb_(3 * width * height, 255) {}
  int width() const { return width_; }
  int height() const { return height_; }
  void Pixel(int x, int y, const unsigned char* c) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    std::copy(c, c + 3, rgb_.begin() + 3 * (y * width_ + x));
  }
  // Axis-aligned filled rectangle [x0, x1] × [y0, y1].
  void Rect(int x0, int y0, int x1, int y1, const unsigned char* c) {
    for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y) {
      for (int x = std::min(x0, x1); x <= std::max(x0, x1); ++x)
        Pixel(x, y, c);
    }
  }
  void Disc(int cx, int cy, int radius, const unsigned char* c) {
    for (int y = -radius; y <= radius; ++y) {
      for (int x = -radius; x <= radius; ++x) {
        if (x * x + y * y <= radius * radius) Pixel(cx + x, cy + y, c);
      }
    }
  }
  std::vector<unsigned char>& rgb() { return rgb_; }

 private:
  int width_, height_;
  std::vector<unsigned char> rgb_;
};

// A picture in the manner of the paper's Fig. 9: a horizontal scale on which each pattern
// sits at its value (better to the right), and below it one row a pattern with its interval.
void WritePng(const solver::ThurstoneResult& r, const std::string& path) {
  const int n = static_cast<int>(r.patterns.size());
  const int kWidth = 960, kRight = 40, kTop = 110, kRow = 34, kFontSize = 18;
  // The row labels set the left margin, up to half the picture.
  int label_width = 0;
  for (const std::string& name : r.patterns) {
    const OIIO::ROI box = OIIO::ImageBufAlgo::text_size(name, kFontSize, "DejaVuSans");
    if (box.defined()) label_width = std::max(label_width, box.width());
  }
  const int kLeft = std::clamp(label_width + 40, 120, kWidth / 2);
  const int height = kTop + n * kRow + 80;
  Canvas canvas(kWidth, height);
  const unsigned char kBlack[3] = {0, 0, 0}, kGrey[3] = {200, 200, 200}, kBlue[3] = {30, 80, 200},
                      kRed[3] = {200, 40, 40};

  // The value range, padded to whole half units.
  double lo = r.scale.minCoeff(), hi = r.scale.maxCoeff();
  if (HasCi(r)) lo = std::min(lo, r.ci_low.minCoeff()), hi = std::max(hi, r.ci_high.maxCoeff());
  lo = std::floor(2 * lo - 0.2) / 2;
  hi = std::ceil(2 * hi + 0.2) / 2;
  const auto x_of = [&](double v) {
    return kLeft + static_cast<int>(std::lround((v - lo) / (hi - lo) * (kWidth - kLeft - kRight)));
  };

  // Draw the geometry: grid, the Fig. 9 scale line with a tick per pattern, interval rows.
  struct Label {
    int x, y;  // of the baseline's left end, or its middle when `centred`
    std::string text;
    bool centred;
  };
  std::vector<Label> labels;
  const int axis_y = 70, bottom_y = kTop + n * kRow + 10;
  for (double v = lo; v <= hi + 1e-9; v += 0.5) {
    canvas.Rect(x_of(v), kTop - 10, x_of(v), bottom_y, kGrey);
    canvas.Rect(x_of(v), bottom_y, x_of(v), bottom_y + 6, kBlack);
    char number[32];
    std::snprintf(number, sizeof number, "%.1f", v);
    labels.push_back({x_of(v), bottom_y + 26, number, true});
  }
  canvas.Rect(kLeft, bottom_y, kWidth - kRight, bottom_y + 1, kBlack);
  canvas.Rect(kLeft, axis_y, kWidth - kRight, axis_y + 1, kBlack);
  const std::vector<int> order = BestFirst(r);
  for (int k = 0; k < n; ++k) {
    const int i = order[n - 1 - k];  // worst at the left of the scale, best at the right
    const int x = x_of(r.scale(i));
    // Alternate label heights so that close patterns stay readable.
    const int up = k % 2 == 0 ? 14 : 36;
    canvas.Rect(x, axis_y - up + 4, x, axis_y + 8, kBlack);
    canvas.Disc(x, axis_y, 4, kRed);
    labels.push_back({x, axis_y - up, r.patterns[i], true});
  }
  for (int k = 0; k < n; ++k) {
    const int i = order[k];
    const int y = kTop + k * kRow + kRow / 2;
    if (HasCi(r)) {
      canvas.Rect(x_of(r.ci_low(i)), y - 1, x_of(r.ci_high(i)), y + 1, kBlue);
      canvas.Rect(x_of(r.ci_low(i)), y - 7, x_of(r.ci_low(i)) + 1, y + 7, kBlue);
      canvas.Rect(x_of(r.ci_high(i)) - 1, y - 7, x_of(r.ci_high(i)), y + 7, kBlue);
    }
    canvas.Disc(x_of(r.scale(i)), y, 6, kRed);
    labels.push_back({16, y + 6, r.patterns[i], false});
  }
  labels.push_back({kLeft, bottom_y + 56, "Thurstone scale value (better to the right)", false});

  // Then the text, with OIIO's font renderer, and the file through a temporary name.
  OIIO::ImageBuf image(OIIO::ImageSpec(kWidth, height, 3, OIIO::TypeDesc::UINT8),
                       canvas.rgb().data());
  const float kInk[3] = {0, 0, 0};
  for (const Label& l : labels) {
    const auto align =
        l.centred ? OIIO::ImageBufAlgo::TextAlignX::Center : OIIO::ImageBufAlgo::TextAlignX::Left;
    if (!OIIO::ImageBufAlgo::render_text(image, l.x, l.y, l.text, kFontSize, "DejaVuSans", kInk,
                                         align)) {
      throw Error(SourceLocation{path},
                  "cannot draw text (" + image.geterror() + "): install fonts-dejavu-core");
    }
  }
  WriteAtomically(path, [&](const std::filesystem::path& tmp) {
    if (!image.write(tmp.string(), OIIO::TypeDesc::UINT8, "png"))
      throw Error(SourceLocation{path}, "cannot write the PNG: " + image.geterror());
  });
}

}  // namespace

void AddThurstoneCommand(CLI::App& app) {
  auto flags = std::make_shared<ThurstoneFlags>();
  CLI::App* cmd = app.add_subcommand(
      "thurstone", "Thurstone Case V scale values of paired-comparison responses (Fig. 9)");
  cmd->add_option("responses", flags->responses, "CSV: judge,pair,left,right,preferred")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--method", flags->method,
                  "lsq: least squares on clamped proportions; ml: probit maximum likelihood")
      ->check(CLI::IsMember({"lsq", "ml"}))
      ->capture_default_str();
  cmd->add_option("--bootstrap", flags->bootstrap, "Resamples of the judges (0: no intervals)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--seed", flags->seed, "Seed of the bootstrap")->capture_default_str();
  cmd->add_option("--confidence", flags->confidence, "Level of the intervals")
      ->check(CLI::Range(0.5, 0.999))
      ->capture_default_str();
  cmd->add_option("--png", flags->png, "Write the scale as a picture like the paper's Fig. 9");
  cmd->add_option("--csv", flags->csv, "Write pattern,scale,ci_low,ci_high");
  cmd->callback([flags] {
    const solver::PairedComparisons data = solver::PairedComparisons::ReadCsv(flags->responses);
    solver::ThurstoneOptions options;
    options.method = flags->method == "ml" ? solver::ThurstoneMethod::kMaximumLikelihood
                                           : solver::ThurstoneMethod::kLeastSquares;
    options.bootstrap = flags->bootstrap;
    options.seed = flags->seed;
    options.confidence = flags->confidence;
    const solver::ThurstoneResult result = [&] {
      try {
        return solver::FitThurstone(data, options);
      } catch (const Error& e) {
        // The fit knows no file; the problem lies in this one.
        if (e.where()) throw;
        throw Error(SourceLocation{flags->responses}, e.message());
      }
    }();
    PrintTable(result, *flags, static_cast<int>(data.judges().size()));
    if (!flags->csv.empty()) WriteCsv(result, flags->csv);
    if (!flags->png.empty()) WritePng(result, flags->png);
  });
}

}  // namespace ph::apps
