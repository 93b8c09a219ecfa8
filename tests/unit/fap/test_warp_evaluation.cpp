// Warp evaluation with a known answer: every subject's real expression is its neutral photo
// warped by the same displacement, so a table learned from the set must reproduce it.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/fap/fap_learn.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/fap/warp_evaluation.hpp"
#include "synthetic.hpp"

using namespace mien::fap;
using mien::shape::Shape;

namespace {

const mien::shape::Scheme& scheme() {
  static const mien::shape::Scheme s = mien::shape::find_scheme("ibug68");
  return s;
}

cv::Mat textured_photo(unsigned seed) {
  cv::Mat noise(400, 400, CV_8UC3);
  cv::theRNG().state = seed;
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.5);
  return noise;
}

// The smile: mouth corners out and up by 4 px, the lower lip down by 2.
Shape smiling(const Shape& n) {
  Shape e = n;
  e.set(48, n.x(48) - 4, n.y(48) - 4);
  e.set(54, n.x(54) + 4, n.y(54) - 4);
  for (int k : {56, 57, 58}) e.set(k, n.x(k), n.y(k) + 2);
  return e;
}

struct Set {
  std::vector<LabelledShape> shapes;
  std::vector<std::string> images;
};

// One eye closing: its upper lid down by 3 px (of the 10 px opening).
Shape winking(const Shape& n) {
  Shape e = n;
  for (int k : {43, 44}) e.set(k, n.x(k), n.y(k) + 3);
  return e;
}

Set known_set(Shape (*expressed)(const Shape&) = smiling) {
  Set set;
  const std::string dir = mien::test::temp_dir("warp_eval");
  for (int s = 0; s < 3; ++s) {
    const Shape n = mien::test::face68(195 + 5 * s, 200 - 3 * s);
    const cv::Mat neutral = textured_photo(10 + s);
    const cv::Mat real = synthesise_expression(neutral, scheme(), n, expressed(n)).image;
    const std::string subject = "s" + std::to_string(s);
    cv::imwrite(dir + "/" + subject + "_n.png", neutral);
    cv::imwrite(dir + "/" + subject + "_h.png", real);
    set.shapes.push_back({subject, "neutral", n});
    set.shapes.push_back({subject, "happy", expressed(n)});
    set.images.push_back(dir + "/" + subject + "_n.png");
    set.images.push_back(dir + "/" + subject + "_h.png");
  }
  return set;
}

TEST(WarpEvaluation, ATableOfTheSetsOwnMoveReproducesTheRealPhoto) {
  const Set set = known_set();
  const FapTable table = learn_fap_table(scheme(), set.shapes);
  const auto scored = evaluate_warps(scheme(), set.shapes, set.images, &table, {});
  ASSERT_EQ(scored.size(), 3u);
  for (const auto& s : scored) {
    EXPECT_TRUE(s.error.empty()) << s.error;
    EXPECT_LT(s.c.error.at("all"), 1e-6);
    // Five mouth points moved 2-5.7 px of the mouth's 20, eye corners 88 px apart: 0.0098.
    EXPECT_NEAR(s.c.baseline.at("mouth"), (2 * std::sqrt(32.0) + 3 * 2.0) / 20 / 88, 1e-9);
    EXPECT_GT(s.image.ssim, 0.99);
    EXPECT_GT(s.image.ssim, s.image.ssim_baseline + 0.002);
    EXPECT_GT(s.image.psnr, s.image.psnr_baseline + 5);
    EXPECT_EQ(s.image.folded, 0);
    EXPECT_FALSE(s.image.synthesised.empty());
  }
  const auto summary = summarise_warps(scored, {"mouth", "all"});
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_EQ(summary[0].expression, "happy");
  EXPECT_EQ(summary[0].cases, 3);
  EXPECT_EQ(summary[0].scored, 3);
  EXPECT_NEAR(summary[0].ssim,
              (scored[0].image.ssim + scored[1].image.ssim + scored[2].image.ssim) / 3, 1e-12);
}

