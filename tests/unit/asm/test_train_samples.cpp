// Training in two halves: collecting samples from files, training from samples in memory.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"
#include "mien/shape/similarity.hpp"
#include "mien/shape/train.hpp"
#include "stars.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

TEST(TrainSamples, TwoHalvesGiveTheModelOfOneCall) {
  const auto set = mien::test::make_star_set("samples_halves", 10, 11);
  const Scheme scheme = mien::test::ring_scheme(mien::test::kStarPoints);
  const TrainOptions o = mien::test::star_options(DescriptorKind::kPatch);
  const TrainingSamples samples = collect_samples(set.entries, scheme, o);
  EXPECT_EQ(samples.n_listed, 10);
  EXPECT_EQ(samples.used.size(), 10u);
  const AsmModel a = train_from_samples(samples, scheme, o).model;
  const AsmModel b = train(set.entries, scheme, o).model;
  EXPECT_EQ((a.shape_model.modes - b.shape_model.modes).norm(), 0.0);
  EXPECT_EQ((a.profiles.models[1][5].mean - b.profiles.models[1][5].mean).norm(), 0.0);
  EXPECT_EQ(a.info.provenance.digest, b.info.provenance.digest);
}

TEST(TrainSamples, MirroringDoublesTheCopiesAndInMemorySamplesTrain) {
  const auto set = mien::test::make_star_set("samples_mirror", 4, 12);
  const Scheme scheme = mien::test::ring_scheme(mien::test::kStarPoints);
  TrainOptions o = mien::test::star_options(DescriptorKind::kHog);
  o.mirror = true;
  TrainingSamples samples = collect_samples(set.entries, scheme, o);
  ASSERT_EQ(samples.used.size(), 4u);
  EXPECT_EQ(samples.used[0].shapes_for_model.size(), 2u);
  EXPECT_EQ(samples.profiles.count, 8);  // 4 images and their flips
  EXPECT_EQ(samples.profiles.levels, o.profile.levels);
  EXPECT_EQ(samples.used_at, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_NO_THROW(train_from_samples(samples, scheme, o));
  // Statistics that do not match the shapes are refused, not trained on.
  samples.used.resize(1);
  EXPECT_THROW(train_from_samples(samples, scheme, o), mien::InvalidArgument);
  samples.used.clear();
  EXPECT_THROW(train_from_samples(samples, scheme, o), mien::InvalidArgument);
}

TEST(TrainSamples, TheSumsDoNotDependOnTheNumberOfThreads) {
  const auto set = mien::test::make_star_set("samples_threads", 9, 13);
  const Scheme scheme = mien::test::ring_scheme(mien::test::kStarPoints);
  TrainOptions o = mien::test::star_options(DescriptorKind::kNormal);
  o.threads = 1;
  const TrainingSamples one = collect_samples(set.entries, scheme, o);
  o.threads = 3;
  const TrainingSamples three = collect_samples(set.entries, scheme, o);
  EXPECT_TRUE(one.profiles == three.profiles);
  EXPECT_EQ(one.profiles.count, 9);
}

TEST(TrainSamples, MirrorShapeRenumbersThroughTheScheme) {
  const Scheme scheme = mien::test::ring_scheme(mien::test::kStarPoints);
  const Shape s = mien::test::star(100, 100, 50, 1.0, 0.1);
  const Shape m = mirror_shape(s, scheme, 200);
  for (int i = 0; i < s.size(); ++i) {
    EXPECT_DOUBLE_EQ(m.x(scheme.mirror[i]), 199 - s.x(i));
    EXPECT_DOUBLE_EQ(m.y(scheme.mirror[i]), s.y(i));
  }
}

// The affine copy moves the pixels and the landmarks alike: a bright dot drawn at every point of
// a star comes out at the copy's point (the brightest pixel within 2 px of it lies within 1 px),
// the map is more than a similarity, and the same seed gives the same copy.
TEST(TrainSamples, AnAffineCopyMovesThePixelsWithTheLandmarks) {
  const Shape s = mien::test::star(100, 90, 50, 1.0, 0.1);
  cv::Mat gray(200, 200, CV_8U, cv::Scalar(20));
  for (int i = 0; i < s.size(); ++i)
    cv::circle(gray, cv::Point(int(std::lround(s.x(i))), int(std::lround(s.y(i)))), 1,
               cv::Scalar(255), cv::FILLED);
  const AffineCopy c = affine_copy(gray, s, 0.15, 7);
  ASSERT_EQ(c.truth.size(), s.size());
  for (int i = 0; i < s.size(); ++i) {
    const cv::Rect near(int(c.truth.x(i)) - 2, int(c.truth.y(i)) - 2, 5, 5);
    ASSERT_TRUE((cv::Rect(0, 0, c.gray.cols, c.gray.rows) & near) == near) << i;
    cv::Point peak;
    cv::minMaxLoc(c.gray(near), nullptr, nullptr, nullptr, &peak);
    EXPECT_LE(cv::norm(cv::Point2d(near.x + peak.x, near.y + peak.y) -
                       cv::Point2d(c.truth.x(i), c.truth.y(i))),
              1.5)
        << i;
  }
  // Not a similarity: the best similarity from the star to its copy leaves a residual.
  const Similarity fit = align_similarity(s, c.truth);
  EXPECT_GT(mean_point_distance(fit.apply(s), c.truth), 0.5);
  const AffineCopy again = affine_copy(gray, s, 0.15, 7);
  EXPECT_EQ(mean_point_distance(again.truth, c.truth), 0.0);
  EXPECT_EQ(cv::norm(again.gray, c.gray, cv::NORM_INF), 0.0);
}

}  // namespace
