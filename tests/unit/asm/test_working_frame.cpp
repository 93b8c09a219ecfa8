#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "mien/shape/similarity.hpp"
#include "mien/shape/working_frame.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

Shape rotated(const Shape& s, double angle, Eigen::RowVector2d centre) {
  Shape out(s.size());
  const double c = std::cos(angle), sn = std::sin(angle);
  for (int i = 0; i < s.size(); ++i) {
    const double x = s.x(i) - centre(0), y = s.y(i) - centre(1);
    out.set(i, centre(0) + c * x - sn * y, centre(1) + sn * x + c * y);
  }
  return out;
}

TEST(WorkingFrame, ScalesTheFaceToItsWorkingSizeAndMapsBack) {
  const cv::Mat gray(400, 400, CV_8U, cv::Scalar(128));
  const Shape face = mien::test::face68(200, 200);
  const WorkingFrame f = make_working_frame(gray, face, 50.0);
  const Shape w = f.to_working(face);
  EXPECT_NEAR(w.rms_radius(), 50.0, 1e-6);
  EXPECT_NEAR(f.scale, 50.0 / face.rms_radius(), 1e-9);
  EXPECT_LT(mean_point_distance(f.to_image(w), face), 1e-9);
  EXPECT_EQ(f.image.type(), CV_32F);
  // The crop holds the whole face with its margin.
  for (int i = 0; i < w.size(); ++i) {
    EXPECT_GE(w.x(i), 0);
    EXPECT_LT(w.x(i), f.image.cols);
  }
}

TEST(WorkingFrame, RollIsTheEyeLineAndTheFrameLevelsIt) {
  const Scheme scheme = find_scheme("ibug68");
  const Shape level = mien::test::face68(200, 200);
  EXPECT_NEAR(eye_roll(level, scheme), 0.0, 1e-9);
  const Shape tilted = rotated(level, 0.2, level.centroid());
  EXPECT_NEAR(eye_roll(tilted, scheme), 0.2, 1e-9);
  const cv::Mat gray(400, 400, CV_8U, cv::Scalar(128));
  const WorkingFrame f = make_working_frame(gray, tilted, 60.0, eye_roll(tilted, scheme));
  EXPECT_NEAR(eye_roll(f.to_working(tilted), scheme), 0.0, 1e-9);
}

TEST(WorkingFrame, CopiesTheImageAtTheWorkingScale) {
  cv::Mat gray(300, 300, CV_8U, cv::Scalar(0));
  gray(cv::Rect(150, 0, 150, 300)).setTo(255);  // right half white
  const Shape face = mien::test::face68(150, 150);
  const WorkingFrame f = make_working_frame(gray, face, 40.0);
  const Shape w = f.to_working(face);
  const cv::Point2d nose = w.point(30);  // the nose tip sits on the edge
  EXPECT_LT(f.image.at<float>(int(nose.y), int(nose.x) - 5), 10.f);
  EXPECT_GT(f.image.at<float>(int(nose.y), int(nose.x) + 5), 245.f);
}

// Bilinear interpolation reproduces a linear function: each frame pixel has the ramp's value at
// the image point it maps back to (scale above 1, so no smoothing; rolled, so both coordinates
// step along a row).
TEST(WorkingFrame, ResamplesALinearRampAtEachPixelsOwnPoint) {
  cv::Mat gray(120, 120, CV_8U);
  for (int y = 0; y < gray.rows; ++y)
    for (int x = 0; x < gray.cols; ++x) gray.at<uchar>(y, x) = uchar(x + y);
  const Shape face = rotated(mien::test::face68(60, 60), 0.3, Eigen::RowVector2d(60, 60));
  const Shape small = Similarity::from_scale_rotation(0.2, 0.0, 48, 48).apply(face);
  const WorkingFrame f = make_working_frame(gray, small, 60.0, 0.3);
  ASSERT_GT(f.scale, 1.0);
  const Similarity back = f.to_frame.inverse();
  int checked = 0;
  for (int y = 0; y < f.image.rows; ++y)
    for (int x = 0; x < f.image.cols; ++x) {
      const Eigen::RowVector2d p = back.apply(Eigen::RowVector2d(x, y));
      if (p.x() < 0 || p.y() < 0 || p.x() > gray.cols - 1 || p.y() > gray.rows - 1) continue;
      ASSERT_NEAR(f.image.at<float>(y, x), p.x() + p.y(), 2e-3) << x << ", " << y;
      ++checked;
    }
  EXPECT_GT(checked, f.image.total() / 2);
}

// Beyond the photo's border a frame repeats the border pixel.
TEST(WorkingFrame, RepeatsTheBorderBeyondThePhoto) {
  cv::Mat gray(100, 100, CV_8U, cv::Scalar(40));
  gray.col(0).setTo(200);
  const Shape face =
      Similarity::from_scale_rotation(0.2, 0.0, 8, 40).apply(mien::test::face68(10, 50));
  const WorkingFrame f = make_working_frame(gray, face, 40.0);
  const Similarity back = f.to_frame.inverse();
  for (int y = 0; y < f.image.rows; ++y)
    for (int x = 0; x < f.image.cols; ++x) {
      const Eigen::RowVector2d p = back.apply(Eigen::RowVector2d(x, y));
      if (p.x() < -1.0 && p.y() > 2 && p.y() < 97) {
        ASSERT_FLOAT_EQ(f.image.at<float>(y, x), 200.f);
      }
    }
}

