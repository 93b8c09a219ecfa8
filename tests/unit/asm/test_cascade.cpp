// The supervised descent cascade on drawn stars with known answers: it brings perturbed starts
// closer to the corners, its model file reads back, and the search methods need what they use.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "mien/core/error.hpp"
#include "mien/shape/fit.hpp"
#include "mien/shape/train.hpp"
#include "shipped.hpp"
#include "stars.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

TrainOptions cascade_options() {
  TrainOptions o = mien::test::star_options(DescriptorKind::kHog);
  o.cascade.stages = 3;
  o.cascade.face_rms_px = 30;  // as the profiles (stars of about 40 px radius)
  o.cascade.cell_px = {6, 4, 3};
  o.cascade.starts = 5;
  return o;
}

// A start 10% too large, turned by 0.08 rad and shifted by (6, -5) px.
Shape perturbed(const Shape& truth) {
  return mien::test::moved_about_centroid(truth, 1.1, 0.08, 6, -5);
}

class CascadeOnStars : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto set = mien::test::make_star_set("cascade_train", 24, 31);
    model_ = new AsmModel(
        train(set.entries, mien::test::ring_scheme(mien::test::kStarPoints), cascade_options())
            .model);
  }
  static void TearDownTestSuite() { delete model_; }
  static AsmModel* model_;
};
AsmModel* CascadeOnStars::model_ = nullptr;

TEST_F(CascadeOnStars, BringsPerturbedStartsCloserOnUnseenStars) {
  ASSERT_EQ(model_->cascade.stages.size(), 3u);
  const auto test = mien::test::make_star_set("cascade_test", 8, 32);
  double before = 0, after = 0;
  for (size_t i = 0; i < test.entries.size(); ++i) {
    const cv::Mat gray = cv::imread(test.entries[i].image, cv::IMREAD_GRAYSCALE);
    const Shape start = perturbed(test.truths[i]);
    before += mean_point_distance(start, test.truths[i]);
    after += mean_point_distance(run_cascade(*model_, gray, start), test.truths[i]);
  }
  // The starts are about 9 px off on stars of about 40 px radius.
  EXPECT_GT(before / 8, 6.0);
  EXPECT_LT(after / 8, 0.2 * before / 8) << "before " << before / 8 << " after " << after / 8;
}

TEST_F(CascadeOnStars, TheModelFileKeepsTheCascade) {
  const std::string path = mien::test::temp_dir("cascade_io") + "/model.yml";
  save_model(path, *model_);
  const AsmModel back = load_model(path);
  ASSERT_EQ(back.cascade.stages.size(), model_->cascade.stages.size());
  EXPECT_EQ(back.cascade.stages[1].cell, 4);
  // Stored as float: the maps read back exactly.
  EXPECT_EQ(back.cascade.stages[2].map, model_->cascade.stages[2].map);
  EXPECT_EQ(back.cascade.basis, model_->cascade.basis);
}

TEST_F(CascadeOnStars, SearchMethodsUseWhatTheModelHas) {
  const auto test = mien::test::make_star_set("cascade_methods", 1, 33);
  const cv::Mat gray = cv::imread(test.entries[0].image, cv::IMREAD_GRAYSCALE);
  const Shape start = perturbed(test.truths[0]);
  FitOptions o;
  for (SearchMethod m :
       {SearchMethod::kAuto, SearchMethod::kProfile, SearchMethod::kCascade, SearchMethod::kBoth}) {
    o.search = m;
    EXPECT_LT(mean_point_distance(fit(*model_, gray, start, o).shape, test.truths[0]), 3.0)
        << to_string(m);
  }
  AsmModel without = *model_;
  without.cascade = Cascade();
  o.search = SearchMethod::kCascade;
  EXPECT_THROW(fit(without, gray, start, o), mien::InvalidArgument);
  o.search = SearchMethod::kAuto;  // the profile search
  EXPECT_NO_THROW(fit(without, gray, start, o));
}

TEST(Cascade, OptionsOutOfRangeAreRefused) {
  CascadeOptions o;
  o.stages = 11;
  EXPECT_THROW(o.validate(), mien::InvalidArgument);
  o = CascadeOptions();
  o.cell_px = {1};
  EXPECT_THROW(o.validate(), mien::InvalidArgument);
  o = CascadeOptions();
  o.regularisation = 0;
  EXPECT_THROW(o.validate(), mien::InvalidArgument);
  o = CascadeOptions();
  o.affine_copies = 11;
  EXPECT_THROW(o.validate(), mien::InvalidArgument);
  o = CascadeOptions();
  o.affine_jitter = 0.5;
  EXPECT_THROW(o.validate(), mien::InvalidArgument);
}

}  // namespace

