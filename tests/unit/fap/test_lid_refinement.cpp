// Lids from the photo (lid_refinement.hpp): a photo whose one eye was closed by a known share,
// given with landmarks that leave both eyes open, gets that share back for that eye and nothing
// for the other; what is not searched stays as given.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "mien/core/error.hpp"
#include "mien/fap/lid_refinement.hpp"
#include "mien/fap/mesh.hpp"
#include "mien/fap/warp.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;

namespace {

// A textured grey face: smoothed noise, a dark iris in each eye and a dark lash line on each
// upper lid of face68 (eyes 24 px wide, lids 5 px above and below the corners' line).
cv::Mat textured_face(const shape::Shape& s) {
  cv::Mat noise(400, 400, CV_32F);
  std::mt19937 rng(7);
  std::normal_distribution<float> g(0.f, 40.f);
  for (int y = 0; y < noise.rows; ++y)
    for (int x = 0; x < noise.cols; ++x) noise.at<float>(y, x) = 140.f + g(rng);
  cv::GaussianBlur(noise, noise, cv::Size(), 1.5);
  cv::Mat face;
  noise.convertTo(face, CV_8U);
  for (int first : {36, 42}) {
    const cv::Point2d c((s.x(first) + s.x(first + 3)) / 2, s.y(first));
    cv::circle(face, c, 4, cv::Scalar(30), cv::FILLED, cv::LINE_AA);
    cv::line(face, {int(s.x(first)), int(s.y(first))}, {int(s.x(first + 1)), int(s.y(first + 1))},
             cv::Scalar(20), 2);
    cv::line(face, {int(s.x(first + 1)), int(s.y(first + 1))},
             {int(s.x(first + 2)), int(s.y(first + 2))}, cv::Scalar(20), 2);
  }
  return face;
}

struct Pair {
  std::vector<LoadedSample> samples;
  shape::Shape neutral, closed;
};

// The neutral photo, and the same face with the upper lid of the image's right eye (the scheme's
// "left_eye", points 42-47) lowered by `share` of its opening, moved by (4, 2) px, given with the
// neutral's landmarks moved with it: both eyes open, as a shape prior might place them.
Pair winking_pair(const std::string& dir, double share) {
  Pair p;
  p.neutral = test::face68();
  const cv::Mat neutral = textured_face(p.neutral);
  p.closed = p.neutral;
  for (auto [up, low] : {std::pair{43, 47}, {44, 46}})
    p.closed.set(up, p.neutral.x(up),
                 p.neutral.y(up) + share * (p.neutral.y(low) - p.neutral.y(up)));
  const Mesh mesh = build_mesh(p.neutral, neutral.size());
  const cv::Mat closed = warp_piecewise_affine(neutral, mesh, moved_vertices(mesh, p.closed)).image;
  cv::Mat moved;
  cv::warpAffine(closed, moved, cv::Matx23d(1, 0, 4, 0, 1, 2), closed.size(), cv::INTER_LINEAR,
                 cv::BORDER_REPLICATE);
  cv::imwrite(dir + "/neutral.png", neutral);
  cv::imwrite(dir + "/wink.png", moved);
  shape::Shape given = p.neutral;
  for (int i = 0; i < given.size(); ++i) given.set(i, given.x(i) + 4, given.y(i) + 2);
  p.samples.push_back({{dir + "/neutral.png", "a", "neutral", ""}, p.neutral, "pts", ""});
  p.samples.push_back({{dir + "/wink.png", "a", "wink", ""}, given, "pts", ""});
  return p;
}

}  // namespace

TEST(LidRefinement, FindsTheShareOneEyeClosedByAndLeavesTheOtherOpen) {
  Pair p = winking_pair(test::temp_dir("lids_wink"), 0.6);
  LidRefinementOptions o;
  o.expressions = {"wink"};
  const auto fits = refine_lids(test::ibug68(), p.samples, o, 1);
  ASSERT_EQ(fits.size(), 2u);
  for (const LidFit& f : fits) {
    const bool closing = f.eye == "left_eye";
    EXPECT_NEAR(f.upper, closing ? 0.6 : 0.0, 0.051) << f.eye;  // one grid step
    EXPECT_LE(f.lower, 0.051) << f.eye;
    EXPECT_NEAR(f.given_opening, 1.0, 1e-9) << f.eye;
    EXPECT_NEAR(f.fitted_opening, closing ? 0.4 : 1.0, 0.051) << f.eye;
    EXPECT_LE(f.fitted_cost, f.given_cost) << f.eye;
    if (closing) {
      EXPECT_LT(f.fitted_cost, 0.5 * f.given_cost);
    }
  }
  // The refined landmarks: the closed lid where the photo has it (in the photo's own coordinates,
  // moved by (4, 2)); every point but the eyes' exactly as given.
  const shape::Shape& refined = *p.samples[1].shape;
  for (int i : {43, 44}) EXPECT_NEAR(refined.y(i), p.closed.y(i) + 2, 0.6) << i;
  for (int i : {37, 38}) EXPECT_NEAR(refined.y(i), p.neutral.y(i) + 2, 0.6) << i;
  for (int i = 0; i < 68; ++i) {
    if (i >= 36 && i < 48) continue;
    EXPECT_EQ(refined.x(i), p.neutral.x(i) + 4) << i;
    EXPECT_EQ(refined.y(i), p.neutral.y(i) + 2) << i;
  }
  // The neutral's landmarks are never touched.
  EXPECT_EQ((p.samples[0].shape->points() - p.neutral.points()).norm(), 0.0);
}

TEST(LidRefinement, OnlyTheChosenExpressionsOfSubjectsWithANeutralChange) {
  Pair p = winking_pair(test::temp_dir("lids_other"), 0.6);
  const shape::Shape given = *p.samples[1].shape;
  LidRefinementOptions o;
  o.expressions = {"sleepy"};
  EXPECT_TRUE(refine_lids(test::ibug68(), p.samples, o, 1).empty());
  EXPECT_EQ((p.samples[1].shape->points() - given.points()).norm(), 0.0);
  // No neutral of the subject: nothing to warp from.
  o.expressions = {"wink"};
  p.samples[0].sample.subject = "b";
  EXPECT_TRUE(refine_lids(test::ibug68(), p.samples, o, 1).empty());
  EXPECT_EQ((p.samples[1].shape->points() - given.points()).norm(), 0.0);
}

TEST(LidRefinement, NamesAnExpressionTheSetsDoNotShow) {
  Pair p = winking_pair(test::temp_dir("lids_names"), 0.6);
  LidRefinementOptions o;
  o.expressions = {"wink"};
  EXPECT_NO_THROW(check_lid_expressions(p.samples, o));
  o.expressions = {"wink", "winkk"};
  try {
    check_lid_expressions(p.samples, o);
    ADD_FAILURE() << "a misspelt expression was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'winkk' (the sets show: wink)"), std::string::npos)
        << e.what();
  }
  o.expressions = {"neutral"};
  EXPECT_THROW(check_lid_expressions(p.samples, o), InvalidArgument);
}

TEST(LidRefinement, RefusesAGridOutsideItsRange) {
  std::vector<LoadedSample> none;
  LidRefinementOptions o;
  o.step = 0;
  EXPECT_THROW(refine_lids(test::ibug68(), none, o, 1), InvalidArgument);
  o.step = 0.05;
  o.max_lower = 1.5;
  EXPECT_THROW(refine_lids(test::ibug68(), none, o, 1), InvalidArgument);
}
