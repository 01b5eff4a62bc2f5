// ph::Error formats its location; PH_CHECK aborts with the condition.
#include "core/error.h"

#include <gtest/gtest.h>

#include "core/check.h"

namespace ph {
namespace {

TEST(Error, PrefixesFileLineAndColumn) {
  const Error e(SourceLocation{"score.xml", 12, 7}, "missing <divisions>");
  EXPECT_STREQ(e.what(), "score.xml:12:7: missing <divisions>");
  EXPECT_EQ(e.message(), "missing <divisions>");
  ASSERT_TRUE(e.where().has_value());
  EXPECT_EQ(e.where()->line, 12);
}

TEST(Error, OmitsWhatIsNotKnown) {
  EXPECT_EQ((SourceLocation{"a.toml", 3, 0}).ToString(), "a.toml:3");
  EXPECT_EQ((SourceLocation{"a.toml", 0, 0}).ToString(), "a.toml");
  EXPECT_STREQ(Error("plain").what(), "plain");
  EXPECT_FALSE(Error("plain").where().has_value());
}

TEST(CheckDeathTest, AbortsNamingTheCondition) {
  const int two = 2;
  EXPECT_DEATH(PH_CHECK(two == 3), "PH_CHECK failed: two == 3");
  EXPECT_DEATH(PH_CHECK_MSG(two < 0, "two must be negative"), "two must be negative");
  PH_CHECK(two == 2);
}

}  // namespace
}  // namespace ph