namespace {

// The cascade's features from the frame's pixels (only where the cells lie) equal the ones read
// off the whole frame's HOG cells, for points inside, at the border of and outside the frame.
TEST(Cascade, FeaturesFromTheFrameEqualThoseOfTheWholeFramesCells) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> grey(0.f, 255.f);
  cv::Mat frame(180, 150, CV_32F);
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x) frame.at<float>(y, x) = grey(random);
  cv::GaussianBlur(frame, frame, cv::Size(), 2.0);
  cv::circle(frame, {70, 90}, 40, cv::Scalar(250), 3);
  Shape working(9);
  const double xs[] = {70, 20.4, 1, 149, 75.6, -3, 160, 0.5, 1e9};
  const double ys[] = {90, 33.3, 1, 179, 5.5, 50, 190, 179.4, 0};
  for (int i = 0; i < 9; ++i) working.set(i, xs[i], ys[i]);
  for (int grid : {2, 3, 4}) {
    for (int cell : {3, 8, 16}) {
      Eigen::VectorXf whole, from_frame;
      cascade_features(descriptor(DescriptorKind::kHog).prepare(frame, 2 * cell), working, whole,
                       grid);
      frame_cascade_features(frame, cell, grid, working, from_frame);
      ASSERT_EQ(whole.size(), 9 * cascade_point_features(grid));
      ASSERT_EQ(whole.size(), from_frame.size());
      EXPECT_LT((whole - from_frame).cwiseAbs().maxCoeff(), 1e-6f)
          << grid << " x " << grid << " cells of " << cell;
      EXPECT_GT(from_frame.cwiseAbs().maxCoeff(), 0.1f);  // not all empty
      // The point far outside reads only empty cells.
      EXPECT_EQ(from_frame.tail(cascade_point_features(grid)).cwiseAbs().maxCoeff(), 0.f);
    }
  }
}

}  // namespace

namespace {

// A frame rendered only on the cell spans gives the same features, to the bit, as the whole
// frame: the spans hold every pixel the cells and their gradients read.
TEST(Cascade, FeaturesFromTheCellSpansEqualTheWholeFrames) {
  const cv::Mat gray = mien::test::sample_photo("london_010_neutral.jpg", cv::IMREAD_GRAYSCALE);
  const Shape mean = mien::test::shipped_model().shape_model.mean_shape();
  const Shape face = Similarity::from_scale_rotation(0.18 * gray.cols / mean.rms_radius(), 0.05,
                                                     0.5 * gray.cols, 0.55 * gray.rows)
                         .apply(mean);
  for (int grid : {2, 4}) {
    for (int cell : {8, 16}) {
      WorkingFrame whole = place_working_frame(gray, face, 80.0, 0.05, 0.35, grid * cell / 2 + 2);
      WorkingFrame spanned = whole;
      render_working_frame(gray, whole);
      const Shape working = whole.to_working(face);
      const std::vector<PixelSpan> spans = cascade_cell_spans(working, cell, grid, whole.size);
      render_working_frame(gray, spanned, &spans);
      Eigen::VectorXf from_whole, from_spans;
      frame_cascade_features(whole.image, cell, grid, working, from_whole);
      frame_cascade_features(spanned.image, cell, grid, working, from_spans);
      ASSERT_EQ(from_whole.size(), from_spans.size());
      EXPECT_EQ((from_whole - from_spans).cwiseAbs().maxCoeff(), 0.f) << grid << " x " << cell;
      // ... and the spans leave out a part of the frame.
      size_t covered = 0;
      for (const PixelSpan& s : spans) covered += size_t(s.end - s.begin);
      EXPECT_LT(covered, 0.9 * whole.image.total()) << grid << " x " << cell;
    }
  }
}

}  // namespace

