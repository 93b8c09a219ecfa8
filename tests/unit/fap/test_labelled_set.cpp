// Expression sets with their landmarks: given, beside the image, or fitted with the ASM.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "mien/core/error.hpp"
#include "mien/fap/labelled_set.hpp"
#include "mien/shape/landmark_io.hpp"
#include "synthetic.hpp"

using namespace mien::fap;
namespace fs = std::filesystem;

namespace {

const std::string kSource = MIEN_SOURCE_DIR;

// set/neutral/{a,b}.png and set/happy/{a,b}.png, each with its .pts; plus what `extra` adds.
std::string folder_set(const std::string& name) {
  const std::string dir = mien::test::temp_dir(name);
  for (const char* e : {"neutral", "happy"}) {
    fs::create_directories(dir + "/" + e);
    for (const char* s : {"a", "b"}) {
      const std::string stem = dir + "/" + e + "/" + s;
      cv::imwrite(stem + ".png", cv::Mat(40, 40, CV_8UC3, cv::Scalar(90, 90, 90)));
      mien::shape::write_pts(stem + ".pts", mien::test::face68(200, 200));
    }
  }
  return dir;
}

TEST(LabelledSet, LandmarksBesideTheImagesAreUsedAndNamed) {
  const std::string dir = folder_set("labelled_pts");
  const auto scheme = mien::shape::find_scheme("ibug68");
  const auto samples = load_expression_sets({dir}, SetLayout::kAuto, scheme, "unused.yml", 1);
  ASSERT_EQ(samples.size(), 4u);
  for (const auto& s : samples) {
    EXPECT_EQ(s.source, "pts");
    EXPECT_TRUE(s.skipped.empty());
    EXPECT_EQ(fs::path(s.sample.landmarks).extension(), ".pts");
  }
  EXPECT_EQ(labelled_shapes(samples).size(), 4u);
}

TEST(LabelledSet, SeveralSetsKeepSubjectsApartAndBadLandmarksAreSkipped) {
  const std::string one = folder_set("labelled_one"), two = folder_set("labelled_two");
  mien::shape::write_pts(two + "/happy/b.pts", mien::shape::Shape(5));  // 5 points, not 68
  const auto scheme = mien::shape::find_scheme("ibug68");
  const auto samples =
      load_expression_sets({one, two}, SetLayout::kFolders, scheme, "unused.yml", 1);
  ASSERT_EQ(samples.size(), 8u);
  EXPECT_EQ(samples[0].sample.subject.substr(0, 2), "1:");
  EXPECT_EQ(samples[4].sample.subject.substr(0, 2), "2:");
  int skipped = 0;
  for (const auto& s : samples) skipped += !s.skipped.empty();
  EXPECT_EQ(skipped, 1);
  EXPECT_EQ(labelled_shapes(samples).size(), 7u);
}

TEST(LabelledSet, ImagesWithoutLandmarksAreFittedWithTheModel) {
  const std::string dir = mien::test::temp_dir("labelled_fit");
  for (const char* e : {"neutral", "happy"}) {
    fs::create_directories(dir + "/" + e);
    fs::copy_file(kSource + "/data/samples/astronaut.png", dir + "/" + e + "/astro.png");
  }
  const auto scheme = mien::shape::find_scheme("ibug68");
  const auto samples = load_expression_sets({dir}, SetLayout::kFolders, scheme,
                                            kSource + "/models/asm_helen68.yml", 2);
  ASSERT_EQ(samples.size(), 2u);
  for (const auto& s : samples) {
    EXPECT_EQ(s.source, "fitted") << s.skipped;
    ASSERT_TRUE(s.shape);
    EXPECT_EQ(s.shape->size(), 68);
  }
  EXPECT_THROW(
      load_expression_sets({dir}, SetLayout::kFolders, mien::shape::find_scheme("xm2vts68"),
                           kSource + "/models/asm_helen68.yml", 1),
      mien::InvalidArgument);
}

TEST(LabelledSet, DigestFollowsWhatWasLearnedFrom) {
  const std::string dir = folder_set("labelled_digest");
  const auto scheme = mien::shape::find_scheme("ibug68");
  auto samples = load_expression_sets({dir}, SetLayout::kAuto, scheme, "unused.yml", 1);
  const std::string d = samples_digest(samples);
  EXPECT_EQ(d.size(), 16u);
  EXPECT_EQ(samples_digest(samples), d);
  samples[1].sample.expression = "sad";
  EXPECT_NE(samples_digest(samples), d);
}

}  // namespace
