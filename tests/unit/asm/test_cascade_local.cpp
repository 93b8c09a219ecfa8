// The cascade's local stages (each point moved by the features around it alone) on drawn stars
// with known answers: they refine what the global stages leave, their moves are bounded, and the
// model file keeps them and refuses what cannot be one.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "mien/core/error.hpp"
#include "mien/shape/fit.hpp"
#include "mien/shape/train.hpp"
#include "stars.hpp"
#include "synthetic.hpp"

using namespace mien::shape;

namespace {

TrainOptions local_stage_options() {
  TrainOptions o = mien::test::star_options(DescriptorKind::kHog);
  // A shape model of one mode cannot hold every star: what it leaves, only moves outside its
  // span (the local stage's) can take up.
  o.shape.max_modes = 1;
  o.cascade.stages = 4;
  o.cascade.local_stages = 1;
  o.cascade.local_reach = 1;
  o.cascade.face_rms_px = 30;  // as the profiles (stars of about 40 px radius)
  o.cascade.cell_px = {6, 4, 3, 3};
  o.cascade.starts = 5;
  return o;
}

// A start 8% too large, turned by 0.06 rad and shifted by (4, -3) px.
Shape slightly_off(const Shape& truth) {
  return mien::test::moved_about_centroid(truth, 1.08, 0.06, 4, -3);
}

class LocalStagesOnStars : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto set = mien::test::make_star_set("cascade_local_train", 24, 41);
    model_ = new AsmModel(
        train(set.entries, mien::test::ring_scheme(mien::test::kStarPoints), local_stage_options())
            .model);
  }
  static void TearDownTestSuite() { delete model_; }
  static AsmModel without_local() {
    AsmModel m = *model_;
    m.cascade.stages.pop_back();
    m.cascade.options.stages -= 1;
    m.cascade.options.local_stages = 0;
    return m;
  }
  static AsmModel* model_;
};
AsmModel* LocalStagesOnStars::model_ = nullptr;

TEST_F(LocalStagesOnStars, TheLastStageIsLocalAndReadsItsNeighbours) {
  ASSERT_EQ(model_->cascade.stages.size(), 4u);
  for (int s = 0; s < 3; ++s) EXPECT_FALSE(model_->cascade.stages[s].local) << s;
  const CascadeStage& last = model_->cascade.stages[3];
  EXPECT_TRUE(last.local);
  EXPECT_EQ(last.reach, 1);
  // One map per point: its own cells and its two neighbours', then the bias, to x and y.
  EXPECT_EQ(last.map.rows(), 3 * cascade_point_features(last.grid) + 1);
  EXPECT_EQ(last.map.cols(), 2 * mien::test::kStarPoints);
}

TEST_F(LocalStagesOnStars, RefineWhatTheGlobalStagesLeaveOnUnseenStars) {
  const auto test = mien::test::make_star_set("cascade_local_test", 8, 42);
  const AsmModel global = without_local();
  double before = 0, after = 0;
  for (size_t i = 0; i < test.entries.size(); ++i) {
    const cv::Mat gray = cv::imread(test.entries[i].image, cv::IMREAD_GRAYSCALE);
    const Shape start = slightly_off(test.truths[i]);
    before += mean_point_distance(run_cascade(global, gray, start), test.truths[i]);
    after += mean_point_distance(run_cascade(*model_, gray, start), test.truths[i]);
  }
  EXPECT_LT(after, 0.9 * before) << "global stages " << before / 8 << " px, with the local one "
                                 << after / 8 << " px";
}

