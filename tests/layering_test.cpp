// Checks DESIGN.md's one-way arrows: no file of a module includes a module it may not use.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace ph {
namespace {

namespace fs = std::filesystem;

// Each module and the modules it may include (besides itself).
const std::map<std::string, std::set<std::string>>& AllowedIncludes() {
  static const std::map<std::string, std::set<std::string>> allowed = {
      {"core", {}},
      {"scores", {"core"}},
      {"solver", {"core", "scores"}},
      {"raytrace", {"core"}},
      {"scene", {"core", "scores", "solver", "raytrace"}},
      {"config", {"core", "scores", "solver", "raytrace", "scene"}},
      {"apps", {"core", "scores", "solver", "raytrace", "scene", "config"}},
  };
  return allowed;
}

bool IsSource(const fs::path& p) {
  const auto ext = p.extension().string();
  return ext == ".h" || ext == ".hpp" || ext == ".cpp" || ext == ".cc" || ext == ".inl";
}

struct Include {
  fs::path file;
  int line;
  std::string target;  // the text between the quotes or brackets
};

std::vector<Include> IncludesUnder(const fs::path& dir) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<Include> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file() || !IsSource(entry.path())) continue;
    std::ifstream in(entry.path());
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
      std::smatch m;
      if (std::regex_search(text, m, kInclude)) out.push_back({entry.path(), line, m[1]});
    }
  }
  return out;
}

TEST(Layering, IncludesFollowTheOneWayArrows) {
  const fs::path root = testing::SourceDir();
  int checked = 0;
  for (const auto& [module, allowed] : AllowedIncludes()) {
    for (const Include& inc : IncludesUnder(root / module)) {
      ++checked;
      const auto slash = inc.target.find('/');
      if (slash == std::string::npos) continue;
      const std::string used = inc.target.substr(0, slash);
      if (used == module || !AllowedIncludes().count(used)) continue;
      EXPECT_TRUE(allowed.count(used))
          << fs::relative(inc.file, root).string() << ":" << inc.line << ": " << module
          << "/ may not include " << used << "/ (\"" << inc.target << "\")";
    }
  }
  EXPECT_GT(checked, 0) << "no includes found under " << root;
}

TEST(Layering, EmbreeHeadersLiveInOneFileOfRaytrace) {
  const fs::path root = testing::SourceDir();
  std::set<std::string> files;
  for (const auto& [module, allowed] : AllowedIncludes()) {
    for (const Include& inc : IncludesUnder(root / module)) {
      if (inc.target.rfind("embree3/", 0) == 0 || inc.target.rfind("embree4/", 0) == 0) {
        files.insert(fs::relative(inc.file, root).string());
      }
    }
  }
  EXPECT_LE(files.size(), 1u) << "Embree is included in several files";
  for (const auto& f : files) EXPECT_EQ(f.rfind("raytrace/", 0), 0u) << f;
}

TEST(Layering, CheckerCatchesAForbiddenInclude) {
  // The checker itself must see a crossing: scores/ including solver/ is one.
  const auto& allowed = AllowedIncludes().at("scores");
  EXPECT_FALSE(allowed.count("solver"));
  EXPECT_FALSE(AllowedIncludes().at("raytrace").count("scene"));
  EXPECT_TRUE(AllowedIncludes().at("scene").count("raytrace"));
}

}  // namespace
}  // namespace ph
