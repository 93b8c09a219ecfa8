// Expression textures (texture.hpp): the ratio image and the mouth interior learned from photo
// pairs with a known answer, applied to a new face, kept in the table file, and the asymmetry of
// learned tables.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>

#include "mien/core/error.hpp"
#include "mien/fap/fap_learn.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/fap/synthesis.hpp"
#include "mien/fap/texture_apply.hpp"
#include "mien/fap/texture_learn.hpp"
#include "synthetic.hpp"

using namespace mien;
using namespace mien::fap;

namespace {

// A smooth skin-like photo: no edges, so that resampling twice changes little.
cv::Mat smooth_photo() {
  cv::Mat m(400, 400, CV_8UC3);
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 400; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(uchar(120 + x / 10), uchar(140 + y / 12), uchar(170));
  return m;
}

// Fills the lips of `face` (the outer lips less the inner) with `colour`.
void paint_lips(cv::Mat& photo, const shape::Shape& face, const cv::Scalar& colour) {
  std::vector<cv::Point> outer, inner;
  for (int i = 48; i < 60; ++i) outer.emplace_back(int(face.x(i)), int(face.y(i)));
  for (int i = 60; i < 68; ++i) inner.emplace_back(int(face.x(i)), int(face.y(i)));
  cv::Mat mask(photo.size(), CV_8U, cv::Scalar(0));
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{outer}, cv::Scalar(255));
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{inner}, cv::Scalar(0));
  photo.setTo(colour, mask);
}

shape::Shape closed_mouth(double cx, double cy) {
  shape::Shape s = test::face68(cx, cy);
  for (int i = 60; i < 68; ++i) s.set(i, s.x(i), cy + 40);
  return s;
}

shape::Shape opened(const shape::Shape& n) {
  shape::Shape s = n;
  const double cy = n.y(62) - 40;
  for (int i : {61, 62, 63}) s.set(i, n.x(i), cy + 35);
  for (int i : {65, 66, 67}) s.set(i, n.x(i), cy + 49);
  for (int i : {55, 56, 57, 58, 59}) s.set(i, n.x(i), n.y(i) + 9);
  return s;
}

constexpr double kCheekFactor = 0.9;  // within the learned bounds (log -0.105)
const cv::Point2d kCheek(-40, 15);    // relative to the face centre

// Three subjects, each neutral and "happy": the expression photo is the neutral photo warped to
// the opened mouth, its right cheek darkened by kCheekFactor and its mouth interior painted light
// grey (`interior_grey`, per subject).
struct SyntheticSet {
  std::vector<LabelledShape> shapes;
  std::vector<TexturePhoto> photos;
};