// However large the map's answer, a point moves by kLocalMoveLimit face radii at most.
TEST_F(LocalStagesOnStars, AMoveIsAtMostTheLimit) {
  const auto test = mien::test::make_star_set("cascade_local_limit", 1, 43);
  const cv::Mat gray = cv::imread(test.entries[0].image, cv::IMREAD_GRAYSCALE);
  AsmModel pushed = *model_;
  Eigen::MatrixXf& map = pushed.cascade.stages.back().map;
  map.setZero();
  for (int p = 0; p < mien::test::kStarPoints; ++p) map(map.rows() - 1, 2 * p) = 1000.f;
  const Shape start = slightly_off(test.truths[0]);
  const Shape before = run_cascade(without_local(), gray, start);
  const Shape after = run_cascade(pushed, gray, start);
  const double limit = kLocalMoveLimit * before.rms_radius();
  for (int p = 0; p < before.size(); ++p) {
    const double moved = std::hypot(after.x(p) - before.x(p), after.y(p) - before.y(p));
    EXPECT_NEAR(moved, limit, 0.02 * limit) << "point " << p;
  }
}

TEST_F(LocalStagesOnStars, TheModelFileKeepsThemAndRefusesAGlobalStageAfterALocalOne) {
  const std::string dir = mien::test::temp_dir("cascade_local_io");
  save_model(dir + "/model.yml", *model_);
  const AsmModel back = load_model(dir + "/model.yml");
  ASSERT_EQ(back.cascade.stages.size(), 4u);
  EXPECT_TRUE(back.cascade.stages[3].local);
  EXPECT_EQ(back.cascade.stages[3].reach, 1);
  EXPECT_EQ(back.cascade.stages[3].map, model_->cascade.stages[3].map);
  EXPECT_EQ(back.cascade.options.local_stages, 1);

  std::stringstream text;
  text << std::ifstream(dir + "/model.yml").rdbuf();
  const std::string yaml = text.str();
  // A local mark on the first stage: a global stage after a local one, its map of the wrong size.
  std::string early = yaml;
  const size_t grid = early.find("grid:");
  ASSERT_NE(grid, std::string::npos);
  const size_t line = early.rfind('\n', grid) + 1;
  const std::string indent = early.substr(line, grid - line);
  early.insert(early.find('\n', grid) + 1, indent + "local: 1\n" + indent + "reach: 0\n");
  std::ofstream(dir + "/early.yml") << early;
  EXPECT_THROW(load_model(dir + "/early.yml"), mien::FormatError);
  // A reach out of range.
  std::string far = yaml;
  const size_t reach = far.find("reach: 1");
  ASSERT_NE(reach, std::string::npos);
  far.replace(reach, 8, "reach: 9");
  std::ofstream(dir + "/far.yml") << far;
  EXPECT_THROW(load_model(dir + "/far.yml"), mien::FormatError);
}

// A model without local stages writes no local keys: files trained before keep their bytes.
TEST(CascadeLocal, AModelWithoutLocalStagesWritesNoLocalKeys) {
  TrainOptions o = local_stage_options();
  o.cascade.stages = 2;
  o.cascade.local_stages = 0;
  const auto set = mien::test::make_star_set("cascade_nolocal", 8, 44);
  const AsmModel model =
      train(set.entries, mien::test::ring_scheme(mien::test::kStarPoints), o).model;
  const std::string path = mien::test::temp_dir("cascade_nolocal_io") + "/model.yml";
  save_model(path, model);
  std::stringstream text;
  text << std::ifstream(path).rdbuf();
  EXPECT_EQ(text.str().find("local"), std::string::npos);
  EXPECT_EQ(text.str().find("reach"), std::string::npos);
}

TEST(CascadeLocal, OptionsOutOfRangeAreRefused) {
  CascadeOptions o;
  o.stages = 2;
  o.local_stages = 3;
  EXPECT_THROW(o.validate(), mien::InvalidArgument);
  o.local_stages = 1;
  EXPECT_NO_THROW(o.validate());
  o.local_reach = 9;
  EXPECT_THROW(o.validate(), mien::InvalidArgument);
  o.local_reach = -1;
  EXPECT_THROW(o.validate(), mien::InvalidArgument);
}

}  // namespace
