// The portrait filter (eq 14) and the long-edge detector on images with known answers.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"
#include "mien/stylize/long_edges.hpp"
#include "mien/stylize/portrait_filter.hpp"

using namespace mien::stylize;

TEST(PortraitFilter, ConstantImageStaysConstant) {
  for (int channels : {1, 3}) {
    const cv::Mat img(60, 80, CV_8UC(channels), cv::Scalar(40, 120, 200));
    for (SolverKind k : {SolverKind::kDct, SolverKind::kPcg}) {
      PortraitOptions o;
      o.solver.kind = k;
      const PortraitResult r = stylize(img, o);
      EXPECT_EQ(r.image.type(), img.type());
      EXPECT_LE(cv::norm(r.image, img, cv::NORM_INF), 1.0) << channels << " " << to_string(k);
    }
  }
}

TEST(PortraitFilter, WithC2OneAndNOneItReturnsTheInput) {
  // An image varying along x only: e^o = 0, so cos^2 = 1 and the targets are u_x itself; a tiny
  // sigma makes n = c2 = 1 wherever there is an edge. Then f = u minimises eq 13 exactly.
  cv::Mat img(48, 64, CV_8UC1);
  for (int x = 0; x < img.cols; ++x) img.col(x).setTo(cv::Scalar(x < 30 ? 40 + 2 * x : 200 - x));
  for (ColourMode mode : {ColourMode::kLuminance, ColourMode::kPerChannel}) {
    PortraitOptions o;
    o.c1 = 0.05;
    o.c2 = 1.0;
    o.sigma = 1e-6;
    o.colour = mode;
    cv::Mat colour;
    cv::cvtColor(img, colour, cv::COLOR_GRAY2BGR);
    EXPECT_LE(cv::norm(stylize(img, o).image, img, cv::NORM_INF), 1.0);
    EXPECT_LE(cv::norm(stylize(colour, o).image, colour, cv::NORM_INF), 1.0) << to_string(mode);
  }
}

TEST(PortraitFilter, FlattensShortTextureAndKeepsLongEdges) {
  // Left half dark, right half light (one long edge), with fine noise texture on top.
  cv::Mat img(120, 160, CV_8UC1);
  img.colRange(0, 80).setTo(70);
  img.colRange(80, 160).setTo(180);
  cv::Mat noise(img.size(), CV_8UC1);
  cv::randu(noise, 0, 24);
  img += noise;
  const PortraitResult r = stylize(img, {});
  auto stddev_of = [](const cv::Mat& m) {
    cv::Scalar mean, sd;
    cv::meanStdDev(m, mean, sd);
    return sd[0];
  };
  const cv::Rect flat(10, 10, 50, 100);
  EXPECT_LT(stddev_of(r.image(flat)), 0.5 * stddev_of(img(flat)));  // texture flattened
  // The edge keeps (exaggerates, c2 = 2) its contrast.
  const double left = cv::mean(r.image(cv::Rect(70, 20, 6, 80)))[0];
  const double right = cv::mean(r.image(cv::Rect(84, 20, 6, 80)))[0];
  EXPECT_GT(right - left, 0.9 * (180 - 70));
}

TEST(LongEdges, StrengthGrowsWithEdgeLength) {
  // Two vertical edges of equal contrast: a long one and a short one.
  cv::Mat u(100, 100, CV_32F, cv::Scalar(0));
  u(cv::Rect(20, 5, 20, 90)).setTo(1.0);  // long edge at x = 20 (90 px)
  u(cv::Rect(70, 45, 20, 5)).setTo(1.0);  // short edge at x = 70 (5 px)
  LongEdgeOptions absolute;  // the short box sits on black, where relative strength is floored
  absolute.relative = false;
  const LongEdges e = detect_long_edges(u, absolute);
  // Across each edge at its middle row.
  double long_max = 0, short_max = 0;
  cv::minMaxLoc(e.strength(cv::Rect(15, 50, 10, 1)), nullptr, &long_max);
  cv::minMaxLoc(e.strength(cv::Rect(65, 47, 10, 1)), nullptr, &short_max);
  EXPECT_GT(long_max, 1.5 * short_max);
  // The orientation across the long edge is horizontal (gradient along x).
  EXPECT_NEAR(e.cos_squared.at<float>(50, 20), 1.0f, 0.01f);
}

