// The paper's comparison study as data: the eight patterns, the 28 pairs with their seeded
// left/right order, the response-sheet template and the metrics table of `pianohands compare`.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "solver/motion_metrics.h"

namespace ph::apps {

// A pattern of the paper's §V: IK method A..D × key-frame group a (keying and releasing only)
// or b (with pre-keying).
struct ComparePattern {
  std::string_view name;  // "Aa" .. "Db"
  std::string_view method;
  std::string_view keyframes;
};

// The eight patterns in the paper's order: Aa Ab Ba Bb Ca Cb Da Db.
inline constexpr std::array<ComparePattern, 8> kComparePatterns = {{{"Aa", "A", "a"},
                                                                    {"Ab", "A", "b"},
                                                                    {"Ba", "B", "a"},
                                                                    {"Bb", "B", "b"},
                                                                    {"Ca", "C", "a"},
                                                                    {"Cb", "C", "b"},
                                                                    {"Da", "D", "a"},
                                                                    {"Db", "D", "b"}}};

// One clip of the study: pair `id` (1-based, the order of presentation) shows `left` and
// `right` side by side.
struct ComparePair {
  int id = 0;
  std::string left, right;
};

// Every unordered pair of `patterns` once (n(n−1)/2 of them), in a presentation order and with
// a left/right order both drawn from std::mt19937(seed): the same seed gives the same list on
// every platform (no std distributions, whose results are implementation-defined).
std::vector<ComparePair> MakeComparePairs(const std::vector<std::string>& patterns, uint32_t seed);

// pairs.csv: "pair,left,right" and one row a pair.
std::string PairsCsv(const std::vector<ComparePair>& pairs);

// responses_template.csv: the header "judge,pair,left,right,preferred" that `pianohands
// thurstone` reads and one row a pair with judge and preferred left blank, for each judge to
// copy and fill in (preferred names the left or the right pattern).
std::string ResponsesTemplateCsv(const std::vector<ComparePair>& pairs);

// One row of the metrics table: a pattern and its metrics (solver::ComputeMotionMetrics).
struct MetricsRow {
  std::string pattern;
  solver::MotionMetrics metrics;
};

// metrics.csv: one row a pattern, SI units named in the columns, full precision (%.17g).
std::string MetricsTableCsv(const std::vector<MetricsRow>& rows);
// metrics.md: the same table for reading, in ms and mm with four significant digits.
std::string MetricsTableMarkdown(const std::vector<MetricsRow>& rows, const std::string& title);

}  // namespace ph::apps
