#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mien/core/enum_names.hpp"
#include "mien/core/error.hpp"

namespace {

TEST(FormatNumber, ShortestFormThatReadsBack) {
  EXPECT_EQ(mien::format_number(0.05), "0.05");
  EXPECT_EQ(mien::format_number(80.0), "80");
  EXPECT_EQ(mien::format_number(1e-5), "1e-05");
  EXPECT_EQ(mien::format_number(-2.5), "-2.5");
  const double third = 1.0 / 3.0;
  EXPECT_EQ(std::strtod(mien::format_number(third).c_str(), nullptr), third);
  EXPECT_EQ(mien::format_number(std::numeric_limits<double>::infinity()), "inf");
}

TEST(Check, MessageNamesWhereWhatValueAndRange) {
  EXPECT_NO_THROW(mien::check(true, "Opts", "levels", 3, "1..6"));
  try {
    mien::check(false, "Opts", "levels", 7, "1..6");
    FAIL() << "no throw";
  } catch (const mien::InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "Opts: levels out of range: 7 (1..6)");
  }
  try {
    mien::check(false, "Opts", "c1", 0.05, ">= 1");
    FAIL() << "no throw";
  } catch (const mien::InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "Opts: c1 out of range: 0.05 (>= 1)");
  }
}

enum class Colour { kRed, kGreen };
constexpr mien::EnumNames<Colour, 2> kColourNames{
    {{Colour::kRed, "red"}, {Colour::kGreen, "green"}}};

TEST(EnumNames, ParsePrintAndChoicesComeFromOneTable) {
  EXPECT_STREQ(mien::enum_name(kColourNames, Colour::kGreen), "green");
  EXPECT_EQ(mien::enum_parse(kColourNames, "red", "colour"), Colour::kRed);
  EXPECT_EQ(mien::enum_choices(kColourNames), "red, green");
  EXPECT_EQ(mien::enum_choices(kColourNames, "|"), "red|green");
  try {
    mien::enum_parse(kColourNames, "blue", "colour");
    FAIL() << "no throw";
  } catch (const mien::InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "colour: unknown value 'blue' (red, green)");
  }
}

}  // namespace
