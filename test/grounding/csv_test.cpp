#include "ris/grounding/csv.h"

#include <gtest/gtest.h>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::grounding {
namespace {

TEST(Csv, SplitsRfc4180RecordsWithTheirLines) {
  const auto r = parse_csv("a,b\r\n\n\"x, \"\"y\"\"\",\"two\nlines\"\nlast,");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].line, 1u);
  EXPECT_EQ(r[0].fields, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(r[1].line, 3u);
  EXPECT_EQ(r[1].fields, (std::vector<std::string>{"x, \"y\"", "two\nlines"}));
  EXPECT_EQ(r[2].line, 5u);
  EXPECT_EQ(r[2].fields, (std::vector<std::string>{"last", ""}));
  RIS_EXPECT_THROW_MSG(parse_csv("a,\"open\n"), InputError, "line 1", "never closed");
  RIS_EXPECT_THROW_MSG(parse_csv("a,b\"c\n"), InputError, "line 1", "quote inside");
}

TEST(Csv, NumbersAreWholeAndFinite) {
  EXPECT_EQ(parse_csv_double(" +2.5 ", 4, "x"), 2.5);
  EXPECT_EQ(trim_csv_field("\t a b "), "a b");
  RIS_EXPECT_THROW_MSG(parse_csv_double("2.5m", 4, "feature 'x'"), InputError, "CSV line 4", "feature 'x'", "'2.5m'");
  RIS_EXPECT_THROW_MSG(parse_csv_double("inf", 4, "x"), InputError, "finite");
  RIS_EXPECT_THROW_MSG(parse_csv_double("1e999", 4, "x"), InputError, "out of the range");
}

}  // namespace
}  // namespace ris::grounding
