#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "mien/core/error.hpp"
#include "mien/shape/landmark_evaluation.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

TEST(LandmarkEvaluation, PerfectShiftedMissingAndBadTruth) {
  const std::string dir = mien::test::temp_dir("landmark_eval");
  std::filesystem::create_directories(dir + "/pred");
  const Scheme scheme = find_scheme("ibug68");
  const Shape face = mien::test::face68(200, 200);
  std::vector<ListEntry> truth;
  for (const char* stem : {"a", "b", "c", "d"}) {
    cv::imwrite(dir + "/" + stem + ".png", cv::Mat(8, 8, CV_8U, cv::Scalar(0)));
    write_pts(dir + "/" + stem + ".pts", face);
    truth.push_back({dir + "/" + stem + ".png", "", std::nullopt, ""});
  }
  std::ofstream(dir + "/d.pts") << "broken\n";
  write_pts(dir + "/pred/a.pts", face);
  Shape moved = face;
  for (int i = 0; i < moved.size(); ++i) moved.set(i, face.x(i) + 3.2, face.y(i));
  write_pts(dir + "/pred/b.pts", moved);  // c has no prediction
  const LandmarkEvaluation ev =
      evaluate_predictions(truth, dir + "/pred", scheme, NmeNormalisation::kOuterCorners);
  ASSERT_EQ(ev.faces.size(), 3u);
  ASSERT_EQ(ev.skipped.size(), 1u);
  EXPECT_NE(ev.skipped[0].find("d.pts"), std::string::npos);
  EXPECT_NEAR(ev.faces[0].nme, 0.0, 1e-9);
  // face68's outer eye corners are 88 px apart: a 3.2 px shift is an NME of 3.2 / 88.
  EXPECT_NEAR(ev.faces[1].nme, 3.2 / 88.0, 1e-6);
  EXPECT_EQ(ev.faces[2].nme, kMissing);
  EXPECT_NE(ev.faces[2].note.find("no prediction"), std::string::npos);
  EXPECT_EQ(ev.overall.n, 3);
  EXPECT_EQ(ev.overall.missing, 1);
  EXPECT_NEAR(ev.overall.mean, 3.2 / 88.0 / 2, 1e-6);
  EXPECT_EQ(ev.regions.count("mouth"), 1u);
  EXPECT_THROW(evaluate_predictions(truth, dir + "/nope", scheme, NmeNormalisation::kPupils),
               mien::IoError);
}

// The folders of a sharded run are evaluated as one folder; a stem predicted in two is an error.
TEST(LandmarkEvaluation, SeveralFoldersAreOneRun) {
  const std::string dir = mien::test::temp_dir("landmark_eval_parts");
  for (const char* d : {"/one", "/part1", "/part2"}) std::filesystem::create_directories(dir + d);
  const Scheme scheme = find_scheme("ibug68");
  const Shape face = mien::test::face68(200, 200);
  std::vector<ListEntry> truth;
  int k = 0;
  for (const char* stem : {"a", "b", "c"}) {
    cv::imwrite(dir + "/" + stem + ".png", cv::Mat(8, 8, CV_8U, cv::Scalar(0)));
    write_pts(dir + "/" + stem + ".pts", face);
    truth.push_back({dir + "/" + stem + ".png", "", std::nullopt, ""});
    Shape moved = face;
    for (int i = 0; i < moved.size(); ++i) moved.set(i, face.x(i) + k, face.y(i));
    write_pts(dir + "/one/" + stem + ".pts", moved);
    write_pts(dir + (k == 1 ? "/part2/" : "/part1/") + stem + ".pts", moved);
    ++k;
  }
  const auto one =
      evaluate_predictions(truth, dir + "/one", scheme, NmeNormalisation::kOuterCorners);
  const auto parts = evaluate_predictions(truth, {dir + "/part1", dir + "/part2"}, scheme,
                                          NmeNormalisation::kOuterCorners);
  EXPECT_EQ(parts.errors, one.errors);
  EXPECT_NEAR(parts.errors[2], 2.0 / 88.0, 1e-6);
  EXPECT_THROW(evaluate_predictions(truth, {dir + "/one", dir + "/part2"}, scheme,
                                    NmeNormalisation::kOuterCorners),
               mien::IoError);
}

// Per-point errors, a point subset and other thresholds: a prediction off on the jaw alone.
TEST(LandmarkEvaluation, PointsSubsetsAndThresholds) {
  const std::string dir = mien::test::temp_dir("landmark_eval_points");
  std::filesystem::create_directories(dir + "/pred");
  const Scheme scheme = find_scheme("ibug68");
  const Shape face = mien::test::face68(200, 200);
  std::vector<ListEntry> truth;
  for (const char* stem : {"a", "b"}) {
    cv::imwrite(dir + "/" + stem + ".png", cv::Mat(8, 8, CV_8U, cv::Scalar(0)));
    write_pts(dir + "/" + stem + ".pts", face);
    truth.push_back({dir + "/" + stem + ".png", "", std::nullopt, ""});
  }
  Shape jaw_off = face;
  for (int i = 0; i < 17; ++i) jaw_off.set(i, face.x(i) + 8.8, face.y(i));  // 0.1 of 88 px
  write_pts(dir + "/pred/a.pts", jaw_off);                                  // b is missing
  EvaluationOptions o;
  o.thresholds = {0.05, 0.2};
  const LandmarkEvaluation all = evaluate_predictions(truth, {dir + "/pred"}, scheme, o);
  EXPECT_NEAR(all.faces[0].nme, 0.1 * 17 / 68, 1e-9);
  ASSERT_EQ(all.points.size(), 68u);
  EXPECT_NEAR(all.points[3].mean, 0.1, 1e-9);  // over the one face with a prediction
  EXPECT_NEAR(all.points[40].mean, 0.0, 1e-9);
  EXPECT_EQ(all.points[3].missing, 1);
  EXPECT_NEAR(all.points[3].at_threshold(0.05).failure_rate, 1.0, 1e-12);   // 0.1 and missing
  EXPECT_NEAR(all.points[40].at_threshold(0.05).failure_rate, 0.5, 1e-12);  // missing only
  ASSERT_EQ(all.overall.at.size(), 2u);
  EXPECT_NEAR(all.overall.at_threshold(0.2).auc, (0.2 - 0.025) / 0.2 / 2, 1e-9);
  o.subset = "51";
  const LandmarkEvaluation inner = evaluate_predictions(truth, {dir + "/pred"}, scheme, o);
  EXPECT_EQ(inner.evaluated.size(), 51u);
  EXPECT_NEAR(inner.faces[0].nme, 0.0, 1e-9);
  EXPECT_NEAR(inner.faces[0].regions.at("jaw"), 0.1, 1e-9);  // regions are not restricted
  o.subset = "50";
  try {
    evaluate_predictions(truth, {dir + "/pred"}, scheme, o);
    ADD_FAILURE() << "an unknown subset was accepted";
  } catch (const mien::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("it has: all, 49, 51"), std::string::npos) << e.what();
  }
}

}  // namespace