SyntheticSet synthetic_set(std::array<int, 3> interior_grey = {210, 210, 210}) {
  SyntheticSet set;
  SynthesisOptions plain;
  plain.fill_mouth = false;
  const double centres[3][2] = {{200, 200}, {196, 204}, {205, 198}};
  for (int k = 0; k < 3; ++k) {
    const std::string subject = "s" + std::to_string(k);
    const shape::Shape n = closed_mouth(centres[k][0], centres[k][1]);
    const shape::Shape x = opened(n);
    const cv::Mat neutral = smooth_photo();
    cv::Mat expressed = synthesise_expression(neutral, test::ibug68(), n, x, plain).image;
    const cv::Point cheek(int(centres[k][0] + kCheek.x), int(centres[k][1] + kCheek.y));
    cv::Mat patch(expressed.size(), CV_8U, cv::Scalar(0));
    cv::circle(patch, cheek, 12, cv::Scalar(255), cv::FILLED);
    cv::Mat darker;
    expressed.convertTo(darker, -1, kCheekFactor);
    darker.copyTo(expressed, patch);
    std::vector<cv::Point> inner;
    for (int i = 60; i < 68; ++i) inner.emplace_back(int(x.x(i)), int(x.y(i)));
    const int g = interior_grey[k];
    cv::fillConvexPoly(expressed, inner, cv::Scalar(g, g, g));
    set.shapes.push_back({subject, "neutral", n});
    set.shapes.push_back({subject, "happy", x});
    set.photos.push_back({subject, "neutral", neutral, n});
    set.photos.push_back({subject, "happy", expressed, x});
  }
  return set;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Loading `path` fails with a FormatError whose message contains `needle`.
void expect_refused(const std::string& path, const std::string& needle) {
  try {
    load_fap_table(path);
    ADD_FAILURE() << path << " was accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

FapTable textured_table() {
  const SyntheticSet set = synthetic_set();
  LearnOptions lo;
  lo.fapu = FapuMode::kPixels;
  FapTable table = learn_fap_table(test::ibug68(), set.shapes, lo);
  learn_textures(table, set.photos);
  return table;
}

// Both of face68's eyes painted `whites`, each with a disc of `iris` centred in its box, of
// radius iris_share of the box's height.
void paint_eyes(cv::Mat& photo, const shape::Shape& face, const cv::Scalar& whites,
                const cv::Scalar& iris, double iris_share) {
  for (int first : {36, 42}) {
    std::vector<cv::Point> eye;
    for (int i = first; i < first + 6; ++i)
      eye.emplace_back(int(std::lround(face.x(i))), int(std::lround(face.y(i))));
    cv::fillConvexPoly(photo, eye, whites);
    const cv::Rect box = cv::boundingRect(eye);
    cv::circle(photo, (box.tl() + box.br()) / 2, int(iris_share * box.height), iris, cv::FILLED);
  }
}

double luma_of(const cv::Vec3b& p) { return 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2]; }

// The cheek of a photo of flat `skin` under `table`'s happy ratio image alone, the face unmoved.
cv::Vec3b shaded_flat_cheek(const FapTable& table, const cv::Vec3b& skin) {
  const shape::Shape face = closed_mouth(200, 200);
  SynthesisOptions plain;
  plain.fill_mouth = false;
  const TextureRequest ratio = texture_request(table, "happy", {}, TextureMode::kRatio);
  const cv::Mat flat(400, 400, CV_8UC3, cv::Scalar(skin[0], skin[1], skin[2]));
  const cv::Point cheek(int(200 + kCheek.x), int(200 + kCheek.y));
  return synthesise_expression(flat, test::ibug68(), face, face, plain, &ratio)
      .image.at<cv::Vec3b>(cheek);
}

}  // namespace

TEST(Texture, LearnsTheKnownRatioAndInterior) {
  const FapTable table = textured_table();
  ASSERT_EQ(table.textures.expressions.size(), 1u);
  const ExpressionTexture& t = table.textures.expressions.front();
  EXPECT_EQ(t.n_pairs, 3);
  EXPECT_EQ(t.n_open, 3);
  // The cheek, in texture pixels: the canonical shape's frame maps the face centre (midway
  // between the outer eye corners, 25 px above the face's centre) to the origin.
  const TextureFrame& f = table.textures.frame;
  const double units = 100.0 / 88.0;  // frame units per photo pixel (eye corners 88 px apart)
  const cv::Point cheek(int(std::lround((kCheek.x * units - f.x0) * f.scale)),
                        int(std::lround(((kCheek.y + 25) * units - f.y0) * f.scale)));
  EXPECT_NEAR(t.log_ratio.at<float>(cheek), std::log(kCheekFactor), 0.025);
  // Elsewhere on the face the geometry cancels: no change.
  const cv::Point other(int(std::lround((40 * units - f.x0) * f.scale)), cheek.y);
  EXPECT_NEAR(t.log_ratio.at<float>(other), 0.0, 0.01);
  // The interior: light grey over the subject's eye-white colour, channel by channel.
  ASSERT_FALSE(t.interior.empty());
  EXPECT_EQ(table.textures.interior_reference, InteriorReference::kEyeWhiteColour);
  const cv::Vec3f mid = t.interior.at<cv::Vec3f>(t.interior.rows / 2, t.interior.cols / 2);
  const cv::Scalar white = eye_white_colour(smooth_photo(), test::ibug68(), closed_mouth(200, 200));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mid[c] * white[c], 210.0, 12.0) << c;
}

// Three open mouths painted 150, 200 and 215: their mean is 188, the medoid (the one nearest the
// mean) the 200 mouth itself.
TEST(Texture, TheMedoidInteriorIsOneSubjectsTheMeanTheirAverage) {
  const SyntheticSet set = synthetic_set({150, 200, 215});
  LearnOptions lo;
  lo.fapu = FapuMode::kPixels;
  const double white = eye_white_luma(smooth_photo(), test::ibug68(), closed_mouth(200, 200));
  auto middle = [&](InteriorRule rule) {
    FapTable table = learn_fap_table(test::ibug68(), set.shapes, lo);
    TextureLearnOptions to;
    to.interior = rule;
    learn_textures(table, set.photos, to);
    const cv::Mat& in = table.textures.expressions.front().interior;
    return in.at<cv::Vec3f>(in.rows / 2, in.cols / 2)[1] * white;
  };
  EXPECT_NEAR(middle(InteriorRule::kMean), (150 + 200 + 215) / 3.0, 6.0);
  EXPECT_NEAR(middle(InteriorRule::kMedoid), 200.0, 6.0);
  EXPECT_EQ(InteriorRule::kMedoid, TextureLearnOptions().interior);
}

