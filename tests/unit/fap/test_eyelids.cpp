// Closing eyelids (eyelids.hpp): lids moved past each other meet, a closing eye is meshed open, and
// a synthesis that shuts both eyes folds nothing and keeps every lid edge in the mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "mien/fap/eyelids.hpp"
#include "mien/fap/mesh.hpp"
#include "mien/fap/synthesis.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;

namespace {

// face68's eyes are level: corners at y = cy - 25, upper lid points 5 px above, lower 5 px below.
// `drop` moves both upper lids down and `rise` both lower lids up.
shape::Shape closing(const shape::Shape& n, double drop, double rise) {
  shape::Shape s = n;
  for (int i : {37, 38, 43, 44}) s.set(i, n.x(i), n.y(i) + drop);
  for (int i : {40, 41, 46, 47}) s.set(i, n.x(i), n.y(i) - rise);
  return s;
}

}  // namespace

TEST(Eyelids, LidsMovedPastEachOtherMeet) {
  const shape::Shape n = test::face68();
  // Not closed so far: unchanged.
  const shape::Shape half = closing(n, 4, 1);
  EXPECT_EQ((close_crossing_lids(test::ibug68(), n, half).points() - half.points()).norm(), 0.0);
  // The upper lids 14 px down, the lower 2 px up: the upper would lie 6 px below the lower.
  const shape::Shape crossed = closing(n, 14, 2);
  const shape::Shape met = close_crossing_lids(test::ibug68(), n, crossed);
  for (auto [up, low] : {std::pair{37, 41}, {38, 40}, {43, 47}, {44, 46}}) {
    EXPECT_NEAR(met.y(low), crossed.y(low), 1e-9) << low;  // the lower lid keeps its move
    EXPECT_NEAR(met.y(up), met.y(low) - kLidGap, 1e-9) << up;
    EXPECT_NEAR(met.x(up), crossed.x(up), 1e-9) << up;
  }
  for (int i = 0; i < 68; ++i) {
    if (i >= 36 && i < 48) continue;
    EXPECT_EQ(met.point(i), crossed.point(i)) << i;
  }
}

TEST(Eyelids, AClosingEyeIsMeshedOnItsOpenShape) {
  const shape::Shape n = test::face68();
  const shape::Shape closed = closing(n, 9.5, 0);
  const shape::Shape topology = meshing_shape(test::ibug68(), n, closed);
  for (int i = 0; i < 68; ++i) {
    const bool eye = i >= 36 && i < 48;
    EXPECT_EQ(topology.point(i), eye ? n.point(i) : closed.point(i)) << i;
  }
  // An eye that opens (surprise) is meshed on the target as the rest.
  const shape::Shape opened = closing(n, -3, 0);
  EXPECT_EQ((meshing_shape(test::ibug68(), n, opened).points() - opened.points()).norm(), 0.0);
}

// Both eyes shut, the upper lids far past the lower ones and the lower lids risen above the eye
// corners (as a wink at mu 2 asks of a London face): the lids meet, no triangle folds, nothing is
// held back, and the lid contours are edges of the mesh. Meshed on the closed shape instead, six
// lid edges are missing: triangles reach from the brows across the slit to the lower lids.
TEST(Eyelids, ShuttingBothEyesFoldsNothingAndKeepsTheLidEdges) {
  const shape::Shape n = test::face68();
  const Synthesis s = plan_expression(cv::Size(400, 400), test::ibug68(), n, closing(n, 20, 8));
  EXPECT_EQ(s.folded, 0);
  EXPECT_EQ(s.step, 1.0);
  EXPECT_TRUE(folded_triangles(s.mesh, moved_vertices(s.mesh, s.shape)).empty());
  std::set<std::pair<int, int>> edges;
  for (const auto& t : s.mesh.triangles)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  for (int first : {36, 42})
    for (int k = 0; k < 6; ++k)
      EXPECT_TRUE(edges.count(std::minmax(first + k, first + (k + 1) % 6)))
          << first + k << "-" << first + (k + 1) % 6;
  EXPECT_TRUE(keeps_eye_contours(s.mesh, test::ibug68()));  // the library's check agrees
  Mesh cut = s.mesh;  // and sees a lid edge gone: a triangle with the edge 36-37 dropped
  for (size_t t = 0; t < cut.triangles.size(); ++t) {
    const auto& tri = cut.triangles[t];
    const bool has =
        std::count(tri.begin(), tri.end(), 36) && std::count(tri.begin(), tri.end(), 37);
    if (has) cut.triangles.erase(cut.triangles.begin() + std::ptrdiff_t(t--));
  }
  EXPECT_FALSE(keeps_eye_contours(cut, test::ibug68()));
  for (auto [up, low] : {std::pair{37, 41}, {38, 40}, {43, 47}, {44, 46}})
    EXPECT_NEAR(s.shape.y(low) - s.shape.y(up), kLidGap, 1e-9);
}
