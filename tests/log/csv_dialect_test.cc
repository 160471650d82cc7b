// How eva's CSV reader splits the lines of the dialects users export in
// (lib/log/csv_dialect.h): delimiters from the header, quotes as RFC 4180
// writes them, decimal commas with semicolons, units in the header names.
#include "csv_dialect.h"

#include <gtest/gtest.h>

namespace eva::internal {
namespace {

using Fields = std::vector<std::string>;

TEST(CsvDialect, TheHeaderSetsTheDelimiter) {
  EXPECT_EQ(CsvDialect::OfHeader("t,x;y").delimiter, ',');
  EXPECT_EQ(CsvDialect::OfHeader("\"a,b\";x").delimiter, ';');  // Not inside quotes.
  EXPECT_TRUE(CsvDialect::OfHeader("t;x").decimal_comma);
  EXPECT_FALSE(CsvDialect::OfHeader("t,x").decimal_comma);
  EXPECT_EQ(CsvDialect::OfHeader("t\tx").delimiter, '\t');
  EXPECT_EQ(CsvDialect::OfHeader("t x y # a, comment").delimiter, ' ');
}

TEST(CsvDialect, FieldsSplitAsTheirWritersQuoteThem) {
  const CsvDialect comma = CsvDialect::OfHeader("t,x");
  EXPECT_EQ(comma.Split(" 1.5 , 2 \r"), (Fields{"1.5", "2"}));
  // A quoted delimiter, a doubled quote, spaces kept inside quotes.
  EXPECT_EQ(comma.Split("\"a,b\",\"say \"\"hi\"\"\",\" c \""),
            (Fields{"a,b", "say \"hi\"", " c "}));
  EXPECT_EQ(comma.Split("1,,3"), (Fields{"1", "", "3"}));  // An empty field stays.
  EXPECT_EQ(comma.Split("1,2,,"), (Fields{"1", "2"}));     // Trailing ones do not.
  EXPECT_EQ(comma.Split("1,2 # note, more"), (Fields{"1", "2"}));
  EXPECT_EQ(comma.Split("\"#1\",2"), (Fields{"#1", "2"}));
  EXPECT_TRUE(comma.Split("# only a comment").empty());
  const CsvDialect semicolon = CsvDialect::OfHeader("t;x");
  EXPECT_EQ(semicolon.Split("0,25;-1,5;\"2,5e-3\""), (Fields{"0.25", "-1.5", "2.5e-3"}));
  // Whitespace: TUM's rows, any of the delimiters too.
  EXPECT_EQ(CsvDialect::OfHeader("t x").Split("1  2,3\t4"), (Fields{"1", "2", "3", "4"}));
}

TEST(CsvDialect, HeaderNamesCarryTheirUnits) {
  const auto column = [](const std::string& field) {
    const CsvColumn c = ParseCsvColumn(field);
    return c.name + "|" + c.unit;
  };
  EXPECT_EQ(column("x [m]"), "x|m");
  EXPECT_EQ(column("vx(m/s)"), "vx|m/s");
  EXPECT_EQ(column(" t "), "t|");
  EXPECT_EQ(column("[m]"), "[m]|");          // No name: not a unit.
  EXPECT_EQ(column("x [m] y"), "x [m] y|");  // Not at the end.
}

}  // namespace
}  // namespace eva::internal