// Three subjects whose "happy" photo is the neutral one brightened by 1.1 above the face centre
// (brows, eyes: less than half the face, so that the pair's median, a change of lighting, stays
// 0); two of them photographed with the frame 34 px above the face centre (through the brows),
// as Yale's photos end above some foreheads. Above that row fewer than half the pairs cover the
// face, and the ratio must fade there, not stop: cut, a surprise's brightened forehead ended in a
// straight hard edge across the brows of a new face.
TEST(Texture, TheRatioFadesWhereFewPairsCoverTheFace) {
  std::vector<LabelledShape> shapes;
  std::vector<TexturePhoto> photos;
  const double centres[3][2] = {{200, 200}, {196, 204}, {205, 198}};
  for (int k = 0; k < 3; ++k) {
    const std::string subject = "s" + std::to_string(k);
    shape::Shape n = closed_mouth(centres[k][0], centres[k][1]);
    cv::Mat neutral = smooth_photo(), brighter = neutral.clone();
    const int centre = int(centres[k][1]);
    neutral.rowRange(0, centre).convertTo(brighter.rowRange(0, centre), -1, 1.1);
    if (k > 0) {
      const int top = centre - 34;
      neutral = neutral.rowRange(top, neutral.rows).clone();
      brighter = brighter.rowRange(top, brighter.rows).clone();
      for (int i = 0; i < n.size(); ++i) n.set(i, n.x(i), n.y(i) - top);
    }
    shapes.push_back({subject, "neutral", n});
    shapes.push_back({subject, "happy", n});
    photos.push_back({subject, "neutral", neutral, n});
    photos.push_back({subject, "happy", brighter, n});
  }
  LearnOptions lo;
  lo.fapu = FapuMode::kPixels;
  FapTable table = learn_fap_table(test::ibug68(), shapes, lo);
  learn_textures(table, photos);
  const cv::Mat& ratio = table.textures.expressions.front().log_ratio;
  // Down the face's middle column (frame y: photo pixels below the eye line, times 100 / 88):
  // the brightening 12 px above the face centre, nothing at the top of the brows (42 px above),
  // and between them no step from one row to the next (the Gaussian ramp's steepest is
  // 0.095 / (4 sqrt(2 pi)) = 0.01 a pixel; cut, the step was 0.095 at 34 px above).
  const TextureFrame& f = table.textures.frame;
  const double units = 100.0 / 88.0;  // frame units per photo pixel (eye corners 88 px apart)
  const auto row = [&](double above_centre) {
    return int(std::lround(((25 - above_centre) * units - f.y0) * f.scale));
  };
  const int column = int(std::lround(-f.x0 * f.scale));
  EXPECT_GT(ratio.at<float>(row(12), column), 0.06);
  EXPECT_NEAR(ratio.at<float>(row(42), column), 0.0, 0.01);
  double steepest = 0;
  for (int y = row(42) + 1; y <= row(12); ++y)
    steepest = std::max(
        steepest, double(std::abs(ratio.at<float>(y, column) - ratio.at<float>(y - 1, column))));
  EXPECT_LT(steepest, 0.02);
}

TEST(Texture, AppliedToANewFaceDarkensTheCheekAndFillsTheMouth) {
  const FapTable table = textured_table();
  const shape::Shape face = closed_mouth(210, 190);
  const shape::Shape target = apply_expression(table, table.find("happy"), face);
  const cv::Mat photo = smooth_photo();
  SynthesisOptions plain;
  plain.fill_mouth = false;
  const Synthesis geometry = synthesise_expression(photo, test::ibug68(), face, target, plain);
  const TextureRequest ratio = texture_request(table, "happy", {}, TextureMode::kRatio);
  const Synthesis shaded =
      synthesise_expression(photo, test::ibug68(), face, target, plain, &ratio);
  EXPECT_GT(shaded.ratio_pixels, 100);
  const cv::Point cheek(int(210 + kCheek.x), int(190 + kCheek.y));
  // The luma is scaled by the ratio; the colour differences stay.
  auto luma = [](const cv::Vec3b& p) { return 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2]; };
  const cv::Vec3b a = shaded.image.at<cv::Vec3b>(cheek), b = geometry.image.at<cv::Vec3b>(cheek);
  EXPECT_NEAR(luma(a) / luma(b), kCheekFactor, 0.02);
  EXPECT_NEAR(int(a[2]) - int(a[0]), int(b[2]) - int(b[0]), 1);
  // Far from the cheek nothing changes.
  EXPECT_EQ(shaded.image.at<cv::Vec3b>(190, 260), geometry.image.at<cv::Vec3b>(190, 260));

  // The mouth: the learned interior fills the new opening, and only it (plus its blend band).
  const TextureRequest mouth = texture_request(table, "happy", {}, TextureMode::kMouth);
  const Synthesis filled = synthesise_expression(photo, test::ibug68(), face, target, {}, &mouth);
  EXPECT_TRUE(filled.mouth.learned);
  const cv::Point centre(int(std::lround(target.x(66))),
                         int(std::lround((target.y(62) + target.y(66)) / 2)));
  EXPECT_NEAR(filled.image.at<cv::Vec3b>(centre)[1], 210.0, 15.0);
  std::vector<cv::Point> inner;
  for (int i = 60; i < 68; ++i)
    inner.emplace_back(int(std::lround(filled.shape.x(i))), int(std::lround(filled.shape.y(i))));
  cv::Mat allowed(photo.size(), CV_8U, cv::Scalar(0));
  cv::fillConvexPoly(allowed, inner, cv::Scalar(255));
  constexpr int kBlendBand = 4;  // px: the feathered edge of the fill
  cv::dilate(allowed, allowed, cv::Mat(), cv::Point(-1, -1), kBlendBand);
  cv::Mat diff;
  cv::absdiff(filled.image, geometry.image, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  cv::Mat outside = (diff > 0) & ~allowed;
  EXPECT_EQ(cv::countNonZero(outside), 0);
  EXPECT_GT(cv::countNonZero(diff > 0), 50);
}

