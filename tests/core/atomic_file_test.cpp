// WriteAtomically: the file is complete or absent, and no temporary is left behind.
#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace ph {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ph_atomic_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, TemporaryKeepsFolderAndExtension) {
  const fs::path tmp = TemporaryPathFor("out/frame.0001.exr");
  EXPECT_EQ(tmp.parent_path(), fs::path("out"));
  EXPECT_EQ(tmp.extension(), ".exr");
  EXPECT_NE(tmp.filename(), fs::path("frame.0001.exr"));
}

TEST(AtomicFile, WritesAndReplaces) {
  const fs::path dir = FreshDir("writes");
  WriteFileAtomically(dir / "a.txt", "first");
  WriteFileAtomically(dir / "a.txt", "second");
  EXPECT_EQ(Slurp(dir / "a.txt"), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, AFailedWriterLeavesNothing) {
  const fs::path dir = FreshDir("fails");
  EXPECT_THROW(WriteAtomically(dir / "b.txt",
                               [](const fs::path& tmp) {
                                 std::ofstream(tmp) << "half";
                                 throw Error("disk full");
                               }),
               Error);
  EXPECT_TRUE(fs::is_empty(dir));
  // Into a folder that does not exist: the rename fails, as a ph::Error.
  EXPECT_THROW(WriteFileAtomically(dir / "missing" / "c.txt", "x"), Error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ph
