// `pianohands compare --metrics-only`, run as a user runs it: the metrics table against
// `pianohands metrics`, the two prior covariances, and bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/run_program.h"
#include "tests/test_util.h"

namespace ph {
namespace {

namespace fs = std::filesystem;

const char* const kPatterns[] = {"Aa", "Ab", "Ba", "Bb", "Ca", "Cb", "Da", "Db"};

using testing::RunProgram;
using testing::RunShell;

fs::path Score() {
  return testing::SourceDir() / "scores/library/c_major_scale.musicxml";
}

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// metrics.csv as pattern → column → value.
std::map<std::string, std::map<std::string, double>> ReadTable(const fs::path& csv) {
  std::istringstream in(testing::ReadFile(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    for (std::string f; std::getline(h, f, ',');)
      header.push_back(f);
  }
  std::map<std::string, std::map<std::string, double>> table;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string pattern, f;
    std::getline(r, pattern, ',');
    for (size_t c = 1; std::getline(r, f, ','); ++c)
      table[pattern][header.at(c)] = std::stod(f);
  }
  return table;
}

TEST(CompareCommand, TheMetricsTableEqualsPianohandsMetricsForEachPattern) {
  const fs::path dir = FreshDir("compare_metrics");
  const fs::path log = dir / "log";
  ASSERT_EQ(
      RunProgram("compare " + Score().string() + " --metrics-only -o " + (dir / "cmp").string(),
                 log),
      0)
      << testing::ReadFile(log);
  const auto table = ReadTable(dir / "cmp/metrics.csv");
  ASSERT_EQ(table.size(), 8u);
  for (const char* p : kPatterns) {
    // `pianohands metrics` of the motion file compare wrote beside the table, and for one
    // pattern of each method (both key-frame groups) of the same pattern made independently by
    // `pianohands motion` (a second each).
    const bool independently = std::string("Ab Ba Cb Da").find(p) != std::string::npos;
    fs::path motion = dir / "cmp" / p / "motion.json";
    if (independently) {
      motion = dir / (std::string(p) + ".json");
      // compare renders the paper's patterns as published; `motion` keeps the hand clear.
      ASSERT_EQ(RunProgram("motion " + Score().string() + " --method " + std::string(1, p[0]) +
                               " --keyframes " + std::string(1, p[1]) + " --no-clearance -o " +
                               motion.string(),
                           log),
                0)
          << testing::ReadFile(log);
    }
    const fs::path metrics = dir / (std::string(p) + ".metrics.json");
    ASSERT_EQ(RunShell(std::string(PH_PIANOHANDS) + " metrics --json " + motion.string() + " > " +
                           metrics.string() + " 2>/dev/null; true",
                       log),
              0);
    const nlohmann::json m = nlohmann::json::parse(testing::ReadFile(metrics));
    const std::map<std::string, double>& row = table.at(p);
    const std::map<std::string, std::string> same = {
        {"f1", "f1"},
        {"precision", "precision"},
        {"recall", "recall"},
        {"false_presses", "false_presses"},
        {"onset_error_mean_s", "mean_abs_onset_error_s"},
        {"onset_error_max_s", "max_abs_onset_error_s"},
        {"limit_violations", "limit_violations"},
        {"prior_energy_mean", "mean_prior_energy"},
        {"prior_energy_max", "max_prior_energy"},
        {"fingertip_peak_speed_mps", "peak_fingertip_speed_mps"},
        {"mean_squared_jerk_m2ps6", "mean_squared_jerk"},
        {"ik_residual_max_m", "max_ik_residual_m"}};
    ASSERT_EQ(row.size(), same.size()) << p;
    for (const auto& [column, key] : same) {
      const double expected = m.at(key).get<double>();
      EXPECT_NEAR(row.at(column), expected, 1e-9 * (1 + std::abs(expected)))
          << p << " " << column << (independently ? " (pianohands motion)" : "");
    }
  }
  // The patterns differ: the table is not one row eight times.
  EXPECT_NE(table.at("Aa").at("prior_energy_mean"), table.at("Cb").at("prior_energy_mean"));
  const std::string md = testing::ReadFile(dir / "cmp/metrics.md");
  for (const char* p : kPatterns)
    EXPECT_NE(md.find(std::string("| ") + p + " |"), std::string::npos) << p;
  fs::remove_all(dir);
}

TEST(CompareCommand, ItsResponseSheetFilledInIsReadByPianohandsThurstone) {
  const fs::path dir = FreshDir("compare_sheet");
  const fs::path log = dir / "log";
  ASSERT_EQ(RunProgram("compare " + Score().string() + " --metrics-only --pair-seed 5 -o " +
                           (dir / "cmp").string(),
                       log),
            0)
      << testing::ReadFile(log);
  // pairs.csv and the template list the same 28 pairs.
  std::istringstream pairs(testing::ReadFile(dir / "cmp/pairs.csv"));
  std::istringstream sheet(testing::ReadFile(dir / "cmp/responses_template.csv"));
  std::string pair_line, sheet_line;
  std::getline(pairs, pair_line);
  std::getline(sheet, sheet_line);
  EXPECT_EQ(pair_line, "pair,left,right");
  ASSERT_EQ(sheet_line, "judge,pair,left,right,preferred");
  // Three judges who all prefer the pattern later in the paper's order: Db scales highest.
  std::string filled = sheet_line + "\n";
  int rows = 0;
  while (std::getline(sheet, sheet_line) && std::getline(pairs, pair_line)) {
    ++rows;
    EXPECT_EQ("," + pair_line + ",", sheet_line);
    const std::string left = pair_line.substr(pair_line.find(',') + 1, 2);
    const std::string right = pair_line.substr(pair_line.rfind(',') + 1);
    for (const char* judge : {"j1", "j2", "j3"})
      filled += judge + sheet_line + std::max(left, right) + "\n";
  }
  EXPECT_EQ(rows, 28);
  {
    std::ofstream out(dir / "filled.csv");
    out << filled;
  }
  ASSERT_EQ(RunProgram("thurstone " + (dir / "filled.csv").string() + " --bootstrap 0 --csv " +
                           (dir / "scale.csv").string(),
                       log),
            0)
      << testing::ReadFile(log);
  std::istringstream scale(testing::ReadFile(dir / "scale.csv"));
  std::string line, best;
  double best_value = -1e300;
  int patterns = 0;
  std::getline(scale, line);
  while (std::getline(scale, line)) {
    ++patterns;
    const double v = std::stod(line.substr(line.find(',') + 1));
    if (v > best_value) best_value = v, best = line.substr(0, line.find(','));
  }
  EXPECT_EQ(patterns, 8);
  EXPECT_EQ(best, "Db");
  fs::remove_all(dir);
}

TEST(CompareCommand, TheIdentityPriorChangesMethodsCAndDButNotA) {
  const fs::path dir = FreshDir("compare_sigma");
  const fs::path log = dir / "log";
  for (const char* sigma : {"anatomical", "identity"})
    ASSERT_EQ(RunProgram("compare " + Score().string() + " --metrics-only --sigma " + sigma +
                             " -o " + (dir / sigma).string(),
                         log),
              0)
        << testing::ReadFile(log);
  for (const char* p : kPatterns) {
    const auto poses = [&](const char* sigma) {
      return nlohmann::json::parse(testing::ReadFile(dir / sigma / p / "motion.json"))
          .at("key_poses");
    };
    const bool same = poses("anatomical") == poses("identity");
    // A and B have no prior term; C and D choose k from it (Eq. (9)).
    if (p[0] == 'A' || p[0] == 'B')
      EXPECT_TRUE(same) << p;
    else
      EXPECT_FALSE(same) << p;
  }
  EXPECT_NE(testing::ReadFile(dir / "identity/metrics.md").find("identity"), std::string::npos);
  // `pianohands metrics` scores each motion with the covariance it was made with (its file says
  // which), so its prior energy is the table's under both, and the two covariances disagree.
  std::map<std::string, double> energy;
  for (const char* sigma : {"anatomical", "identity"}) {
    const fs::path metrics = dir / (std::string(sigma) + ".json");
    ASSERT_EQ(
        RunShell("(" + std::string(PH_PIANOHANDS) + " metrics --json " +
                     (dir / sigma / "Cb/motion.json").string() + " > " + metrics.string() + ")",
                 log),
        0)
        << testing::ReadFile(log);
    energy[sigma] =
        nlohmann::json::parse(testing::ReadFile(metrics)).at("mean_prior_energy").get<double>();
    const double expected = ReadTable(dir / sigma / "metrics.csv").at("Cb").at("prior_energy_mean");
    EXPECT_NEAR(energy[sigma], expected, 1e-9 * (1 + std::abs(expected))) << sigma;
  }
  EXPECT_GT(std::abs(energy["anatomical"] - energy["identity"]), 1e-3);
  fs::remove_all(dir);
}

TEST(CompareCommand, BadInputFailsWithAMessage) {
  const fs::path dir = FreshDir("compare_bad");
  const fs::path log = dir / "log";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"compare " + (dir / "missing.musicxml").string() + " --metrics-only -o " +
           (dir / "a").string(),
       "missing.musicxml"},
      {"compare " + Score().string() + " --sigma diagonal --metrics-only -o " +
           (dir / "b").string(),
       "--sigma"},
      {"compare " + Score().string() + " --frames 0-3 --preset test -o " + (dir / "c").string(),
       "0-3"},
      {"compare " + Score().string() + " --resolution 32by18 --preset test -o " +
           (dir / "d").string(),
       "32by18"},
      {"compare " + Score().string() + " --metrics-only", "--output"},
  };
  for (const Case& c : cases) {
    EXPECT_NE(RunProgram(c.args, log), 0) << c.args;
    EXPECT_NE(testing::ReadFile(log).find(c.message), std::string::npos)
        << c.args << ": " << testing::ReadFile(log);
  }
  // The clips of a folder without frames.
  ASSERT_EQ(
      RunProgram("compare " + Score().string() + " --metrics-only -o " + (dir / "m").string(), log),
      0);
  const std::string script = (testing::SourceDir() / "scripts/compare_clips.sh").string();
  EXPECT_NE(RunShell("bash " + script + " " + (dir / "m").string(), log), 0);
  EXPECT_NE(testing::ReadFile(log).find("--metrics-only"), std::string::npos)
      << testing::ReadFile(log);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ph
