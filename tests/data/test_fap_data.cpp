// Real data: FAP tables learned from London and Yale, leave-one-subject-out against the real
// expressions, and the warp on real photos.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <tuple>

#include "mien/fap/evaluation.hpp"
#include "mien/fap/expression_set.hpp"
#include "mien/fap/face_frame.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/image_similarity.hpp"
#include "mien/fap/labelled_set.hpp"
#include "mien/fap/lid_refinement.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/shape/landmark_io.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;

namespace {

struct LoadedSet {
  std::vector<LabelledShape> shapes;
  std::vector<std::string> images;
};

// The set's faces with their .pts (the data's landmarks; images without one are left out).
LoadedSet load(const std::vector<ExpressionSample>& samples) {
  LoadedSet s;
  for (const auto& e : samples) {
    const auto pts = shape::load_landmarks({e.image, e.landmarks, std::nullopt, ""}, 68);
    if (!pts) continue;
    s.shapes.push_back({e.subject, e.expression, *pts});
    s.images.push_back(e.image);
  }
  return s;
}

// Yale's expressions, as scripts/yale_manifest.sh lists them.
std::vector<ExpressionSample> yale(const std::string& root) {
  std::vector<ExpressionSample> out;
  for (int s = 1; s <= 12; ++s) {
    char subject[16];
    std::snprintf(subject, sizeof subject, "subject%02d", s);
    for (const char* e : {"normal", "happy", "sad", "surprised", "sleepy", "wink"}) {
      const std::string image = root + "/yale/" + subject + "_" + e + ".png";
      if (std::filesystem::exists(image))
        out.push_back({image, subject, normalise_expression(e), ""});
    }
  }
  return out;
}

double mean_of(const std::vector<LosoCase>& cases, const std::string& region, bool baseline) {
  double sum = 0;
  for (const auto& c : cases) sum += (baseline ? c.baseline : c.error).at(region);
  return sum / double(cases.size());
}

}  // namespace

TEST(FapData, LondonLeaveOneSubjectOutBeatsNoChange) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const LoadedSet set = load(read_expression_set(root + "/london"));
  ASSERT_GE(set.shapes.size(), 130u);
  const FapTable t = learn_fap_table(shape::find_scheme("ibug68"), set.shapes, {});
  EXPECT_GE(t.find("happy").n_subjects, 65);
  // The paper's rule and Table 1: the mouth error of the synthesised smile against the real one,
  // as a fraction of the no-change error. Measured 0.748 (the figure: about 0.78).
  const auto cases = leave_one_subject_out(shape::find_scheme("ibug68"), set.shapes, {});
  const double ratio = mean_of(cases, "mouth", false) / mean_of(cases, "mouth", true);
  std::cout << "London LOSO, paper rule, Table 1: mouth error / no-change = " << ratio << " over "
            << cases.size() << " subjects\n";
  EXPECT_LT(ratio, 0.78);
  // The extended groups (mouth x, jaw) do better: measured 0.650.
  const auto extended =
      leave_one_subject_out(shape::find_scheme("ibug68-extended"), set.shapes, {});
  const double ratio_ext = mean_of(extended, "mouth", false) / mean_of(extended, "mouth", true);
  std::cout << "London LOSO, extended groups: mouth error / no-change = " << ratio_ext << "\n";
  EXPECT_LT(ratio_ext, ratio);
  EXPECT_LT(ratio_ext, 0.70);
}

TEST(FapData, YaleExpressionsAndTheirMovements) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const LoadedSet set = load(yale(root));
  const auto scheme = shape::find_scheme("ibug68");
  const FapTable t = learn_fap_table(scheme, set.shapes, {});
  for (const char* e : {"happy", "sad", "surprised", "sleepy", "wink"}) EXPECT_TRUE(t.has(e)) << e;
  EXPECT_FALSE(t.has("angry"));
  // Surprise drops the lower lip (+y) and raises the brows (-y); sleepy lowers the upper lids.
  const auto& su = t.find("surprised");
  EXPECT_GT(su.ty[57], 0.3);
  EXPECT_LT(su.ty.segment(17, 10).mean(), 0.0);
  EXPECT_GT(t.find("sleepy").ty[37] + t.find("sleepy").ty[44], 0.2);
  LosoOptions lo;
  const auto cases = leave_one_subject_out(scheme, set.shapes, lo);
  std::vector<LosoCase> surprised;
  for (const auto& c : cases)
    if (c.expression == "surprised") surprised.push_back(c);
  ASSERT_GE(surprised.size(), 10u);
  EXPECT_LT(mean_of(surprised, "mouth", false), 0.6 * mean_of(surprised, "mouth", true));
}

