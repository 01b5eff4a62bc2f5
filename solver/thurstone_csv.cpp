// PairedComparisons: the response sheet of a paired-comparison study, read from CSV.
#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "core/check.h"
#include "core/error.h"
#include "solver/thurstone.h"

namespace ph::solver {
namespace {

struct Field {
  std::string text;
  int column = 1;  // 1-based column of the field's first character
};

// Splits one CSV line (no line break) into trimmed fields; double quotes may enclose a field
// and "" inside them is a quote.
std::vector<Field> SplitCsvLine(std::string_view line, const SourceLocation& where) {
  std::vector<Field> fields;
  size_t i = 0;
  while (true) {
    Field f;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
      ++i;
    f.column = static_cast<int>(i) + 1;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            f.text += '"';
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        f.text += line[i++];
      }
      if (!closed) {
        throw Error({where.file, where.line, f.column}, "unterminated quoted field");
      }
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
        ++i;
      if (i < line.size() && line[i] != ',') {
        throw Error({where.file, where.line, static_cast<int>(i) + 1},
                    "expected ',' after a quoted field");
      }
    } else {
      while (i < line.size() && line[i] != ',')
        f.text += line[i++];
      while (!f.text.empty() && (f.text.back() == ' ' || f.text.back() == '\t')) {
        f.text.pop_back();
      }
    }
    fields.push_back(std::move(f));
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return fields;
}

int IndexOf(std::map<std::string, int>& index, std::vector<std::string>& names,
            const std::string& name) {
  auto [it, inserted] = index.emplace(name, static_cast<int>(names.size()));
  if (inserted) names.push_back(name);
  return it->second;
}

}  // namespace

PairedComparisons::PairedComparisons(std::vector<std::string> patterns,
                                     std::vector<std::string> judges,
                                     std::vector<Judgement> judgements)
    : patterns_(std::move(patterns)),
      judges_(std::move(judges)),
      judgements_(std::move(judgements)) {
  const int n = size();
  wins_per_judge_.assign(judges_.size(), Eigen::MatrixXd::Zero(n, n));
  for (const Judgement& j : judgements_) {
    PH_CHECK(j.judge >= 0 && j.judge < static_cast<int>(judges_.size()));
    PH_CHECK(j.winner >= 0 && j.winner < n && j.loser >= 0 && j.loser < n);
    PH_CHECK(j.winner != j.loser);
    wins_per_judge_[j.judge](j.winner, j.loser) += 1;
  }
}

Eigen::MatrixXd PairedComparisons::Wins(const std::vector<int>& judge_weight) const {
  PH_CHECK(judge_weight.empty() || judge_weight.size() == judges_.size());
  Eigen::MatrixXd wins = Eigen::MatrixXd::Zero(size(), size());
  for (size_t k = 0; k < judges_.size(); ++k) {
    const int w = judge_weight.empty() ? 1 : judge_weight[k];
    if (w != 0) wins += w * wins_per_judge_[k];
  }
  return wins;
}

PairedComparisons PairedComparisons::ParseCsv(std::string_view text, const std::string& file) {
  // Read the header and find the five columns.
  std::vector<std::string> lines;
  {
    std::string line;
    std::istringstream in{std::string(text)};
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines.push_back(line);
    }
  }
  if (lines.empty() || lines[0].find_first_not_of(" \t") == std::string::npos) {
    throw Error({file, 1, 1},
                "empty response sheet: expected the header judge,pair,left,right,preferred");
  }
  const char* kColumns[] = {"judge", "pair", "left", "right", "preferred"};
  int column_of[5] = {-1, -1, -1, -1, -1};
  const std::vector<Field> header = SplitCsvLine(lines[0], {file, 1, 1});
  for (int c = 0; c < 5; ++c) {
    for (size_t h = 0; h < header.size(); ++h) {
      if (header[h].text == kColumns[c]) column_of[c] = static_cast<int>(h);
    }
    if (column_of[c] < 0) {
      throw Error({file, 1, 1}, std::string("missing column '") + kColumns[c] +
                                    "': the header must name judge,pair,left,right,preferred");
    }
  }
  const size_t needed = static_cast<size_t>(*std::max_element(column_of, column_of + 5)) + 1;

  // One judgement a non-blank row.
  std::map<std::string, int> pattern_index, judge_index;
  std::vector<std::string> patterns, judges;
  std::vector<Judgement> judgements;
  for (size_t r = 1; r < lines.size(); ++r) {
    const int line_no = static_cast<int>(r) + 1;
    if (lines[r].find_first_not_of(" \t") == std::string::npos) continue;
    const std::vector<Field> row = SplitCsvLine(lines[r], {file, line_no, 1});
    if (row.size() < needed) {
      throw Error({file, line_no, static_cast<int>(lines[r].size()) + 1},
                  "expected " + std::to_string(header.size()) + " fields, found " +
                      std::to_string(row.size()));
    }
    const Field& judge = row[column_of[0]];
    const Field& left = row[column_of[2]];
    const Field& right = row[column_of[3]];
    const Field& preferred = row[column_of[4]];
    for (const Field* f : {&judge, &left, &right, &preferred}) {
      if (f->text.empty()) throw Error({file, line_no, f->column}, "empty field");
    }
    if (left.text == right.text) {
      throw Error({file, line_no, right.column},
                  "pattern '" + left.text + "' is compared with itself");
    }
    if (preferred.text != left.text && preferred.text != right.text) {
      throw Error({file, line_no, preferred.column}, "preferred '" + preferred.text +
                                                         "' is neither left '" + left.text +
                                                         "' nor right '" + right.text + "'");
    }
    const int l = IndexOf(pattern_index, patterns, left.text);
    const int rt = IndexOf(pattern_index, patterns, right.text);
    const bool left_won = preferred.text == left.text;
    judgements.push_back(
        {IndexOf(judge_index, judges, judge.text), left_won ? l : rt, left_won ? rt : l});
  }
  if (judgements.empty()) {
    throw Error({file, static_cast<int>(lines.size()) + 1, 1}, "no responses after the header");
  }
  return PairedComparisons(std::move(patterns), std::move(judges), std::move(judgements));
}

PairedComparisons PairedComparisons::ReadCsv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(SourceLocation{path.string()}, "cannot open the response sheet");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseCsv(text.str(), path.string());
}

}  // namespace ph::solver
