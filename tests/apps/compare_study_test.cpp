// The comparison study's data: the 28 pairs and their seeded order, the response sheet that
// `pianohands thurstone` reads, and the metrics table.
#include "apps/compare_study.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "solver/thurstone.h"

namespace ph::apps {
namespace {

std::vector<std::string> Names() {
  std::vector<std::string> names;
  for (const ComparePattern& p : kComparePatterns)
    names.emplace_back(p.name);
  return names;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

TEST(CompareStudy, ThePaperEightPatternsInOrder) {
  const std::vector<std::string> expected = {"Aa", "Ab", "Ba", "Bb", "Ca", "Cb", "Da", "Db"};
  EXPECT_EQ(Names(), expected);
  for (const ComparePattern& p : kComparePatterns) {
    EXPECT_EQ(p.name.substr(0, 1), p.method);
    EXPECT_EQ(p.name.substr(1, 1), p.keyframes);
  }
}

TEST(CompareStudy, EveryUnorderedPairOnceAndEachPatternSevenTimes) {
  const std::vector<ComparePair> pairs = MakeComparePairs(Names(), 1);
  ASSERT_EQ(pairs.size(), 28u);
  std::set<std::set<std::string>> unordered;
  std::map<std::string, int> appearances, on_left;
  for (size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_EQ(pairs[k].id, static_cast<int>(k) + 1);
    EXPECT_NE(pairs[k].left, pairs[k].right);
    unordered.insert({pairs[k].left, pairs[k].right});
    ++appearances[pairs[k].left];
    ++appearances[pairs[k].right];
    ++on_left[pairs[k].left];
  }
  EXPECT_EQ(unordered.size(), 28u);
  ASSERT_EQ(appearances.size(), 8u);
  for (const auto& [name, count] : appearances)
    EXPECT_EQ(count, 7) << name;
  // The sides are drawn, not the enumeration order (where Aa is always on the left): with
  // seed 1 at least one pattern earlier in the list ends up on the right.
  int swapped = 0;
  for (const ComparePair& p : pairs)
    swapped += p.left > p.right;
  EXPECT_GT(swapped, 0);
  EXPECT_LT(swapped, 28);
}

TEST(CompareStudy, ThePairListIsReproducibleFromItsSeed) {
  const std::string a = PairsCsv(MakeComparePairs(Names(), 7));
  EXPECT_EQ(a, PairsCsv(MakeComparePairs(Names(), 7)));
  EXPECT_NE(a, PairsCsv(MakeComparePairs(Names(), 8)));
  const std::vector<std::string> lines = Lines(a);
  ASSERT_EQ(lines.size(), 29u);
  EXPECT_EQ(lines[0], "pair,left,right");
  EXPECT_EQ(lines[1].rfind("1,", 0), 0u);
  EXPECT_THROW(MakeComparePairs({"Aa"}, 1), Error);
}

TEST(CompareStudy, AFilledInResponseSheetRoundTripsThroughTheThurstoneReader) {
  const std::vector<ComparePair> pairs = MakeComparePairs(Names(), 3);
  const std::vector<std::string> lines = Lines(ResponsesTemplateCsv(pairs));
  ASSERT_EQ(lines.size(), 29u);
  ASSERT_EQ(lines[0], "judge,pair,left,right,preferred");
  // The template itself is not a response sheet yet: the blank judge is an error.
  EXPECT_THROW(solver::PairedComparisons::ParseCsv(ResponsesTemplateCsv(pairs), "t.csv"), Error);

  // Two judges fill it in: j1 always prefers the pattern later in the paper's order, j2 the
  // left clip.
  std::string sheet = lines[0] + "\n";
  for (const char* judge : {"j1", "j2"}) {
    for (size_t k = 1; k < lines.size(); ++k) {
      const ComparePair& p = pairs[k - 1];
      const std::string preferred = std::string(judge) == "j1" ? std::max(p.left, p.right) : p.left;
      sheet += judge + lines[k] + preferred + "\n";
    }
  }
  const solver::PairedComparisons responses =
      solver::PairedComparisons::ParseCsv(sheet, "responses.csv");
  EXPECT_EQ(responses.size(), 8);
  EXPECT_EQ(responses.judges().size(), 2u);
  EXPECT_EQ(responses.judgements().size(), 56u);
  const Eigen::MatrixXd wins = responses.Wins();
  std::map<std::string, int> index;
  for (int i = 0; i < responses.size(); ++i)
    index[responses.patterns()[i]] = i;
  // Db (last in the order) beat everyone for j1 and won its pairs on the left for j2; Aa
  // (first) lost everything for j1 and its pairs on the right for j2.
  int db_left = 0, aa_left = 0;
  for (const ComparePair& p : pairs) {
    db_left += p.left == "Db";
    aa_left += p.left == "Aa";
  }
  EXPECT_EQ(wins.row(index.at("Db")).sum(), 7 + db_left);
  EXPECT_EQ(wins.col(index.at("Aa")).sum(), 7 + (7 - aa_left));
  // Every pair was judged twice.
  EXPECT_EQ((wins + wins.transpose()).sum(), 2 * 56.0);
}

TEST(CompareStudy, TheMetricsTableHasOneRowAPatternWithItsValues) {
  std::vector<MetricsRow> rows;
  for (const ComparePattern& p : kComparePatterns) {
    solver::MotionMetrics m;
    m.f1 = 0.5;
    m.false_presses = 3;
    m.max_abs_onset_error_s = 0.0125;
    m.max_ik_residual_m = 0.002;
    rows.push_back({std::string(p.name), m});
  }
  rows[5].metrics.f1 = 0.25;
  const std::vector<std::string> csv = Lines(MetricsTableCsv(rows));
  ASSERT_EQ(csv.size(), 9u);
  EXPECT_EQ(csv[0],
            "pattern,f1,precision,recall,false_presses,onset_error_mean_s,onset_error_max_s,"
            "limit_violations,prior_energy_mean,prior_energy_max,fingertip_peak_speed_mps,"
            "mean_squared_jerk_m2ps6,ik_residual_max_m");
  EXPECT_EQ(csv[6].rfind("Cb,0.25,1,1,3,0,0.012500000000000001,0,", 0), 0u) << csv[6];
  const std::vector<std::string> md = Lines(MetricsTableMarkdown(rows, "t"));
  ASSERT_EQ(md.size(), 2u + 2u + 8u);
  EXPECT_EQ(md[0], "# t");
  EXPECT_NE(md[4].find("| Aa | 0.5 | 1 | 1 | 3 | 0 | 12.5 |"), std::string::npos) << md[4];
  EXPECT_NE(md[4].find("| 2 |"), std::string::npos) << md[4];  // 2 mm residual
}

}  // namespace
}  // namespace ph::apps
