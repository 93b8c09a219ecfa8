// The whole ASM on drawn images with known answers: a star whose corners are the landmarks.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"
#include "mien/shape/fit.hpp"
#include "mien/shape/train.hpp"
#include "stars.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

using mien::test::kStarPoints;
using mien::test::make_star_set;
using mien::test::star_options;
using mien::test::StarSet;
constexpr int kPoints = kStarPoints;

double fit_error(const AsmModel& m, const StarSet& test, ShapeFitMethod method) {
  double sum = 0.0;
  for (size_t i = 0; i < test.entries.size(); ++i) {
    const cv::Mat gray = cv::imread(test.entries[i].image, cv::IMREAD_GRAYSCALE);
    // Start 8% too large and shifted by (5, -4) px.
    Shape start = test.truths[i];
    const Eigen::RowVector2d c = start.centroid();
    for (int p = 0; p < start.size(); ++p) {
      start.set(p, c(0) + 1.08 * (start.x(p) - c(0)) + 5.0,
                c(1) + 1.08 * (start.y(p) - c(1)) - 4.0);
    }
    FitOptions fo;
    fo.method = method;
    sum += mean_point_distance(fit(m, gray, start, fo).shape, test.truths[i]);
  }
  return sum / test.entries.size();
}

TrainResult train_patch_model(const StarSet& set) {
  return train(set.entries, mien::test::ring_scheme(kPoints), star_options(DescriptorKind::kPatch));
}

}  // namespace

// Outside the anonymous namespace: gtest derives the test classes from it (-Wsubobject-linkage).
class AsmOnStars : public ::testing::TestWithParam<DescriptorKind> {};

