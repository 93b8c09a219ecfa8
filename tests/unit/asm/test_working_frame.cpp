#include <gtest/gtest.h>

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

}  // namespace