// Yale's folder read by its names ('{subject}_{expression}') is the set the manifest lists, plus
// the lighting and glasses variants as "expressions" of their own.
TEST(FapData, YaleByNamePatternIsTheManifestsSet) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const auto by_pattern =
      read_expression_set(root + "/yale", SetLayout::kAuto, "{subject}_{expression}");
  std::vector<ExpressionSample> expressions;
  std::set<std::string> others;
  for (const auto& e : by_pattern) {
    if (e.expression == "neutral" || e.expression == "happy" || e.expression == "sad" ||
        e.expression == "surprised" || e.expression == "sleepy" || e.expression == "wink")
      expressions.push_back(e);
    else
      others.insert(e.expression);
  }
  const auto listed = yale(root);
  ASSERT_EQ(expressions.size(), listed.size());
  std::set<std::tuple<std::string, std::string, std::string>> a, b;
  for (const auto& e : expressions) a.insert({e.image, e.subject, e.expression});
  for (const auto& e : listed) b.insert({e.image, e.subject, e.expression});
  EXPECT_EQ(a, b);
  EXPECT_EQ(others, (std::set<std::string>{"centerlight", "glasses", "leftlight", "noglasses",
                                           "rightlight"}));
}

TEST(FapData, WarpOnRealPhotosMovesTowardsTheRealSmile) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const LoadedSet set = load(read_expression_set(root + "/london"));
  const auto scheme = shape::find_scheme("ibug68-extended");
  auto cases = leave_one_subject_out(scheme, set.shapes, {});
  cases.resize(8);
  double ssim = 0, ssim_baseline = 0;
  for (const auto& c : cases) {
    const cv::Mat neutral = cv::imread(set.images[c.neutral_index], cv::IMREAD_COLOR);
    const cv::Mat real = cv::imread(set.images[c.expressed_index], cv::IMREAD_COLOR);
    const auto& ns = set.shapes[c.neutral_index].shape;
    const Synthesis s = synthesise_expression(neutral, scheme, ns, c.synthesised);
    // No fold is left, but inside the opened mouth, which is shaded over.
    std::vector<char> mouth;
    for (const auto& contour : scheme.contours)
      if (contour.name == "inner_lips") mouth = triangles_within(s.mesh, contour.points);
    EXPECT_TRUE(folded_triangles(s.mesh, moved_vertices(s.mesh, s.shape), &mouth).empty());
    // Outside the face's mesh neighbourhood the photo is untouched.
    EXPECT_EQ(cv::norm(s.image.row(0), neutral.row(0), cv::NORM_INF), 0.0);
    const auto sim = rigid_alignment(scheme, set.shapes[c.expressed_index].shape, ns);
    cv::Mat aligned;
    cv::warpAffine(real, aligned, cv::Matx23d(sim.a, -sim.b, sim.tx, sim.b, sim.a, sim.ty),
                   neutral.size());
    std::vector<cv::Point> pts, hull;
    for (int i = 0; i < 68; ++i)
      pts.emplace_back(int(c.real_aligned.x(i)), int(c.real_aligned.y(i)));
    cv::convexHull(pts, hull);
    cv::Mat mask(neutral.size(), CV_8U, cv::Scalar(0));
    cv::fillConvexPoly(mask, hull, cv::Scalar(255));
    ssim += masked_ssim(s.image, aligned, mask);
    ssim_baseline += masked_ssim(neutral, aligned, mask);
  }
  std::cout << "London, 8 subjects: SSIM in the face hull " << ssim / 8 << " (neutral photo "
            << ssim_baseline / 8 << ")\n";
  EXPECT_GT(ssim, ssim_baseline);
}