// An interior learned from grey photos (Yale's), nearly black, on a colour face: its dark parts
// take the lips' hue and no part is darker than the shaded cavity's middle (0.16 of the lip luma);
// on a grey face it stays as learned.
TEST(Texture, AGreyInteriorOnAColourFaceTakesTheLipsHueAndIsNoHole) {
  FapTable table = textured_table();
  constexpr float kDark = 0.02f;  // of the eye-white luma: about 4 grey levels
  table.textures.expressions.front().interior.setTo(cv::Scalar(kDark, kDark, kDark));
  const shape::Shape face = closed_mouth(210, 190);
  const shape::Shape target = apply_expression(table, table.find("happy"), face);
  const TextureRequest mouth = texture_request(table, "happy", {}, TextureMode::kMouth);
  cv::Mat photo = smooth_photo();
  std::vector<cv::Point> outer;
  for (int i = 48; i < 60; ++i) outer.emplace_back(int(face.x(i)), int(face.y(i)));
  const cv::Vec3b lips(110, 100, 190);  // BGR: red lips
  cv::fillConvexPoly(photo, outer, cv::Scalar(lips[0], lips[1], lips[2]));
  auto luma = [](const cv::Vec3b& p) { return 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2]; };
  const cv::Point centre(int(std::lround(target.x(66))),
                         int(std::lround((target.y(62) + target.y(66)) / 2)));
  const cv::Vec3b c = synthesise_expression(photo, test::ibug68(), face, target, {}, &mouth)
                          .image.at<cv::Vec3b>(centre);
  EXPECT_GE(luma(c), 0.16 * luma(lips) - 2.0);
  EXPECT_LT(luma(c), 0.16 * luma(lips) + 8.0);  // lifted, not made light
  // The lips' chromaticity: red over green and blue over green as the lips' (within 15%).
  EXPECT_NEAR(double(c[2]) / c[1], double(lips[2]) / lips[1], 0.15 * lips[2] / lips[1]);
  EXPECT_NEAR(double(c[0]) / c[1], double(lips[0]) / lips[1], 0.15 * lips[0] / lips[1]);

  cv::Mat grey;
  cv::cvtColor(photo, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(grey, grey, cv::COLOR_GRAY2BGR);  // a grey photo read as colour, as imread does
  const cv::Vec3b g = synthesise_expression(grey, test::ibug68(), face, target, {}, &mouth)
                          .image.at<cv::Vec3b>(centre);
  const double white = eye_white_colour(grey, test::ibug68(), face)[1];
  EXPECT_NEAR(g[1], kDark * white, 1.5);
  EXPECT_EQ(g[0], g[2]);
}

// The two bounds with known values: hard clamps; soft keeps a value within half a bound,
// bends one beyond it to b - b^2 / (4 |v|) (continuous with the same slope at b / 2) and stays
// below the bound, on either side with its own bound.
TEST(Texture, BoundedLogRatioClampsOrBendsAsAsked) {
  EXPECT_EQ(bounded_log_ratio(0.05, 0.15, 0.1, RatioBound::kHard), 0.05);
  EXPECT_EQ(bounded_log_ratio(0.3, 0.15, 0.1, RatioBound::kHard), 0.1);
  EXPECT_EQ(bounded_log_ratio(-0.3, 0.15, 0.1, RatioBound::kHard), -0.15);
  EXPECT_EQ(bounded_log_ratio(0.0, 0.15, 0.1, RatioBound::kSoft), 0.0);
  EXPECT_EQ(bounded_log_ratio(0.05, 0.15, 0.1, RatioBound::kSoft), 0.05);
  EXPECT_NEAR(bounded_log_ratio(0.1, 0.15, 0.1, RatioBound::kSoft), 0.075, 1e-12);
  EXPECT_NEAR(bounded_log_ratio(-0.3, 0.15, 0.1, RatioBound::kSoft), -(0.15 - 0.0225 / 1.2), 1e-12);
  EXPECT_NEAR(bounded_log_ratio(1e6, 0.15, 0.1, RatioBound::kSoft), 0.1, 1e-6);
  double last = 0;
  for (double v = 0.001; v < 2; v += 0.001) {  // increasing, below the bound, slope at most 1
    const double f = bounded_log_ratio(v, 0.15, 0.1, RatioBound::kSoft);
    EXPECT_GT(f, last);
    EXPECT_LT(f, 0.1);
    EXPECT_LE(f - last, 0.001 + 1e-12);
    last = f;
  }
  const double h = 1e-7;  // the slope just past the knee is 1, as before it
  EXPECT_NEAR((bounded_log_ratio(0.05 + h, 0.15, 0.1, RatioBound::kSoft) - 0.05) / h, 1.0, 1e-5);
  EXPECT_EQ(bounded_log_ratio(0.2, 0.0, 0.0, RatioBound::kSoft), 0.0);  // a zero bound: no change
}