TEST(PortraitFilter, OptionsAreChecked) {
  const cv::Mat img(10, 10, CV_8UC1, cv::Scalar(3));
  PortraitOptions o;
  o.c2 = 0.5;
  EXPECT_THROW(stylize(img, o), mien::InvalidArgument);
  o = {};
  o.c1 = -1;
  EXPECT_THROW(stylize(img, o), mien::InvalidArgument);
  o = {};
  o.sigma = 0;
  EXPECT_THROW(stylize(img, o), mien::InvalidArgument);
  EXPECT_THROW(stylize(cv::Mat(10, 10, CV_16UC1), {}), mien::InvalidArgument);
}

namespace {

// A vertical step from 40 to 200 grey levels at x = 80, softened over a few pixels.
cv::Mat soft_step() {
  cv::Mat img(120, 160, CV_8UC1);
  img.colRange(0, 80).setTo(40);
  img.colRange(80, 160).setTo(200);
  cv::GaussianBlur(img, img, cv::Size(), 2.0);
  return img;
}

}  // namespace

// Exaggerated edge gradients integrate to a step larger than the input's: without the guard the
// result overshoots beside the edge (a halo); with it, nothing leaves the input's range by more
// than the guard's 2 grey levels (and 1 of rounding).
TEST(PortraitFilter, AStepEdgeGetsNoHalo) {
  const cv::Mat img = soft_step();
  PortraitOptions guard;
  guard.reference_pixels = 0;  // c1 per pixel as given: the overshoot of a 1 MP picture
  PortraitOptions raw = guard;
  raw.halo_radius = 0;
  double lo = 0, hi = 0;
  cv::minMaxLoc(stylize(img, raw).image, &lo, &hi);
  EXPECT_GT(std::max(40 - lo, hi - 200), 4.0) << "the unguarded filter should overshoot";
  const cv::Mat guarded = stylize(img, guard).image;
  cv::minMaxLoc(guarded, &lo, &hi);
  EXPECT_GE(lo, 40 - 3);
  EXPECT_LE(hi, 200 + 3);
  // The edge is kept steep: the contrast across it is the input's.
  const double left = cv::mean(guarded(cv::Rect(60, 10, 10, 100)))[0];
  const double right = cv::mean(guarded(cv::Rect(90, 10, 10, 100)))[0];
  EXPECT_GT(right - left, 0.95 * (200 - 40));
}

// The tone is the input's: no range stretch moves the mean (it once moved a dark face's sheet by
// 15 grey levels).
TEST(PortraitFilter, TheToneIsKept) {
  cv::Mat img = soft_step();
  cv::Mat noise(img.size(), CV_8UC1);
  cv::randu(noise, 0, 20);
  img += noise;
  for (PortraitStyle style :
       {PortraitStyle::kSoft, PortraitStyle::kPortrait, PortraitStyle::kSketch})
    EXPECT_LE(std::abs(cv::mean(stylize(img, portrait_style(style)).image)[0] - cv::mean(img)[0]),
              1.0)
        << to_string(style);
}

// c1 holds at the reference size: a picture of a quarter of its pixels is filtered with 4 c1.
TEST(PortraitFilter, TheDataWeightScalesWithThePictureSize) {
  const cv::Mat img = soft_step();
  PortraitOptions scaled;
  scaled.reference_pixels = 4.0 * double(img.total());
  PortraitOptions given = scaled;
  given.reference_pixels = 0;
  given.c1 = 4 * scaled.c1;
  EXPECT_EQ(cv::norm(stylize(img, scaled).image, stylize(img, given).image, cv::NORM_INF), 0.0);
}

