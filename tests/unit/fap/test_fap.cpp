// FAPU, FAP table learning and eq 8 on synthetic faces with known displacements; table files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "mien/core/error.hpp"
#include "mien/fap/face_frame.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/fap_table.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/fap/fapu.hpp"
#include "mien/fap/mu.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;
using shape::Shape;

namespace {

const shape::Scheme& ibug68() {
  static const shape::Scheme s = shape::find_scheme("ibug68");
  return s;
}

// A known expression: every moved point's T, per axis, from a fixed seed (0 where unmoved).
void known_t(const PointUnits& units, Eigen::VectorXd& tx, Eigen::VectorXd& ty) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  const int n = int(units.x.size());
  tx = Eigen::VectorXd::Zero(n);
  ty = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) {
    if (!units.x[k].empty()) tx[k] = u(rng);
    if (!units.y[k].empty()) ty[k] = u(rng);
  }
}

// The expression of `neutral` with displacement T (eq 7 inverted), in the neutral's own frame.
Shape express(const Shape& neutral, const PointUnits& units, const Eigen::VectorXd& tx,
              const Eigen::VectorXd& ty) {
  UnitSizes sizes = unit_sizes(ibug68(), units, neutral);
  // Pixels of the normalised face (eye corners kFrameEyeDistance apart) in this face's pixels.
  const double px =
      (neutral.points().row(45) - neutral.points().row(36)).norm() / kFrameEyeDistance;
  for (int k = 0; k < neutral.size(); ++k) {
    if (units.x[k] == kPixelUnit) sizes.x[k] = px;
    if (units.y[k] == kPixelUnit) sizes.y[k] = px;
  }
  Shape e = neutral;
  for (int k = 0; k < neutral.size(); ++k)
    e.set(k, neutral.x(k) + tx[k] * sizes.x[k], neutral.y(k) + ty[k] * sizes.y[k]);
  return e;
}

// Subjects: the synthetic face with per-subject jitter of the non-rigid points, each subject's
// neutral and expression photographed under its own similarity (head pose and distance).
std::vector<LabelledShape> synthetic_set(int subjects, double jitter, const PointUnits& units,
                                         const Eigen::VectorXd& tx, const Eigen::VectorXd& ty) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, jitter);
  std::vector<char> rigid(68, 0);
  for (int r : ibug68().rigid_points) rigid[r] = 1;
  std::vector<LabelledShape> set;
  for (int s = 0; s < subjects; ++s) {
    Shape n = test::face68(0, 0);
    for (int k = 0; k < 68; ++k)
      if (!rigid[k]) n.set(k, n.x(k) + noise(rng), n.y(k) + noise(rng));
    const Shape e = express(n, units, tx, ty);
    const shape::Similarity pose = shape::Similarity::from_scale_rotation(
        1.0 + 0.1 * s, 0.05 * (s % 3 - 1), 300 + 10 * s, 250 - 5 * s);
    const std::string id = "s" + std::to_string(s);
    set.push_back({id, "neutral", pose.apply(n)});
    set.push_back({id, "happy", pose.apply(e)});
  }
  return set;
}

}  // namespace

TEST(Fapu, MeasuresTheDefinitionsOfTheScheme) {
  const Shape face = test::face68();
  const auto f = measure_fapu(ibug68(), face);
  EXPECT_NEAR(f.at("MWO"), 50.0, 1e-9);     // x54 - x48
  EXPECT_NEAR(f.at("ESO"), 64.0, 1e-9);     // eye centres at -32 and +32
  EXPECT_NEAR(f.at("IRISDO"), 10.0, 1e-9);  // upper lids 5 above, lower 5 below the corners
  EXPECT_NEAR(f.at("ENSO"), 37.0, 0.5);     // eye centre y -25 to nose base 33 at y 12
  EXPECT_NEAR(f.at("MNSO"), 26.0, 1e-9);    // nose base 12 to inner upper lip 38
  // Units scale with the face and ignore where it is.
  const auto g =
      measure_fapu(ibug68(), shape::Similarity::from_scale_rotation(2, 0, 7, 9).apply(face));
  for (const auto& [name, v] : f) EXPECT_NEAR(g.at(name), 2 * v, 1e-9) << name;
}

TEST(Fapu, UpsideDownFaceIsRejected) {
  const Shape flipped = shape::Similarity::from_scale_rotation(1, M_PI, 0, 0).apply(test::face68());
  EXPECT_THROW(measure_fapu(ibug68(), flipped), InvalidArgument);
}