// The cheek darkened to 0.9 (log -0.105) learned with a darkening bound of 0.08: the hard bound
// stores the clamped -0.08; the soft one stores the mean as it is, for the synthesis to bend once
// (bent at learning too, it was bent twice: weaker at mu 1 than the set showed).
TEST(Texture, ASoftBoundStoresTheMeanAndAHardOneClampsIt) {
  const SyntheticSet set = synthetic_set();
  LearnOptions lo;
  lo.fapu = FapuMode::kPixels;
  const FapTable geometry = learn_fap_table(test::ibug68(), set.shapes, lo);
  const auto cheek_value = [&](RatioBound bound) {
    FapTable table = geometry;
    TextureLearnOptions to;
    to.max_darken = 0.08;
    to.ratio_bound = bound;
    learn_textures(table, set.photos, to);
    const TextureFrame& f = table.textures.frame;
    const double units = 100.0 / 88.0;
    const cv::Point cheek(int(std::lround((kCheek.x * units - f.x0) * f.scale)),
                          int(std::lround(((kCheek.y + 25) * units - f.y0) * f.scale)));
    return double(table.textures.expressions.front().log_ratio.at<float>(cheek));
  };
  EXPECT_NEAR(cheek_value(RatioBound::kHard), -0.08, 1e-6);
  const double soft = cheek_value(RatioBound::kSoft);
  EXPECT_NEAR(soft, std::log(kCheekFactor), 0.025);
  EXPECT_LT(soft, -0.09);  // beyond the bound: not bent
}

// The cheek's learned log ratio, log 0.9 = -0.105, at mu 3 would be -0.316; the hard bound stops
// it at the table's bound (here set to 0.12), while at mu 1 it is inside the bound and applied as
// learned.
TEST(Texture, AtALargeMuTheRatioStaysWithinItsBounds) {
  FapTable table = textured_table();
  table.textures.max_darken = 0.12;
  const shape::Shape face = closed_mouth(210, 190);
  const cv::Mat photo = smooth_photo();
  SynthesisOptions plain;
  plain.fill_mouth = false;
  auto luma = [](const cv::Vec3b& p) { return 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2]; };
  const cv::Point cheek(int(210 + kCheek.x), int(190 + kCheek.y));
  auto darkening = [&](double mu) {
    const ApplyOptions m{mu, mu};
    const shape::Shape target = apply_expression(table, table.find("happy"), face, m);
    const TextureRequest ratio = texture_request(table, "happy", m, TextureMode::kRatio);
    const Synthesis geometry = synthesise_expression(photo, test::ibug68(), face, target, plain);
    const Synthesis shaded =
        synthesise_expression(photo, test::ibug68(), face, target, plain, &ratio);
    return luma(shaded.image.at<cv::Vec3b>(cheek)) / luma(geometry.image.at<cv::Vec3b>(cheek));
  };
  table.textures.ratio_bound = RatioBound::kHard;  // the learned 0.9 lies within the bound
  EXPECT_NEAR(darkening(1.0), kCheekFactor, 0.02);
  EXPECT_NEAR(darkening(3.0), std::exp(-0.12), 0.01);
  // Soft: log 0.9 is beyond half the bound, so it is bent already at mu 1; a larger mu darkens
  // more, never as far as the bound (one grey level of rounding allowed).
  table.textures.ratio_bound = RatioBound::kSoft;
  const double one = darkening(1.0), three = darkening(3.0);
  EXPECT_GT(one, kCheekFactor);
  EXPECT_LT(three, one - 0.01);
  EXPECT_GT(three, std::exp(-0.12) - 1.0 / 120);
}

