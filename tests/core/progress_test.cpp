// The progress reporter: lines off a terminal, a bar with ETA on one, from a fake clock.
#include "core/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace ph {
namespace {

std::string Captured(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buf[512];
  while (size_t n = std::fread(buf, 1, sizeof buf, f)) s.append(buf, n);
  return s;
}

TEST(Progress, WritesOneLinePerStepWithEta) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  double now = 0;
  {
    ProgressOptions o;
    o.style = ProgressOptions::Style::kLines;
    o.clock = [&] { return now; };
    ProgressReporter p("render", 4, f, o);
    now = 2;
    p.Step(1, "frame 1");
    EXPECT_DOUBLE_EQ(p.eta_s(), 6.0);  // 2 s a step, 3 steps left
    now = 4;
    p.Step(1, "frame 2");
  }
  const std::string out = Captured(f);
  std::fclose(f);
  EXPECT_NE(out.find("render: 1/4 frame 1 (2.0s elapsed, ETA 6.0s)\n"), std::string::npos) << out;
  EXPECT_NE(out.find("render: 2/4 frame 2 (4.0s elapsed, ETA 4.0s)\n"), std::string::npos) << out;
}

TEST(Progress, DrawsABarThatEndsWithANewline) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  double now = 0;
  ProgressOptions o;
  o.style = ProgressOptions::Style::kBar;
  o.bar_width = 10;
  o.clock = [&] { return now; };
  {
    ProgressReporter p("solve", 2, f, o);
    now = 1;
    p.Step();
    p.Step(5);  // clamped to the total
    EXPECT_EQ(p.done(), 2);
  }
  const std::string out = Captured(f);
  std::fclose(f);
  EXPECT_NE(out.find("[#####-----] 1/2  50%"), std::string::npos) << out;
  EXPECT_NE(out.find("[##########] 2/2 100%"), std::string::npos) << out;
  EXPECT_EQ(out.back(), '\n');
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(FormatDuration(12.34), "12.3s");
  EXPECT_EQ(FormatDuration(185), "3m05s");
  EXPECT_EQ(FormatDuration(3720), "1h02m");
  EXPECT_EQ(FormatDuration(-1), "?");
}

}  // namespace
}  // namespace ph
