// The pairs, response sheet and metrics table of the comparison study.
#include "apps/compare_study.h"

#include <cstdio>
#include <random>
#include <utility>

#include "core/error.h"

namespace ph::apps {
namespace {

// Uniform in [0, n) from the raw 32-bit engine: rejection sampling, so that no bias and no
// implementation-defined distribution enters.
uint32_t Below(std::mt19937& rng, uint32_t n) {
  const uint32_t limit = static_cast<uint32_t>(0x100000000ull / n * n - 1);
  uint32_t x;
  do {
    x = static_cast<uint32_t>(rng());
  } while (x > limit);
  return x % n;
}

std::string Number(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

struct Column {
  const char* csv_name;
  const char* md_name;
  double csv_scale, md_scale;  // SI → the column's unit
  double (*get)(const solver::MotionMetrics&);
};

// The columns of the table, in order.
const std::vector<Column>& Columns() {
  using M = solver::MotionMetrics;
  static const std::vector<Column> columns = {
      {"f1", "F1", 1, 1, [](const M& m) { return m.f1; }},
      {"precision", "precision", 1, 1, [](const M& m) { return m.precision; }},
      {"recall", "recall", 1, 1, [](const M& m) { return m.recall; }},
      {"false_presses", "false presses", 1, 1,
       [](const M& m) { return static_cast<double>(m.false_presses); }},
      {"onset_error_mean_s", "onset error mean (ms)", 1, 1e3,
       [](const M& m) { return m.mean_abs_onset_error_s; }},
      {"onset_error_max_s", "onset error max (ms)", 1, 1e3,
       [](const M& m) { return m.max_abs_onset_error_s; }},
      {"limit_violations", "limit violations", 1, 1,
       [](const M& m) { return static_cast<double>(m.limit_violations); }},
      {"prior_energy_mean", "prior energy mean", 1, 1,
       [](const M& m) { return m.mean_prior_energy; }},
      {"prior_energy_max", "prior energy max", 1, 1, [](const M& m) { return m.max_prior_energy; }},
      {"fingertip_peak_speed_mps", "fingertip peak speed (m/s)", 1, 1,
       [](const M& m) { return m.peak_fingertip_speed_mps; }},
      {"mean_squared_jerk_m2ps6", "mean squared jerk ((m/s³)²)", 1, 1,
       [](const M& m) { return m.mean_squared_jerk; }},
      {"ik_residual_max_m", "IK residual max (mm)", 1, 1e3,
       [](const M& m) { return m.max_ik_residual_m; }},
  };
  return columns;
}

}  // namespace

std::vector<ComparePair> MakeComparePairs(const std::vector<std::string>& patterns, uint32_t seed) {
  if (patterns.size() < 2) throw Error("a paired comparison needs at least two patterns");
  std::mt19937 rng(seed);
  std::vector<ComparePair> pairs;
  for (size_t i = 0; i < patterns.size(); ++i)
    for (size_t j = i + 1; j < patterns.size(); ++j)
      pairs.push_back({0, patterns[i], patterns[j]});
  // Fisher–Yates for the order of presentation, then a coin for each pair's sides.
  for (size_t i = pairs.size() - 1; i > 0; --i)
    std::swap(pairs[i], pairs[Below(rng, static_cast<uint32_t>(i + 1))]);
  for (size_t k = 0; k < pairs.size(); ++k) {
    pairs[k].id = static_cast<int>(k) + 1;
    if (Below(rng, 2) == 1) std::swap(pairs[k].left, pairs[k].right);
  }
  return pairs;
}

std::string PairsCsv(const std::vector<ComparePair>& pairs) {
  std::string out = "pair,left,right\n";
  for (const ComparePair& p : pairs)
    out += std::to_string(p.id) + "," + p.left + "," + p.right + "\n";
  return out;
}

std::string ResponsesTemplateCsv(const std::vector<ComparePair>& pairs) {
  std::string out = "judge,pair,left,right,preferred\n";
  for (const ComparePair& p : pairs)
    out += "," + std::to_string(p.id) + "," + p.left + "," + p.right + ",\n";
  return out;
}

std::string MetricsTableCsv(const std::vector<MetricsRow>& rows) {
  std::string out = "pattern";
  for (const Column& c : Columns())
    out += std::string(",") + c.csv_name;
  out += "\n";
  for (const MetricsRow& r : rows) {
    out += r.pattern;
    for (const Column& c : Columns())
      out += "," + Number("%.17g", c.csv_scale * c.get(r.metrics));
    out += "\n";
  }
  return out;
}

std::string MetricsTableMarkdown(const std::vector<MetricsRow>& rows, const std::string& title) {
  std::string out = "# " + title + "\n\n| pattern |";
  std::string rule = "|---|";
  for (const Column& c : Columns()) {
    out += std::string(" ") + c.md_name + " |";
    rule += "---:|";
  }
  out += "\n" + rule + "\n";
  for (const MetricsRow& r : rows) {
    out += "| " + r.pattern + " |";
    for (const Column& c : Columns())
      out += " " + Number("%.4g", c.md_scale * c.get(r.metrics)) + " |";
    out += "\n";
  }
  return out;
}

}  // namespace ph::apps
