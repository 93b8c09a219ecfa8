// Real faces: mu means what it says. On every London neutral face (its .pts) and every expression
// of the shipped default table, the move grows with mu, no triangle folds at any mu up to 5, and
// up to mu 3 the eyes' contours stay edges of the mesh (no sliver from a brow across a closed eye).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "mien/fap/expression_set.hpp"
#include "mien/fap/eyelids.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/fap/mu.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/shape/landmark_io.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;

namespace {

const std::string kSource = MIEN_SOURCE_DIR;

// The mean distance the landmarks move from the neutral at `mu` (fold limit applied).
double move_at(const FapTable& table, const ExpressionTable& e, const shape::Shape& neutral,
               cv::Size size, double mu, Synthesis* plan = nullptr) {
  const shape::Shape target = apply_expression(table, e, neutral, {mu, mu});
  Synthesis s = plan_expression(size, table.scheme, neutral, target);
  const double move = shape::mean_point_distance(s.shape, s.neutral);
  if (plan) *plan = std::move(s);
  return move;
}

TEST(MuData, TheMoveGrowsWithMuAndNothingFoldsOnLondonFaces) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset";
  const FapTable table = load_fap_table(kSource + "/models/fap_default.yml");
  int faces = 0, cases = 0;
  for (const auto& sample : read_expression_set(root + "/london")) {
    if (sample.expression != "neutral") continue;
    const auto neutral =
        shape::load_landmarks({sample.image, sample.landmarks, std::nullopt, ""}, 68);
    if (!neutral) continue;
    ++faces;
    const cv::Size size(1350, 1350);  // London's photos
    for (const auto& e : table.expressions) {
      const double half = move_at(table, e, *neutral, size, 0.5);
      const double one = move_at(table, e, *neutral, size, 1.0);
      const double two = move_at(table, e, *neutral, size, 2.0);
      EXPECT_GT(two, one) << sample.image << " " << e.name;
      EXPECT_GT(one, half) << sample.image << " " << e.name;
      for (double mu : {0.5, 1.0, 2.0, 3.0, 5.0}) {
        Synthesis plan;
        move_at(table, e, *neutral, size, mu, &plan);
        std::vector<char> ignore;
        for (const auto& c : table.scheme.contours)
          if (c.name == "inner_lips") ignore = triangles_within(plan.mesh, c.points);
        for (int t : folded_triangles(plan.mesh, plan.mesh.vertices)) ignore[t] = 1;
        EXPECT_TRUE(
            folded_triangles(plan.mesh, moved_vertices(plan.mesh, plan.shape), &ignore).empty())
            << sample.image << " " << e.name << " mu " << mu;
        // Up to mu 3. At mu 5 sad and wink raise the lower lid 14 px above the eye corners on most
        // faces; one lid edge of the crescent then falls out of the mesh (37 and 47 of the 70
        // faces), which folds nothing (above) but is not the open eye's triangulation.
        if (mu <= 3.0) {
          EXPECT_TRUE(keeps_eye_contours(plan.mesh, table.scheme))
              << sample.image << " " << e.name << " mu " << mu;
        }
      }
      ++cases;
    }
  }
  EXPECT_GE(faces, 60);
  EXPECT_EQ(cases, faces * int(table.expressions.size()));
}

}  // namespace
