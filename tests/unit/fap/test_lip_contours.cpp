// The lip profiles' interpolation (libfap/src/lip_contours.hpp, internal to the library).
#include <gtest/gtest.h>

#include "../../../libfap/src/lip_contours.hpp"

using mien::fap::detail::ContourFrame;

namespace {

// A lower lip from corner (0, 0) to corner (40, 0) through three points sagging to 10 px.
std::vector<Eigen::Vector2d> sagging_lip() { return {{0, 0}, {10, 6}, {20, 10}, {30, 6}, {40, 0}}; }

}  // namespace

TEST(LipContours, TheSmoothCurvePassesThroughThePointsAndRoundsTheCorners) {
  const auto p = sagging_lip();
  for (const auto& q : p) EXPECT_NEAR(ContourFrame::smooth_v_at(p, q.x()), q.y(), 1e-12);
  // Between the points the curve bulges outward of the chords (the polygon's edges) ...
  EXPECT_GT(ContourFrame::smooth_v_at(p, 15), ContourFrame::v_at(p, 15));
  EXPECT_GT(ContourFrame::smooth_v_at(p, 5), ContourFrame::v_at(p, 5));
  // ... with no overshoot: never below or beyond its span's ends, flat at the lowest point.
  for (double u = 0; u <= 40; u += 0.25) {
    const double v = ContourFrame::smooth_v_at(p, u);
    EXPECT_GE(v, -1e-12) << u;
    EXPECT_LE(v, 10 + 1e-12) << u;
  }
  const double h = 1e-4;
  EXPECT_NEAR(ContourFrame::smooth_v_at(p, 20 + h), ContourFrame::smooth_v_at(p, 20 - h), 1e-6);
  // Beyond the corners it is v_at's.
  EXPECT_EQ(ContourFrame::smooth_v_at(p, -3), ContourFrame::v_at(p, -3));
  EXPECT_EQ(ContourFrame::smooth_v_at(p, 45), ContourFrame::v_at(p, 45));
}

TEST(LipContours, AStraightLipStaysStraight) {
  const std::vector<Eigen::Vector2d> p = {{0, 0}, {10, 2}, {20, 4}, {30, 6}};
  for (double u = 0; u <= 30; u += 0.5)
    EXPECT_NEAR(ContourFrame::smooth_v_at(p, u), 0.2 * u, 1e-12) << u;
}