// Yale's winks shut the photo's right eye (the scheme's left_eye, 42-47) and keep the other open,
// but its landmarks (dlib's) close both by about as much. The lids found from the photos close
// the winking eye by much more than the open one, and so does the table learned from them.
TEST(FapData, YaleWinkLidsFromThePhotosCloseOneEye) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const LoadedSet set = load(yale(root));
  std::vector<LoadedSample> samples;
  for (size_t i = 0; i < set.shapes.size(); ++i)
    samples.push_back({{set.images[i], set.shapes[i].subject, set.shapes[i].expression, ""},
                       set.shapes[i].shape,
                       "pts",
                       ""});
  LidRefinementOptions o;
  o.expressions = {"wink"};
  const auto fits = refine_lids(shape::find_scheme("ibug68"), samples, o, 0);
  ASSERT_EQ(fits.size(), 24u);  // 12 winks, 2 eyes
  std::map<std::string, double> given, found;
  for (const LidFit& f : fits) {
    given[f.eye] += (1 - f.given_opening) / 12;
    found[f.eye] += (1 - f.fitted_opening) / 12;
  }
  // Measured (closed shares of the neutral opening): given 0.43 and 0.32, found 0.70 and 0.38.
  std::cout << "Yale wink, closed share of the opening: winking eye " << given["left_eye"]
            << " given, " << found["left_eye"] << " found; open eye " << given["right_eye"]
            << " given, " << found["right_eye"] << " found\n";
  EXPECT_GT(found["left_eye"], given["left_eye"] + 0.15);
  EXPECT_GT(found["left_eye"], 1.5 * found["right_eye"]);
  // The tables: each eye's upper lid move (+y, FAPU), from the given and the found lids.
  auto upper_lid_moves = [](const std::vector<LabelledShape>& shapes) {
    const FapTable t = learn_fap_table(shape::find_scheme("ibug68"), shapes, {});
    const auto& w = t.find("wink");
    return std::pair{w.ty[37] + w.ty[38], w.ty[43] + w.ty[44]};  // open eye, winking eye
  };
  const auto [open_given, wink_given] = upper_lid_moves(set.shapes);
  const auto [open_found, wink_found] = upper_lid_moves(labelled_shapes(samples));
  std::cout << "Yale wink table, upper lid moves: open eye " << open_given << " -> " << open_found
            << ", winking eye " << wink_given << " -> " << wink_found << "\n";
  EXPECT_GT(wink_found, 1.5 * open_found);
  EXPECT_GT(wink_found / open_found, wink_given / open_given);
}

// London and Yale pooled, as the default table learns: Yale's expressions, which London's
// subjects do not show, are Yale's own moves (before 2026-12-24 they were measured against all 82
// neutral faces, and sad's, sleepy's and wink's jaw rose by 0.14-0.19 MNSO).
TEST(FapData, PooledSetsKeepEachExpressionItsOwnSubjectsMove) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const shape::Scheme scheme = shape::find_scheme("ibug68-extended");
  const LoadedSet yale_set = load(yale(root));
  LoadedSet pooled = load(read_expression_set(root + "/london"));
  pooled.shapes.insert(pooled.shapes.end(), yale_set.shapes.begin(), yale_set.shapes.end());
  const FapTable alone = learn_fap_table(scheme, yale_set.shapes, {});
  const FapTable both = learn_fap_table(scheme, pooled.shapes, {});
  EXPECT_EQ(both.find("happy").n_subjects, 82);
  for (const std::string name : {"sad", "sleepy", "surprised", "wink"}) {
    const double dx = (both.find(name).tx - alone.find(name).tx).cwiseAbs().maxCoeff();
    const double dy = (both.find(name).ty - alone.find(name).ty).cwiseAbs().maxCoeff();
    std::cout << name << ": pooled against Yale alone, largest |T| difference " << dx << " (x), "
              << dy << " (y)\n";
    EXPECT_LT(std::max(dx, dy), 0.01) << name;  // measured 0.0018-0.0031; 0.19 before
  }
}

// Whether a learned move carries to a new face: Yale's eleven sad faces do not agree on theirs
// (agreement under 1/n: held out, their mean does worse than no move), its surprised faces do.
TEST(FapData, YaleSadMovesDoNotAgreeItsSurprisedOnesDo) {
  const std::string root = test::data_root();
  if (root.empty()) GTEST_SKIP() << "MIEN_DATA is unset: real-data test skipped";
  const shape::Scheme scheme = shape::find_scheme("ibug68-extended");
  const LoadedSet set = load(yale(root));
  const FapTable t = learn_fap_table(scheme, set.shapes, {});
  const MoveAgreement sad = move_agreement(t, set.shapes, "sad", scheme.fap_groups);
  const MoveAgreement surprised = move_agreement(t, set.shapes, "surprised", scheme.fap_groups);
  std::cout << "agreement: sad " << sad.agreement << " over " << sad.subjects << ", surprised "
            << surprised.agreement << " over " << surprised.subjects << "\n";
  EXPECT_EQ(sad.subjects, 11);
  EXPECT_LT(sad.agreement, 1.0 / sad.subjects);  // measured -0.06
  EXPECT_FALSE(sad.carries());
  EXPECT_TRUE(surprised.carries());
  EXPECT_GT(surprised.agreement, 0.5);  // measured 0.82
}