TEST(Fapu, PointUnitsFollowTableOne) {
  const PointUnits paper = point_units(ibug68(), FapuMode::kPaper);
  EXPECT_EQ(paper.y[50], "MNSO");
  EXPECT_EQ(paper.x[48], "MWO");
  EXPECT_EQ(paper.x[50], "");  // Table 1 moves the mouth in y only, its corners in x
  EXPECT_EQ(paper.y[19], "ENSO");
  EXPECT_EQ(paper.x[21], "ESO");
  EXPECT_EQ(paper.y[37], "IRISDO");
  EXPECT_EQ(paper.x[36], "");  // eye corners are rigid
  const PointUnits io = point_units(ibug68(), FapuMode::kInterOcular);
  EXPECT_EQ(io.y[50], "ESO");
  EXPECT_EQ(point_units(ibug68(), FapuMode::kPixels).y[50], kPixelUnit);
}

class LearnKnownDisplacement : public ::testing::TestWithParam<std::tuple<LearnRule, FapuMode>> {};

TEST_P(LearnKnownDisplacement, RecoversT) {
  const auto [rule, mode] = GetParam();
  const PointUnits units = point_units(ibug68(), mode);
  Eigen::VectorXd tx, ty;
  known_t(units, tx, ty);
  // Without per-subject variation both rules recover T exactly (up to round-off).
  LearnOptions lo;
  lo.rule = rule;
  lo.fapu = mode;
  const FapTable t = learn_fap_table(ibug68(), synthetic_set(6, 0.0, units, tx, ty), lo);
  ASSERT_EQ(t.expressions.size(), 1u);
  const ExpressionTable& e = t.find("happy");
  EXPECT_EQ(e.n_subjects, 6);
  EXPECT_LT((e.tx - tx).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((e.ty - ty).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(e.spread_x.maxCoeff(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    AllRulesAndUnits, LearnKnownDisplacement,
    ::testing::Combine(::testing::Values(LearnRule::kMeanShape, LearnRule::kPaired),
                       ::testing::Values(FapuMode::kPaper, FapuMode::kInterOcular,
                                         FapuMode::kPixels)));

TEST(Learn, BothRulesRecoverTUnderSubjectVariation) {
  // Faces differ (1.5 px jitter of every non-rigid point). The paired rule is exact; so is the
  // mean-shape rule for units that are linear in the points (x, y differences of point means),
  // since the mean of the displacements is then the displacement of the means; ESO (a distance)
  // leaves a small bias on the inner brows' x.
  const PointUnits units = point_units(ibug68(), FapuMode::kPaper);
  Eigen::VectorXd tx, ty;
  known_t(units, tx, ty);
  const auto set = synthetic_set(12, 1.5, units, tx, ty);
  LearnOptions paired;
  paired.rule = LearnRule::kPaired;
  const FapTable p = learn_fap_table(ibug68(), set, paired);
  EXPECT_LT((p.find("happy").ty - ty).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((p.find("happy").tx - tx).cwiseAbs().maxCoeff(), 1e-6);
  const FapTable m = learn_fap_table(ibug68(), set, {});
  EXPECT_LT((m.find("happy").ty - ty).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((m.find("happy").tx - tx).cwiseAbs().maxCoeff(), 5e-3);
  // The spread over subjects is zero for the paired rule, positive for the mean-shape rule
  // (each subject's own displacement measured from the mean neutral).
  EXPECT_LT(p.find("happy").spread_y.maxCoeff(), 1e-6);
  EXPECT_GT(m.find("happy").spread_y.maxCoeff(), 1e-3);
}

TEST(Learn, PooledSetsMeasureEachExpressionAgainstItsOwnSubjectsNeutralFaces) {
  // Two sets, as the default table pools London and Yale: one shows happy, the other, whose
  // faces have a longer jaw and a lower mouth, shows sad. Each expression's T is its own
  // subjects' move; measured against all neutral faces, sad would carry the sets' difference.
  const PointUnits units = point_units(ibug68(), FapuMode::kPaper);
  Eigen::VectorXd tx, ty;
  known_t(units, tx, ty);
  auto set = synthetic_set(6, 0.0, units, tx, ty);
  const Eigen::VectorXd sad_x = -0.5 * tx, sad_y = 0.7 * ty;
  Shape other = test::face68(0, 0);
  for (int k = 0; k < 17; ++k) other.set(k, other.x(k), other.y(k) + 10);
  for (int k = 48; k < 68; ++k) other.set(k, other.x(k), other.y(k) + 4);
  for (int s = 0; s < 4; ++s) {
    const std::string id = "other" + std::to_string(s);
    set.push_back({id, "neutral", other});
    set.push_back({id, "sad", express(other, units, sad_x, sad_y)});
  }
  const FapTable t = learn_fap_table(ibug68(), set, {});
  EXPECT_LT((t.find("happy").tx - tx).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((t.find("happy").ty - ty).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((t.find("sad").tx - sad_x).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((t.find("sad").ty - sad_y).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Apply, Eq8RoundTripAndMuScalesTheMove) {
  const PointUnits units = point_units(ibug68(), FapuMode::kPaper);
  Eigen::VectorXd tx, ty;
  known_t(units, tx, ty);
  const auto set = synthetic_set(4, 0.0, units, tx, ty);
  const FapTable t = learn_fap_table(ibug68(), set, {});
  // Every subject's neutral, in its own pose, becomes its own expression.
  for (size_t i = 0; i < set.size(); i += 2) {
    const Shape got = apply_expression(t, t.find("happy"), set[i].shape, {1.0, 1.0});
    EXPECT_LT((got.points() - set[i + 1].shape.points()).cwiseAbs().maxCoeff(), 1e-6);
  }
  const Shape& n = set[0].shape;
  const Shape one = apply_expression(t, t.find("happy"), n, {1.0, 1.0});
  const Shape two = apply_expression(t, t.find("happy"), n, {2.0, 2.0});
  const Shape none = apply_expression(t, t.find("happy"), n, {0.0, 0.0});
  EXPECT_LT((none.points() - n.points()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(((two.points() - n.points()) - 2 * (one.points() - n.points())).cwiseAbs().maxCoeff(),
            1e-9);
  // mu per axis: mu_x = 0 leaves every x as it was in the table's frame (upright face here).
  const Shape y_only = apply_expression(t, t.find("happy"), test::face68(), {0.0, 1.0});
  EXPECT_LT((y_only.points().col(0) - test::face68().points().col(0)).cwiseAbs().maxCoeff(), 1e-6);
}

// A neutral face with closed eyes (each lid's points on its lower lid's: IRISDO 0) takes the
// mean face's IRISDO, says so, and its lids move as the mean face's would; the face's other units
// are its own.
TEST(Apply, ClosedEyesTakeTheMeanFacesIrisUnit) {
  const PointUnits units = point_units(ibug68(), FapuMode::kPaper);
  Eigen::VectorXd tx, ty;
  known_t(units, tx, ty);
  const FapTable t = learn_fap_table(ibug68(), synthetic_set(4, 0.0, units, tx, ty), {});
  Shape closed = test::face68();
  for (auto [upper, lower] : {std::pair{37, 41}, {38, 40}, {43, 47}, {44, 46}}) {
    const double y = 0.5 * (closed.y(upper) + closed.y(lower));
    closed.set(upper, closed.x(upper), y);
    closed.set(lower, closed.x(lower), y);
  }
  EXPECT_THROW(measure_fapu(ibug68(), closed), InvalidArgument);
  std::vector<std::string> borrowed;
  const Shape got = apply_expression(t, t.find("happy"), closed, {1.0, 1.0}, &borrowed);
  EXPECT_EQ(borrowed, std::vector<std::string>{"IRISDO"});
  // In the table's frame (this upright face is nearly in it) the lid points move by T times the
  // mean face's IRISDO; the mouth by T times the face's own MNSO.
  const double iris = measure_fapu(ibug68(), t.reference).at("IRISDO");
  const shape::Similarity to_frame = rigid_alignment(ibug68(), closed, t.reference);
  const Shape a = to_frame.apply(closed), b = to_frame.apply(got);
  for (int lid : {37, 38, 40, 41, 43, 44, 46, 47})
    EXPECT_NEAR(b.y(lid) - a.y(lid), t.find("happy").ty[lid] * iris, 1e-6) << lid;
  const double mnso = fapu_values(ibug68(), a).at("MNSO");
  EXPECT_NEAR(b.y(51) - a.y(51), t.find("happy").ty[51] * mnso, 1e-6);
  // An open-eyed face borrows nothing.
  borrowed.clear();
  apply_expression(t, t.find("happy"), test::face68(), {1.0, 1.0}, &borrowed);
  EXPECT_TRUE(borrowed.empty());
}

TEST(Apply, MuOutOfRangeIsRejected) {
  EXPECT_THROW((ApplyOptions{-0.5, 1.0}.validate()), InvalidArgument);
  EXPECT_THROW((ApplyOptions{1.0, kMaxMu + 1}.validate()), InvalidArgument);
  EXPECT_NO_THROW((ApplyOptions{kMaxMu, 0.0}.validate()));
}

TEST(Learn, BadSetsFailClearly) {
  const PointUnits units = point_units(ibug68(), FapuMode::kPaper);
  Eigen::VectorXd tx, ty;
  known_t(units, tx, ty);
  auto set = synthetic_set(3, 0.0, units, tx, ty);
  std::vector<LabelledShape> no_neutral;
  for (const auto& s : set)
    if (s.expression != "neutral") no_neutral.push_back(s);
  EXPECT_THROW(learn_fap_table(ibug68(), no_neutral, {}), InvalidArgument);
  auto one_sad = set;
  one_sad.push_back({"s0", "sad", set[1].shape});
  try {
    learn_fap_table(ibug68(), one_sad, {});
    FAIL() << "an expression with one subject must be refused";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'sad' has 1"), std::string::npos) << e.what();
  }
  LearnOptions lo;
  lo.expressions = {"angry"};
  EXPECT_THROW(learn_fap_table(ibug68(), set, lo), InvalidArgument);
  const FapTable t = learn_fap_table(ibug68(), set, {});
  try {
    t.find("angry");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("it has: happy"), std::string::npos) << e.what();
  }
}

TEST(FapTableFile, RoundTripAndBadFiles) {
  const PointUnits units = point_units(ibug68(), FapuMode::kInterOcular);
  Eigen::VectorXd tx, ty;
  known_t(units, tx, ty);
  LearnOptions lo;
  lo.fapu = FapuMode::kInterOcular;
  lo.rule = LearnRule::kPaired;
  FapTable t = learn_fap_table(ibug68(), synthetic_set(3, 0.5, units, tx, ty), lo);
  t.provenance = {"test", "now", "abc"};
  const std::string dir = test::temp_dir("fap_table");
  const std::string path = dir + "/t.yml";
  save_fap_table(path, t);
  const FapTable r = load_fap_table(path);
  EXPECT_EQ(r.rule, LearnRule::kPaired);
  EXPECT_EQ(r.fapu_mode, FapuMode::kInterOcular);
  EXPECT_EQ(r.units.y, t.units.y);
  EXPECT_EQ(r.scheme.name, "ibug68");
  EXPECT_EQ(r.n_neutral_subjects, 3);
  ASSERT_EQ(r.expressions.size(), 1u);
  EXPECT_LT((r.expressions[0].ty - t.expressions[0].ty).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.expressions[0].spread_x - t.expressions[0].spread_x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.reference.points() - t.reference.points()).cwiseAbs().maxCoeff(), 1e-12);

  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(dir + "/" + name) << content;
    return dir + "/" + name;
  };
  EXPECT_THROW(load_fap_table(write("cut.yml", text.substr(0, text.size() / 2))), FormatError);
  std::string newer = text;
  newer.replace(newer.find("format_version: 2"), 17, "format_version: 9");
  EXPECT_THROW(load_fap_table(write("newer.yml", newer)), FormatError);
  // Version 1 (before textures) still reads: a table without textures.
  std::string older = text;
  older.replace(older.find("format_version: 2"), 17, "format_version: 1");
  EXPECT_TRUE(load_fap_table(write("older.yml", older)).textures.empty());
  std::string foreign = text;
  foreign.replace(foreign.find("mien.fap_table"), 14, "mien.asm_model");
  EXPECT_THROW(load_fap_table(write("foreign.yml", foreign)), FormatError);
  EXPECT_THROW(load_fap_table(dir + "/missing.yml"), IoError);
}

TEST(FaceFrame, CanonicalFrameLevelsTheEyes) {
  const Shape tilted =
      shape::Similarity::from_scale_rotation(1.7, 0.3, 40, -20).apply(test::face68());
  const Shape c = to_canonical_frame(ibug68(), tilted);
  EXPECT_NEAR(c.y(36), c.y(45), 1e-9);
  EXPECT_NEAR(c.x(45) - c.x(36), kFrameEyeDistance, 1e-9);
  EXPECT_NEAR(c.x(36) + c.x(45), 0.0, 1e-9);
}
