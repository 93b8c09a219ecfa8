// chroma_fit: a colour given a new luma keeps its hue when a channel would leave [0, 255].
#include <gtest/gtest.h>

#include "mien/core/gamut.hpp"

namespace {

double luma(const double* bgr) { return 0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2]; }

}  // namespace

TEST(Gamut, AColourThatFitsKeepsItsDifferences) {
  const double diff[3] = {-30, 5, 40};
  EXPECT_EQ(mien::chroma_fit(150, diff, 3), 1.0);
  EXPECT_EQ(mien::chroma_fit(0, diff, 0), 1.0);
}

TEST(Gamut, ABrightenedHighlightStaysWarmInsteadOfTurningCyan) {
  // A warm skin highlight (B 215, G 230, R 250, luma 234) brightened by 15 in luma.
  const double pixel[3] = {215, 230, 250};
  const double y = luma(pixel), target = y + 15;
  double diff[3];
  for (int c = 0; c < 3; ++c) diff[c] = pixel[c] - y;
  const double k = mien::chroma_fit(target, diff, 3);
  ASSERT_GT(k, 0.0);
  ASSERT_LT(k, 1.0);
  double out[3];
  for (int c = 0; c < 3; ++c) out[c] = target + k * diff[c];
  EXPECT_NEAR(out[2], 255.0, 1e-9);  // red reaches the top, no further
  EXPECT_NEAR(luma(out), target, 1e-9);
  EXPECT_GE(out[2], out[1]);  // still red over green over blue
  EXPECT_GE(out[1], out[0]);
  // Clipping each channel on its own would have kept blue's full rise and cut red's; here the
  // differences shrink together.
  EXPECT_NEAR(out[2] - out[0], k * (pixel[2] - pixel[0]), 1e-9);
}

TEST(Gamut, ADarkenedColourStopsAtBlack) {
  const double diff[3] = {-40, 10, 20};
  const double k = mien::chroma_fit(20, diff, 3);
  EXPECT_NEAR(20 + k * diff[0], 0.0, 1e-9);
  EXPECT_NEAR(mien::chroma_fit(0, diff, 3), 0.0, 1e-12);  // grey at black
}
