// Shared test helpers.
#include "tests/test_util.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace ph::testing {

std::filesystem::path SourceDir() { return PH_SOURCE_DIR; }

std::filesystem::path CorpusDir() {
  if (const char* env = std::getenv("PH_CORPUS_DIR"); env && *env) {
    if (std::filesystem::is_directory(env)) return env;
    return {};
  }
  const auto beside = SourceDir().parent_path() / "shared" / "corpus";
  if (std::filesystem::is_directory(beside)) return beside;
  return {};
}

bool InCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace ph::testing