namespace {

// Test-time mirroring is symmetric: the averaged fit of the mirror image is the mirror of the
// averaged fit of the image (each is the mean of the same two cascade runs).
TEST(Cascade, MirrorAverageOfTheMirrorImageIsTheMirror) {
  const AsmModel& model = mien::test::shipped_model();
  const cv::Mat gray = mien::test::sample_photo("london_010_neutral.jpg", cv::IMREAD_GRAYSCALE);
  const Shape mean = model.shape_model.mean_shape();
  const double scale = 0.18 * gray.cols / mean.rms_radius();
  const Shape start =
      Similarity::from_scale_rotation(scale, 0.03, 0.52 * gray.cols, 0.55 * gray.rows).apply(mean);
  FitOptions o;
  o.search = SearchMethod::kCascade;
  const Shape plain = fit(model, gray, start, o).shape;
  o.mirror_average = true;
  const Shape averaged = fit(model, gray, start, o).shape;
  cv::Mat flipped;
  cv::flip(gray, flipped, 1);
  const Shape other =
      mirror_shape(fit(model, flipped, mirror_shape(start, model.scheme, gray.cols), o).shape,
                   model.scheme, gray.cols);
  EXPECT_LT((averaged.as_vector() - other.as_vector()).cwiseAbs().maxCoeff(), 1e-6 * gray.cols);
  // And it is not the plain fit: the learned maps are not symmetric.
  EXPECT_GT((averaged.as_vector() - plain.as_vector()).cwiseAbs().maxCoeff(), 0.01);
}

// A model's stages keep their grids; a model file from before grids (no `grid` key) reads as
// the 2 x 2 cells it was trained with.
TEST(Cascade, StagesKeepTheirGridsAndOldFilesReadAsTwoByTwo) {
  TrainOptions o = cascade_options();
  o.cascade.grid = {2, 3};
  const auto set = mien::test::make_star_set("cascade_grid", 12, 34);
  const AsmModel model =
      train(set.entries, mien::test::ring_scheme(mien::test::kStarPoints), o).model;
  ASSERT_EQ(model.cascade.stages.size(), 3u);
  EXPECT_EQ(model.cascade.stages[0].grid, 2);
  EXPECT_EQ(model.cascade.stages[1].grid, 3);
  EXPECT_EQ(model.cascade.stages[2].grid, 3);  // the last repeats
  EXPECT_EQ(model.cascade.stages[2].map.rows(),
            mien::test::kStarPoints * cascade_point_features(3) + 1);
  const std::string dir = mien::test::temp_dir("cascade_grid_io");
  save_model(dir + "/model.yml", model);
  const AsmModel back = load_model(dir + "/model.yml");
  EXPECT_EQ(back.cascade.stages[1].grid, 3);
  EXPECT_EQ(back.cascade.stages[1].map, model.cascade.stages[1].map);

  AsmModel two = model;
  two.cascade.stages.resize(1);  // the 2 x 2 stage alone
  save_model(dir + "/two.yml", two);
  std::ifstream in(dir + "/two.yml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const size_t key = yaml.find("grid: 2");
  ASSERT_NE(key, std::string::npos);
  const size_t line = yaml.rfind('\n', key) + 1;  // the whole line, its indentation too
  yaml.erase(line, yaml.find('\n', key) - line + 1);
  ASSERT_EQ(yaml.find("grid:"), std::string::npos);
  std::ofstream(dir + "/old.yml") << yaml;
  const AsmModel old = load_model(dir + "/old.yml");
  EXPECT_EQ(old.cascade.stages[0].grid, 2);
  EXPECT_EQ(old.cascade.stages[0].map, model.cascade.stages[0].map);
}

// Affine copies of the training faces change what the stages learn, are stored with the model,
// and a model trained without them writes no such keys (its file as before).
TEST(Cascade, AffineCopiesAreLearnedFromAndStoredWithTheModel) {
  const auto set = mien::test::make_star_set("cascade_affine", 12, 35);
  const Scheme scheme = mien::test::ring_scheme(mien::test::kStarPoints);
  TrainOptions o = cascade_options();
  const AsmModel plain = train(set.entries, scheme, o).model;
  o.cascade.affine_copies = 1;
  o.cascade.affine_jitter = 0.1;
  const AsmModel copied = train(set.entries, scheme, o).model;
  EXPECT_GT((copied.cascade.stages[0].map - plain.cascade.stages[0].map).norm(), 0.0);
  const std::string dir = mien::test::temp_dir("cascade_affine_io");
  save_model(dir + "/copied.yml", copied);
  save_model(dir + "/plain.yml", plain);
  const AsmModel back = load_model(dir + "/copied.yml");
  EXPECT_EQ(back.cascade.options.affine_copies, 1);
  EXPECT_DOUBLE_EQ(back.cascade.options.affine_jitter, 0.1);
  std::stringstream text;
  text << std::ifstream(dir + "/plain.yml").rdbuf();
  EXPECT_EQ(text.str().find("affine_"), std::string::npos);
  EXPECT_EQ(load_model(dir + "/plain.yml").cascade.options.affine_copies, 0);
}

}  // namespace

namespace {

// A start 1.4 times the face's size leaves the cascade at the wrong size (the jaw on the neck);
// also fitting from it scaled by 0.7 finds the face the well-sized start finds, and is kept for
// its lower profile cost.
TEST(Fit, StartScalesRescueAStartOfTheWrongSize) {
  const AsmModel& model = mien::test::shipped_model();
  const cv::Mat gray = mien::test::sample_photo("london_010_neutral.jpg", cv::IMREAD_GRAYSCALE);
  FitOptions o;
  o.search = SearchMethod::kCascade;
  o.cascade_restarts = 0;  // they rescue part of it too (below)
  const Shape mean = model.shape_model.mean_shape();
  auto placed = [&](double size) {
    return Similarity::from_scale_rotation(size * 0.18 * gray.cols / mean.rms_radius(), 0.0,
                                           0.5 * gray.cols, 0.55 * gray.rows)
        .apply(mean);
  };
  // The costs judge each fit's shape before the cascade's local stages (judged_shape()).
  const FitResult good_fit = fit(model, gray, placed(0.7), o);  // checked by eye on the photo
  const FitResult plain_fit = fit(model, gray, placed(1.0), o);
  const Shape &good = good_fit.shape, &plain = plain_fit.shape;
  o.start_scales = {0.7};
  const FitResult rescued_fit = fit(model, gray, placed(1.0), o);
  const Shape& rescued = rescued_fit.shape;
  EXPECT_GT(mean_point_distance(plain, good), 5.0);
  EXPECT_LT(mean_point_distance(rescued, good), 0.5 * mean_point_distance(plain, good));
  EXPECT_LE(profile_cost(model, gray, rescued_fit.judged_shape()),
            profile_cost(model, gray, plain_fit.judged_shape()));
  o.start_scales = {5.0};
  EXPECT_THROW(fit(model, gray, placed(1.0), o), mien::InvalidArgument);
  // Tried only above a profile cost: the wrong-sized start's first fit costs more than the good
  // one's, so a threshold between the two rescues it and one above both keeps the first fit.
  o.start_scales = {0.7};
  const double good_cost = profile_cost(model, gray, good_fit.judged_shape());
  const double plain_cost = profile_cost(model, gray, plain_fit.judged_shape());
  ASSERT_LT(good_cost, plain_cost);
  o.start_scales_above = 0.5 * (good_cost + plain_cost);
  const FitResult between = fit(model, gray, placed(1.0), o);
  EXPECT_LT(mean_point_distance(between.shape, good), 0.5 * mean_point_distance(plain, good));
  EXPECT_EQ(between.profile_cost, profile_cost(model, gray, between));
  o.start_scales_above = 2 * plain_cost;
  const FitResult above = fit(model, gray, placed(1.0), o);
  EXPECT_EQ(mean_point_distance(above.shape, plain), 0.0);
  // The fit's cost is sampled from its reduced photo: near the photo's (TheCostFromTheFitsSource).
  EXPECT_NEAR(above.profile_cost, plain_cost, 0.02 * plain_cost);
  EXPECT_TRUE(std::isnan(fit(model, gray, placed(1.0), FitOptions{}).profile_cost));
  o.start_scales_above = 0;
  o.start_scales_above = -1;
  EXPECT_THROW(fit(model, gray, placed(1.0), o), mien::InvalidArgument);
}

}  // namespace

namespace {

// Restarts: each run of the cascade starts from the mean face at the pose the last run found, so
// a start of the wrong size (the one above) comes back to the fit of a well-sized start.
TEST(Fit, CascadeRestartsBringAStartOfTheWrongSizeBack) {
  const AsmModel& model = mien::test::shipped_model();
  const cv::Mat gray = mien::test::sample_photo("london_010_neutral.jpg", cv::IMREAD_GRAYSCALE);
  const Shape mean = model.shape_model.mean_shape();
  auto placed = [&](double size) {
    return Similarity::from_scale_rotation(size * 0.18 * gray.cols / mean.rms_radius(), 0.0,
                                           0.5 * gray.cols, 0.55 * gray.rows)
        .apply(mean);
  };
  FitOptions o;
  o.search = SearchMethod::kCascade;
  o.cascade_restarts = 0;
  const Shape good = fit(model, gray, placed(0.7), o).shape;  // as in the test above
  const Shape once = fit(model, gray, placed(1.0), o).shape;
  EXPECT_EQ(mean_point_distance(once, run_cascade(model, gray, placed(1.0))), 0.0);
  o.cascade_restarts = 2;
  const Shape restarted = fit(model, gray, placed(1.0), o).shape;
  EXPECT_GT(mean_point_distance(once, good), 0.1 * good.rms_radius());
  EXPECT_LT(mean_point_distance(restarted, good), 0.1 * mean_point_distance(once, good))
      << "once " << mean_point_distance(once, good) << " px from the good fit";
  // A well-sized start stays where it was, within 3% of the face's RMS radius (its restarts
  // start from the mean face, not from its points).
  EXPECT_LT(mean_point_distance(fit(model, gray, placed(0.7), o).shape, good),
            0.03 * good.rms_radius());
  o.cascade_restarts = 11;
  EXPECT_THROW(fit(model, gray, placed(1.0), o), mien::InvalidArgument);
}

}  // namespace