TEST(Texture, ARatioOfOnesChangesNothing) {
  FapTable table = textured_table();
  table.textures.expressions.front().log_ratio.setTo(0);
  const shape::Shape face = closed_mouth(200, 200);
  const shape::Shape target = apply_expression(table, table.find("happy"), face);
  SynthesisOptions plain;
  plain.fill_mouth = false;
  const TextureRequest ratio = texture_request(table, "happy", {}, TextureMode::kRatio);
  const cv::Mat photo = smooth_photo();
  const Synthesis a = synthesise_expression(photo, test::ibug68(), face, target, plain);
  const Synthesis b = synthesise_expression(photo, test::ibug68(), face, target, plain, &ratio);
  EXPECT_EQ(b.ratio_pixels, 0);
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  // And a constant photo stays constant through the whole synthesis without a mouth fill.
  const cv::Mat flat(400, 400, CV_8UC3, cv::Scalar(90, 120, 200));
  EXPECT_EQ(cv::norm(synthesise_expression(flat, test::ibug68(), face, target, plain, &ratio).image,
                     flat, cv::NORM_INF),
            0.0);
}

// A brightening ratio on warm, light skin raises the luma only as far as the red channel allows,
// and keeps the colour differences whole: no channel clipped alone (a hue shift), no colour
// differences shrunk (a pale patch). On mid-tone skin the luma is scaled as learned.
TEST(Texture, BrighteningStopsAtTheGamutAndKeepsTheColour) {
  FapTable table = textured_table();
  cv::Mat& ratio_image = table.textures.expressions.front().log_ratio;
  ratio_image.setTo(0.08, ratio_image != 0);  // inside the face: brighten by e^0.08 = 1.083
  for (const cv::Vec3b& skin : {cv::Vec3b(170, 200, 245), cv::Vec3b(90, 110, 150)}) {
    const cv::Vec3b out = shaded_flat_cheek(table, skin);
    const double before = luma_of(skin), headroom = 255 - (double(skin[2]) - before);
    EXPECT_NEAR(luma_of(out), std::min(std::exp(0.08) * before, headroom), 1.0) << skin;
    EXPECT_NEAR(int(out[2]) - int(out[1]), int(skin[2]) - int(skin[1]), 1) << skin;
    EXPECT_NEAR(int(out[1]) - int(out[0]), int(skin[1]) - int(skin[0]), 1) << skin;
  }
}

// A darkening ratio scales the luma of unclipped skin as learned, fades out on skin near the top
// of the range and leaves clipped skin (a channel at 255: its colour washed out) as it is, where
// darkened it became a grey stain beside the unclipped skin.
TEST(Texture, DarkeningFadesOutOnClippedSkin) {
  FapTable table = textured_table();
  cv::Mat& ratio_image = table.textures.expressions.front().log_ratio;
  ratio_image.setTo(-0.1, ratio_image != 0);  // inside the face: darken by e^-0.1 = 0.905
  table.textures.ratio_bound = RatioBound::kHard;
  table.textures.max_darken = 0.3;
  const cv::Vec3b mid(90, 110, 150), light(180, 215, 239), half(200, 230, 247),
      clipped(225, 242, 255);
  EXPECT_NEAR(luma_of(shaded_flat_cheek(table, mid)), std::exp(-0.1) * luma_of(mid), 1.0);
  EXPECT_NEAR(luma_of(shaded_flat_cheek(table, light)), std::exp(-0.1) * luma_of(light), 1.0);
  // Half way into the fade (brightest channel 247 of 239..255): half the log ratio.
  EXPECT_NEAR(luma_of(shaded_flat_cheek(table, half)), std::exp(-0.05) * luma_of(half), 1.0);
  EXPECT_EQ(shaded_flat_cheek(table, clipped), clipped);
}

TEST(Texture, ModeNoneAsksForNothing) {
  const FapTable table = textured_table();
  EXPECT_EQ(texture_request(table, "happy", {}, TextureMode::kNone).texture, nullptr);
  const TextureRequest all = texture_request(table, "happy", {2.0, 1.0}, TextureMode::kAll);
  EXPECT_TRUE(all.ratio);
  EXPECT_TRUE(all.interior);
  EXPECT_DOUBLE_EQ(all.strength, 1.5);
}

TEST(Texture, SurvivesTheTableFileAndRefusesHostileSizes) {
  const FapTable table = textured_table();
  const std::string dir = test::temp_dir("texture_io");
  const std::string path = dir + "/table.yml";
  save_fap_table(path, table);
  const FapTable back = load_fap_table(path);
  ASSERT_EQ(back.textures.expressions.size(), 1u);
  const auto& a = table.textures.expressions.front();
  const auto& b = back.textures.expressions.front();
  EXPECT_EQ(back.textures.frame.size, table.textures.frame.size);
  EXPECT_LE(cv::norm(a.log_ratio, b.log_ratio, cv::NORM_INF), 1.0 / 4096 + 1e-6);
  EXPECT_LE(cv::norm(a.interior, b.interior, cv::NORM_INF), 1.0 / 64 + 1e-6);
  EXPECT_EQ(a.interior_box, b.interior_box);
  EXPECT_EQ(back.textures.interior_reference, InteriorReference::kEyeWhiteColour);
  EXPECT_EQ(back.textures.max_darken, table.textures.max_darken);
  EXPECT_EQ(back.textures.max_brighten, table.textures.max_brighten);
  EXPECT_EQ(back.textures.ratio_bound, RatioBound::kSoft);

  const std::string text = file_text(path);
  const std::string hostile =
      std::regex_replace(text, std::regex("\n   width: [0-9]+"), "\n   width: 99999999");
  ASSERT_NE(hostile, text);
  std::ofstream(dir + "/hostile.yml") << hostile;
  expect_refused(dir + "/hostile.yml", "out of range");  // a texture of 99999999 columns
}