// The eyes' figure sees what the lower face's cannot: an eye that closes. With the set's own move
// the synthesised eyes are the real ones; the neutral photo's differ from them.
TEST(WarpEvaluation, TheEyesFigureSeesAnEyeThatCloses) {
  const Set set = known_set(winking);
  const FapTable table = learn_fap_table(scheme(), set.shapes);
  const auto scored = evaluate_warps(scheme(), set.shapes, set.images, &table, {});
  ASSERT_EQ(scored.size(), 3u);
  for (const auto& s : scored) {
    EXPECT_GT(s.image.eyes_mad_baseline, 0.01);
    EXPECT_LT(s.image.eyes_mad, 0.2 * s.image.eyes_mad_baseline);
    EXPECT_LT(s.image.lower_mad_baseline, 0.2 * s.image.eyes_mad_baseline);  // the mouth is still
    // Each eye alone: only the photo's right eye (the scheme's left_eye, [1]) closed.
    EXPECT_GT(s.image.eye_mad_baseline[1], 0.01);
    EXPECT_LT(s.image.eye_mad[1], 0.2 * s.image.eye_mad_baseline[1]);
    EXPECT_LT(s.image.eye_mad_baseline[0], 0.2 * s.image.eye_mad_baseline[1]);
  }
  const auto summary = summarise_warps(scored, {"eyes"});
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_LT(summary[0].eyes_mad, 0.2 * summary[0].eyes_mad_baseline);
  EXPECT_NEAR(summary[0].eye_mad_baseline[1],
              (scored[0].image.eye_mad_baseline[1] + scored[1].image.eye_mad_baseline[1] +
               scored[2].image.eye_mad_baseline[1]) /
                  3,
              1e-12);
  EXPECT_LT(summary[0].eye_mad_baseline[0], 0.2 * summary[0].eye_mad_baseline[1]);
  EXPECT_LE(summary[0].eyes_mad_ratio_ci.low, summary[0].eyes_mad_ratio_ci.high);
}

TEST(WarpEvaluation, LeaveOneSubjectOutAndMuScaleTheMove) {
  const Set set = known_set();
  WarpEvaluationOptions o;
  o.mu = {{1.0, 1.0}, {0.0, 0.0}};
  const auto scored = evaluate_warps(scheme(), set.shapes, set.images, nullptr, o);
  ASSERT_EQ(scored.size(), 6u);
  for (const auto& s : scored) {
    if (s.mu.mu_x == 1.0) {
      EXPECT_LT(s.c.error.at("all"), 1e-6);  // the other two subjects moved the same way
    } else {
      // mu 0 is no change: the error is the baseline.
      EXPECT_NEAR(s.c.error.at("all"), s.c.baseline.at("all"), 1e-9);
    }
  }
  const auto summary = summarise_warps(scored, {"all"});
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].mu.mu_x, 0.0);  // sorted by mu
}

TEST(WarpEvaluation, UnreadablePhotosAreReportedPerCase) {
  Set set = known_set();
  set.images[1] = set.images[1] + ".missing.png";
  const FapTable table = learn_fap_table(scheme(), set.shapes);
  const auto scored = evaluate_warps(scheme(), set.shapes, set.images, &table, {});
  ASSERT_EQ(scored.size(), 3u);
  EXPECT_NE(scored[0].error.find("missing"), std::string::npos);
  EXPECT_TRUE(scored[1].error.empty());
  const auto summary = summarise_warps(scored, {"all"});
  EXPECT_EQ(summary[0].cases, 3);
  EXPECT_EQ(summary[0].scored, 2);
  EXPECT_THROW(evaluate_warps(scheme(), set.shapes, {}, &table, {}), mien::InvalidArgument);
}

// The 95% interval of a ratio of means: computed, reproducible, around the
// estimate, and narrower with more cases of the same spread.
TEST(WarpEvaluation, BootstrapIntervalsOfRatios) {
  std::vector<double> a, b;
  for (int i = 0; i < 20; ++i) {
    a.push_back(0.5 + 0.1 * ((i * 7) % 5));  // ratios between 0.5 and 0.9 of b
    b.push_back(1.0);
  }
  const double estimate = std::accumulate(a.begin(), a.end(), 0.0) / 20.0;
  const Interval i20 = bootstrap_ratio_interval(a, b);
  EXPECT_LT(i20.low, estimate);
  EXPECT_GT(i20.high, estimate);
  EXPECT_GT(i20.low, 0.5);
  EXPECT_LT(i20.high, 0.9);
  const Interval again = bootstrap_ratio_interval(a, b);
  EXPECT_EQ(again.low, i20.low);
  EXPECT_EQ(again.high, i20.high);
  std::vector<double> a4(a), b4(b);
  for (int k = 0; k < 3; ++k)
    a4.insert(a4.end(), a.begin(), a.end()), b4.insert(b4.end(), b.begin(), b.end());
  const Interval i80 = bootstrap_ratio_interval(a4, b4);
  EXPECT_LT(i80.high - i80.low, 0.7 * (i20.high - i20.low));  // about half, by sqrt(4)
  const Interval same = bootstrap_ratio_interval({2.0, 2.0, 2.0}, {4.0, 4.0, 4.0});
  EXPECT_DOUBLE_EQ(same.low, 0.5);
  EXPECT_DOUBLE_EQ(same.high, 0.5);
  const Interval one = bootstrap_ratio_interval({1.0}, {2.0});
  EXPECT_EQ(one.low, 0.0);
  EXPECT_EQ(one.high, 0.0);
  EXPECT_THROW(bootstrap_ratio_interval({1.0}, {}), mien::InvalidArgument);
}

}  // namespace
