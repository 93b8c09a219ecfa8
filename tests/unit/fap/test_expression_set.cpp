// Expression sets in the three layouts, and expression names.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mien/core/error.hpp"
#include "mien/fap/expression_set.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;
namespace fs = std::filesystem;

namespace {
void touch(const std::string& path) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << "x";
}
}  // namespace

TEST(ExpressionNames, SynonymsAndCodes) {
  EXPECT_EQ(normalise_expression("HA"), "happy");
  EXPECT_EQ(normalise_expression("smiling"), "happy");
  EXPECT_EQ(normalise_expression("Normal"), "neutral");
  EXPECT_EQ(normalise_expression("NE"), "neutral");
  EXPECT_EQ(normalise_expression("SU"), "surprised");
  EXPECT_EQ(normalise_expression("surprise"), "surprised");
  EXPECT_EQ(normalise_expression("AN"), "angry");
  EXPECT_EQ(normalise_expression("DI"), "disgusted");
  EXPECT_EQ(normalise_expression("FE"), "fearful");
  EXPECT_EQ(normalise_expression("SA"), "sad");
  EXPECT_EQ(normalise_expression("Wink"), "wink");  // unknown: kept, lower-cased
}

TEST(ExpressionSet, JaffeNames) {
  const std::string dir = test::temp_dir("jaffe");
  for (const char* n : {"KA.AN1.39.tiff", "KA.NE1.26.tiff", "KL.HA2.30.tiff", "KL.NE3.15.tiff"})
    touch(dir + "/" + n);
  const auto set = read_expression_set(dir);
  ASSERT_EQ(set.size(), 4u);
  EXPECT_EQ(set[0].subject, "KA");
  EXPECT_EQ(set[0].expression, "angry");
  EXPECT_EQ(set[1].expression, "neutral");
  EXPECT_EQ(set[2].subject, "KL");
  EXPECT_EQ(set[2].expression, "happy");
  touch(dir + "/notjaffe.png");
  try {
    read_expression_set(dir, SetLayout::kJaffe);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("notjaffe.png"), std::string::npos);
  }
}

TEST(ExpressionSet, NamePatterns) {
  const std::string dir = test::temp_dir("pattern");
  for (const char* n :
       {"subject01_happy.png", "subject01_normal.png", "subject02_sad.png", "x_y_z_surprise.png"})
    touch(dir + "/" + n);
  const auto set = read_expression_set(dir, SetLayout::kAuto, "{subject}_{expression}");
  ASSERT_EQ(set.size(), 4u);
  EXPECT_EQ(set[0].subject, "subject01");
  EXPECT_EQ(set[0].expression, "happy");
  EXPECT_EQ(set[1].expression, "neutral");  // normal, normalised
  EXPECT_EQ(set[3].subject, "x");           // the shortest subject that lets the name match
  EXPECT_EQ(set[3].expression, "y_z_surprise");
  const std::string takes = test::temp_dir("pattern_takes");
  touch(takes + "/a_take1_happy.png");
  touch(takes + "/b_take2_sad.png");
  const auto ignored =
      read_expression_set(takes, SetLayout::kPattern, "{subject}_{*}_{expression}");
  ASSERT_EQ(ignored.size(), 2u);
  EXPECT_EQ(ignored[1].subject, "b");
  EXPECT_EQ(ignored[1].expression, "sad");
  // The pattern's dots are literal: JAFFE's names by pattern.
  const std::string jaffe = test::temp_dir("pattern_jaffe");
  touch(jaffe + "/KA.AN1.39.tiff");
  touch(jaffe + "/KAxAN1x39.tiff");
  EXPECT_THROW(read_expression_set(jaffe, SetLayout::kPattern, "{subject}.{expression}1.{*}"),
               FormatError);  // KAxAN1x39 does not match: the dots are not "any character"
  std::filesystem::remove(jaffe + "/KAxAN1x39.tiff");
  const auto ka = read_expression_set(jaffe, SetLayout::kPattern, "{subject}.{expression}1.{*}");
  ASSERT_EQ(ka.size(), 1u);
  EXPECT_EQ(ka[0].subject, "KA");
  EXPECT_EQ(ka[0].expression, "angry");
  for (const char* bad :
       {"{subject}", "{expression}", "{subject}{expression}", "{subject}_{who}",
        "{subject}_{expression", "subject}_{expression}", "{subject}_{expression}_{subject}"})
    EXPECT_THROW(compile_name_pattern(bad), InvalidArgument) << bad;
  std::string subject, expression;
  EXPECT_FALSE(NamePattern{}.match("", subject, expression));  // not made by compile_name_pattern
  EXPECT_THROW(read_expression_set(dir, SetLayout::kPattern), InvalidArgument);  // no pattern
  EXPECT_THROW(read_expression_set(dir, SetLayout::kJaffe, "{subject}_{expression}"),
               InvalidArgument);
  touch(dir + "/nounderscore.png");
  try {
    read_expression_set(dir, SetLayout::kAuto, "{subject}_{expression}");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("nounderscore.png: its name does not match the pattern"),
              std::string::npos)
        << e.what();
  }
}

TEST(ExpressionSet, FoldersAndManifest) {
  const std::string dir = test::temp_dir("folders");
  touch(dir + "/neutral/001.jpg");
  touch(dir + "/smiling/001.jpg");
  touch(dir + "/smiling/002.jpg");
  const auto set = read_expression_set(dir);
  ASSERT_EQ(set.size(), 3u);
  EXPECT_EQ(set[0].expression, "neutral");
  EXPECT_EQ(set[1].expression, "happy");
  EXPECT_EQ(set[1].subject, "001");

  const std::string csv = dir + "/m.csv";
  std::ofstream(csv) << "image,subject,expression,landmarks\n"
                        "neutral/001.jpg,a,normal,\n"
                        "# a comment\n"
                        "smiling/001.jpg,a,happy,x.pts\n";
  const auto m = read_expression_set(csv);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].image, (fs::path(dir) / "neutral/001.jpg").string());
  EXPECT_EQ(m[0].expression, "neutral");
  EXPECT_EQ(m[0].landmarks, "");
  EXPECT_EQ(m[1].landmarks, (fs::path(dir) / "x.pts").string());
  std::ofstream(dir + "/bad.csv") << "image,subject,expression\nonly,two\n";
  try {
    read_expression_set(dir + "/bad.csv");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_expression_set(dir + "/nothing"), IoError);
  EXPECT_THROW(read_expression_set(test::temp_dir("empty_set")), InvalidArgument);
}
