// side_foreshortening and eq 8 with it: a turned face's far side moves less, a frontal face as
// eq 8 prints it.
#include <gtest/gtest.h>

#include "mien/fap/face_frame.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/foreshortening.hpp"
#include "mien/fap/mu.hpp"
#include "shipped.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;
using shape::Shape;

namespace {

// The synthetic face (symmetric about x = 0) with its left half widened and its right half
// narrowed about the midline, as a turn shows them.
Shape turned(double near_scale, double far_scale) {
  Shape s = test::face68(0, 0);
  for (int k = 0; k < s.size(); ++k)
    s.set(k, s.x(k) * (s.x(k) < 0 ? near_scale : far_scale), s.y(k));
  return s;
}

// A table whose one expression moves the mouth corners out by 5 px and up by 3.
FapTable smile_table() {
  const Shape neutral = test::face68(0, 0);
  Shape smile = neutral;
  smile.set(48, neutral.x(48) - 5, neutral.y(48) - 3);
  smile.set(54, neutral.x(54) + 5, neutral.y(54) - 3);
  return learn_fap_table(test::ibug68_scheme(), {{"a", "neutral", neutral},
                                                 {"a", "happy", smile},
                                                 {"b", "neutral", neutral},
                                                 {"b", "happy", smile}});
}

}  // namespace

TEST(Foreshortening, AFrontalFaceKeepsEveryMoveAsItIs) {
  const Shape face = test::face68(0, 0);
  for (double f : side_foreshortening(test::ibug68_scheme(), face, face)) EXPECT_EQ(f, 1.0);
  // Up to kFrontalAsymmetry a side's difference is the face's own.
  for (double f : side_foreshortening(test::ibug68_scheme(), turned(1.1, 0.9), face))
    EXPECT_EQ(f, 1.0);
}

TEST(Foreshortening, ATurnedFacesSidesTakeTheirDifferenceBeyondAFrontalOnes) {
  const Shape face = test::face68(0, 0);
  const std::vector<double> f = side_foreshortening(test::ibug68_scheme(), turned(1.5, 0.5), face);
  // Mouth corners 25 px from the midline: 37.5 and 12.5 on the turned face, 0.5 either side of
  // the mean, less the frontal 0.12.
  const double near = 1 + (0.5 - kFrontalAsymmetry), far = 1 - (0.5 - kFrontalAsymmetry);
  EXPECT_NEAR(f[48], near, 1e-12);
  EXPECT_NEAR(f[54], far, 1e-12);
  // Point 49, 16 px out (24 on the turned face), takes 24 / 37.5 of its side's difference.
  EXPECT_NEAR(f[49], 1 + (near - 1) * 24.0 / 37.5, 1e-12);
  EXPECT_EQ(f[51], 1.0);  // on the midline
  // The eyes' side from the eye centres (32 px out): the same halves.
  EXPECT_NEAR(f[36], near, 1e-12);
  EXPECT_NEAR(f[45], far, 1e-12);
}

TEST(Foreshortening, ASideHiddenPastTheMidlineIsBounded) {
  const Shape face = test::face68(0, 0);
  const std::vector<double> f = side_foreshortening(test::ibug68_scheme(), turned(1.0, 0.02), face);
  EXPECT_EQ(f[54], kMinSideFactor);
  EXPECT_EQ(f[48], kMaxSideFactor);
}

TEST(Foreshortening, Eq8MovesATurnedFacesFarCornerLessAndAFrontalOneAsPrinted) {
  const FapTable table = smile_table();
  const ExpressionTable& smile = table.find("happy");
  ApplyOptions sides, printed;
  printed.foreshorten = false;
  const Shape frontal = test::face68(300, 200);
  const Shape a = apply_expression(table, smile, frontal, sides);
  const Shape b = apply_expression(table, smile, frontal, printed);
  EXPECT_EQ(a.points(), b.points());  // bit for bit

  // In the table's frame (eq 8 moves there): the corners' x moves as printed are alike, with the
  // sides in the ratio of the sides' factors on the face in that frame.
  const Shape face = turned(1.5, 0.5);
  const shape::Similarity to_frame = rigid_alignment(test::ibug68_scheme(), face, table.reference);
  const Shape in_frame = to_frame.apply(face);
  const Shape with_sides = to_frame.apply(apply_expression(table, smile, face, sides));
  const Shape without = to_frame.apply(apply_expression(table, smile, face, printed));
  auto out = [&](const Shape& s, int k) { return std::abs(s.x(k) - in_frame.x(k)); };
  EXPECT_NEAR(out(without, 48) / out(without, 54), 1.0, 1e-9);
  const std::vector<double> f =
      side_foreshortening(test::ibug68_scheme(), in_frame, table.reference);
  EXPECT_GT(f[48], 1.3);
  EXPECT_LT(f[54], 0.7);
  EXPECT_NEAR(out(with_sides, 48) / out(with_sides, 54), f[48] / f[54], 1e-9);
  // The rise, along y, is not foreshortened by a turn.
  EXPECT_NEAR(with_sides.y(48), without.y(48), 1e-9);
  EXPECT_NEAR(with_sides.y(54), without.y(54), 1e-9);
}