// A table written before the interior_reference key existed keeps its meaning (relative to the
// face's luma); an unknown reference is refused.
TEST(Texture, TablesWithoutAnInteriorReferenceAreRelativeToTheFace) {
  const std::string dir = test::temp_dir("texture_reference");
  save_fap_table(dir + "/table.yml", textured_table());
  const std::string text = file_text(dir + "/table.yml");
  const std::regex key("\n   interior_reference: [a-z_]+");
  ASSERT_TRUE(std::regex_search(text, key));
  std::ofstream(dir + "/old.yml") << std::regex_replace(text, key, "");
  EXPECT_EQ(load_fap_table(dir + "/old.yml").textures.interior_reference, InteriorReference::kFace);
  std::ofstream(dir + "/bad.yml") << std::regex_replace(text, key,
                                                        "\n   interior_reference: teeth");
  expect_refused(dir + "/bad.yml", "interior_reference");
}

// A table written before the ratio_bound key existed was clamped, and is applied so; an unknown
// bound is refused.
TEST(Texture, TablesWithoutARatioBoundAreClamped) {
  const std::string dir = test::temp_dir("texture_bound");
  save_fap_table(dir + "/table.yml", textured_table());
  const std::string text = file_text(dir + "/table.yml");
  const std::regex key("\n   ratio_bound: [a-z]+");
  ASSERT_TRUE(std::regex_search(text, key));
  std::ofstream(dir + "/old.yml") << std::regex_replace(text, key, "");
  EXPECT_EQ(load_fap_table(dir + "/old.yml").textures.ratio_bound, RatioBound::kHard);
  std::ofstream(dir + "/bad.yml") << std::regex_replace(text, key, "\n   ratio_bound: tanh");
  expect_refused(dir + "/bad.yml", "ratio_bound");
}

// The eye whites' luma does not follow the skin: two faces of different skin with the same eye
// whites (each eye a third dark iris) give the same reference; without eye contours it is the
// face's mean luma.
TEST(Texture, EyeWhiteLumaIsTheEyeWhitesNotTheSkin) {
  const shape::Shape face = test::face68();
  for (int skin : {60, 190}) {
    cv::Mat photo(400, 400, CV_8UC3, cv::Scalar(skin, skin, skin));
    for (int first : {36, 42}) {
      std::vector<cv::Point> eye;
      for (int i = first; i < first + 6; ++i)
        eye.emplace_back(int(std::lround(face.x(i))), int(std::lround(face.y(i))));
      cv::fillConvexPoly(photo, eye, cv::Scalar(215, 215, 215));
      const cv::Rect box = cv::boundingRect(eye);
      cv::circle(photo, (box.tl() + box.br()) / 2, box.height / 2, cv::Scalar(40, 40, 40),
                 cv::FILLED);
    }
    EXPECT_NEAR(eye_white_luma(photo, test::ibug68(), face), 215.0, 1.0) << "skin " << skin;
    shape::Scheme no_eyes = test::ibug68();
    no_eyes.contours.clear();
    EXPECT_DOUBLE_EQ(eye_white_luma(photo, no_eyes, face), face_luma(photo, face));
  }
}

// A light blue iris as bright as the whites (a small or shadowed eye) does not tint them: the less
// colourful half of the brightest pixels is the sclera's.
TEST(Texture, EyeWhiteColourIsNotALightIrisColour) {
  const shape::Shape face = test::face68();
  cv::Mat photo(400, 400, CV_8UC3, cv::Scalar(120, 150, 200));  // skin
  // BGR; the iris a little lighter than the whites (luma 206 against 201) and a tenth of the eye.
  const cv::Scalar whites(196, 200, 206), iris(255, 215, 170);
  paint_eyes(photo, face, whites, iris, 0.25);
  const cv::Scalar c = eye_white_colour(photo, test::ibug68(), face);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], whites[k], 1.0) << k;
}

// The eye whites' colour, channel by channel: warm whites under a warm light, not the skin's or
// the irises' colour; the face's mean colour where the scheme has no eyes.
TEST(Texture, EyeWhiteColourIsTheWhitesColour) {
  const shape::Shape face = test::face68();
  cv::Mat photo(400, 400, CV_8UC3, cv::Scalar(90, 130, 200));  // skin
  const cv::Scalar whites(170, 200, 235);
  paint_eyes(photo, face, whites, cv::Scalar(30, 40, 60), 0.5);
  const cv::Scalar c = eye_white_colour(photo, test::ibug68(), face);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], whites[k], 1.0) << k;
  shape::Scheme no_eyes = test::ibug68();
  no_eyes.contours.clear();
  const cv::Scalar f = eye_white_colour(photo, no_eyes, face);
  EXPECT_GT(f[2] - f[0], 30.0);  // mostly skin
  const cv::Scalar luma_reference =
      interior_reference_colour(InteriorReference::kEyeWhites, photo, test::ibug68(), face);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(luma_reference[k], eye_white_luma(photo, test::ibug68(), face)) << k;
}