// Rendering only some spans gives those pixels the whole frame's values to the bit, and leaves
// the rest zero: on a noisy photo enlarged into the frame and on one reduced into it (smoothed
// and area-averaged first).
TEST(WorkingFrame, SpansRenderTheWholeFramesPixels) {
  cv::Mat gray(900, 900, CV_8U);
  cv::randu(gray, 0, 256);
  for (const double size : {0.3, 3.0}) {
    const Shape face = rotated(mien::test::face68(450, 450), -0.1, Eigen::RowVector2d(450, 450));
    const Shape sized =
        Similarity::from_scale_rotation(size, 0.0, 450 * (1 - size), 450 * (1 - size)).apply(face);
    WorkingFrame whole = place_working_frame(gray, sized, 70.0, -0.1, 0.35, 20);
    WorkingFrame part = whole;
    render_working_frame(gray, whole);
    const std::vector<PixelSpan> spans = spans_covering(
        {cv::Rect(5, 5, 40, 30), cv::Rect(30, 20, 50, 50), cv::Rect(-10, 100, 30, 4)}, part.size);
    render_working_frame(gray, part, &spans);
    cv::Mat in_spans(part.size, CV_8U, cv::Scalar(0));
    for (const PixelSpan& s : spans) in_spans.row(s.y).colRange(s.begin, s.end).setTo(1);
    for (int y = 0; y < part.size.height; ++y)
      for (int x = 0; x < part.size.width; ++x) {
        const float expected = in_spans.at<uchar>(y, x) ? whole.image.at<float>(y, x) : 0.f;
        ASSERT_EQ(part.image.at<float>(y, x), expected) << size << ": " << x << ", " << y;
      }
    EXPECT_GT(cv::countNonZero(in_spans), 3000);
  }
}

// Every pixel of the (clipped) rectangles lies in exactly one span, and no other pixel does.
TEST(WorkingFrame, SpansCoverTheRectanglesEachPixelOnce) {
  const cv::Size size(60, 50);
  cv::RNG rng(7);
  std::vector<cv::Rect> rects;
  for (int i = 0; i < 40; ++i)
    rects.emplace_back(rng.uniform(-10, 60), rng.uniform(-10, 50), rng.uniform(0, 20),
                       rng.uniform(0, 20));
  cv::Mat wanted(size, CV_8U, cv::Scalar(0)), count(size, CV_8U, cv::Scalar(0));
  for (const cv::Rect& r : rects) wanted(r & cv::Rect(0, 0, size.width, size.height)).setTo(1);
  for (const PixelSpan& s : spans_covering(rects, size)) {
    ASSERT_LT(s.begin, s.end);
    count.row(s.y).colRange(s.begin, s.end) += 1;
  }
  EXPECT_EQ(cv::countNonZero(count > 1), 0);
  EXPECT_EQ(cv::countNonZero(count != wanted), 0);
  EXPECT_GT(cv::countNonZero(wanted), 500);
}

// A source made for one frame holds that frame and one moved a little, not one moved far; a
// frame sampled from a source made for a nearby, slightly larger estimate is its own frame up to
// the smoothing (reduced 2.2 times where its own is reduced 2 times before the bilinear step).
TEST(WorkingFrame, ANearbySourceHoldsTheFrameAndGivesNearlyItsPixels) {
  cv::Mat gray(2000, 2000, CV_8U);
  cv::randu(gray, 0, 256);
  cv::GaussianBlur(gray, gray, cv::Size(), 6.0);
  cv::normalize(gray, gray, 0, 255, cv::NORM_MINMAX);
  const Shape face = mien::test::face68(1000, 1000);
  const double to_size = 4.0;  // the face 4 times larger than face68's, the frame reduces it
  const Shape big =
      Similarity::from_scale_rotation(to_size, 0.0, 1000 * (1 - to_size), 1000 * (1 - to_size))
          .apply(face);
  const Shape larger =
      Similarity::from_scale_rotation(1.1, 0.02, 1000 * (1 - 1.1), 1000 * (1 - 1.1)).apply(big);
  const Shape moved = Similarity::from_scale_rotation(1.0, 0.0, 30, -20).apply(big);
  const Shape far = Similarity::from_scale_rotation(1.0, 0.0, 800, 0).apply(big);
  const FrameSource source = frame_source(gray, place_working_frame(gray, larger, 80.0));
  WorkingFrame own = place_working_frame(gray, big, 80.0, 0.0, 0.35, 20);
  ASSERT_LT(own.scale, 0.5);
  EXPECT_TRUE(holds(source, own));
  EXPECT_TRUE(holds(source, place_working_frame(gray, moved, 80.0, 0.0, 0.35, 20)));
  EXPECT_FALSE(holds(source, place_working_frame(gray, far, 80.0, 0.0, 0.35, 20)));
  EXPECT_FALSE(holds(FrameSource{}, own));
  // Within the source's pixels but at a scale more than a quarter off its own (a fit that grew
  // or shrank away from its start): a frame of its own, neither blurred nor aliased.
  const Shape shrunk = scaled_about_centroid(big, 0.7);
  EXPECT_TRUE(holds(source, place_working_frame(gray, scaled_about_centroid(big, 0.95), 80.0)));
  EXPECT_FALSE(holds(source, place_working_frame(gray, shrunk, 80.0, 0.0, 0.35, 20)));
  WorkingFrame from_source = own;
  render_working_frame(gray, own);
  render_working_frame(source, from_source);
  EXPECT_LT(cv::norm(own.image, from_source.image, cv::NORM_L1) / double(own.image.total()), 1.0);
  EXPECT_GT(cv::norm(own.image, cv::NORM_L1) / double(own.image.total()), 50.0);  // not blank
}

}  // namespace