TEST(PortraitFilter, StylesDifferAndSketchIsGrey) {
  cv::Mat colour;
  cv::cvtColor(soft_step(), colour, cv::COLOR_GRAY2BGR);
  colour.col(5).setTo(cv::Scalar(10, 60, 120));
  const cv::Mat sketch = stylize(colour, portrait_style(PortraitStyle::kSketch)).image;
  std::vector<cv::Mat> bgr;
  cv::split(sketch, bgr);
  EXPECT_EQ(cv::norm(bgr[0], bgr[1], cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(bgr[1], bgr[2], cv::NORM_INF), 0.0);
  EXPECT_EQ(portrait_style(portrait_style_from_string("portrait")).c2, PortraitOptions{}.c2);
  EXPECT_GT(cv::norm(stylize(colour, portrait_style(PortraitStyle::kSoft)).image,
                     stylize(colour, portrait_style(PortraitStyle::kPortrait)).image, cv::NORM_INF),
            2.0);
}

// Weber contrast: an edge from 0.2 to 0.4 counts as much as one from 0.4 to 0.8 (a dark face's
// outlines are not flattened as texture); in absolute units it is half.
TEST(LongEdges, RelativeStrengthSeesContrastRatios) {
  auto peak = [](double a, double b, bool relative) {
    cv::Mat u(64, 64, CV_32F, cv::Scalar(a));
    u.colRange(32, 64).setTo(b);
    LongEdgeOptions o;
    o.relative = relative;
    double most = 0;
    cv::minMaxLoc(detect_long_edges(u, o).strength.row(32), nullptr, &most);
    return most;
  };
  EXPECT_NEAR(peak(0.2, 0.4, true) / peak(0.4, 0.8, true), 1.0, 0.1);
  EXPECT_NEAR(peak(0.2, 0.4, false) / peak(0.4, 0.8, false), 0.5, 0.03);
}

namespace {

// The orientation across an edge as cos^2: 1 for a vertical edge (gradient along x), 0 for a
// horizontal one, 1/2 on the diagonal; the same with and without the relative strength.
TEST(LongEdges, CosSquaredFollowsTheEdgesDirection) {
  cv::Mat vertical(60, 60, CV_32F, cv::Scalar(0.2)), horizontal, diagonal(60, 60, CV_32F);
  vertical.colRange(30, 60).setTo(0.8);
  cv::transpose(vertical, horizontal);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 60; ++x) diagonal.at<float>(y, x) = x + y < 60 ? 0.2f : 0.8f;
  for (const bool relative : {true, false}) {
    LongEdgeOptions o;
    o.relative = relative;
    EXPECT_NEAR(detect_long_edges(vertical, o).cos_squared.at<float>(30, 30), 1.0f, 0.01f);
    EXPECT_NEAR(detect_long_edges(horizontal, o).cos_squared.at<float>(30, 30), 0.0f, 0.01f);
    EXPECT_NEAR(detect_long_edges(diagonal, o).cos_squared.at<float>(30, 30), 0.5f, 0.02f);
  }
}

// OpenCV's own threads (its blurs, resizes and transforms split rows among them) do not change a
// portrait: one thread and four give the same bytes.
TEST(PortraitFilter, OneThreadAndFourGiveTheSamePortrait) {
  cv::Mat photo(300, 400, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(photo, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(photo, photo, cv::Size(), 3.0);
  cv::circle(photo, {200, 150}, 90, cv::Scalar(230, 200, 180), -1);
  const int before = cv::getNumThreads();
  cv::setNumThreads(1);
  const cv::Mat one = stylize(photo).image;
  cv::setNumThreads(4);
  const cv::Mat four = stylize(photo).image;
  cv::setNumThreads(before);
  EXPECT_EQ(cv::norm(one, four, cv::NORM_INF), 0.0);
}

}  // namespace