// Teeth learned under a white light take the new face's light: on the same face under an orange
// cast (blue 0.8, red 1.2), the filled mouth's red over blue grows by that cast's 1.5, as the eye
// whites' does, instead of staying white (which read as blue-grey on faces lit orange).
TEST(Texture, ALearnedInteriorTakesTheLightsColourFromTheEyeWhites) {
  const FapTable table = textured_table();
  const shape::Shape face = closed_mouth(210, 190);
  const shape::Shape target = apply_expression(table, table.find("happy"), face);
  const TextureRequest mouth = texture_request(table, "happy", {}, TextureMode::kMouth);
  const cv::Point centre(int(std::lround(target.x(66))),
                         int(std::lround((target.y(62) + target.y(66)) / 2)));
  cv::Mat white_light = smooth_photo();
  paint_lips(white_light, face, cv::Scalar(100, 100, 190));  // red: the interior keeps its colour
  cv::Mat orange;
  cv::multiply(white_light, cv::Scalar(0.8, 1.0, 1.2), orange);
  const cv::Vec3b a = synthesise_expression(white_light, test::ibug68(), face, target, {}, &mouth)
                          .image.at<cv::Vec3b>(centre);
  const cv::Vec3b b = synthesise_expression(orange, test::ibug68(), face, target, {}, &mouth)
                          .image.at<cv::Vec3b>(centre);
  const double before = double(a[2]) / a[0], after = double(b[2]) / b[0];
  EXPECT_NEAR(after / before, 1.5, 0.08);
}

// A colour interior on a grey photo is grey: the learned gums' red and the teeth's yellow would
// read as painted into a black-and-white picture; on the same face with red lips it keeps them.
TEST(Texture, AColourInteriorOnAGreyPhotoIsGrey) {
  FapTable table = textured_table();
  cv::Mat& interior = table.textures.expressions.front().interior;
  interior.forEach<cv::Vec3f>([](cv::Vec3f& v, const int*) {
    v = {v[0] * 0.8f, v[1], v[2] * 1.3f};
  });
  const shape::Shape face = closed_mouth(210, 190);
  const shape::Shape target = apply_expression(table, table.find("happy"), face);
  const TextureRequest mouth = texture_request(table, "happy", {}, TextureMode::kMouth);
  const cv::Point centre(int(std::lround(target.x(66))),
                         int(std::lround((target.y(62) + target.y(66)) / 2)));
  cv::Mat colour = smooth_photo(), grey;
  paint_lips(colour, face, cv::Scalar(100, 100, 190));
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(grey, grey, cv::COLOR_GRAY2BGR);
  const cv::Vec3b c = synthesise_expression(colour, test::ibug68(), face, target, {}, &mouth)
                          .image.at<cv::Vec3b>(centre);
  const cv::Vec3b g = synthesise_expression(grey, test::ibug68(), face, target, {}, &mouth)
                          .image.at<cv::Vec3b>(centre);
  EXPECT_GT(int(c[2]) - int(c[0]), 20);  // red on the colour face
  EXPECT_LE(std::max({g[0], g[1], g[2]}) - std::min({g[0], g[1], g[2]}), 2);
}

// A one-sided expression keeps its side: the learned table moves the left eye's lids and leaves
// the right eye's where they were (no left/right averaging).
TEST(Texture, AsymmetricExpressionsStayAsymmetric) {
  std::vector<LabelledShape> set;
  for (int k = 0; k < 4; ++k) {
    const shape::Shape n = test::face68(200 + 3 * k, 200 - 2 * k);
    shape::Shape wink = n;
    for (int i : {43, 44}) wink.set(i, n.x(i), n.y(i) + 4);  // the left upper lid comes down
    set.push_back({"s" + std::to_string(k), "neutral", n});
    set.push_back({"s" + std::to_string(k), "wink", wink});
  }
  for (LearnRule rule : {LearnRule::kMeanShape, LearnRule::kPaired}) {
    LearnOptions lo;
    lo.rule = rule;
    const FapTable t = learn_fap_table(test::ibug68(), set, lo);
    const ExpressionTable& w = t.find("wink");
    EXPECT_GT(w.ty[43], 0.1);
    EXPECT_GT(w.ty[44], 0.1);
    for (int i : {37, 38, 40, 41}) EXPECT_NEAR(w.ty[i], 0.0, 1e-9) << i;
  }
}