TEST_P(AsmOnStars, SearchConvergesOnDrawnCorners) {
  const StarSet train_set = make_star_set("stars_train", 40, 1);
  const StarSet test_set = make_star_set("stars_test", 8, 2);
  const TrainResult r =
      train(train_set.entries, mien::test::ring_scheme(kPoints), star_options(GetParam()));
  EXPECT_EQ(r.report.n_used, 40);
  EXPECT_TRUE(r.report.skipped.empty());
  // Starting about 7 px off, the search must come back to within 1.5 px (the stars are ~120 px).
  for (ShapeFitMethod method : {ShapeFitMethod::kRobust, ShapeFitMethod::kClassic}) {
    EXPECT_LT(fit_error(r.model, test_set, method), 1.5) << to_string(method);
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, AsmOnStars,
                         ::testing::Values(DescriptorKind::kNormal, DescriptorKind::kPatch,
                                           DescriptorKind::kHog),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(AsmModelFile, RoundTripGivesTheSameFit) {
  const StarSet train_set = make_star_set("stars_io", 20, 3);
  const TrainResult r = train_patch_model(train_set);
  const std::string path = train_set.dir + "/model.yml";
  save_model(path, r.model);
  const AsmModel back = load_model(path);
  EXPECT_EQ(back.scheme.name, r.model.scheme.name);
  EXPECT_EQ(back.shape_model.n_modes(), r.model.shape_model.n_modes());
  EXPECT_EQ(back.info.provenance.digest, r.model.info.provenance.digest);
  const cv::Mat gray = cv::imread(train_set.entries[0].image, cv::IMREAD_GRAYSCALE);
  const Shape start = train_set.truths[0];
  // Profiles are stored as float: the fits agree to well under a pixel.
  EXPECT_LT(mean_point_distance(fit(r.model, gray, start).shape, fit(back, gray, start).shape),
            0.05);
}

// A model with a fallback cascade keeps its name and its own box mapping; a start from a box the
// fallback found is placed by that mapping, one from the first cascade's box by the first's.
TEST(AsmModelFile, AFallbackCascadeAndItsMappingSurviveTheFile) {
  const StarSet train_set = make_star_set("stars_fallback", 12, 5);
  TrainResult r = train_patch_model(train_set);
  EXPECT_FALSE(r.model.fallback_box.valid());  // the stars train no detector
  r.model.detector_box.mean_in_box = mien::test::ellipse(kPoints, 0.0, 0.0, 0.3, 0.35);
  r.model.detector_box.n_samples = 7;
  r.model.fallback_box.mean_in_box = mien::test::ellipse(kPoints, 0.05, -0.1, 0.4, 0.45);
  r.model.fallback_box.n_samples = 5;
  r.model.fallback_box.rms_error = 0.125;
  r.model.detector.fallback_cascade = "haarcascade_frontalface_default.xml";
  r.model.detector.min_size_px = 64;
  r.model.detector.small_min_size_px = 30;
  const std::string path = train_set.dir + "/model.yml";
  save_model(path, r.model);
  const AsmModel back = load_model(path);
  EXPECT_EQ(back.detector.fallback_cascade, "haarcascade_frontalface_default.xml");
  EXPECT_EQ(back.detector.min_size_px, 64);
  EXPECT_EQ(back.detector.small_min_size_px, 30);
  EXPECT_EQ(back.fallback_box.n_samples, 5);
  EXPECT_EQ(back.fallback_box.rms_error, 0.125);
  EXPECT_EQ(back.fallback_box.mean_in_box.points(), r.model.fallback_box.mean_in_box.points());
  FaceBox box(cv::Rect2d(100, 50, 200, 200));
  const Shape first = initial_shape(back, box, BoxSource::kDetector);
  box.from_fallback = true;
  const Shape second = initial_shape(back, box, BoxSource::kDetector);
  EXPECT_EQ(first.points(), place_in_box(back.detector_box, box).points());
  EXPECT_EQ(second.points(), place_in_box(back.fallback_box, box).points());
  EXPECT_GT(mean_point_distance(first, second), 10.0);
  // Without a fallback mapping (a model from before it) the first cascade's is used.
  TrainResult before = train_patch_model(train_set);
  before.model.detector.small_min_size_px = 0;  // not written, as in a file from before it
  save_model(path, before.model);
  AsmModel old = load_model(path);
  EXPECT_TRUE(old.detector.fallback_cascade.empty());
  EXPECT_EQ(old.detector.small_min_size_px, 0);  // nor a last pass for small faces
  EXPECT_FALSE(old.fallback_box.valid());
  old.detector_box = back.detector_box;
  EXPECT_EQ(initial_shape(old, box, BoxSource::kDetector).points(), first.points());
}

TEST(AsmModelFile, CorruptForeignNewerAndTruncatedFilesFailClearly) {
  const StarSet train_set = make_star_set("stars_bad", 10, 4);
  const TrainResult r = train_patch_model(train_set);
  const std::string good = train_set.dir + "/model.yml";
  save_model(good, r.model);
  std::ifstream in(good);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto expect = [&](const std::string& content, const std::string& needle) {
    const std::string path = train_set.dir + "/bad.yml";
    std::ofstream(path) << content;
    try {
      load_model(path);
      ADD_FAILURE() << "accepted a file that should fail with '" << needle << "'";
    } catch (const mien::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect(text.substr(0, text.size() / 2), "");  // truncated
  std::string foreign = text;
  foreign.replace(foreign.find("mien.asm_model"), 14, "mien.fap_table");
  expect(foreign, "expected 'mien.asm_model'");
  std::string newer = text;
  newer.replace(newer.find("format_version: 1"), 17, "format_version: 7");
  expect(newer, "format_version 7");
  std::string missing = text;
  missing.replace(missing.find("total_variance"), 14, "total_varianze");
  expect(missing, "shape_model.total_variance");
  expect("%YAML:1.0\n---\nhello: 1\n", "no 'format' key");
  expect("\x89PNG not yaml at all {{{", "");
  EXPECT_THROW(load_model(train_set.dir + "/absent.yml"), mien::IoError);
}

TEST(Train, SkipsAndReportsBadSamples) {
  StarSet set = make_star_set("stars_skip", 6, 5);
  std::ofstream(set.dir + "/star0.pts") << "1 2\n";  // wrong point count
  std::ofstream(set.dir + "/star1.png") << "not an image";
  std::filesystem::remove(set.dir + "/star2.pts");
  const TrainResult r =
      train(set.entries, mien::test::ring_scheme(kPoints), star_options(DescriptorKind::kPatch));
  EXPECT_EQ(r.report.n_used, 3);
  ASSERT_EQ(r.report.skipped.size(), 3u);
  EXPECT_NE(r.report.skipped[0].reason.find("expected 12"), std::string::npos)
      << r.report.skipped[0].reason;
  EXPECT_NE(r.report.skipped[1].reason.find("not a readable image"), std::string::npos)
      << r.report.skipped[1].reason;
  EXPECT_NE(r.report.skipped[2].reason.find("no landmarks"), std::string::npos)
      << r.report.skipped[2].reason;
}

TEST(Train, ThreadCountDoesNotChangeTheModel) {
  const StarSet set = make_star_set("stars_threads", 12, 6);
  TrainOptions one = star_options(DescriptorKind::kNormal), two = one;
  one.threads = 1;
  two.threads = 2;
  const AsmModel a = train(set.entries, mien::test::ring_scheme(kPoints), one).model;
  const AsmModel b = train(set.entries, mien::test::ring_scheme(kPoints), two).model;
  EXPECT_EQ((a.shape_model.modes - b.shape_model.modes).norm(), 0.0);
  EXPECT_EQ((a.profiles.models[0][3].mean - b.profiles.models[0][3].mean).norm(), 0.0);
}
