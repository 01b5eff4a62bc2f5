// Helpers shared by the test suites: where the sources and the shared corpus are.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace ph::testing {

// The repository's root (the tests run from anywhere).
std::filesystem::path SourceDir();

// The shared third-party corpus of MusicXML files: $PH_CORPUS_DIR, else ../shared/corpus
// beside the repository. Empty when neither exists.
std::filesystem::path CorpusDir();

// True under CI=true, where tests that need the corpus must not skip.
bool InCi();

// Reads a whole file; fails the test when it cannot.
std::string ReadFile(const std::filesystem::path& path);

}  // namespace ph::testing

// Skips the test when the corpus is absent, except under CI=true where it fails instead.
#define PH_REQUIRE_CORPUS()                                                               \
  do {                                                                                    \
    if (::ph::testing::CorpusDir().empty()) {                                             \
      if (::ph::testing::InCi()) FAIL() << "CI=true but the shared corpus is missing";    \
      GTEST_SKIP() << "shared corpus not found (set PH_CORPUS_DIR or add ../shared/corpus)"; \
    }                                                                                     \
  } while (false)
