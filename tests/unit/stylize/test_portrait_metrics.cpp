// The portrait figures (portrait_metrics.hpp) on images whose answers are known.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "mien/core/error.hpp"
#include "mien/stylize/portrait_metrics.hpp"

using namespace mien::stylize;

namespace {

// A vertical step (60 | 180) with a fine checker texture of +-6 grey levels on both sides.
cv::Mat step_with_texture() {
  cv::Mat img(80, 80, CV_8U);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      img.at<uchar>(y, x) = uchar((x < 40 ? 60 : 180) + (((x + y) & 1) ? 6 : -6));
  return img;
}

}  // namespace

TEST(PortraitMetrics, AnUnchangedImageKeepsEverything) {
  const cv::Mat img = step_with_texture();
  const PortraitMetrics m = measure_portrait(img, img);
  EXPECT_DOUBLE_EQ(m.tone_shift, 0.0);
  EXPECT_NEAR(m.flat_texture, 1.0, 1e-9);
  EXPECT_NEAR(m.edge_contrast, 1.0, 1e-9);
  EXPECT_EQ(m.halo_fraction, 0.0);
  EXPECT_EQ(m.halo_max, 0.0);
}

TEST(PortraitMetrics, ABrighterCopyShiftsTheToneAndIsAHaloWhereItLeavesTheRange) {
  const cv::Mat img = step_with_texture();
  const cv::Mat brighter = img + cv::Scalar(10);
  const PortraitMetrics m = measure_portrait(img, brighter);
  EXPECT_NEAR(m.tone_shift, 10.0, 1e-9);
  EXPECT_NEAR(m.flat_texture, 1.0, 1e-5);  // the texture moved with it (float blur rounding)
  // The checker's dark cells rise within their 9 x 9 neighbourhood's range (+-6 around the side's
  // level) by 10 - 12 < 0; the light cells leave it by 10 > 4 grey levels, except on the dark
  // side's four columns beside the step, whose neighbourhood reaches the light side: half the
  // pixels less half of 4 of the 80 columns.
  EXPECT_NEAR(m.halo_fraction, 0.5 - 0.5 * 4 / 80.0, 1e-9);
  EXPECT_NEAR(m.halo_max, 10.0, 1e-9);
}

TEST(PortraitMetrics, SmoothingTheTextureAwayIsSeenInFlatPlaces) {
  const cv::Mat img = step_with_texture();
  cv::Mat flat = img.clone();  // the checker gone, the step kept
  for (int y = 0; y < flat.rows; ++y)
    for (int x = 0; x < flat.cols; ++x) flat.at<uchar>(y, x) = x < 40 ? 60 : 180;
  const PortraitMetrics m = measure_portrait(img, flat);
  EXPECT_LT(m.flat_texture, 0.05);
  EXPECT_GT(m.edge_contrast, 0.9);
  EXPECT_EQ(m.halo_fraction, 0.0);
}

TEST(PortraitMetrics, TheFaceMaskIsTheLandmarksHull) {
  // Four corners of a 20 x 10 rectangle and a point inside it: the hull is the rectangle.
  const cv::Mat mask = face_hull_mask({50, 40}, {{10, 10}, {30, 10}, {30, 20}, {10, 20}, {20, 15}});
  EXPECT_EQ(cv::countNonZero(mask), 21 * 11);
  EXPECT_EQ(mask.at<uchar>(15, 20), 255);
  EXPECT_EQ(mask.at<uchar>(5, 5), 0);
  EXPECT_THROW(face_hull_mask({50, 40}, {{1, 1}, {2, 2}}), mien::InvalidArgument);
}

TEST(PortraitMetrics, MismatchedImagesAreRefused) {
  const cv::Mat img = step_with_texture();
  EXPECT_THROW(measure_portrait(img, cv::Mat(10, 10, CV_8U, cv::Scalar(0))), mien::InvalidArgument);
  EXPECT_THROW(measure_portrait(img, img, cv::Mat(img.size(), CV_8U, cv::Scalar(0))),
               mien::InvalidArgument);
}
