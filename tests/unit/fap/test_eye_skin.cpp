// The finer mesh around the eyes (eye_skin.hpp): its points, how they move, and a closing lid whose
// crease bends smoothly instead of at the lid landmarks.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "mien/fap/eye_skin.hpp"
#include "mien/fap/synthesis.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;

namespace {

// face68's upper lids (37, 38 and 43, 44) lowered by `drop` px.
shape::Shape sleepy(const shape::Shape& n, double drop) {
  shape::Shape s = n;
  for (int i : {37, 38, 43, 44}) s.set(i, n.x(i), n.y(i) + drop);
  return s;
}

// The row (sub-pixel: the darkness-weighted mean over rows 150-174) of a dark line in column x.
double line_row(const cv::Mat& grey, int x) {
  double sum = 0, weight = 0;
  for (int y = 150; y <= 174; ++y) {
    const double w = std::max(0.0, 200.0 - grey.at<uchar>(y, x));
    sum += w * y;
    weight += w;
  }
  return weight > 0 ? sum / weight : 0.0;
}

}  // namespace

TEST(EyeSkin, PointsBetweenTheLidsAndTheBrowsThatFollowAnAffineMoveExactly) {
  const shape::Shape n = test::face68();
  const auto points = eye_skin_points(test::ibug68(), n);
  // Per eye: 3 on each lid, 5 in the upper lid's skin, 4 on the brow.
  ASSERT_EQ(points.size(), 30u);
  for (size_t k = 0; k < points.size(); ++k) {
    const bool right = k < 15;
    EXPECT_NEAR(points[k].x, right ? 168.0 : 232.0, k % 15 < 11 ? 12.0 + 1e-9 : 25.0) << k;
    EXPECT_GE(points[k].y, 156.0) << k;  // below the brows' top
    EXPECT_LE(points[k].y, 180.0) << k;  // above the lower lids' bottom
  }
  // Unmoved landmarks leave them where they are; a translation moves them with it.
  const auto same = move_eye_skin(test::ibug68(), n, n);
  ASSERT_EQ(same.size(), points.size());
  for (size_t k = 0; k < points.size(); ++k) EXPECT_EQ(same[k], points[k]) << k;
  shape::Shape shifted = n;
  for (int i = 0; i < n.size(); ++i) shifted.set(i, n.x(i) + 3, n.y(i) - 2);
  const auto moved = move_eye_skin(test::ibug68(), n, shifted);
  for (size_t k = 0; k < points.size(); ++k) {
    EXPECT_NEAR(moved[k].x, points[k].x + 3, 1e-9) << k;
    EXPECT_NEAR(moved[k].y, points[k].y - 2, 1e-9) << k;
  }
  // A closing upper lid (6 px): its skin moves down half as far as the lid under it (the brows
  // stay), less towards the corners, which stay.
  const auto closing = move_eye_skin(test::ibug68(), n, sleepy(n, 6));
  for (int k : {7, 8, 9}) EXPECT_NEAR(closing[k].y - points[k].y, 3.0, 1e-9) << k;
  for (int k : {6, 10}) {
    EXPECT_GT(closing[k].y - points[k].y, 0.5) << k;
    EXPECT_LT(closing[k].y - points[k].y, 3.0) << k;
  }
  for (int k : {0, 1, 2}) EXPECT_GT(closing[k].y - points[k].y, 2.5) << k;  // the lid itself
  for (int k : {11, 12, 13, 14}) EXPECT_EQ(closing[k], points[k]) << k;     // the brow stays
  // A scheme without eyes has none.
  shape::Scheme no_eyes = test::ibug68();
  no_eyes.contours.clear();
  EXPECT_TRUE(eye_skin_points(no_eyes, n).empty());
}

// A dark crease drawn across the lid skin of a grey face: closing the lids by 8 px bends it at
// the lid landmarks through the landmarks' mesh, and smoothly through the finer one.
TEST(EyeSkin, AClosingLidsCreaseBendsWithoutKinks) {
  const shape::Shape n = test::face68();
  cv::Mat photo(400, 400, CV_8UC3, cv::Scalar(200, 200, 200));
  cv::line(photo, {140, 165}, {192, 165}, cv::Scalar(40, 40, 40), 2, cv::LINE_AA);
  SynthesisOptions plain, fine;
  plain.eye_skin = false;
  plain.fill_mouth = fine.fill_mouth = false;
  const Synthesis a = synthesise_expression(photo, test::ibug68(), n, sleepy(n, 8), plain);
  const Synthesis b = synthesise_expression(photo, test::ibug68(), n, sleepy(n, 8), fine);
  EXPECT_FALSE(a.eye_skin);
  ASSERT_TRUE(b.eye_skin);
  // The crease's steepest change of slope, over 2 px steps, across the eye (corners 156-180).
  auto kink = [](const cv::Mat& image) {
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    double most = 0;
    for (int x = 158; x <= 178; ++x)
      most = std::max(
          most, std::abs(line_row(grey, x - 2) - 2 * line_row(grey, x) + line_row(grey, x + 2)));
    return most;
  };
  const double plain_kink = kink(a.image), fine_kink = kink(b.image);
  std::cout << "crease's steepest change of slope: " << plain_kink << " px (landmarks' mesh), "
            << fine_kink << " px (finer mesh)\n";
  EXPECT_GT(plain_kink, 0.5);  // the kink is there to be removed
  EXPECT_LT(fine_kink, 0.6 * plain_kink);
  // Both move the crease down by about as much in the middle of the eye.
  cv::Mat ga, gb;
  cv::cvtColor(a.image, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b.image, gb, cv::COLOR_BGR2GRAY);
  EXPECT_NEAR(line_row(ga, 168), line_row(gb, 168), 1.0);
  EXPECT_GT(line_row(gb, 168), 165.5);
  // And a constant photo stays constant through the finer mesh.
  const cv::Mat flat(400, 400, CV_8UC3, cv::Scalar(90, 120, 200));
  EXPECT_EQ(cv::norm(synthesise_expression(flat, test::ibug68(), n, sleepy(n, 8), fine).image, flat,
                     cv::NORM_INF),
            0.0);
}
